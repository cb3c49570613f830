"""Strongly connected components of an automaton, with their acceptance marks.

Tarjan's algorithm, iterative (no recursion limit), on the graph of the edges whose guard
is satisfiable. An SCC is *accepting* when a run can stay in it forever and be accepting:
it is non-trivial (it has an internal edge) and, for a Büchi automaton, holds an accepting
state; for a generalized Büchi automaton, its internal edges carry every mark.

Examples
--------
>>> from ltlcomm.omega import BuchiAutomaton, Edge, Guard
>>> t = Guard.true(("p",))
>>> aut = BuchiAutomaton(num_states=3, initial={0}, accepting={2}, atoms=("p",),
...     edges=[Edge(0, t, 1), Edge(1, t, 0), Edge(1, t, 2), Edge(2, t, 2)])
>>> [(sorted(c.states), c.accepting) for c in strongly_connected_components(aut)]
[([2], True), ([0, 1], False)]
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

from ltlcomm.omega.automaton import BuchiAutomaton, GeneralizedBuchiAutomaton

__all__ = ["SCC", "strongly_connected_components", "tarjan"]


def tarjan(adj: Sequence[Sequence[int]], roots: Sequence[int] | None = None) -> list[list[int]]:
    """The SCCs of the graph ``adj`` (``adj[v]`` = successors of ``v``), in reverse
    topological order (every edge leaves an SCC for one listed earlier, or stays inside).

    Only the nodes reachable from ``roots`` are visited (default: all nodes).

    Examples
    --------
    >>> tarjan([[1], [0, 2], []])
    [[2], [1, 0]]
    """
    n = len(adj)
    index = [-1] * n
    low = [0] * n
    on_stack = [False] * n
    stack: list[int] = []
    out: list[list[int]] = []
    counter = 0
    for root in range(n) if roots is None else roots:
        if index[root] != -1:
            continue
        work = [(root, 0)]
        index[root] = low[root] = counter
        counter += 1
        stack.append(root)
        on_stack[root] = True
        while work:
            v, i = work[-1]
            succ = adj[v]
            if i < len(succ):
                work[-1] = (v, i + 1)
                w = succ[i]
                if index[w] == -1:
                    index[w] = low[w] = counter
                    counter += 1
                    stack.append(w)
                    on_stack[w] = True
                    work.append((w, 0))
                elif on_stack[w] and index[w] < low[v]:
                    low[v] = index[w]
            else:
                work.pop()
                if work and low[v] < low[work[-1][0]]:
                    low[work[-1][0]] = low[v]
                if low[v] == index[v]:
                    comp = []
                    while True:
                        w = stack.pop()
                        on_stack[w] = False
                        comp.append(w)
                        if w == v:
                            break
                    out.append(comp)
    return out


@dataclass(frozen=True, slots=True)
class SCC:
    """A strongly connected component: its ``states``; ``trivial`` when it is a single
    state without a self-loop (no run stays there); ``marks``, the acceptance marks on its
    internal edges (for a Büchi automaton ``{0}`` when it holds an accepting state and is
    non-trivial); ``accepting``, whether some run that stays in it forever is accepting.
    """

    states: frozenset[int]
    trivial: bool
    marks: frozenset[int]
    accepting: bool


def strongly_connected_components(
    aut: BuchiAutomaton | GeneralizedBuchiAutomaton, *, reachable_only: bool = False
) -> tuple[SCC, ...]:
    """The SCCs of ``aut`` in reverse topological order, with acceptance information.

    Parameters
    ----------
    aut
        A Büchi or generalized Büchi automaton. Edges with an unsatisfiable guard are
        ignored.
    reachable_only
        Only the states reachable from the initial states.
    """
    n = aut.num_states
    adj: list[list[int]] = [[] for _ in range(n)]
    for e in aut.edges:
        if e.guard.cubes:
            adj[e.src].append(e.dst)
    comps = tarjan(adj, sorted(aut.initial) if reachable_only else None)
    comp_of = [-1] * n
    for k, c in enumerate(comps):
        for v in c:
            comp_of[v] = k
    internal: list[set[int]] = [set() for _ in comps]
    has_edge = [False] * len(comps)
    if isinstance(aut, GeneralizedBuchiAutomaton):
        for e, m in zip(aut.edges, aut.marks, strict=True):
            k = comp_of[e.src]
            if e.guard.cubes and k >= 0 and comp_of[e.dst] == k:
                has_edge[k] = True
                internal[k] |= m
        full = set(range(aut.num_sets))
    else:
        for e in aut.edges:
            k = comp_of[e.src]
            if e.guard.cubes and k >= 0 and comp_of[e.dst] == k:
                has_edge[k] = True
        for k, c in enumerate(comps):
            if has_edge[k] and any(v in aut.accepting for v in c):
                internal[k].add(0)
        full = {0}
    return tuple(
        SCC(
            states=frozenset(c),
            trivial=not has_edge[k],
            marks=frozenset(internal[k]),
            accepting=has_edge[k] and internal[k] >= full,
        )
        for k, c in enumerate(comps)
    )
