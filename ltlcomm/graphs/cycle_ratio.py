"""The exact minimum cycle ratio  min over cycles C of  sum_C w1 / sum_C w2.

The search is Howard's policy iteration (Cochet-Terrasson, Cohen, Gaubert, McGettrick and
Quadrat 1998) in floating point, vectorised with numpy over all strongly connected
components at once; its answer is then *proved* in exact integer arithmetic. For a
candidate ratio ``lambda = p/q`` (the exact ratio of the best cycle the float phase found,
weights scaled to integers) the integer costs ``c(e) = q w1(e) - p w2(e)`` admit a
potential ``x`` with ``c(u, v) + x(v) - x(u) >= 0`` on every edge exactly when no cycle
has a ratio below ``lambda``. The potential comes from the final policy, in exact
integers; when the check fails on some edge (the float phase could not tell two ratios
apart), the component is finished by Lawler's parametric search: networkx's exact
negative-cycle test on ``c`` gives a cycle of smaller ratio, which becomes the new
candidate, until none is left. The result is therefore exact for integer, rational and
(rationalised) float weights.

Examples
--------
A triangle ``a -> b -> c -> a`` and a two-cycle ``a <-> c``:

>>> import networkx as nx
>>> from ltlcomm.graphs import min_cycle_ratio
>>> G = nx.DiGraph()
>>> G.add_edge("a", "b", w1=1, w2=4)
>>> G.add_edge("b", "c", w1=1, w2=4)
>>> G.add_edge("c", "a", w1=1, w2=4)
>>> G.add_edge("a", "c", w1=3, w2=2)
>>> min_cycle_ratio(G)          # the triangle: 3/12; the two-cycle: 4/6
(Fraction(1, 4), ['a', 'b', 'c'])
"""

from __future__ import annotations

import math
import operator
from collections.abc import Hashable, Mapping, Sequence
from dataclasses import dataclass, field
from fractions import Fraction
from numbers import Rational
from typing import Any

import networkx as nx
import numpy as np
from scipy.sparse import csr_matrix
from scipy.sparse.csgraph import connected_components

from ltlcomm.errors import GraphError

__all__ = ["CycleRatio", "min_cycle_ratio", "scc_cycle_ratios", "walk_ratio"]

_INT64_SAFE = 2**62


@dataclass(frozen=True)
class CycleRatio:
    """The minimum cycle ratio of one strongly connected component, with its proof."""

    ratio: Fraction
    """``min sum w1 / sum w2`` over the cycles of the component."""
    cycle: tuple[Hashable, ...]
    """A cycle attaining it: nodes ``v0, v1, ..., v_{k-1}`` with edges ``v_i -> v_{i+1}``
    and the closing edge ``v_{k-1} -> v0``."""
    nodes: frozenset[Hashable]
    """The nodes of the component."""
    potential: Mapping[Hashable, Fraction] = field(default_factory=dict, repr=False)
    """Node -> Fraction ``x`` with ``w1(u, v) - ratio * w2(u, v) + x(v) - x(u) >= 0`` on
    every edge of the component (the certificate; summing it around any cycle shows that no
    cycle has a smaller ratio). Edges where it is 0 are the *tight* edges: a cycle has ratio
    `ratio` exactly when all its edges are tight. Empty unless asked for
    (``potentials=True``)."""


def _as_fraction(value: Any, name: str, u: Any, v: Any) -> Fraction | int:
    if isinstance(value, bool):
        raise GraphError(f"edge ({u!r}, {v!r}): weight {name!r} is a bool ({value!r})")
    if isinstance(value, int | np.integer):
        return int(value)
    if isinstance(value, Fraction):
        return value
    if isinstance(value, Rational):
        return Fraction(int(value.numerator), int(value.denominator))
    if isinstance(value, float | np.floating):
        if not math.isfinite(value):
            raise GraphError(f"edge ({u!r}, {v!r}): weight {name!r} is {value!r}, not finite")
        # The float's exact binary value: exact answers for what the caller gave.
        return Fraction(float(value))
    raise GraphError(
        f"edge ({u!r}, {v!r}): weight {name!r} must be a number (int, Fraction or float), "
        f"got {value!r} ({type(value).__name__})"
    )


