"""Tests of the on-demand build for objective "time" (exact least time: the same as the
full build's on random maps, same feasibility, fewer pairs), of the pairs the bound rules
out, and of the pruning of pairs no plan can use (removing them from the full T changes no
plan)."""

from __future__ import annotations

import math
from fractions import Fraction
from typing import Any

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from ltlcomm.abstraction import PairJob, PairResult, SerialExecutor, build_transition_system
from ltlcomm.abstraction.ondemand import (
    OnDemandGoal,
    job_step_bound,
    relaxed_time_system,
    useful_pairs,
)
from ltlcomm.errors import ProblemError
from ltlcomm.graphs import TransitionSystem
from ltlcomm.problem import Problem
from ltlcomm.synthesis import NoPlan, Plan, synthesize
from ltlcomm.synthesis.time import least_time_lasso

_BOUNDS: dict[tuple[Any, ...], Any] = {}


def _bound(job: PairJob):
    key = (job.source, job.target, job.initial_set[1].tobytes(), job.target_set[1].tobytes())
    key += (None if job.U is None else job.U[1].tobytes(), int(job.rrt["N_max"]))
    if key not in _BOUNDS:
        _BOUNDS[key] = job_step_bound(job)
    return _BOUNDS[key]


def bounded_solver(job: PairJob) -> PairResult:
    """A stand-in for Algorithm 1 that keeps to what the real one can certify: no pair the
    step bound rules out, k_M at least the bound (and at most N_max L_max), M >= k_M /
    L_max; found or not and the weights from the pair's seed."""
    b = _bound(job)
    rng = np.random.default_rng(job.seed)
    L, k_max = int(job.rrt["L_max"]), int(job.rrt["N_max"]) * int(job.rrt["L_max"])
    if b.unreachable or rng.random() < 0.25:
        return PairResult(job.source, job.target, job.seed, False, None, None, None, {}, 0.0)
    k = min(k_max, b.lower + int(rng.integers(0, 30)))
    m = int(rng.integers(math.ceil(k / L), k + 1))
    return PairResult(job.source, job.target, job.seed, True, m, k, {}, {"nodes": 1}, 0.0)


bounded_solver.step_bound = _bound  # type: ignore[attr-defined]  # the LP, memoised


