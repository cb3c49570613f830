"""The checking layer: LTL model checking of transition systems, and checks on formulas.

=========================  =============================================================
:mod:`~.model`             :func:`model_check`, :class:`CheckResult`, counterexamples
:mod:`~.system`            the system side: a Kripke structure from a transition system
                           or a networkx graph, deadlock handling
:mod:`~.product`           the on-the-fly product with a Büchi automaton, Couvreur's
                           emptiness check, short lassos
:mod:`~.formulas`          :func:`is_satisfiable`, :func:`is_valid`, :func:`implies`,
                           :func:`equivalent`, :func:`example_word`,
                           :func:`difference_word`
:mod:`~.word`              :class:`Word`, a lasso word with ``prefix`` and ``cycle``
=========================  =============================================================

Examples
--------
>>> import networkx as nx
>>> from ltlcomm.checking import model_check, equivalent
>>> G = nx.DiGraph([("idle", "busy"), ("busy", "idle")])
>>> G.nodes["busy"]["labels"] = ["busy"]
>>> model_check(G, "G F busy", initial="idle").holds
True
>>> equivalent("G F busy", "G F F busy")
True
"""

from __future__ import annotations

from ltlcomm.checking.formulas import (
    difference_word,
    equivalent,
    example_word,
    implies,
    is_satisfiable,
    is_valid,
)
from ltlcomm.checking.model import (
    CheckResult,
    CheckStats,
    Counterexample,
    check_backend,
    model_check,
)
from ltlcomm.checking.system import DEADLOCK_MODES, Kripke, graph_from_dict, kripke
from ltlcomm.checking.word import Word

__all__ = [
    "DEADLOCK_MODES",
    "CheckResult",
    "CheckStats",
    "Counterexample",
    "Kripke",
    "Word",
    "check_backend",
    "difference_word",
    "equivalent",
    "example_word",
    "graph_from_dict",
    "implies",
    "is_satisfiable",
    "is_valid",
    "kripke",
    "model_check",
]