class _Arrays:
    """Integer-scaled weights of a DiGraph as arrays, edges grouped by source."""

    def __init__(self, G: nx.DiGraph, w1: str, w2: str) -> None:
        if not isinstance(G, nx.DiGraph) or G.is_multigraph():
            raise GraphError(
                "min_cycle_ratio needs a networkx.DiGraph (directed, no parallel edges), "
                f"got {type(G).__name__}"
            )
        nodes = list(G)
        index = {v: i for i, v in enumerate(nodes)}
        src_l: list[int] = []
        dst_l: list[int] = []
        a: list[Any] = []
        b: list[Any] = []
        # Adjacency order groups the edges by source, in node order: no sort needed.
        # (the raw dict of dicts: the view classes cost seconds on 10^6 edges)
        adj = G._succ if isinstance(getattr(G, "_succ", None), dict) else G.adj
        get = index.__getitem__
        get1, get2 = operator.itemgetter(w1), operator.itemgetter(w2)
        for u, nbrs in adj.items():
            src_l.extend([index[u]] * len(nbrs))
            dst_l.extend(map(get, nbrs))
            datas = nbrs.values()
            try:
                a.extend(map(get1, datas))
                b.extend(map(get2, datas))
            except KeyError:
                for v, d in nbrs.items():
                    for name in (w1, w2):
                        if name not in d:
                            raise GraphError(
                                f"edge ({u!r}, {v!r}) has no weight attribute {name!r}; "
                                f"every edge needs {w1!r} and {w2!r}"
                            ) from None
                raise
        m = len(a)
        types = set(map(type, a)) | set(map(type, b))
        scale = 1
        if types <= {int}:
            if m and min(b) <= 0:
                k = next(i for i, y in enumerate(b) if y <= 0)
                self._bad_w2(nodes[src_l[k]], nodes[dst_l[k]], w2, b[k])
        else:
            for k in range(m):
                u, v = nodes[src_l[k]], nodes[dst_l[k]]
                a[k] = _as_fraction(a[k], w1, u, v)
                b[k] = _as_fraction(b[k], w2, u, v)
                if b[k] <= 0:
                    self._bad_w2(u, v, w2, b[k])
            for val in (*a, *b):
                if isinstance(val, Fraction):
                    scale = math.lcm(scale, val.denominator)
            a = [int(x * scale) for x in a]
            b = [int(y * scale) for y in b]
        # the integer weights are the given ones times `scale`
        self.scale = scale
        self.nodes = nodes
        self.src = np.array(src_l, dtype=np.int64)
        self.dst = np.array(dst_l, dtype=np.int64)
        self.max_w1 = max(max(a, default=0), -min(a, default=0))
        self.max_w2 = max(b, default=0)
        self.int64 = self.max_w1 + self.max_w2 < _INT64_SAFE
        dtype: Any = np.int64 if self.int64 else object
        self.a = np.array(a, dtype=dtype)
        self.b = np.array(b, dtype=dtype)
        if self.int64:
            self.fa = self.a.astype(float)
            self.fb = self.b.astype(float)
        else:
            self.fa = np.array([float(x) for x in a], dtype=float)
            self.fb = np.array([float(y) for y in b], dtype=float)
        self.n = len(nodes)
        self.m = m

    @staticmethod
    def _bad_w2(u: Any, v: Any, w2: str, y: Any) -> None:
        raise GraphError(
            f"edge ({u!r}, {v!r}): weight {w2!r} must be positive, got {y}; the ratio "
            "divides by the sum of w2 around a cycle"
        )


def _first_per_group(mask: np.ndarray, src: np.ndarray) -> np.ndarray:
    """Indices of the first True edge of each source (edges sorted by source)."""
    idx = np.flatnonzero(mask)
    if idx.size == 0:
        return idx
    s = src[idx]
    keep = np.empty(idx.size, dtype=bool)
    keep[0] = True
    np.not_equal(s[1:], s[:-1], out=keep[1:])
    return idx[keep]


def _policy_structure(succ: np.ndarray) -> tuple[np.ndarray, np.ndarray, int]:
    """For a functional graph (node -> successor), by pointer doubling: rep[v] = the least
    node on the cycle that v runs into, a mask of the nodes on cycles, and the number of
    doubling steps used (2**steps >= number of nodes)."""
    n = succ.size
    steps = max(1, math.ceil(math.log2(max(n, 2))) + 1)
    low = np.arange(n)
    hop = succ.copy()
    for _ in range(steps):
        low = np.minimum(low, low[hop])
        hop = hop[hop]
    # hop = succ^(2^steps)(v) lies on v's cycle, and every cycle node is hit (the policy
    # permutes each cycle); low[c] for a cycle node c is the least node of its cycle.
    on_cycle = np.zeros(n, dtype=bool)
    on_cycle[hop] = True
    return low[hop], on_cycle, steps


