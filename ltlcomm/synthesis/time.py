"""The time objective (Remark 4, (37)): the run of least prefix-plus-cycle time whose cycle
rate is below rho_bar.

A run is a lasso of T: a path ``P = s_0 .. s_{n1-1}`` and a closed walk
``C = s_{n1} .. s_{n1+n2-1}``, the run ``P C^omega``; its time is the sum of ``w2`` over
the edges of P (including the edge into ``C[0]``) and over all edges of C. The lasso must
satisfy the formula and ``sum_C w1 / sum_C w2 < rho_bar``. The time is measured on the
lasso of T, not on a lasso of T x B: the product may need several passes of C before its
automaton component repeats, and counting those passes as "prefix" would penalise, for
instance, a single cycle through every region that starts at the initial state.

This is a resource-constrained cycle problem, solved exactly by dynamic programming over the
integer time:

- *prefix*: Dijkstra over pairs ``(x, S)``: "the cycle would start at x, and the automaton,
  having read the labels of the prefix, is in one of the states S" (a subset construction
  along T);
- *cycle*: for each entry s, the walks from s, indexed by time t, end node v and the
  *transfer relation* M of the labels read (for every automaton state q, the states reachable
  from q and those reachable through an accepting state), keeping the least cost
  ``sum (q w1 - p w2)`` for ``rho_bar = p/q``;
- a lasso is accepting iff some state in S reaches, in the graph of M, a cycle that uses an
  accepting step; its rate is below rho_bar iff its cost is negative.

The time is bounded by the total time of the rate-optimal plan (an admissible lasso), so the
program is finite and its answer is the exact optimum.

Examples
--------
Two ways to visit c forever from a: the short loop ``a -> c -> a`` communicates at rate 1/2,
the long one ``a -> b -> c -> a`` at rate 1/9:

>>> from fractions import Fraction
>>> from ltlcomm.graphs import TransitionSystem
>>> from ltlcomm.omega import translate
>>> ts = TransitionSystem(["a", "b", "c"], "a", {"a": {"a"}, "b": {"b"}, "c": {"c"}},
...     [("a", "c", 1, 2), ("c", "a", 1, 2), ("a", "b", 0, 3), ("b", "c", 1, 3)])
>>> aut = translate("G F c", exclusive=True)
>>> least_time_lasso(ts, aut, Fraction(1, 3), budget=100)[:3]
(8, (), ('a', 'b', 'c'))
>>> least_time_lasso(ts, aut, Fraction(3, 5), budget=100)[:3]
(4, (), ('a', 'c'))
"""

from __future__ import annotations

import heapq
from collections.abc import Hashable
from fractions import Fraction
from typing import Any

from ltlcomm.graphs import TransitionSystem

__all__ = ["least_time_lasso"]

State = Hashable
# transfer relation: (reach masks per automaton state, accepting-reach masks per state)
Relation = tuple[tuple[int, ...], tuple[int, ...]]


class _Letters:
    """Automaton successor masks on the labels of T's states, cached."""

    def __init__(self, ts: TransitionSystem, aut: Any) -> None:
        self.n = aut.num_states
        self.f_mask = sum(1 << q for q in aut.accepting)
        self.init_mask = sum(1 << q for q in aut.initial)
        self._succ: dict[State, tuple[int, ...]] = {}
        for s in ts.states:
            letter = aut.letter_mask(ts.label(s))
            self._succ[s] = tuple(
                sum(1 << d for d in aut.successors_mask(q, letter)) for q in range(self.n)
            )
        self._set_cache: dict[tuple[int, State], int] = {}

    def step_set(self, S: int, s: State) -> int:
        key = (S, s)
        out = self._set_cache.get(key)
        if out is None:
            succ = self._succ[s]
            out = 0
            q = 0
            m = S
            while m:
                if m & 1:
                    out |= succ[q]
                m >>= 1
                q += 1
            self._set_cache[key] = out
        return out

    def first(self, s: State) -> Relation:
        reach = self._succ[s]
        return reach, tuple(r & self.f_mask for r in reach)

    def extend(self, M: Relation, s: State) -> Relation:
        reach, acc = M
        new_reach = tuple(self.step_set(r, s) for r in reach)
        new_acc = tuple(
            self.step_set(a, s) | (nr & self.f_mask) for a, nr in zip(acc, new_reach, strict=True)
        )
        return new_reach, new_acc


def _good_mask(M: Relation, n: int) -> int:
    """States from which the graph of M reaches a cycle with an accepting step."""
    reach, acc = M
    # q is on a good cycle iff some accepting step q -> q' has q' reaching q back
    closure = list(reach)
    changed = True
    while changed:  # transitive closure by repeated squaring over at most n states
        changed = False
        for q in range(n):
            r = closure[q]
            extra = 0
            m = r
            i = 0
            while m:
                if m & 1:
                    extra |= closure[i]
                m >>= 1
                i += 1
            if extra | r != r:
                closure[q] = r | extra
                changed = True
    on_good = 0
    for q in range(n):
        a = acc[q]
        i = 0
        m = a
        while m:
            if m & 1 and (i == q or closure[i] >> q & 1):
                on_good |= 1 << q
                break
            m >>= 1
            i += 1
    good = on_good
    for q in range(n):
        if closure[q] & on_good:
            good |= 1 << q
    return good


