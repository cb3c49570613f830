"""Exact minimum cycle ratio: hand cases, brute force over simple cycles, an LP."""

from __future__ import annotations

from fractions import Fraction

import networkx as nx
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.optimize import linprog

import ltlcomm.graphs.cycle_ratio as cycle_ratio_module
from ltlcomm.errors import GraphError
from ltlcomm.graphs import min_cycle_ratio, scc_cycle_ratios, walk_ratio


def _brute_force(G: nx.DiGraph) -> Fraction | None:
    """Minimum over every simple cycle (networkx enumerates them, self-loops included)."""
    best = None
    for c in nx.simple_cycles(G):
        r = walk_ratio(G, c)
        best = r if best is None or r < best else best
    return best


def _lp(G: nx.DiGraph) -> float:
    """max lambda s.t. potentials x exist with w1 - lambda w2 + x(v) - x(u) >= 0 (HiGHS)."""
    nodes = list(G)
    idx = {v: i + 1 for i, v in enumerate(nodes)}
    rows, rhs = [], []
    for u, v, d in G.edges(data=True):
        row = np.zeros(len(nodes) + 1)
        row[0] = float(d["w2"])
        row[idx[u]] += 1.0
        row[idx[v]] -= 1.0
        rows.append(row)
        rhs.append(float(d["w1"]))
    c = np.zeros(len(nodes) + 1)
    c[0] = -1.0
    res = linprog(
        c, A_ub=np.array(rows), b_ub=np.array(rhs), bounds=[(None, None)] * len(c), method="highs"
    )
    assert res.status == 0, res.message
    return float(res.x[0])


def _random_graph(rng: np.random.Generator, n: int, p: float, w1_max: int, w2_max: int):
    G = nx.DiGraph()
    G.add_nodes_from(range(n))
    for u in range(n):
        for v in range(n):
            if rng.random() < p:
                G.add_edge(
                    u, v, w1=int(rng.integers(0, w1_max + 1)), w2=int(rng.integers(1, w2_max + 1))
                )
    return G


def _check_certificate(G: nx.DiGraph) -> None:
    for res in scc_cycle_ratios(G, potentials=True):
        assert walk_ratio(G, res.cycle) == res.ratio
        assert set(res.cycle) <= res.nodes
        for u, v, d in G.edges(data=True):
            if u in res.nodes and v in res.nodes:
                red = d["w1"] - res.ratio * d["w2"] + res.potential[v] - res.potential[u]
                assert red >= 0


# --- hand-checked cases ---------------------------------------------------------------


def test_triangle_against_two_cycle() -> None:
    # triangle a->b->c->a: (1+1+1)/(4+4+4) = 1/4; two-cycle a->c->a: (3+1)/(2+4) = 2/3
    G = nx.DiGraph()
    G.add_edge("a", "b", w1=1, w2=4)
    G.add_edge("b", "c", w1=1, w2=4)
    G.add_edge("c", "a", w1=1, w2=4)
    G.add_edge("a", "c", w1=3, w2=2)
    ratio, cycle = min_cycle_ratio(G)
    assert ratio == Fraction(1, 4)
    assert cycle == ["a", "b", "c"]


def test_two_components_and_a_dead_end() -> None:
    # {0,1}: 3/7; {2}: self-loop 1/9; 3 has no cycle
    G = nx.DiGraph()
    G.add_edge(0, 1, w1=1, w2=3)
    G.add_edge(1, 0, w1=2, w2=4)
    G.add_edge(1, 2, w1=0, w2=1)
    G.add_edge(2, 2, w1=1, w2=9)
    G.add_edge(2, 3, w1=0, w2=1)
    per = {r.nodes: r.ratio for r in scc_cycle_ratios(G)}
    assert per == {frozenset({0, 1}): Fraction(3, 7), frozenset({2}): Fraction(1, 9)}
    assert min_cycle_ratio(G) == (Fraction(1, 9), [2])


