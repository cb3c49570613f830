"""Degeneralization: transition-based generalized Büchi to state-based Büchi.

The classic counter construction: a state ``(q, l)`` remembers how many acceptance sets
(in a fixed order) have been seen since the last accepting visit; taking an edge advances
the counter over every set the edge carries, greedily, and a state whose counter reached
``k`` is accepting (and starts over). Three refinements keep the result small, each
language-preserving:

* the counter only matters inside a strongly connected component: an edge that enters a
  new SCC resets it (to a copy of the target that already exists when there is one);
* in a non-accepting SCC (whose internal edges miss some set) no copy is needed at all;
* sets that every internal edge of an SCC carries are skipped there;
* an accepting SCC may be entered at any level (the counter starts anywhere at most once
  per entry, and a run enters SCCs finitely often): the entry levels are chosen per SCC
  so that its copies are fewest, reusing a copy of an entry state that the other entries
  already reach (a level cache), and the order of the SCC's sets is chosen the same way
  (every order for up to 3 sets, else the given one or its reverse). Entering at the
  accepting level gives ``G(a -> F b)`` 2 states, not 3; entering at level 0 gives
  ``G(a -> G(b -> F c))`` 3 states, not 4.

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

import itertools
from collections import deque

from ltlcomm.omega.automaton import BuchiAutomaton, Edge, GeneralizedBuchiAutomaton
from ltlcomm.omega.scc import tarjan
from ltlcomm.omega.tableau import Budget

__all__ = ["degeneralize"]


class _Sccs:
    """The SCC structure the construction needs: the component of each state, which
    components are accepting, and the sets that matter in each (in order)."""

    def __init__(self, gba: GeneralizedBuchiAutomaton):
        n, k = gba.num_states, gba.num_sets
        self.out: list[list[tuple[int, int, int]]] = [[] for _ in range(n)]  # (dst, marks, edge)
        masks: dict[frozenset[int], int] = {}  # the edges share few distinct mark sets
        for idx, (e, mk) in enumerate(zip(gba.edges, gba.marks, strict=True)):
            if e.guard.cubes:
                m = masks.get(mk)
                if m is None:
                    m = masks[mk] = sum(1 << x for x in mk)
                self.out[e.src].append((e.dst, m, idx))
        # one state: one SCC, as tarjan finds it (with or without a loop)
        comps = [[0]] if n == 1 else tarjan([[d for d, _, _ in o] for o in self.out])
        self.comp_of = [0] * n
        for c, states in enumerate(comps):
            for q in states:
                self.comp_of[q] = c
        full = (1 << k) - 1
        # per SCC: marks on all internal edges (AND), marks on some internal edge (OR)
        every = [full] * len(comps)
        some = [0] * len(comps)
        internal = [False] * len(comps)
        for q in range(n):
            c = self.comp_of[q]
            for d, m, _ in self.out[q]:
                if self.comp_of[d] == c:
                    internal[c] = True
                    every[c] &= m
                    some[c] |= m
        self.accepting = [internal[c] and some[c] == full for c in range(len(comps))]
        self.relevant = [
            [i for i in range(k) if not every[c] >> i & 1] if self.accepting[c] else []
            for c in range(len(comps))
        ]
        self.members = comps
        self._inside: dict[int, dict[int, list[tuple[int, int]]]] = {}

    def step(self, q: int, level: int, m: int) -> int:
        """The level after an internal edge with marks ``m`` from ``(q, level)``: from the
        accepting level start over, then advance over every set in order the edge
        carries (skipping levels)."""
        rel = self.relevant[self.comp_of[q]]
        r = 0 if level == len(rel) else level
        while r < len(rel) and m >> rel[r] & 1:
            r += 1
        return r

    def closure(
        self,
        seeds: dict[int, int],
        c: int,
        budget: Budget | None,
        seen: set[tuple[int, int]] | None = None,
    ) -> set[tuple[int, int]]:
        """The copies ``(q, level)`` of SCC ``c`` reachable inside it from ``seeds``;
        with ``seen`` (a set closed already), that set extended in place."""
        seen = set() if seen is None else seen
        stack = [s for s in seeds.items() if s not in seen]
        seen.update(stack)
        rel = self.relevant[c]  # self.step, inlined: every state here lies in c
        top = len(rel)
        inside = self._internal(c)
        while stack:
            if budget is not None and len(seen) % 64 == 0:
                budget.check("degeneralization")
            q, lv = stack.pop()
            for d, m in inside[q]:
                r = 0 if lv == top else lv
                while r < top and m >> rel[r] & 1:
                    r += 1
                nxt = (d, r)
                if nxt not in seen:
                    seen.add(nxt)
                    stack.append(nxt)
        return seen

    def _internal(self, c: int) -> dict[int, list[tuple[int, int]]]:
        """The edges ``(dst, marks)`` inside SCC ``c``, per source state (remembered)."""
        got = self._inside.get(c)
        if got is None:
            comp_of = self.comp_of
            got = self._inside[c] = {
                q: [(d, m) for d, m, _ in self.out[q] if comp_of[d] == c] for q in self.members[c]
            }
        return got


def _entries(gba: GeneralizedBuchiAutomaton, sccs: _Sccs) -> dict[int, list[int]]:
    """The states of each accepting SCC that a run enters it by (initial states, targets
    of edges from other SCCs), in a fixed order."""
    found: dict[int, dict[int, None]] = {}
    for q in sorted(gba.initial):
        found.setdefault(sccs.comp_of[q], {})[q] = None
    for q in range(gba.num_states):
        for d, _, _ in sccs.out[q]:
            c = sccs.comp_of[d]
            if c != sccs.comp_of[q]:
                found.setdefault(c, {})[d] = None
    return {c: list(qs) for c, qs in found.items() if sccs.accepting[c]}


def _orders(sets: list[int]) -> list[list[int]]:
    """The orders of an SCC's sets that are tried: all of them for up to 3 sets, else
    the given order and its reverse."""
    if len(sets) <= 3:
        return [list(p) for p in itertools.permutations(sets)]
    return [sets, sets[::-1]]


def _choose_levels(
    sccs: _Sccs, c: int, entries: list[int], budget: Budget | None
) -> dict[int, int]:
    """The order of the sets of SCC ``c`` (stored in ``sccs.relevant[c]``) and the level
    at which each entry state is entered, chosen so that the copies of ``c`` are as few
    as possible (a level cache).

    Any entry level keeps the language: the counter starts anywhere at most once per
    entry into the SCC, and a run enters SCCs finitely often; any order of the sets does
    too. For every order and candidate start level (the accepting level first), the
    entries are seeded in turn, each reusing a copy of its state that the earlier seeds
    already reach, else the candidate level; the fewest copies win (the first of them).

    An SCC of one state ``q`` (its only entry) is entered at the accepting level without
    trying the others: from any copy of ``q`` a walk inside the SCC reaches an accepting
    copy (see :func:`degeneralize`), which can only be ``(q, top)``, so every other
    start's copies include those of ``(q, top)``, tried first."""
    best: tuple[int, list[int], dict[int, int]] | None = None
    only_top = _one_member(sccs, c)
    for order in _orders(sccs.relevant[c]):
        if budget is not None:
            budget.check("degeneralization (levels)")
        sccs.relevant[c] = order
        top = len(order)
        for start in [top] if only_top else [top, *range(top)]:
            seeds: dict[int, int] = {}
            reached: set[tuple[int, int]] = set()
            for q in entries:
                have = [lv for lv in range(top, -1, -1) if (q, lv) in reached]
                seeds[q] = have[0] if have else start
                if not have:
                    sccs.closure({q: start}, c, budget, reached)
            if best is None or len(reached) < best[0]:
                best = (len(reached), order, seeds)
    assert best is not None
    sccs.relevant[c] = best[1]
    return best[2]