def grid_problem(n: int, formula: str, rho_bar: float, seed: int, u: float = 0.5) -> Problem:
    """n disjoint 1x1 boxes on a 4x4 grid (cells 2 apart) of a 2-D single integrator with
    |u_i| <= u, initial r0, objective "time"."""
    rng = np.random.default_rng(seed)
    cells = rng.choice(16, size=n, replace=False)
    regions = []
    for i, c in enumerate(cells):
        lo = [2.0 * (c % 4) + 0.5, 2.0 * (c // 4) + 0.5]
        regions.append({"name": f"r{i}", "lo": lo, "hi": [lo[0] + 1, lo[1] + 1]})
    return Problem.from_dict(
        {
            "system": {"time": "discrete", "A": [[1, 0], [0, 1]], "B": [[1, 0], [0, 1]]},
            "disturbance": {"radius": 0.01},
            "constraints": {
                "state": {"lo": [0, 0], "hi": [8, 8]},
                "input": {"lo": [-u, -u], "hi": [u, u]},
            },
            "regions": regions,
            "initial": {"region": "r0", "x0": [x + 0.5 for x in regions[0]["lo"]]},
            "gain": {"K": [[-0.2, 0], [0, -0.2]]},
            "rrt": {"L_max": 5, "N_max": 4, "seed": seed},
            "specification": {"formula": formula, "rho_bar": rho_bar, "objective": "time"},
        }
    )


FORMULAS = [
    "G F r1 & G F r2",
    "F r2 & G F r1",
    "G F r0 & G F r1 & G F r2",
    "(G F r1 & G F r2) | (G F r1 & G F r2 & G F r0)",
    "F r1 & F r2 & G F r0",
]


def builds(problem: Problem, **kw: Any):
    ex = {"solver": bounded_solver, "executor": SerialExecutor()}
    full = build_transition_system(problem, **ex)
    lazy = build_transition_system(problem, transitions="on-demand", **ex, **kw)
    return full, lazy


def test_relaxed_lasso_by_hand():
    # a -> c -> a at rate 1/2 is too fast for rho_bar 1/3; a -> b -> c -> a is admitted.
    # With a -> c relaxed (w2 its bound, 2), the short cycle is admitted too: time 4.
    ts = TransitionSystem(
        ["a", "b", "c"],
        "a",
        {"a": {"a"}, "b": {"b"}, "c": {"c"}},
        [("a", "c", 1, 2), ("c", "a", 1, 2), ("a", "b", 0, 3), ("b", "c", 1, 3)],
    )
    from ltlcomm.omega import translate

    aut = translate("G F c", exclusive=True)
    assert least_time_lasso(ts, aut, Fraction(1, 3), 100)[:3] == (8, (), ("a", "b", "c"))
    relaxed = frozenset({("a", "c")})
    got = least_time_lasso(ts, aut, Fraction(1, 3), 100, relaxed=relaxed)
    assert got is not None and got[:3] == (4, (), ("a", "c")) and got[3] < 0


def test_time_on_demand_by_hand():
    p = grid_problem(6, "G F r1 & G F r2", 0.9, seed=3)
    (ts, full), (ts2, lazy) = builds(p)
    best = synthesize(ts, p.formula, rho_bar=p.rho_bar, objective="time")
    got = synthesize(ts2, p.formula, rho_bar=p.rho_bar, objective="time")
    assert isinstance(best, Plan) and isinstance(got, Plan)
    assert got.total_steps == best.total_steps
    assert lazy.pairs_computed < full.pairs_computed == 30
    # every computed pair: the full build's answer
    by_pair = {(r.source, r.target): r for r in full.pairs}
    assert all(r == by_pair[(r.source, r.target)] for r in lazy.pairs)


@settings(max_examples=40, deadline=None)
@given(
    st.integers(3, 8),
    st.sampled_from(FORMULAS),
    st.integers(0, 10**6),
    st.sampled_from([0.3, 0.5, 0.9]),
    st.sampled_from([0.25, 0.5, 2.0]),
)
def test_on_demand_least_time_equals_the_full_builds(n, formula, seed, rho_bar, u):
    p = grid_problem(n, formula, rho_bar, seed, u)
    (ts, full), (ts2, lazy) = builds(p)
    best = synthesize(ts, formula, rho_bar=rho_bar, objective="time")
    got = synthesize(ts2, formula, rho_bar=rho_bar, objective="time")
    assert isinstance(best, Plan) == isinstance(got, Plan)
    if isinstance(best, Plan):
        assert isinstance(got, Plan) and got.total_steps == best.total_steps
        assert got.rate < rho_bar
    assert {tuple(e[:4]) for e in ts2.edges} <= {tuple(e[:4]) for e in ts.edges}
    assert lazy.pairs_computed <= full.pairs_computed


def test_time_needs_rho_bar():
    with pytest.raises(ProblemError, match="rho_bar"):
        OnDemandGoal("G F r1", None, "optimal", "time")
    with pytest.raises(ProblemError, match="objective"):
        OnDemandGoal("G F r1", 0.5, "optimal", "money")  # type: ignore[arg-type]


def test_relaxed_system_weights():
    p = grid_problem(3, FORMULAS[0], 0.5, seed=1)
    spec = p.abstraction_spec()
    ts, relaxed = relaxed_time_system(spec, {}, {("r0", "r1"): 12})
    assert relaxed == frozenset(spec.pairs)
    assert ts.edge("r0", "r1")[:2] == (3, 12)  # w1 = ceil(12 / L_max): ignored anyway
    assert ts.edge("r1", "r0")[:2] == (1, 1)


def test_ruled_out_pairs_are_recorded_with_the_reason():
    # speed 0.05, N_max L_max = 20 steps: 1 unit at most, the gap to any other box is >= 1
    from ltlcomm.abstraction import solve_pair

    p = grid_problem(3, FORMULAS[0], 0.5, seed=2, u=0.04)
    ts, rep = build_transition_system(p, executor=SerialExecutor(), solver=solve_pair)
    assert rep.pairs_computed == 6 and not rep.found and ts.graph.number_of_edges() == 0
    for r in rep.to_dict()["pairs"]:
        assert r["stats"]["skipped"].startswith("unreachable by the input bound")
    assert all("unreachable by the input bound (1)" in line for line in rep.rejections())


@settings(max_examples=30, deadline=None)
@given(st.integers(3, 7), st.sampled_from(FORMULAS), st.integers(0, 10**6))
def test_pairs_no_plan_can_use_can_be_dropped(n, formula, seed):
    # oracle: the full T without the pairs useful_pairs leaves out gives the same rate
    # plan and the same least time
    p = grid_problem(n, formula, 0.9, seed)
    ts, _ = build_transition_system(p, solver=bounded_solver, executor=SerialExecutor())
    keep = useful_pairs(p.abstraction_spec(), {}, formula)
    pruned = TransitionSystem(
        ts.states,
        ts.initial,
        {s: ts.label(s) for s in ts.states},
        [e for e in ts.edges if (e[0], e[1]) in keep],
    )
    for kw in ({}, {"rho_bar": 0.9, "objective": "time"}):
        a, b = synthesize(ts, formula, **kw), synthesize(pruned, formula, **kw)
        assert isinstance(a, Plan) == isinstance(b, Plan)
        if isinstance(a, Plan):
            assert isinstance(b, Plan)
            assert (a.infimum, a.total_steps) == (b.infimum, b.total_steps)
        else:
            assert isinstance(b, NoPlan)
    # and the rate on-demand build asks for useful pairs only
    _, lazy = build_transition_system(
        p, solver=bounded_solver, executor=SerialExecutor(), transitions="on-demand", stop="optimal"
    )
    assert {(r.source, r.target) for r in lazy.pairs} <= keep
