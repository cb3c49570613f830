"""objective="time" (Remark 4, (37)): exact least total time under rate < rho_bar, against an
explicit depth-first enumeration of closed walks."""

from __future__ import annotations

import itertools
from fractions import Fraction

import networkx as nx
import numpy as np

from ltlcomm.graphs import TransitionSystem, accepting_components, product
from ltlcomm.logic import holds
from ltlcomm.omega import translate
from ltlcomm.synthesis import Plan, least_time_cycle, synthesize


def _ts() -> TransitionSystem:
    # a -> b -> a: 4 comms in 8 steps (1/2); b -> c -> b: 1 comm in 20 steps (1/20)
    return TransitionSystem(
        ["a", "b", "c"],
        "a",
        {"a": {"a"}, "b": {"b"}, "c": {"c"}},
        [("a", "b", 2, 4), ("b", "a", 2, 4), ("b", "c", 1, 10), ("c", "b", 0, 10)],
    )


def test_hand_checked_time_against_rate() -> None:
    ts = _ts()
    rate = synthesize(ts, "G F b", rho_bar=0.6)
    assert rate.rate == Fraction(1, 20) and rate.prefix == ("a",)
    assert rate.total_steps == 4 + 20
    fast = synthesize(ts, "G F b", rho_bar=0.6, objective="time")
    # a b a ... at rate 1/2 < 0.6 takes 8 steps and needs no prefix
    assert fast.objective == "time" and fast.total_steps == 8
    assert fast.prefix == () and fast.cycle == ("a", "b") and fast.rate == Fraction(1, 2)
    assert fast.infimum == Fraction(1, 20)
    # with rho_bar = 0.4 the short cycle is not allowed; nothing beats the rate plan (24)
    slow = synthesize(ts, "G F b", rho_bar=0.4, objective="time")
    assert slow.total_steps == 24 and slow.rate < Fraction(2, 5)


def test_least_time_cycle_may_revisit_the_entry() -> None:
    # through 0 and accepting 2: 0 -> 1 -> 0 (cheap, short) then 0 -> 2 -> 0 (costly)
    G = nx.DiGraph()
    G.add_edge(0, 1, w1=0, w2=1)
    G.add_edge(1, 0, w1=0, w2=1)
    G.add_edge(0, 2, w1=2, w2=1)
    G.add_edge(2, 0, w1=0, w2=1)
    # 0 2 alone: 2/2 = 1; with one 0 1 0: 2/4; with two: 2/6
    assert least_time_cycle(G, 0, frozenset({2}), Fraction(3, 5), 20) == (4, [0, 1, 0, 2])
    assert least_time_cycle(G, 0, frozenset({2}), Fraction(2, 5), 20) == (6, [0, 1, 0, 1, 0, 2])
    assert least_time_cycle(G, 0, frozenset({2}), Fraction(2, 5), 5) is None


def _brute_cycle(G, entry, accepting, rho, budget):
    """Least time of a closed walk from entry through accepting with rate < rho (DFS)."""
    best = None
    stack = [(entry, 0, 0, entry in accepting)]
    while stack:
        u, t, c, flag = stack.pop()
        for v in G.successors(u):
            d = G.edges[u, v]
            t2, c2 = t + d["w2"], c + d["w1"]
            if t2 > budget or (best is not None and t2 >= best):
                continue
            f2 = flag or v in accepting
            if v == entry and f2 and Fraction(c2, t2) < rho:
                best = t2
            stack.append((v, t2, c2, f2))
    return best


def test_least_time_cycle_against_dfs() -> None:
    rng = np.random.default_rng(8)
    found = 0
    for _ in range(250):
        n = int(rng.integers(2, 6))
        G = nx.DiGraph()
        for u, v in itertools.permutations(range(n), 2):
            if rng.random() < 0.5:
                G.add_edge(u, v, w1=int(rng.integers(0, 4)), w2=int(rng.integers(1, 4)))
        if 0 not in G:
            continue
        acc = frozenset(v for v in G if rng.random() < 0.4)
        rho = Fraction(int(rng.integers(1, 5)), 5)
        got = least_time_cycle(G, 0, acc, rho, 12)
        want = _brute_cycle(G, 0, acc, rho, 12)
        assert (got[0] if got else None) == want
        if got:
            t, walk = got
            pairs = list(zip(walk, [*walk[1:], walk[0]], strict=True))
            assert all(G.has_edge(*e) for e in pairs) and walk[0] == 0
            assert sum(G.edges[e]["w2"] for e in pairs) == t
            assert Fraction(sum(G.edges[e]["w1"] for e in pairs), t) < rho
            assert set(walk) & acc
            found += 1
    assert found > 30


def test_time_objective_against_brute_force(random_ts) -> None:
    rng = np.random.default_rng(31)
    checked = 0
    for _ in range(120):
        ts = random_ts(rng, int(rng.integers(2, 5)), ["a", "b", "c"], p=0.6, w1_max=3, w2_max=3)
        formula = ["G F a", "G F a & G F b", "F b & G F c", "G (a -> F b)"][int(rng.integers(4))]
        rho = Fraction(int(rng.integers(1, 4)), 4)
        res = synthesize(ts, formula, rho_bar=rho, objective="time")
        if not isinstance(res, Plan):
            continue
        rate_plan = synthesize(ts, formula, rho_bar=rho)
        assert res.total_steps <= rate_plan.total_steps
        assert res.rate < rho and holds(formula, res.prefix_labels, res.cycle_labels)
        budget = rate_plan.total_steps
        if budget > 14:
            continue
        P = product(ts, translate(formula, exclusive=True))
        dist = nx.multi_source_dijkstra_path_length(P.graph, set(P.initial), weight="w2")
        best = None
        for comp in accepting_components(P.graph, P.accepting):
            C = P.graph.subgraph(comp)
            for e in comp:
                t = _brute_cycle(C, e, P.accepting & comp, rho, budget - dist[e])
                if t is not None and (best is None or dist[e] + t < best):
                    best = dist[e] + t
        assert res.total_steps == best
        checked += 1
    assert checked > 20
