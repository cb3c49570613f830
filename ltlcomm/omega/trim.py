"""Trimming: keep the states that lie on some accepting run.

A state is useful when it is reachable from an initial state and can reach an accepting
SCC (a non-trivial SCC holding an accepting state, or for a generalized automaton an SCC
whose internal edges carry every mark). Everything else, and every edge with an
unsatisfiable guard, is removed; the language is unchanged. States are renumbered in
increasing order of their old numbers.

Examples
--------
>>> from ltlcomm.omega import BuchiAutomaton, Edge, Guard
>>> t = Guard.true(("p",))
>>> aut = BuchiAutomaton(num_states=4, initial={0}, accepting={1, 3}, atoms=("p",),
...     edges=[Edge(0, t, 1), Edge(1, t, 1), Edge(0, t, 2), Edge(3, t, 3)])
>>> small = trim(aut)          # 2 is a dead end, 3 is unreachable
>>> small.num_states, sorted(small.accepting)
(2, [1])
"""

from __future__ import annotations

from typing import Any, TypeVar, cast

from ltlcomm.omega.automaton import BuchiAutomaton, Edge, GeneralizedBuchiAutomaton
from ltlcomm.omega.scc import tarjan

__all__ = ["renumber", "trim", "useful_states"]

A = TypeVar("A", BuchiAutomaton, GeneralizedBuchiAutomaton)


def useful_states(aut: BuchiAutomaton | GeneralizedBuchiAutomaton) -> frozenset[int]:
    """The states that are reachable and can reach an accepting SCC."""
    # the SCCs of strongly_connected_components(aut, reachable_only=True), decided here
    # without building them (a trim is asked for after every reduction stage)
    n = aut.num_states
    if _one_state(aut):
        return _one_state_useful(aut)
    adj: list[list[int]] = [[] for _ in range(n)]
    pred: list[list[int]] = [[] for _ in range(n)]
    live = []  # the indices of the edges with a satisfiable guard
    for k, e in enumerate(aut.edges):
        if e.guard.cubes:
            adj[e.src].append(e.dst)
            pred[e.dst].append(e.src)
            live.append(k)
    comps = tarjan(adj, sorted(aut.initial))
    comp_of = [-1] * n
    for c, members in enumerate(comps):
        for v in members:
            comp_of[v] = c
    # accepting SCCs: an internal edge, and an accepting state (Büchi) or every mark on
    # the internal edges (generalized)
    good: set[int] = set()
    if isinstance(aut, GeneralizedBuchiAutomaton):
        full = (1 << aut.num_sets) - 1
        got = [-1] * len(comps)  # -1: no internal edge
        for k in live:
            e = aut.edges[k]
            c = comp_of[e.src]
            if c >= 0 and comp_of[e.dst] == c:
                got[c] = max(got[c], 0) | sum(1 << x for x in aut.marks[k])
        for c, members in enumerate(comps):
            if got[c] >= 0 and got[c] & full == full:
                good.update(members)
    else:
        internal = [False] * len(comps)
        for k in live:
            e = aut.edges[k]
            c = comp_of[e.src]
            if c >= 0 and comp_of[e.dst] == c:
                internal[c] = True
        accepting = aut.accepting
        for c, members in enumerate(comps):
            if internal[c] and any(v in accepting for v in members):
                good.update(members)
    stack = list(good)
    while stack:
        q = stack.pop()
        for p in pred[q]:
            if p not in good and comp_of[p] >= 0:
                good.add(p)
                stack.append(p)
    return frozenset(good)


def _one_state(aut: BuchiAutomaton | GeneralizedBuchiAutomaton) -> bool:
    """Whether :func:`useful_states` takes its one-state path."""
    return aut.num_states == 1


def _one_state_useful(aut: BuchiAutomaton | GeneralizedBuchiAutomaton) -> frozenset[int]:
    """:func:`useful_states` of a one-state automaton, without the graph (8 µs of the
    translation of ``G p1 & ... & G p4``): its edges are self-loops, so the state is
    useful when it is initial and its loops with a satisfiable guard make it an
    accepting SCC (some loop, and the state accepting, or every mark on the loops)."""
    if not aut.initial:
        return frozenset()
    live = [k for k, e in enumerate(aut.edges) if e.guard.cubes]
    if not live:
        return frozenset()
    if isinstance(aut, GeneralizedBuchiAutomaton):
        got = 0
        for k in live:
            got |= sum(1 << x for x in aut.marks[k])
        full = (1 << aut.num_sets) - 1
        return frozenset({0}) if got & full == full else frozenset()
    return frozenset({0}) if 0 in aut.accepting else frozenset()


def renumber(aut: A, keep: frozenset[int] | set[int]) -> A:
    """The sub-automaton on the states ``keep`` (renumbered in order), satisfiable edges
    between them only (``aut`` itself when that is all of it)."""
    if len(keep) == aut.num_states and all(e.guard.cubes for e in aut.edges):
        return aut
    new = {q: i for i, q in enumerate(sorted(keep))}
    names = None if aut.names is None else [aut.names[q] for q in sorted(keep)]
    idx = [k for k, e in enumerate(aut.edges) if e.src in new and e.dst in new and e.guard.cubes]
    edges = [Edge(new[aut.edges[k].src], aut.edges[k].guard, new[aut.edges[k].dst]) for k in idx]
    initial = {new[q] for q in aut.initial if q in new}
    if isinstance(aut, GeneralizedBuchiAutomaton):
        return cast(
            Any,
            GeneralizedBuchiAutomaton(
                num_states=len(new),
                initial=initial,
                edges=edges,
                marks=[aut.marks[k] for k in idx],
                num_sets=aut.num_sets,
                atoms=aut.atoms,
                names=names,
                metadata=aut.metadata,
            ),
        )
    return cast(
        Any,
        BuchiAutomaton(
            num_states=len(new),
            initial=initial,
            edges=edges,
            accepting={new[q] for q in aut.accepting if q in new},
            atoms=aut.atoms,
            names=names,
            metadata=aut.metadata,
        ),
    )


def trim(aut: A) -> A:
    """``aut`` restricted to its useful states (see :func:`useful_states`)."""
    return renumber(aut, useful_states(aut))