def _path_sums(succ: np.ndarray, rep: np.ndarray, cost: np.ndarray, steps: int) -> np.ndarray:
    """x(v) = sum of cost along the policy path from v to its cycle's rep (rep has 0)."""
    n = succ.size
    reps = np.flatnonzero(rep == np.arange(n))
    hop = succ.copy()
    hop[reps] = reps
    acc = cost.copy()
    acc[reps] = 0
    for _ in range(steps):
        acc = acc + acc[hop]
        hop = hop[hop]
    return acc


def _howard(sub: _Sub, starts: np.ndarray, n: int) -> np.ndarray:
    """Float Howard policy iteration (edges sorted by source, every node 0..n-1 has one);
    returns the final policy, an edge index per node."""
    src, dst, fa, fb = sub.src, sub.dst, sub.fa, sub.fb
    scale_eta = max(1.0, float(np.max(np.abs(fa))) / float(np.min(fb)))
    tol_eta = 1e-12 * scale_eta
    tol_x = 1e-12 * scale_eta * float(np.max(fb)) * max(n, 1)
    # start with each node's best edge ratio
    r = fa / fb
    node_min = np.minimum.reduceat(r, starts)
    policy = _first_per_group(r <= node_min[src], src)
    for _ in range(10_000):
        succ = dst[policy]
        rep, cyc, steps = _policy_structure(succ)
        num = np.bincount(rep[cyc], weights=fa[policy][cyc], minlength=n)
        den = np.bincount(rep[cyc], weights=fb[policy][cyc], minlength=n)
        with np.errstate(invalid="ignore", divide="ignore"):
            ratio_of_rep = num / den
        eta = ratio_of_rep[rep]
        x = _path_sums(succ, rep, fa[policy] - eta * fb[policy], steps)
        e_eta = eta[dst]
        best_eta = np.minimum.reduceat(e_eta, starts)
        eta_better = best_eta < eta - tol_eta
        new_policy = policy.copy()
        changed = False
        if eta_better.any():
            cand = _first_per_group((e_eta <= best_eta[src]) & eta_better[src], src)
            new_policy[src[cand]] = cand
            changed = True
        val = np.where(e_eta <= eta[src] + tol_eta, fa - eta[src] * fb + x[dst], np.inf)
        best_val = np.minimum.reduceat(val, starts)
        x_better = (~eta_better) & (best_val < x - tol_x)
        if x_better.any():
            cand = _first_per_group((val <= best_val[src]) & x_better[src], src)
            new_policy[src[cand]] = cand
            changed = True
        if not changed:
            break
        policy = new_policy
    return policy


def _walk_cycle(succ: np.ndarray, start: int) -> list[int]:
    cycle = [start]
    v = int(succ[start])
    while v != start:
        cycle.append(v)
        v = int(succ[v])
    return cycle


def scc_cycle_ratios(
    G: nx.DiGraph, w1: str = "w1", w2: str = "w2", *, potentials: bool = False
) -> list[CycleRatio]:
    """Return the exact minimum cycle ratio of every strongly connected component of G
    that has a cycle (a component of one node counts only with a self-loop).

    Parameters
    ----------
    G : networkx.DiGraph
        Each edge has numeric attributes `w1` and `w2`, with ``w2 > 0``.
    w1, w2 : str
        The edge attributes of the numerator and the denominator.
    potentials : bool, default False
        Also return each component's certificate (:attr:`CycleRatio.potential`).

    Returns
    -------
    list of CycleRatio
        One per cyclic component, in no particular order.

    Raises
    ------
    GraphError
        A missing or non-numeric weight, ``w2 <= 0``, or a graph that is not a DiGraph.

    Examples
    --------
    >>> import networkx as nx
    >>> G = nx.DiGraph()
    >>> G.add_edge(0, 1, w1=1, w2=2); G.add_edge(1, 0, w1=1, w2=2)
    >>> G.add_edge(1, 2, w1=0, w2=1); G.add_edge(2, 2, w1=5, w2=1)
    >>> sorted((r.ratio, r.cycle) for r in scc_cycle_ratios(G))
    [(Fraction(1, 2), (0, 1)), (Fraction(5, 1), (2,))]
    """
    arr = _Arrays(G, w1, w2)
    if arr.m == 0:
        return []
    n = arr.n
    mat = csr_matrix((np.ones(arr.m), (arr.src, arr.dst)), shape=(n, n))
    _, comp = connected_components(mat, directed=True, connection="strong")
    inside = comp[arr.src] == comp[arr.dst]
    if not inside.any():
        return []
    # Active nodes: those with an out-edge inside their component (exactly the nodes of
    # cyclic components); renumber them 0..k-1.
    active = np.zeros(n, dtype=bool)
    active[arr.src[inside]] = True
    new_id = np.full(n, -1, dtype=np.int64)
    act_nodes = np.flatnonzero(active)
    new_id[act_nodes] = np.arange(act_nodes.size)
    keep = np.flatnonzero(inside)
    k = act_nodes.size
    loc_src = new_id[arr.src[keep]]
    loc_dst = new_id[arr.dst[keep]]
    starts = np.flatnonzero(np.r_[True, loc_src[1:] != loc_src[:-1]])
    sub = _Sub(arr, keep, loc_src, loc_dst)
    policy = _howard(sub, starts, k)
    loc_comp = comp[act_nodes]
    results = _certify(sub, policy, loc_comp, act_nodes, potentials)
    return results


