"""Restriction to exclusive letters.

When every state of the transition system lies in at most one region, the automaton only
ever reads the empty letter and the singletons ``{p}``. Restricting to those letters
rewrites each guard in its small exclusive form (see :meth:`Guard.restrict_exclusive`),
removes the edges that no exclusive letter can take, and trims. On exclusive words the
result accepts exactly what the original accepts.

Examples
--------
>>> from ltlcomm.omega import BuchiAutomaton, Edge, Guard
>>> atoms = ("a", "b")
>>> aut = BuchiAutomaton(num_states=1, initial={0}, accepting={0}, atoms=atoms,
...     edges=[Edge(0, Guard.parse("a & b", atoms), 0), Edge(0, Guard.parse("a & !b", atoms), 0)])
>>> [str(e.guard) for e in restrict_exclusive(aut).edges]
['a']
"""

from __future__ import annotations

from typing import Any, TypeVar, cast

from ltlcomm.omega.automaton import BuchiAutomaton, Edge, GeneralizedBuchiAutomaton
from ltlcomm.omega.trim import trim

__all__ = ["restrict_exclusive"]

A = TypeVar("A", BuchiAutomaton, GeneralizedBuchiAutomaton)


def restrict_exclusive(aut: A) -> A:
    """``aut`` with guards restricted to the exclusive letters, dead edges removed, trimmed;
    ``metadata["exclusive"]`` is set to True."""
    meta = {**aut.metadata, "exclusive": True}
    keep = [k for k, e in enumerate(aut.edges)]
    guards = [aut.edges[k].guard.restrict_exclusive() for k in keep]
    edges = [Edge(aut.edges[k].src, g, aut.edges[k].dst) for k, g in zip(keep, guards, strict=True)]
    if isinstance(aut, GeneralizedBuchiAutomaton):
        out: BuchiAutomaton | GeneralizedBuchiAutomaton = GeneralizedBuchiAutomaton(
            num_states=aut.num_states,
            initial=aut.initial,
            edges=edges,
            marks=aut.marks,
            num_sets=aut.num_sets,
            atoms=aut.atoms,
            names=aut.names,
            metadata=meta,
        )
    else:
        out = BuchiAutomaton(
            num_states=aut.num_states,
            initial=aut.initial,
            edges=edges,
            accepting=aut.accepting,
            atoms=aut.atoms,
            names=aut.names,
            metadata=meta,
        )
    return cast(A, trim(cast(Any, out)))
