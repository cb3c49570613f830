"""Fixtures of the abstraction tests: a small feasible problem and a stand-in solver.

The stand-in solver (``fake_solver``) exercises the executor, checkpoint and progress
machinery without Algorithm 1: a deterministic function of the job's seed that returns a
genuine :class:`~ltlcomm.reach.Trajectory` payload (a nominal run of the job's system) for
about two thirds of the pairs. Tests of the real path use :func:`solve_pair`.
"""

from __future__ import annotations

import copy
import time
from typing import Any

import numpy as np
import pytest

from ltlcomm.abstraction import PairJob, PairResult
from ltlcomm.problem import Problem

SMALL: dict[str, Any] = {
    "name": "small",
    "system": {"time": "discrete", "A": [[1, 0], [0, 1]], "B": [[1, 0], [0, 1]]},
    "disturbance": {"radius": 0.01},
    "constraints": {"state": {"lo": [0, 0], "hi": [10, 10]}},
    "workspace": {"obstacles": [{"lo": [4, 0], "hi": [6, 6]}]},
    "regions": [
        {"name": "a", "lo": [1, 1], "hi": [2, 2]},
        {"name": "b", "lo": [8, 1], "hi": [9, 2]},
        {"name": "c", "vertices": [[5, 7], [6, 9], [4, 9]]},
    ],
    "initial": {"region": "a", "x0": [1.5, 1.5]},
    "gain": {"K": [[-0.2, 0], [0, -0.2]]},
    "rrt": {"L_max": 5, "N_max": 200, "sampling": "near", "seed": 3},
    "executor": {"jobs": 1},
}


def small_data() -> dict[str, Any]:
    return copy.deepcopy(SMALL)


@pytest.fixture
def small_problem() -> Problem:
    """A 2-D single integrator, an obstacle wall, three regions: 6 pairs, ~0.2 s each."""
    return Problem.from_dict(small_data())


def make_fake_result(job: PairJob, delay: float = 0.0) -> PairResult:
    from ltlcomm.dynamics import LinearSystem
    from ltlcomm.geometry import HPolytope
    from ltlcomm.reach import Trajectory

    if delay:
        time.sleep(delay)
    rng = np.random.default_rng(job.seed)
    nodes = int(rng.integers(1, 100))
    if rng.random() < 1 / 3:
        return PairResult(
            job.source, job.target, job.seed, False, None, None, None, {"nodes": nodes}, 0.0
        )
    holds = rng.integers(1, 4, size=int(rng.integers(1, 4)))
    comm = (0, *np.cumsum(holds).tolist())
    _n, m = job.B.shape
    init = HPolytope(*job.initial_set)
    x = init.chebyshev_center()[0]
    states, inputs = [x], []
    for h in holds:
        u = rng.uniform(-0.1, 0.1, size=m)
        for _ in range(int(h)):
            x = job.A @ x + job.B @ u
            states.append(x)
            inputs.append(u)
    system = LinearSystem(job.A, job.B, HPolytope(*job.W), require_controllable=False)
    traj = Trajectory(
        source=job.source,
        target=job.target,
        states=states,
        inputs=inputs,
        comm_times=comm,
        K=job.K,
        initial_set=init,
        system=system,
    )
    return PairResult(
        job.source,
        job.target,
        job.seed,
        True,
        traj.M,
        traj.k_M,
        traj.to_dict(),
        {"nodes": nodes},
        0.0,
    )


def verify_fake(job: PairJob, result: PairResult) -> str | None:
    # The fake's trajectories are not certified transitions, so the build's default check
    # of a reused checkpoint (re-certification) would refuse them; the fake is
    # deterministic, so its exact oracle is a recomputation.
    fresh = make_fake_result(job).to_dict()
    return None if result.to_dict() == fresh else "differs from the fake solver's result"


def fake_solver(job: PairJob) -> PairResult:
    return make_fake_result(job)


fake_solver.verify_result = verify_fake  # type: ignore[attr-defined]


@pytest.fixture
def fake() -> Any:
    return fake_solver


def jittery_solver(job: PairJob) -> PairResult:
    # Finishes in an order unrelated to submission (sleep derived from the seed).
    return make_fake_result(job, delay=(job.seed % 7) * 0.01)


jittery_solver.verify_result = verify_fake  # type: ignore[attr-defined]


@pytest.fixture
def jittery() -> Any:
    return jittery_solver


@pytest.fixture
def small_dict() -> Any:
    """Factory of the small problem's data (a fresh deep copy each call)."""
    return small_data