class _Sub:
    """The arrays restricted to the edges inside components, with local node ids."""

    def __init__(self, arr: _Arrays, keep: np.ndarray, src: np.ndarray, dst: np.ndarray):
        self.parent = arr
        self.src = src
        self.dst = dst
        self.a = arr.a[keep]
        self.b = arr.b[keep]
        self.fa = arr.fa[keep]
        self.fb = arr.fb[keep]
        self.int64 = arr.int64
        self.global_src = arr.src[keep]
        self.global_dst = arr.dst[keep]


def _candidates(
    sub: _Sub,
    policy: np.ndarray,
    loc_comp: np.ndarray,
    succ: np.ndarray,
    rep: np.ndarray,
    cyc_mask: np.ndarray,
) -> dict[int, tuple[Fraction, int]]:
    """Per component, the least exact ratio among the policy cycles whose float ratio is
    within a relative 1e-9 of the component's float minimum, and a node on that cycle."""
    k = loc_comp.size
    fnum = np.bincount(rep[cyc_mask], weights=sub.fa[policy][cyc_mask], minlength=k)
    fden = np.bincount(rep[cyc_mask], weights=sub.fb[policy][cyc_mask], minlength=k)
    reps = np.flatnonzero(rep == np.arange(k))
    freps = fnum[reps] / fden[reps]
    comp_of_rep = loc_comp[reps]
    order = np.lexsort((freps, comp_of_rep))
    best: dict[int, tuple[Fraction, int]] = {}
    comp_min: dict[int, float] = {}
    for i in order:
        c = int(comp_of_rep[i])
        fr = float(freps[i])
        if c not in comp_min:
            comp_min[c] = fr
        elif fr > comp_min[c] + 1e-9 * max(1.0, abs(comp_min[c])):
            continue
        cycle = _walk_cycle(succ, int(reps[i]))
        pe = policy[cycle]
        num = sum(int(x) for x in sub.a[pe])
        den = sum(int(y) for y in sub.b[pe])
        ratio = Fraction(num, den)
        if c not in best or ratio < best[c][0]:
            best[c] = (ratio, int(reps[i]))
    return best


def _potentials(
    sub: _Sub,
    policy: np.ndarray,
    loc_comp: np.ndarray,
    best: dict[int, tuple[Fraction, int]],
    succ: np.ndarray,
    rep: np.ndarray,
    steps: int,
) -> tuple[np.ndarray, set[int]]:
    """Exact integer costs ``q w1 - p w2`` with each component's candidate ``p/q``, the
    policy's path sums ``x`` as potentials, and the components where some edge's reduced
    cost is still negative (the candidate is not the minimum there)."""
    arr = sub.parent
    comps = sorted(best)
    p_of = {c: best[c][0].numerator for c in comps}
    q_of = {c: best[c][0].denominator for c in comps}
    edge_comp = loc_comp[sub.src]
    bound = max(q_of[c] * arr.max_w1 + abs(p_of[c]) * arr.max_w2 for c in comps)
    bound *= max(loc_comp.size, 1)
    use_int = sub.int64 and bound * 4 < _INT64_SAFE
    dtype: Any = np.int64 if use_int else object
    cmap = np.zeros(int(loc_comp.max()) + 1, dtype=np.int64)
    pv = np.zeros(cmap.size, dtype=dtype)
    qv = np.zeros(cmap.size, dtype=dtype)
    for c in comps:
        pv[c] = p_of[c]
        qv[c] = q_of[c]
    a = sub.a.astype(dtype)
    b = sub.b.astype(dtype)
    cost = qv[edge_comp] * a - pv[edge_comp] * b
    x = _path_sums(succ, rep, cost[policy], steps)
    reduced = cost + x[sub.dst] - x[sub.src]
    bad = reduced < 0
    bad_comps = set(np.unique(edge_comp[bad]).tolist()) if bad.any() else set()
    return x, bad_comps