def test_zero_communications_cycle() -> None:
    G = nx.DiGraph(
        [
            (0, 1, {"w1": 0, "w2": 5}),
            (1, 0, {"w1": 0, "w2": 2}),
            (1, 2, {"w1": 1, "w2": 1}),
            (2, 1, {"w1": 1, "w2": 1}),
        ]
    )
    assert min_cycle_ratio(G)[0] == 0


def test_rational_and_float_weights() -> None:
    G = nx.DiGraph()
    G.add_edge(0, 1, w1=Fraction(1, 3), w2=Fraction(1, 2))
    G.add_edge(1, 0, w1=Fraction(1, 6), w2=Fraction(1, 4))
    assert min_cycle_ratio(G)[0] == Fraction(2, 3)
    H = nx.DiGraph([(0, 1, {"w1": 0.1, "w2": 1.0}), (1, 0, {"w1": 0.2, "w2": 2.0})])
    # floats are taken at their exact binary value
    expected = (Fraction(0.1) + Fraction(0.2)) / 3
    assert min_cycle_ratio(H)[0] == expected


def test_custom_attribute_names() -> None:
    G = nx.DiGraph([("x", "y", {"m": 2, "k": 9}), ("y", "x", {"m": 1, "k": 3})])
    assert min_cycle_ratio(G, w1="m", w2="k") == (Fraction(1, 4), ["x", "y"])


def test_float_phase_cannot_tell_the_ratios_apart() -> None:
    # 1 - 1/(10^17 + 1) and 1 are the same double: the exact phase must find the smaller.
    big = 10**17
    G = nx.DiGraph()
    G.add_edge(0, 0, w1=1, w2=1)
    G.add_edge(0, 1, w1=big, w2=big)
    G.add_edge(1, 0, w1=0, w2=1)
    calls = []
    original = cycle_ratio_module._lawler

    def spy(*args, **kwargs):
        calls.append(1)
        return original(*args, **kwargs)

    cycle_ratio_module._lawler = spy
    try:
        ratio, cycle = min_cycle_ratio(G)
    finally:
        cycle_ratio_module._lawler = original
    assert ratio == Fraction(big, big + 1)
    assert sorted(cycle) == [0, 1]
    assert calls, "the exact fallback should have been needed here"
    _check_certificate(G)


def test_huge_weights_use_exact_integers() -> None:
    G = nx.DiGraph()
    G.add_edge(0, 1, w1=2**70 + 1, w2=2**71)
    G.add_edge(1, 0, w1=2**70, w2=2**71 + 3)
    G.add_edge(1, 2, w1=1, w2=1)
    G.add_edge(2, 1, w1=1, w2=1)
    assert min_cycle_ratio(G)[0] == Fraction(2**71 + 1, 2**72 + 3)
    _check_certificate(G)


@pytest.mark.parametrize(
    ("G", "words"),
    [
        (nx.DiGraph([(0, 1, {"w1": 1, "w2": 1})]), ["no cycle"]),
        (nx.DiGraph([(0, 1, {"w1": 1})]), ["no weight attribute 'w2'"]),
        (nx.DiGraph([(0, 0, {"w1": 1, "w2": 0})]), ["'w2' must be positive"]),
        (nx.DiGraph([(0, 0, {"w1": "3", "w2": 1})]), ["'w1' must be a number"]),
        (nx.DiGraph([(0, 0, {"w1": float("nan"), "w2": 1})]), ["not finite"]),
        (nx.MultiDiGraph([(0, 0, {"w1": 1, "w2": 1})]), ["DiGraph"]),
    ],
)
def test_bad_input(G, words) -> None:
    with pytest.raises(GraphError) as info:
        min_cycle_ratio(G)
    for word in words:
        assert word in str(info.value)


# --- oracles on random graphs -----------------------------------------------------------


