"""The pipeline with an on-demand build (``run(..., transitions="on-demand")``), with
Algorithm 1 itself on a small problem: the same plan optimum as the full build in the
optimal mode (rate and time objectives), a plan under rho_bar in the feasible mode, every
computed pair with the full build's answer (same per-pair seeds), and a simulation of the
plan."""

from __future__ import annotations

import copy
from typing import Any

import pytest

from ltlcomm.pipeline import run
from ltlcomm.problem import Problem
from ltlcomm.synthesis import Plan, synthesize

SMALL: dict[str, Any] = {
    "name": "small-on-demand",
    "system": {"time": "discrete", "A": [[1, 0], [0, 1]], "B": [[1, 0], [0, 1]]},
    "disturbance": {"radius": 0.01},
    "constraints": {"state": {"lo": [0, 0], "hi": [10, 10]}},
    "workspace": {"obstacles": [{"lo": [4, 0], "hi": [6, 6]}]},
    "regions": [
        {"name": "a", "lo": [1, 1], "hi": [2, 2]},
        {"name": "b", "lo": [8, 1], "hi": [9, 2]},
        {"name": "c", "vertices": [[5, 7], [6, 9], [4, 9]]},
        {"name": "d", "lo": [1, 7], "hi": [2, 8]},
    ],
    "initial": {"region": "a", "x0": [1.5, 1.5]},
    "gain": {"K": [[-0.2, 0], [0, -0.2]]},
    "rrt": {"L_max": 5, "N_max": 200, "sampling": "near", "seed": 3, "stop_when_found": True},
    "executor": {"jobs": 1},
    "specification": {"formula": "G F b & G F c", "rho_bar": 0.9},
    "simulation": {"periods": 1, "runs": 1, "seed": 0},
}


def problem(**spec: Any) -> Problem:
    d = copy.deepcopy(SMALL)
    d["specification"] |= spec
    return Problem.from_dict(d)


@pytest.fixture(scope="module")
def full() -> Any:
    return run(problem(), figures=False)


def same_pairs(lazy: Any, full: Any) -> None:
    by_pair = {(r.source, r.target): r for r in full.build.pairs}
    for r in lazy.build.pairs:
        f = by_pair[(r.source, r.target)]
        assert (r.seed, r.found, r.communications, r.steps) == (
            f.seed,
            f.found,
            f.communications,
            f.steps,
        )


def test_optimal_rate_on_demand_equals_the_full_build(full):
    lazy = run(problem(), figures=False, transitions="on-demand")
    assert lazy.build.transitions == "on-demand" and full.build.transitions == "all"
    assert isinstance(full.plan, Plan) and isinstance(lazy.plan, Plan)
    assert lazy.plan.infimum == full.plan.infimum
    assert lazy.build.pairs_computed <= full.build.pairs_computed == 12
    same_pairs(lazy, full)
    assert lazy.simulations and lazy.simulations[0].follows_plan


def test_feasible_on_demand_plans_under_rho_bar(full):
    d = copy.deepcopy(SMALL)
    d["abstraction"] = {"transitions": "on-demand", "stop": "feasible"}
    lazy = run(Problem.from_dict(d), figures=False)
    assert lazy.build.transitions == "on-demand"
    assert isinstance(lazy.plan, Plan) and lazy.plan.rate < lazy.plan.rho_bar
    assert lazy.build.pairs_computed < full.build.pairs_computed
    same_pairs(lazy, full)


def test_least_time_on_demand_equals_the_full_build(full):
    # the objective does not change T: the full build's least time is synthesis on it
    p = problem(objective="time")
    whole = synthesize(full.ts, p.formula, rho_bar=p.rho_bar, objective="time")
    lazy = run(p, figures=False, transitions="on-demand")
    assert isinstance(whole, Plan) and isinstance(lazy.plan, Plan)
    assert lazy.plan.objective == "time"
    assert lazy.plan.total_steps == whole.total_steps
    assert lazy.plan.rate < lazy.plan.rho_bar
    same_pairs(lazy, full)