def _members(loc_comp: np.ndarray) -> dict[int, np.ndarray]:
    """The local nodes of each component."""
    comp_nodes: dict[int, np.ndarray] = {}
    order_nodes = np.argsort(loc_comp, kind="stable")
    bounds = np.flatnonzero(np.r_[True, loc_comp[order_nodes][1:] != loc_comp[order_nodes][:-1]])
    for i, start in enumerate(bounds):
        end = bounds[i + 1] if i + 1 < bounds.size else order_nodes.size
        comp_nodes[int(loc_comp[order_nodes[start]])] = order_nodes[start:end]
    return comp_nodes


def _certify(
    sub: _Sub,
    policy: np.ndarray,
    loc_comp: np.ndarray,
    act_nodes: np.ndarray,
    potentials: bool,
) -> list[CycleRatio]:
    """Exact answers from Howard's float policy: the best policy cycle per component,
    certified by integer potentials, or handed to Lawler's exact search where the
    potentials show a better cycle."""
    arr = sub.parent
    succ = sub.dst[policy]
    rep, cyc_mask, steps = _policy_structure(succ)
    best = _candidates(sub, policy, loc_comp, succ, rep, cyc_mask)
    x, bad_comps = _potentials(sub, policy, loc_comp, best, succ, rep, steps)
    node_ids = arr.nodes
    comp_nodes = _members(loc_comp)
    results: list[CycleRatio] = []
    for c in sorted(best):
        members = comp_nodes[c]
        names = frozenset(node_ids[int(act_nodes[v])] for v in members)
        if c in bad_comps:
            results.append(
                _lawler(sub, members, act_nodes, best[c][0], succ, best[c][1], x, potentials)
            )
            continue
        ratio, r0 = best[c]
        named = tuple(node_ids[int(act_nodes[v])] for v in _walk_cycle(succ, r0))
        pot: dict[Hashable, Fraction] = {}
        if potentials:
            scale = ratio.denominator * arr.scale
            for v in members:
                pot[node_ids[int(act_nodes[v])]] = Fraction(int(x[v]), scale)
        results.append(CycleRatio(ratio, named, names, pot))
    return results


def _negative_cycle(
    adj: Mapping[int, list[tuple[int, int, int]]], cost_of: Any, dist: dict[int, int]
) -> list[int] | None:
    """Exact Bellman-Ford in rounds from the finite start labels `dist` (updated in place).

    Returns a cycle of negative cost as a node list, or None when no edge can be relaxed
    (then ``dist[v] <= dist[u] + cost(u, v)`` on every edge). A cycle in the parent graph
    is always negative: closing it strictly lowered a label, and every parent edge keeps
    ``dist[v] >= dist[parent] + cost``. While a negative cycle exists the labels fall
    without bound, so the parent graph eventually holds one; it is looked for after every
    round.
    """
    parent: dict[int, int] = {}
    active = list(adj)
    while active:
        changed: list[int] = []
        seen_changed: set[int] = set()
        for u in active:
            du = dist[u]
            for v, a, b in adj[u]:
                nd = du + cost_of(a, b)
                if nd < dist[v]:
                    dist[v] = nd
                    parent[v] = u
                    if v not in seen_changed:
                        seen_changed.add(v)
                        changed.append(v)
        cycle = _parent_cycle(parent)
        if cycle is not None:
            return cycle
        active = changed
    return None


def _parent_cycle(parent: Mapping[int, int]) -> list[int] | None:
    state: dict[int, int] = {}  # 1 on the current walk, 2 finished
    for start in parent:
        if start in state:
            continue
        walk = []
        v = start
        while v in parent and v not in state:
            state[v] = 1
            walk.append(v)
            v = parent[v]
        if state.get(v) == 1:
            # v is on the current walk: the cycle is v <- parent ... ; reverse to edge order
            cyc = walk[walk.index(v) :]
            for w in walk:
                state[w] = 2
            return cyc[::-1]
        for w in walk:
            state[w] = 2
    return None