def test_brute_force_on_thousands_of_random_graphs() -> None:
    rng = np.random.default_rng(20261214)
    checked = 0
    for trial in range(3000):
        n = int(rng.integers(1, 8))
        # tiny weight ranges make ties common; w1 = 0 appears often
        w1_max, w2_max = [(1, 1), (2, 3), (5, 9), (0, 4)][trial % 4]
        G = _random_graph(rng, n, float(rng.uniform(0.15, 0.6)), w1_max, w2_max)
        expected = _brute_force(G)
        if expected is None:
            with pytest.raises(GraphError):
                min_cycle_ratio(G)
            continue
        ratio, cycle = min_cycle_ratio(G)
        assert ratio == expected, (trial, list(G.edges(data=True)))
        assert walk_ratio(G, cycle) == ratio
        assert len(set(cycle)) == len(cycle)
        checked += 1
    assert checked > 2000


def test_lp_on_random_graphs() -> None:
    rng = np.random.default_rng(7)
    for _ in range(400):
        n = int(rng.integers(2, 12))
        G = _random_graph(rng, n, 0.3, 30, 100)
        if not any(True for _ in nx.simple_cycles(G, length_bound=n)):
            continue
        ratio, _ = min_cycle_ratio(G)
        assert abs(float(ratio) - _lp(G)) <= 1e-7 * max(1.0, abs(float(ratio)))


def test_parallel_structure_many_equal_paths() -> None:
    # a ladder of parallel two-step paths 0 -> i -> 0 with equal ratios: all ties
    G = nx.DiGraph()
    for i in range(1, 30):
        G.add_edge(0, i, w1=i % 3, w2=3 - i % 3)
        G.add_edge(i, 0, w1=3 - i % 3, w2=i % 3 + 1)
    assert min_cycle_ratio(G)[0] == _brute_force(G)
    _check_certificate(G)


@st.composite
def _graphs(draw):
    n = draw(st.integers(1, 6))
    G = nx.DiGraph()
    G.add_nodes_from(range(n))
    pairs = [(u, v) for u in range(n) for v in range(n)]
    for u, v in draw(st.lists(st.sampled_from(pairs), unique=True, min_size=1)):
        G.add_edge(u, v, w1=draw(st.integers(-3, 6)), w2=draw(st.integers(1, 6)))
    return G


@settings(max_examples=300)
@given(_graphs())
def test_property_against_brute_force_with_certificate(G) -> None:
    # negative w1 too: the algorithm is general
    expected = _brute_force(G)
    if expected is None:
        assert scc_cycle_ratios(G) == []
        return
    assert min_cycle_ratio(G)[0] == expected
    per_scc = scc_cycle_ratios(G, potentials=True)
    for res in per_scc:
        assert res.ratio == _brute_force(G.subgraph(res.nodes))
    _check_certificate(G)


@settings(max_examples=100)
@given(_graphs(), st.integers(1, 7))
def test_scaling_by_a_rational(G, k) -> None:
    H = nx.DiGraph()
    for u, v, d in G.edges(data=True):
        H.add_edge(u, v, w1=Fraction(d["w1"], k), w2=Fraction(d["w2"], k + 1))
    if _brute_force(G) is None:
        return
    assert min_cycle_ratio(H)[0] == min_cycle_ratio(G)[0] * Fraction(k + 1, k)


def test_exact_phase_repairs_any_policy(monkeypatch) -> None:
    # Replace the float search by a random policy: the exact verification must notice every
    # suboptimal one and the parametric search must still end at the true minimum.
    rng = np.random.default_rng(3)

    def random_policy(sub, starts, n):
        ends = np.r_[starts[1:], sub.src.size]
        return np.array([int(rng.integers(s, e)) for s, e in zip(starts, ends, strict=True)])

    monkeypatch.setattr(cycle_ratio_module, "_howard", random_policy)
    repaired = 0
    for _ in range(400):
        G = _random_graph(rng, int(rng.integers(2, 8)), 0.45, 6, 6)
        expected = _brute_force(G)
        if expected is None:
            continue
        assert min_cycle_ratio(G)[0] == expected
        _check_certificate(G)
        repaired += 1
    assert repaired > 300
