"""Tests of the on-demand build: the same optimal rate as the full build (random maps and
random edge weights, checked against synthesis on the full T), the same answer per pair,
feasibility mode, checkpoints shared between the modes, and build.json's record."""

from __future__ import annotations

import copy
import math
from typing import Any

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from ltlcomm.abstraction import PairJob, PairResult, SerialExecutor, build_transition_system
from ltlcomm.abstraction.ondemand import optimistic_weights
from ltlcomm.errors import ProblemError
from ltlcomm.problem import Problem
from ltlcomm.synthesis import NoPlan, Plan, synthesize


def weights_solver(job: PairJob) -> PairResult:
    """A stand-in for Algorithm 1: from the pair's seed, found or not and weights (M, k_M)
    that a real trajectory could have (holds of at most L_max steps: M >= k_M / L_max)."""
    rng = np.random.default_rng(job.seed)
    L = int(job.rrt["L_max"])
    if rng.random() < 0.25:
        return PairResult(job.source, job.target, job.seed, False, None, None, None, {}, 0.0)
    k = int(rng.integers(1, 40))
    m = int(rng.integers(math.ceil(k / L), k + 1))
    return PairResult(job.source, job.target, job.seed, True, m, k, {}, {"nodes": 1}, 0.0)


def grid_problem(n: int, formula: str, rho_bar: float | None = None, seed: int = 0) -> Problem:
    """n disjoint 1x1 boxes on a 4x4 grid of a 2-D single integrator, initial r0."""
    regions = [{"name": f"r{i}", "lo": [2 * (i % 4) + 0.5, 2 * (i // 4) + 0.5]} for i in range(n)]
    for r in regions:
        r["hi"] = [r["lo"][0] + 1, r["lo"][1] + 1]
    spec: dict[str, Any] = {"formula": formula}
    if rho_bar is not None:
        spec["rho_bar"] = rho_bar
    return Problem.from_dict(
        {
            "system": {"time": "discrete", "A": [[1, 0], [0, 1]], "B": [[1, 0], [0, 1]]},
            "disturbance": {"radius": 0.01},
            "constraints": {"state": {"lo": [0, 0], "hi": [8, 8]}},
            "regions": regions,
            "initial": {"region": "r0", "x0": [1.0, 1.0]},
            "gain": {"K": [[-0.2, 0], [0, -0.2]]},
            "rrt": {"L_max": 5, "N_max": 20, "seed": seed},
            "specification": spec,
        }
    )


FORMULAS = [
    "G F r1 & G F r2",
    "F r2 & G F r1",
    "G F r0 & G F r1 & G F r2",
    "(G F r1 & G F r2) | (G F r1 & G F r2 & G F r0)",
    "F r1 & F r2 & G F r0",
]


def full_and_on_demand(problem: Problem, **kw: Any):
    full = build_transition_system(problem, solver=weights_solver, executor=SerialExecutor())
    lazy = build_transition_system(
        problem,
        solver=weights_solver,
        executor=SerialExecutor(),
        transitions="on-demand",
        **kw,
    )
    return full, lazy


def test_by_hand_computes_fewer_pairs_and_agrees(small_problem, fake):
    d_formula = "G F a & G F b"
    p = Problem.from_dict(small_problem.to_dict() | {"specification": {"formula": d_formula}})
    (ts, full), (ts2, lazy) = (
        build_transition_system(p, solver=fake, executor=SerialExecutor()),
        build_transition_system(p, solver=fake, executor=SerialExecutor(), transitions="on-demand"),
    )
    best, got = synthesize(ts, d_formula), synthesize(ts2, d_formula)
    assert isinstance(best, Plan) and isinstance(got, Plan)
    assert got.infimum == best.infimum and got.rate == best.rate
    # every computed pair has the full build's answer, with the same seed
    by_pair = {(r.source, r.target): r for r in full.pairs}
    for r in lazy.pairs:
        assert r == by_pair[(r.source, r.target)]
    assert lazy.transitions == "on-demand" and lazy.pairs_total == 6
    d = lazy.to_dict()
    assert d["transitions"] == "on-demand" and d["pairs_computed"] == len(lazy.pairs) <= 6
    assert full.to_dict()["transitions"] == "all" and full.to_dict()["pairs_computed"] == 6


@settings(max_examples=60, deadline=None)
@given(
    st.integers(3, 8),
    st.sampled_from(FORMULAS),
    st.integers(0, 10**6),
    st.sampled_from([None, 0.3, 0.5, 0.9]),
)
def test_on_demand_rate_equals_the_full_builds_optimal_rate(n, formula, seed, rho_bar):
    problem = grid_problem(n, formula, rho_bar=rho_bar, seed=seed)
    (ts, full), (ts2, lazy) = full_and_on_demand(problem)
    best, got = synthesize(ts, formula), synthesize(ts2, formula)
    assert isinstance(best, Plan) == isinstance(got, Plan)
    if isinstance(best, Plan):
        assert isinstance(got, Plan)
        assert got.infimum == best.infimum
        if best.attained:
            assert got.rate == best.rate
    else:
        assert isinstance(got, NoPlan) and got.kind == best.kind
    # with the bound: a plan below rho_bar exactly when the full T has one
    if rho_bar is not None:
        bounded = (
            synthesize(ts, formula, rho_bar=rho_bar),
            synthesize(ts2, formula, rho_bar=rho_bar),
        )
        assert isinstance(bounded[0], Plan) == isinstance(bounded[1], Plan)
    # T on demand is a part of the full T, edge for edge
    assert {tuple(e[:4]) for e in ts2.edges} <= {tuple(e[:4]) for e in ts.edges}
    assert len(lazy.pairs) <= len(full.pairs)


@settings(max_examples=20, deadline=None)
@given(st.integers(3, 8), st.sampled_from(FORMULAS), st.integers(0, 10**6), st.floats(0.25, 0.6))
def test_feasible_mode_finds_a_plan_under_rho_bar_iff_the_full_build_has_one(
    n, formula, seed, rho_bar
):
    problem = grid_problem(n, formula, rho_bar=rho_bar, seed=seed)
    (ts, _), (ts2, _lazy) = full_and_on_demand(problem, stop="feasible")
    best = synthesize(ts, formula, rho_bar=rho_bar)
    got = synthesize(ts2, formula, rho_bar=rho_bar)
    assert isinstance(best, Plan) == isinstance(got, Plan)
    if isinstance(got, Plan):
        assert got.rate < got.rho_bar


def test_optimistic_weights_bound_every_true_edge():
    # rate 1/L_max at the longest time a tree can take: w1 / w2 = 1 / L_max
    p = grid_problem(3, FORMULAS[0])
    w1, w2 = optimistic_weights(p.abstraction_spec())
    assert (w1, w2) == (20, 100) and w1 * 5 == w2


def test_checkpoints_are_shared_between_the_modes(tmp_path, fake):
    p = grid_problem(6, FORMULAS[0], rho_bar=0.9, seed=4)
    ck = tmp_path / "ck"
    kw: dict[str, Any] = {"solver": fake, "executor": SerialExecutor()}
    _, lazy = build_transition_system(
        p, transitions="on-demand", stop="feasible", checkpoint_dir=ck, **kw
    )
    assert len(list(ck.glob("pair-*.json"))) == len(lazy.pairs) < 30
    ts_full, full = build_transition_system(p, checkpoint_dir=ck, **kw)
    assert full.computed == 30 - len(lazy.pairs)
    fresh, _ = build_transition_system(p, **kw)
    assert ts_full.to_json() == fresh.to_json()
    # and an on-demand build again takes everything from the checkpoints
    _, again = build_transition_system(p, transitions="on-demand", checkpoint_dir=ck, **kw)
    assert again.computed == 0 and again.pairs_computed > 0


def test_on_demand_needs_a_formula(small_problem, fake):
    with pytest.raises(ProblemError, match=r"specification\.formula: missing"):
        build_transition_system(
            small_problem, solver=fake, executor=SerialExecutor(), transitions="on-demand"
        )
    with pytest.raises(ProblemError, match="transitions must be"):
        build_transition_system(small_problem, solver=fake, transitions="some")


def test_the_file_key_and_the_real_solver(small_dict):
    d = copy.deepcopy(small_dict())
    d["specification"] = {"formula": "G F a & G F c"}
    d["abstraction"] = {"transitions": "on-demand"}
    p = Problem.from_dict(d)
    assert p.transitions == "on-demand" and p.to_dict()["abstraction"]["transitions"] == "on-demand"
    # the abstraction mode does not enter the fingerprint: checkpoints serve both modes
    assert "abstraction" not in p.fingerprint_data()
    ts2, lazy = build_transition_system(p, executor=SerialExecutor())
    ts, full = build_transition_system(p, executor=SerialExecutor(), transitions="all")
    assert lazy.transitions == "on-demand" and full.transitions == "all"
    by_pair = {(r.source, r.target): r for r in full.pairs}
    for r in lazy.pairs:
        f = by_pair[(r.source, r.target)]
        assert (r.found, r.communications, r.steps) == (f.found, f.communications, f.steps)
    best, got = synthesize(ts, "G F a & G F c"), synthesize(ts2, "G F a & G F c")
    assert isinstance(best, Plan) == isinstance(got, Plan)
    if isinstance(best, Plan):
        assert isinstance(got, Plan) and got.infimum == best.infimum