def _lawler(
    sub: _Sub,
    members: np.ndarray,
    act_nodes: np.ndarray,
    ratio: Fraction,
    succ: np.ndarray,
    rep0: int,
    start: np.ndarray,
    potentials: bool,
) -> CycleRatio:
    """Exact parametric search on one component, from a candidate `ratio` (the ratio of the
    policy cycle through `rep0`) and integer labels `start` (the policy's potentials)."""
    arr = sub.parent
    node_ids = arr.nodes
    adj: dict[int, list[tuple[int, int, int]]] = {int(v): [] for v in members}
    for e in np.flatnonzero(np.isin(sub.src, members)):
        adj[int(sub.src[e])].append((int(sub.dst[e]), int(sub.a[e]), int(sub.b[e])))
    cycle = _walk_cycle(succ, rep0)
    # labels d = -x: the policy's potentials satisfy most edges already
    dist = {v: -int(start[v]) for v in adj}
    while True:
        p, q = ratio.numerator, ratio.denominator
        neg = _negative_cycle(adj, lambda a, b, p=p, q=q: q * a - p * b, dist)
        if neg is None:
            break
        num = den = 0
        for u, v in zip(neg, [*neg[1:], neg[0]], strict=True):
            a, b = next((a, b) for w, a, b in adj[u] if w == v)
            num += a
            den += b
        new = Fraction(num, den)
        if new >= ratio:  # pragma: no cover - a negative cycle has a smaller ratio
            raise AssertionError("the negative-cycle test returned a cycle that is not negative")
        ratio, cycle = new, neg
        dist = dict.fromkeys(adj, 0)
    pot: dict[Hashable, Fraction] = {}
    if potentials:
        scale = ratio.denominator * arr.scale
        pot = {node_ids[int(act_nodes[v])]: Fraction(-dist[v], scale) for v in adj}
    return CycleRatio(
        ratio,
        tuple(node_ids[int(act_nodes[v])] for v in cycle),
        frozenset(node_ids[int(act_nodes[v])] for v in members),
        pot,
    )


def min_cycle_ratio(G: nx.DiGraph, w1: str = "w1", w2: str = "w2") -> tuple[Fraction, list]:
    """Return the exact minimum cycle ratio of G and a cycle attaining it.

    Parameters
    ----------
    G : networkx.DiGraph
        Each edge has numeric attributes `w1` and `w2` (int, Fraction or float; floats are
        taken at their exact binary value), with ``w2 > 0``.
    w1, w2 : str, default "w1", "w2"
        The edge attributes of the numerator and the denominator.

    Returns
    -------
    ratio : Fraction
        ``min over cycles C of sum_C w1 / sum_C w2``, exactly.
    cycle : list
        Nodes ``[v0, ..., v_{k-1}]`` of a cycle attaining it (edges ``v_i -> v_{i+1}`` and
        the closing edge ``v_{k-1} -> v0``).

    Raises
    ------
    GraphError
        If G has no cycle, an edge lacks a weight, a weight is not a number, or ``w2 <= 0``.

    Examples
    --------
    >>> import networkx as nx
    >>> G = nx.DiGraph([(0, 1, {"w1": 2, "w2": 5}), (1, 0, {"w1": 0, "w2": 3})])
    >>> min_cycle_ratio(G)
    (Fraction(1, 4), [0, 1])
    >>> G.add_edge(1, 1, w1=1, w2=7)      # a self-loop is a cycle too
    >>> min_cycle_ratio(G)
    (Fraction(1, 7), [1])
    """
    results = scc_cycle_ratios(G, w1, w2)
    if not results:
        raise GraphError(
            f"the graph has no cycle ({G.number_of_nodes()} nodes, {G.number_of_edges()} "
            "edges), so there is no cycle ratio to minimise"
        )
    best = min(results, key=lambda r: r.ratio)
    return best.ratio, list(best.cycle)


def walk_ratio(G: nx.DiGraph, cycle: Sequence[Hashable], w1: str = "w1", w2: str = "w2"):
    """Return ``sum w1 / sum w2`` over the edges of the closed walk `cycle` (nodes; the
    closing edge from the last node back to the first is included)."""
    num: Any = 0
    den: Any = 0
    for u, v in zip(cycle, [*cycle[1:], cycle[0]], strict=True):
        d = G.edges[u, v]
        num += _as_fraction(d[w1], w1, u, v)
        den += _as_fraction(d[w2], w2, u, v)
    return Fraction(num) / Fraction(den)