def least_time_lasso(
    ts: TransitionSystem,
    automaton: Any,
    rho_bar: Fraction,
    budget: int,
    *,
    relaxed: frozenset[tuple[State, State]] = frozenset(),
) -> tuple[int, tuple[State, ...], tuple[State, ...], int] | None:
    """The accepting lasso of `ts` of least total time with cycle rate below `rho_bar`.

    Parameters
    ----------
    ts : TransitionSystem
    automaton : BuchiAutomaton
        For the formula; letters are the labels of the states of `ts`.
    rho_bar : Fraction
    budget : int
        Largest total time considered (the rate-optimal plan's time is a valid bound).
    relaxed : frozenset of (state, state)
        Edges of `ts` whose weights are only bounds (the on-demand build's pairs not yet
        computed): a cycle that takes one of them is admitted whatever its rate. Each gets
        the cost ``-(budget * c_max + 1)``, ``c_max`` the largest cost of another edge: a
        closed walk within the budget has at most `budget` edges (``w2 >= 1``), so its
        other edges cannot bring its cost back to 0.

    Returns
    -------
    (total, prefix, cycle, cost) or None
        `prefix` and `cycle` as T states (the run ``prefix . cycle^omega``), `total` their
        time, `cost` ``sum_C (q w1 - p w2) < 0``. Among lassos of least time, one of least
        cost (lowest rate). None when no admissible lasso fits the budget.
    """
    p, q = rho_bar.numerator, rho_bar.denominator
    L = _Letters(ts, automaton)
    G = ts.graph
    edge_cost = {(u, v): q * d["w1"] - p * d["w2"] for u, v, d in G.edges(data=True)}
    if relaxed:
        c_max = max([0, *(c for e, c in edge_cost.items() if e not in relaxed)])
        waive = -(budget * c_max + 1)
        edge_cost |= {e: waive for e in edge_cost if e in relaxed}
    out = {s: [(v, edge_cost[s, v], int(d["w2"])) for v, d in G.adj[s].items()] for s in ts.states}
    # prefix: Dijkstra over (x, S)
    start = (ts.initial, L.init_mask)
    dist: dict[tuple[State, int], int] = {start: 0}
    parent: dict[tuple[State, int], tuple[State, int] | None] = {start: None}
    heap: list[tuple[int, int, tuple[State, int]]] = [(0, 0, start)]
    tick = 1
    while heap:
        d0, _, node = heapq.heappop(heap)
        if d0 > dist[node] or d0 > budget:
            continue
        x, S = node
        S2 = L.step_set(S, x)
        if not S2:
            continue
        for y, _, dt in out[x]:
            nxt = (y, S2)
            nd = d0 + dt
            if nd <= budget and nd < dist.get(nxt, budget + 1):
                dist[nxt] = nd
                parent[nxt] = node
                heapq.heappush(heap, (nd, tick, nxt))
                tick += 1
    entries: dict[State, list[tuple[int, int]]] = {}
    for (x, S), d0 in dist.items():
        entries.setdefault(x, []).append((d0, S))
    for lst in entries.values():
        lst.sort()
    good_cache: dict[Relation, int] = {}
    best: tuple[int, int, State, int, Any] | None = None  # total, cost, s, S, cycle key
    order = sorted(entries, key=lambda s: (entries[s][0][0], repr(s)))
    for s in order:
        d_min = entries[s][0][0]
        limit = budget if best is None else best[0]
        if d_min + 1 > limit:
            continue
        horizon = limit - d_min
        layers: list[dict[tuple[State, Relation], tuple[int, Any]]] = [
            {} for _ in range(horizon + 1)
        ]
        layers[0][(s, L.first(s))] = (0, None)
        found_here: tuple[int, int, int, Any] | None = None  # total, cost, S, closing key
        # (v, M) reached earlier at a cost <= this one dominates: every continuation of the
        # later walk is also a continuation of the earlier one, sooner and no dearer
        cheapest: dict[tuple[State, Relation], int] = {}
        for t in range(horizon + 1):
            layer = layers[t]
            if not layer:
                continue
            for key0, (cost, _) in list(layer.items()):
                seen = cheapest.get(key0)
                if seen is not None and seen <= cost:
                    continue
                cheapest[key0] = cost
                v, M = key0
                for w, c, dt in out[v]:
                    t2 = t + dt
                    if t2 > horizon:
                        continue
                    nc = cost + c
                    if w == s and nc < 0:
                        good = good_cache.get(M)
                        if good is None:
                            good = _good_mask(M, L.n)
                            good_cache[M] = good
                        for d0, S in entries[s]:
                            total = d0 + t2
                            cur = (total, nc)
                            lim = best[:2] if best is not None else None
                            if lim is not None and cur >= lim:
                                break
                            if found_here is not None and cur >= found_here[:2]:
                                break
                            if S & good:
                                found_here = (total, nc, S, (t, v, M))
                                break
                    key = (w, L.extend(M, w))
                    old = layers[t2].get(key)
                    if old is None or nc < old[0]:
                        layers[t2][key] = (nc, (t, v, M))
            if found_here is not None and found_here[0] - d_min <= t:
                break
        if found_here is not None:
            total, nc, S, closing = found_here
            walk = _cycle_walk(layers, closing)
            cand = (total, nc, s, S, walk)
            if best is None or cand[:2] < best[:2]:
                best = cand
    if best is None:
        return None
    total, cost, s, S, walk = best
    back: tuple[State, int] | None = (s, S)
    chain = []
    while back is not None:
        chain.append(back[0])
        back = parent[back]
    chain.reverse()
    return total, tuple(chain[:-1]), tuple(walk), cost


def _cycle_walk(layers: list[dict], closing: tuple[int, State, Relation]) -> list[State]:
    nodes: list[State] = []
    key: Any = closing
    while key is not None:
        t, v, M = key
        nodes.append(v)
        key = layers[t][(v, M)][1]
    nodes.reverse()
    return nodes
