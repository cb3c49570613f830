"""Büchi automata: the types, guards, translators from LTL, operations and file formats.

The entry point is :func:`translate`, which turns a next-free LTL formula into a
state-based :class:`BuchiAutomaton` with the built-in tableau, Spot, or a command-line
translator (``ltl2tgba``, ``ltl2ba``, ``spin``, ``lbt``).

Examples
--------
>>> from ltlcomm.omega import translate
>>> aut = translate("G F p & F q", backend="tableau")
>>> aut.accepts([{"q"}], [{"p"}]), aut.accepts([], [{"p"}])
(True, False)
"""

from __future__ import annotations

from ltlcomm.omega.automaton import BuchiAutomaton, Edge, GeneralizedBuchiAutomaton
from ltlcomm.omega.backends import available_backends, spot_available
from ltlcomm.omega.caches import clear_caches
from ltlcomm.omega.complement import complement
from ltlcomm.omega.degeneralize import degeneralize
from ltlcomm.omega.dot import to_dot, to_text
from ltlcomm.omega.emptiness import accepting_lasso, accepts, is_empty
from ltlcomm.omega.exclusive import restrict_exclusive
from ltlcomm.omega.generate import random_automaton
from ltlcomm.omega.guard import Guard, exclusive_letters, letter_mask, mask_letter
from ltlcomm.omega.hoa import read_hoa, read_hoa_all, to_hoa, write_hoa
from ltlcomm.omega.inclusion import are_equivalent, contains, difference_word
from ltlcomm.omega.lbt import read_lbt
from ltlcomm.omega.never import read_never
from ltlcomm.omega.product import complete, intersection, product
from ltlcomm.omega.relabel import relabel, with_atoms
from ltlcomm.omega.scc import SCC, strongly_connected_components
from ltlcomm.omega.simulation import direct_simulation, reduce_simulation
from ltlcomm.omega.tableau import tableau
from ltlcomm.omega.translate import BACKENDS, reduce, translate
from ltlcomm.omega.trim import trim

__all__ = [
    "BACKENDS",
    "SCC",
    "BuchiAutomaton",
    "Edge",
    "GeneralizedBuchiAutomaton",
    "Guard",
    "accepting_lasso",
    "accepts",
    "are_equivalent",
    "available_backends",
    "clear_caches",
    "complement",
    "complete",
    "contains",
    "degeneralize",
    "difference_word",
    "direct_simulation",
    "exclusive_letters",
    "intersection",
    "is_empty",
    "letter_mask",
    "mask_letter",
    "product",
    "random_automaton",
    "read_hoa",
    "read_hoa_all",
    "read_lbt",
    "read_never",
    "reduce",
    "reduce_simulation",
    "relabel",
    "restrict_exclusive",
    "spot_available",
    "strongly_connected_components",
    "tableau",
    "to_dot",
    "to_hoa",
    "to_text",
    "translate",
    "trim",
    "with_atoms",
    "write_hoa",
]