def _one_member(sccs: _Sccs, c: int) -> bool:
    """Whether SCC ``c`` has one state (:func:`_choose_levels` tries one level then)."""
    return len(sccs.members[c]) == 1


def degeneralize(
    gba: GeneralizedBuchiAutomaton, *, budget: Budget | None = None, names: bool = True
) -> BuchiAutomaton:
    """An equivalent state-based Büchi automaton (only reachable states are built).

    Parameters
    ----------
    gba
        A transition-based generalized Büchi automaton.
    budget
        A running time budget (:class:`~ltlcomm.omega.tableau.Budget`), checked as states
        are built.
    names
        Whether to name the states (the translation pipeline, which drops the names,
        does not).

    Returns
    -------
    BuchiAutomaton
        State names are ``q`` or ``q.l`` (state of ``gba``, counter level), or none
        without ``names``; metadata is copied.

    Notes
    -----
    Trimmed in, trimmed out: when every state of ``gba`` is reachable and reaches an
    accepting SCC (no false guard), so does every state of the result
    (:func:`~ltlcomm.omega.trim.trim` returns it itself). Every copy is built from an
    initial copy, along edges with satisfiable guards. A copy ``(q, l)`` in an accepting
    SCC reaches an accepting copy: inside the SCC, a walk to an internal edge carrying
    the set the counter waits for advances it, and so on up to the accepting level (the
    counter only grows until then); from there, again, so that some accepting copy lies
    on a cycle. A copy of a state of another SCC follows the edges of ``q``'s path into
    an accepting SCC (every edge of a state is copied at each of its copies) to a copy
    there.
    """
    if budget is not None:
        budget.check("degeneralization")
    sccs = _Sccs(gba)
    chosen: dict[int, int] = {}
    if _no_sets(gba):
        # no acceptance set: every accepting SCC has one copy of each state, at level 0
        # (its accepting level), which _choose_levels would choose for every entry (one
        # order, of no set, one candidate level)
        chosen = {q: 0 for q in range(gba.num_states) if sccs.accepting[sccs.comp_of[q]]}
    else:
        for c, qs in _entries(gba, sccs).items():
            chosen.update(_choose_levels(sccs, c, qs, budget))
    ids: dict[tuple[int, int], int] = {}
    labels: list[str] | None = [] if names else None
    accepting: set[int] = set()
    queue: deque[tuple[int, int]] = deque()

    def state(q: int, level: int) -> int:
        key = (q, level)
        v = ids.get(key)
        if v is None:
            v = ids[key] = len(ids)
            if labels is not None:
                labels.append(gba.state_name(q) if level < 0 else f"{gba.state_name(q)}.{level}")
            c = sccs.comp_of[q]
            if sccs.accepting[c] and level == len(sccs.relevant[c]):
                accepting.add(v)
            queue.append(key)
        return v

    def entry_level(q: int) -> int:
        return chosen.get(q, -1)  # -1: the single copy of a non-accepting SCC

    initial = [state(q, entry_level(q)) for q in sorted(gba.initial)]
    edges: list[Edge] = []
    old_edges = gba.edges
    comp_of, accepting_scc = sccs.comp_of, sccs.accepting
    src = -1  # the states leave the queue in the order of their numbers
    while queue:
        src += 1
        if budget is not None and (src + 1) % 64 == 0:
            budget.check("degeneralization")
        q, level = queue.popleft()
        c = comp_of[q]
        for d, m, idx in sccs.out[q]:
            if comp_of[d] != c:
                dst = state(d, entry_level(d))
            elif not accepting_scc[c]:
                dst = state(d, -1)
            else:
                dst = state(d, sccs.step(q, level, m))
            e = old_edges[idx]
            # the edge itself when its ends keep their numbers (most states have one copy)
            edges.append(e if e.src == src and e.dst == dst else Edge(src, e.guard, dst))
    # valid by construction: states numbered as built, the edges of ``gba`` (over its
    # atoms) or copies with new ends, grouped by source in increasing order (the states
    # leave the queue in the order of their numbers)
    return BuchiAutomaton._trusted(
        len(ids),
        frozenset(initial),
        tuple(edges),
        frozenset(accepting),
        gba.atoms,
        None if labels is None else tuple(labels),
        gba.metadata,
    )


def _no_sets(gba: GeneralizedBuchiAutomaton) -> bool:
    """Whether :func:`degeneralize` takes its path for no acceptance set."""
    return gba.num_sets == 0
