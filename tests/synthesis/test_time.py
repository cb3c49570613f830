"""objective="time" (Remark 4, (37)): the least prefix-plus-cycle time of a lasso of T with
cycle rate < rho_bar, against an explicit enumeration of lassos of T checked with the
formula semantics (no automata in the oracle)."""

from __future__ import annotations

from fractions import Fraction

import numpy as np

from ltlcomm.graphs import TransitionSystem
from ltlcomm.logic import holds
from ltlcomm.omega import translate
from ltlcomm.synthesis import Plan, least_time_lasso, synthesize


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
    assert fast.infimum == Fraction(1, 20) and fast.attained
    # with rho_bar = 0.4 the short cycle is not allowed; nothing beats the rate plan (24)
    slow = synthesize(ts, "G F b", rho_bar=0.4, objective="time")
    assert slow.total_steps == 24 and slow.rate < Fraction(2, 5)


def test_one_cycle_through_every_region_from_the_start() -> None:
    # F a & F b & F c & G F a: the cycle a b c a ... started at a needs no prefix, although
    # the automaton state only settles after one pass (a product lasso would need one).
    ts = TransitionSystem(
        ["a", "b", "c"],
        "a",
        {"a": {"a"}, "b": {"b"}, "c": {"c"}},
        [
            ("a", "b", 1, 10),
            ("b", "c", 1, 10),
            ("c", "a", 1, 10),
            ("a", "c", 5, 5),
            ("c", "b", 5, 5),
        ],
    )
    plan = synthesize(ts, "F a & F b & F c & G F a", rho_bar=0.2, objective="time")
    assert plan.prefix == () and plan.cycle == ("a", "b", "c") and plan.total_steps == 30


def test_revisiting_the_entry_lowers_the_rate() -> None:
    # from a: a <-> b is free; a -> c -> a costs 2 in 2 steps. G F c at rho_bar 2/5 needs
    # the cheap loop twice per visit of c: a b a b a c (6 steps, rate 2/6)
    ts = TransitionSystem(
        ["a", "b", "c"],
        "a",
        {"a": {"a"}, "b": {"b"}, "c": {"c"}},
        [("a", "b", 0, 1), ("b", "a", 0, 1), ("a", "c", 2, 1), ("c", "a", 0, 1)],
        allow_rate_above_one=True,  # a c carries 2 communications in 1 step: abstract graph
    )
    aut = translate("G F c", exclusive=True)
    total, prefix, cycle, cost = least_time_lasso(ts, aut, Fraction(2, 5), 50)
    assert (total, prefix) == (6, ())
    assert sorted(cycle) == ["a", "a", "a", "b", "b", "c"] and cycle[0] == "a"
    assert cost == 5 * 2 - 2 * 6  # q w1 - p w2 with rho_bar = p/q = 2/5
    assert least_time_lasso(ts, aut, Fraction(2, 5), 5) is None
    assert least_time_lasso(ts, aut, Fraction(3, 5), 50)[0] == 4


def _brute_force(ts, formula, rho, budget):
    """Least time over every lasso (prefix walk, closed walk) of T within the budget whose
    trace satisfies the formula (by its semantics) and whose cycle rate is below rho."""
    G = ts.graph
    best = None
    stack = [((ts.initial,), 0)]  # walk from s_init and the time of its edges
    while stack:
        walk, t = stack.pop()
        last = walk[-1]
        for j, first in enumerate(walk):
            if not G.has_edge(last, first):
                continue
            total = t + G.edges[last, first]["w2"]
            if total > budget or (best is not None and total >= best):
                continue
            cyc = walk[j:]
            pairs = list(zip(cyc, [*cyc[1:], cyc[0]], strict=True))
            rate = Fraction(
                sum(G.edges[e]["w1"] for e in pairs), sum(G.edges[e]["w2"] for e in pairs)
            )
            if rate < rho and holds(
                formula, [ts.label(s) for s in walk[:j]], [ts.label(s) for s in cyc]
            ):
                best = total
        for v in G.successors(last):
            t2 = t + G.edges[last, v]["w2"]
            if t2 < budget:
                stack.append(((*walk, v), t2))
    return best


def test_time_objective_against_brute_force(random_ts) -> None:
    rng = np.random.default_rng(31)
    formulas = [
        "G F a",
        "G F a & G F b",
        "F b & G F c",
        "G (a -> F b)",
        "F c & G F a & G !b",
        "(a U b) & G F c",
    ]
    checked = 0
    for _ in range(160):
        ts = random_ts(rng, int(rng.integers(2, 5)), ["a", "b", "c"], p=0.6, w1_max=2, w2_max=3)
        formula = formulas[int(rng.integers(len(formulas)))]
        rho = Fraction(int(rng.integers(1, 4)), 4)
        res = synthesize(ts, formula, rho_bar=rho, objective="time")
        if not isinstance(res, Plan):
            continue
        rate_plan = synthesize(ts, formula, rho_bar=rho)
        assert res.total_steps <= rate_plan.total_steps
        assert res.rate < rho and holds(formula, res.prefix_labels, res.cycle_labels)
        if rate_plan.total_steps > 15:
            continue
        assert res.total_steps == _brute_force(ts, formula, rho, rate_plan.total_steps)
        checked += 1
    assert checked > 15
