"""The rate objective (35), done right (PAPER_NOTES points 2 and 4).

In an accepting strongly connected component C of T x B, the suffixes are the closed walks
of C through an accepting state. Their rates (all edges counted, the closing one included)
have the infimum ``lambda_C`` = the minimum cycle ratio of C: taking the best cycle k times
and then a detour through an accepting state gives rates that tend to ``lambda_C``. The
infimum is *attained* exactly when some cycle of ratio ``lambda_C`` passes an accepting
state. With the certificate ``x`` of :func:`~ltlcomm.graphs.scc_cycle_ratios` the reduced
costs ``r(u, v) = w1 - lambda_C w2 + x(v) - x(u)`` are >= 0, and a cycle has ratio
``lambda_C`` iff all its edges have ``r = 0`` (a tight cycle): the test is whether an
accepting state lies on a cycle of tight edges, decided exactly.

When it is not attained, the suffix is the best cycle Z repeated k times plus the detour
``z -> f -> z`` (z on Z, f accepting) of least excess ``sum (w1 - lambda_C w2)`` (equal to
the sum of reduced costs, so found by Dijkstra), with the least k that makes the rate
``(k A_Z + A_D) / (k B_Z + B_D)`` fall below rho_bar.

Examples
--------
A two-state cycle whose rate the printed (33) gets wrong: the suffix ``a b`` takes the edges
``a -> b`` (1 communication, 10 steps) and ``b -> a`` (3, 10). (33) sums only ``a -> b``:
1/10; the run communicates 4 times every 20 steps, 1/5.

>>> import networkx as nx
>>> from ltlcomm.graphs import walk_ratio
>>> G = nx.DiGraph([("a", "b", {"w1": 1, "w2": 10}), ("b", "a", {"w1": 3, "w2": 10})])
>>> walk_ratio(G, ["a", "b"])
Fraction(1, 5)
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from fractions import Fraction
from typing import Any

import networkx as nx

from ltlcomm.errors import ParameterError
from ltlcomm.graphs import scc_cycle_ratios, walk_ratio

__all__ = ["MAX_SUFFIX_STATES", "ComponentSuffix", "component_suffix", "least_repetitions"]

MAX_SUFFIX_STATES = 10**6
"""Longest suffix (states per period) built for an infimum that is not attained."""

Node = Any


@dataclass(frozen=True)
class ComponentSuffix:
    """The rate answer for one accepting component of the product."""

    nodes: frozenset[Node]
    """The component."""
    infimum: Fraction
    """Its minimum cycle ratio: the infimum of suffix rates there."""
    attained: bool
    """Whether a cycle through an accepting state has rate `infimum`."""
    best_cycle: tuple[Node, ...]
    """A cycle of ratio `infimum` (through an accepting state when attained)."""
    suffix: tuple[Node, ...] | None
    """A closed walk through an accepting state (product nodes): the optimal cycle when
    attained; otherwise ``best_cycle`` k times plus the detour. None when rho_bar was given
    and ``infimum >= rho_bar`` (then `repetitions` is 0), or when the suffix would be longer
    than :data:`MAX_SUFFIX_STATES` (then `repetitions` is the k it would need)."""
    rate: Fraction | None
    """The rate of `suffix`."""
    repetitions: int
    """k (1 when attained)."""


def least_repetitions(a_z: int, b_z: int, a_d: int, b_d: int, rho_bar: Fraction) -> int:
    """The least k >= 0 with ``(k a_z + a_d) / (k b_z + b_d) < rho_bar``.

    Needs ``a_z / b_z < rho_bar`` (then k exists). Examples: best cycle 1/10, detour 5/10,
    bound 1/5: k = 3 gives 8/40 = 1/5 (not below), k = 4 gives 9/50.

    >>> least_repetitions(1, 10, 5, 10, Fraction(1, 5))
    4
    """
    slack = rho_bar * b_z - a_z  # > 0
    if slack <= 0:
        raise ParameterError(
            f"least_repetitions: the best cycle's rate {a_z}/{b_z} must be below rho_bar = "
            f"{rho_bar}, otherwise no number of repetitions gets under it"
        )
    excess = a_d - rho_bar * b_d
    if excess < 0:
        return 0
    # k * slack > excess
    return math.floor(excess / slack) + 1


def _tight_graph(C: nx.DiGraph, ratio: Fraction, x: Mapping[Node, Fraction]) -> nx.DiGraph:
    T = nx.DiGraph()
    T.add_nodes_from(C)
    for u, v, d in C.edges(data=True):
        if d["w1"] - ratio * d["w2"] + x[v] - x[u] == 0:
            T.add_edge(u, v, **d)
    return T


def _shortest_cycle_through(T: nx.DiGraph, f: Node) -> tuple[int, list[Node]] | None:
    """Least-time cycle through f in T (by w2), as (time, nodes starting at f)."""
    dist, paths = nx.single_source_dijkstra(T, f, weight="w2")
    best: tuple[int, list[Node]] | None = None
    for u in T.predecessors(f):
        if u in dist:
            t = dist[u] + T.edges[u, f]["w2"]
            if best is None or t < best[0]:
                best = (t, paths[u])
    return best


def component_suffix(
    G: nx.DiGraph,
    nodes: frozenset[Node],
    accepting: frozenset[Node],
    rho_bar: Fraction | None,
    prefix_time: Mapping[Node, int | float],
) -> ComponentSuffix:
    """Return the rate answer of one accepting component (see the module docstring).

    Parameters
    ----------
    G : networkx.DiGraph
        The product graph (edge attributes ``w1``, ``w2``).
    nodes : frozenset
        A strongly connected component of G with a cycle and an accepting node.
    accepting : frozenset
        The accepting nodes of G.
    rho_bar : Fraction or None
        The rate bound; decides k when the infimum is not attained (k = 1 without it).
    prefix_time : mapping
        Least prefix time to each node, used to break ties between optimal cycles.
    """
    C = G.subgraph(nodes)
    (res,) = scc_cycle_ratios(C, potentials=True)
    lam = res.ratio
    acc = sorted(nodes & accepting, key=repr)
    tight = _tight_graph(C, lam, res.potential)
    # attained iff an accepting node lies on a tight cycle
    best_att: tuple[Any, int, list[Node]] | None = None
    for f in acc:
        found = _shortest_cycle_through(tight, f)
        if found is None:
            continue
        t, cyc = found
        entry = min(prefix_time.get(v, math.inf) for v in cyc)
        key = (entry + t, t, cyc)
        if best_att is None or key[:2] < best_att[:2]:
            best_att = key
    if best_att is not None and rho_bar is not None and lam >= rho_bar:
        return ComponentSuffix(nodes, lam, True, tuple(best_att[2]), None, None, 0)
    if best_att is not None:
        att = tuple(best_att[2])
        return ComponentSuffix(nodes, lam, True, att, att, walk_ratio(C, att), 1)
    best = res.cycle
    if rho_bar is not None and lam >= rho_bar:
        return ComponentSuffix(nodes, lam, False, best, None, None, 0)

    def reduced(u: Node, v: Node, d: Mapping[str, int]) -> Fraction:
        return d["w1"] - lam * d["w2"] + res.potential[v] - res.potential[u]

    from_z = {z: nx.single_source_dijkstra(C, z, weight=reduced) for z in best}
    from_f = {f: nx.single_source_dijkstra(C, f, weight=reduced) for f in acc}
    choice: tuple[Any, int, Node, Node] | None = None
    for z in best:
        for f in acc:
            excess = from_z[z][0][f] + from_f[f][0][z]
            walk = from_z[z][1][f][:-1] + from_f[f][1][z][:-1]
            t = sum(C.edges[u, v]["w2"] for u, v in zip(walk, [*walk[1:], walk[0]], strict=True))
            cand = (excess, t, z, f)
            if choice is None or cand[:2] < choice[:2]:
                choice = cand
    assert choice is not None
    _, _, z, f = choice
    detour = from_z[z][1][f][:-1] + from_f[f][1][z][:-1]
    i = best.index(z)
    z_cycle = list(best[i:] + best[:i])
    a_z = sum(C.edges[u, v]["w1"] for u, v in _pairs(z_cycle))
    b_z = sum(C.edges[u, v]["w2"] for u, v in _pairs(z_cycle))
    a_d = sum(C.edges[u, v]["w1"] for u, v in _pairs(detour))
    b_d = sum(C.edges[u, v]["w2"] for u, v in _pairs(detour))
    k = 1 if rho_bar is None else least_repetitions(a_z, b_z, a_d, b_d, rho_bar)
    if k * len(z_cycle) + len(detour) > MAX_SUFFIX_STATES:
        return ComponentSuffix(nodes, lam, False, best, None, None, k)
    suffix = tuple(z_cycle * k + detour)
    rate = Fraction(k * a_z + a_d, k * b_z + b_d)
    assert rate == walk_ratio(C, suffix)
    return ComponentSuffix(nodes, lam, False, best, suffix, rate, k)


def _pairs(walk: list[Node]) -> list[tuple[Node, Node]]:
    return list(zip(walk, [*walk[1:], walk[0]], strict=True))
