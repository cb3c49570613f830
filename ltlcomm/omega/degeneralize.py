"""Degeneralization: transition-based generalized Büchi to state-based Büchi.

The classic counter construction: a state ``(q, l)`` remembers how many acceptance sets
(in a fixed order) have been seen since the last accepting visit; taking an edge advances
the counter over every set the edge carries, greedily, and a state whose counter reached
``k`` is accepting (and starts over). Three refinements keep the result small, each
language-preserving:

* the counter only matters inside a strongly connected component: an edge that enters a
  new SCC resets it (to a copy of the target that already exists when there is one);
* in a non-accepting SCC (whose internal edges miss some set) no copy is needed at all;
* sets that every internal edge of an SCC carries are skipped there, and an accepting
  SCC is entered at the accepting level (one extra accepting visit per entry into an SCC
  changes no run's acceptance, and the accepting copy of a state has the same successors
  as its level-0 copy: ``G(a -> F b)`` gets 2 states, not 3).

Examples
--------
>>> from ltlcomm.omega import Edge, GeneralizedBuchiAutomaton, Guard
>>> atoms = ("a", "b")
>>> gba = GeneralizedBuchiAutomaton(                 # G F a & G F b, one state, two sets
...     num_states=1, initial={0}, atoms=atoms, num_sets=2,
...     edges=[Edge(0, Guard.parse(g, atoms), 0)
...            for g in ("a & b", "a & !b", "!a & b", "!a & !b")],
...     marks=[{0, 1}, {0}, {1}, set()])
>>> ba = degeneralize(gba)
>>> ba.num_states, len(ba.accepting)
(3, 1)
>>> ba.accepts([], [{"a"}, {"b"}]), ba.accepts([], [{"a"}])
(True, False)
"""

from __future__ import annotations

from collections import deque

from ltlcomm.omega.automaton import BuchiAutomaton, Edge, GeneralizedBuchiAutomaton
from ltlcomm.omega.scc import tarjan
from ltlcomm.omega.tableau import Budget

__all__ = ["degeneralize"]


def degeneralize(gba: GeneralizedBuchiAutomaton, *, budget: Budget | None = None) -> BuchiAutomaton:
    """An equivalent state-based Büchi automaton (only reachable states are built).

    Parameters
    ----------
    gba
        A transition-based generalized Büchi automaton.
    budget
        A running time budget (:class:`~ltlcomm.omega.tableau.Budget`), checked as states
        are built.

    Returns
    -------
    BuchiAutomaton
        State names are ``q`` or ``q.l`` (state of ``gba``, counter level); metadata is
        copied.
    """
    n, k = gba.num_states, gba.num_sets
    out: list[list[tuple[int, int, int]]] = [[] for _ in range(n)]  # (dst, marks, edge)
    for idx, (e, mk) in enumerate(zip(gba.edges, gba.marks, strict=True)):
        if e.guard.cubes:
            out[e.src].append((e.dst, sum(1 << x for x in mk), idx))
    adj = [[d for d, _, _ in o] for o in out]
    comps = tarjan(adj)
    comp_of = [0] * n
    for c, states in enumerate(comps):
        for q in states:
            comp_of[q] = c
    full = (1 << k) - 1
    # per SCC: marks on all internal edges (AND), marks on some internal edge (OR)
    every: list[int] = [full] * len(comps)
    some: list[int] = [0] * len(comps)
    has_internal = [False] * len(comps)
    for q in range(n):
        for d, m, _ in out[q]:
            c = comp_of[q]
            if comp_of[d] == c:
                has_internal[c] = True
                every[c] &= m
                some[c] |= m
    accepting_scc = [has_internal[c] and some[c] == full for c in range(len(comps))]
    # the sets that matter in each accepting SCC, in order
    relevant = [
        [i for i in range(k) if not every[c] >> i & 1] if accepting_scc[c] else []
        for c in range(len(comps))
    ]
    # level r (0..len(relevant)) of an accepting SCC; r == len(relevant) is accepting.
    # Non-accepting SCCs use the single level -1.
    ids: dict[tuple[int, int], int] = {}
    names: list[str] = []
    accepting: set[int] = set()
    queue: deque[tuple[int, int]] = deque()
    first_level: dict[int, int] = {}

    def state(q: int, level: int) -> int:
        key = (q, level)
        v = ids.get(key)
        if v is None:
            v = ids[key] = len(names)
            names.append(gba.state_name(q) if level < 0 else f"{gba.state_name(q)}.{level}")
            c = comp_of[q]
            if accepting_scc[c] and level == len(relevant[c]):
                accepting.add(v)
            first_level.setdefault(q, level)
            queue.append(key)
        return v

    def entry_level(q: int) -> int:
        c = comp_of[q]
        if not accepting_scc[c]:
            return -1
        if q in first_level:
            return first_level[q]
        return len(relevant[c])

    initial = [state(q, entry_level(q)) for q in sorted(gba.initial)]
    edges: list[Edge] = []
    built = 0
    while queue:
        built += 1
        if budget is not None and built % 64 == 0:
            budget.check("degeneralization")
        q, level = queue.popleft()
        src = ids[(q, level)]
        c = comp_of[q]
        for d, m, idx in out[q]:
            guard = gba.edges[idx].guard
            if comp_of[d] != c:
                edges.append(Edge(src, guard, state(d, entry_level(d))))
                continue
            if not accepting_scc[c]:
                edges.append(Edge(src, guard, state(d, -1)))
                continue
            rel = relevant[c]
            r = 0 if level == len(rel) else level
            while r < len(rel) and m >> rel[r] & 1:
                r += 1
            edges.append(Edge(src, guard, state(d, r)))
    return BuchiAutomaton(
        num_states=len(names),
        initial=initial,
        edges=edges,
        accepting=accepting,
        atoms=gba.atoms,
        names=names,
        metadata=gba.metadata,
    )
