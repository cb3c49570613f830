"""Büchi automata: the types, guards, translators from LTL, operations and file formats.

The entry point is :func:`translate`, which turns a next-free LTL formula into a
state-based :class:`BuchiAutomaton` with the built-in tableau, Spot, or a command-line
translator (``ltl2tgba``, ``ltl2ba``, ``spin``, ``lbt``).

Examples
--------
>>> from ltlcomm.omega import BuchiAutomaton, Edge, Guard
>>> aut = BuchiAutomaton(num_states=1, initial={0}, accepting={0}, atoms=("p",),
...                      edges=[Edge(0, Guard.parse("p", ("p",)), 0)])
>>> aut.accepts([], [{"p"}]), aut.accepts([], [set()])
(True, False)
"""

from __future__ import annotations

from ltlcomm.omega.automaton import BuchiAutomaton, Edge, GeneralizedBuchiAutomaton
from ltlcomm.omega.emptiness import accepting_lasso, accepts, is_empty
from ltlcomm.omega.guard import Guard, exclusive_letters, letter_mask, mask_letter
from ltlcomm.omega.scc import SCC, strongly_connected_components

__all__ = [
    "SCC",
    "BuchiAutomaton",
    "Edge",
    "GeneralizedBuchiAutomaton",
    "Guard",
    "accepting_lasso",
    "accepts",
    "exclusive_letters",
    "is_empty",
    "letter_mask",
    "mask_letter",
    "strongly_connected_components",
]
