"""Tests of the step lower bound: hand cases, a closed-form oracle (a single integrator
between boxes), random rollouts of random systems (no simulated run reaches the target in
fewer steps), and Algorithm 1 itself on random maps (no certified trajectory is shorter,
and no pair the bound rules out is found)."""

from __future__ import annotations

import math
from collections import Counter

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from ltlcomm.errors import DimensionError, ParameterError
from ltlcomm.reach.bounds import StepBound, step_lower_bound


def box(lo, hi):
    lo, hi = np.atleast_1d(np.asarray(lo, float)), np.atleast_1d(np.asarray(hi, float))
    n = lo.size
    return np.vstack([np.eye(n), -np.eye(n)]), np.concatenate([hi, -lo])


def test_single_integrator_by_hand():
    # gap 4 at speed 1: 4 steps; at speed 0.3: ceil(4 / 0.3) = 14
    A, B = np.eye(1), np.eye(1)
    assert step_lower_bound(A, B, box(0, 1), box(5, 6), k_max=50, U=box(-1, 1)).steps == 4
    b = step_lower_bound(A, B, box(0, 1), box(5, 6), k_max=50, U=box(-0.3, 0.3))
    assert b.steps == 14 and not b.unreachable and b.lower == 14
    b = step_lower_bound(A, B, box(0, 1), box(5, 6), k_max=13, U=box(-0.3, 0.3))
    assert b.unreachable and b.steps is None and b.lower == 14
    assert "unreachable by the input bound" in b.reason()


def test_the_state_constraint_counts_on_every_step():
    # a double integrator from rest, x+ = x + v, v+ = v + u: position 0 to [10, 11] with
    # an unbounded input, but a speed of at most 1 on every step: x_k = v_1 + .. + v_{k-1}
    # <= k - 1, so 11 steps; without the state set, x_2 = u_0 can be anything: 2 steps
    A = np.array([[1.0, 1.0], [0.0, 1.0]])
    B = np.array([[0.0], [1.0]])
    X0 = box([0, 0], [0, 0])
    T = box([10, -100], [11, 100])
    X = box([-100, -1], [100, 1])
    assert step_lower_bound(A, B, X0, T, k_max=40, X=X).steps == 11
    assert step_lower_bound(A, B, X0, T, k_max=40).steps == 2


def test_a_direction_the_input_cannot_move():
    # x+ = x + (u, 0): the second coordinate never changes; its ranges do not meet
    A, B = np.eye(2), np.array([[1.0], [0.0]])
    b = step_lower_bound(A, B, box([0, 0], [1, 1]), box([0, 3], [1, 4]), k_max=500)
    assert b.unreachable and b.lps == 0  # the screen alone decides every k


def test_the_disturbance_is_held_at_a_point_of_w():
    # W = [0.5, 1] holds no 0: the drift w_bar = 0.75 per step is in every realisation
    A, B = np.eye(1), np.eye(1)
    b = step_lower_bound(A, B, box(0, 1), box(5, 6), k_max=50, U=box(-0.25, 0.25), W=box(0.5, 1))
    assert b.steps == 4  # 1 + 4 (0.75 + 0.25) = 5


def test_bad_arguments():
    A, B = np.eye(1), np.eye(1)
    with pytest.raises(ParameterError, match="k_max"):
        step_lower_bound(A, B, box(0, 1), box(5, 6), k_max=0)
    with pytest.raises(DimensionError, match="target"):
        step_lower_bound(A, B, box(0, 1), box([5, 5], [6, 6]), k_max=3)


def test_the_lp_budget_gives_a_bound_without_a_verdict():
    A = np.array([[1.0, 1.0], [0.0, 1.0]])
    B = np.array([[0.0], [1.0]])
    b = step_lower_bound(
        A,
        B,
        box([0, 0], [0, 0]),
        box([10, -100], [11, 100]),
        k_max=40,
        X=box([-100, -1], [100, 1]),
        max_lps=3,
    )
    assert b == StepBound(None, 40, 4, 3) and not b.unreachable and b.lower == 5


@settings(max_examples=60, deadline=None)
@given(
    st.lists(st.floats(-5, 5), min_size=2, max_size=2),
    st.lists(st.floats(-5, 5), min_size=2, max_size=2),
    st.lists(st.floats(0.1, 1.0), min_size=2, max_size=2),
)
def test_single_integrator_matches_the_closed_form(a, c, u):
    # from the box a + [0, 1]^2 to c + [0, 1]^2 with |u_i| <= u_i: per axis the gap is
    # max(0, |c_i - a_i| - 1), covered in ceil(gap_i / u_i) steps, all axes at once
    A, B = np.eye(2), np.eye(2)
    a_, c_, u_ = np.array(a), np.array(c), np.array(u)
    gap = np.maximum(0.0, np.abs(c_ - a_) - 1.0)
    expect = max(1, *(math.ceil(g / v - 1e-9) for g, v in zip(gap, u_, strict=True)))
    b = step_lower_bound(A, B, box(a_, a_ + 1), box(c_, c_ + 1), k_max=200, U=box(-u_, u_))
    assert b.steps is not None and abs(b.steps - expect) <= 1  # the tolerance, at a tie
    assert b.steps <= expect


@settings(max_examples=40, deadline=None)
@given(st.integers(0, 10**6))
def test_no_random_run_reaches_the_target_sooner(seed):
    # random 2-D systems, random input sequences in U from random starts in X0: every
    # step at which a run is inside the target (all earlier states inside X) is >= steps
    rng = np.random.default_rng(seed)
    A = np.eye(2) + 0.3 * rng.standard_normal((2, 2))
    B = rng.standard_normal((2, 1))
    X0, T, X = box([-0.5, -0.5], [0.5, 0.5]), box([1.5, 0.5], [2.5, 1.5]), box([-4, -4], [4, 4])
    U = box([-0.5], [0.5])
    b = step_lower_bound(A, B, X0, T, k_max=30, U=U, X=X)
    first = None
    x0 = rng.uniform(-0.5, 0.5, size=(4000, 2))
    xs = x0.copy()
    alive = np.ones(len(xs), bool)
    for k in range(1, 31):
        xs = xs @ A.T + rng.uniform(-0.5, 0.5, size=(len(xs), 1)) @ B.T
        alive &= np.all(np.abs(xs) <= 4, axis=1)
        inside = alive & (np.abs(xs[:, 0] - 2) <= 0.5) & (np.abs(xs[:, 1] - 1) <= 0.5)
        if inside.any():
            first = k
            break
    if first is not None:
        assert b.steps is not None and b.steps <= first
    if b.unreachable:
        assert first is None


def _map(seed: int, N_max: int, radius: float):
    from ltlcomm.problem import Problem

    rng = np.random.default_rng(seed)
    cells = rng.choice(16, size=4, replace=False)
    regions = []
    for i, c in enumerate(cells):
        lo = [2 * (c % 4) + 0.5, 2 * (c // 4) + 0.5]
        regions.append({"name": f"r{i}", "lo": lo, "hi": [lo[0] + 1, lo[1] + 1]})
    return Problem.from_dict(
        {
            "system": {"time": "discrete", "A": [[1, 0], [0, 1]], "B": [[1, 0], [0, 1]]},
            "disturbance": {"radius": 0.01},
            "constraints": {
                "state": {"lo": [0, 0], "hi": [8, 8]},
                "input": {"lo": [-0.3, -0.3], "hi": [0.3, 0.3]},
            },
            "regions": regions,
            "initial": {"region": "r0", "x0": [x + 0.5 for x in regions[0]["lo"]]},
            "gain": {"K": [[-0.2, 0], [0, -0.2]]},
            "rrt": {
                "L_max": 3,
                "N_max": N_max,
                "seed": seed,
                "goal_bias": 0.3,
                "sampling": "near",
                "sample_radius": radius,
                "stop_when_found": True,
            },
        }
    )


def _rrt(job):
    from ltlcomm.abstraction.build import grow_tree

    return grow_tree(job)  # the tree alone, without solve_pair's step bound


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_algorithm_1_never_beats_the_bound(seed):
    # N_max = 40: most pairs are found; every certified trajectory takes >= the bound
    from ltlcomm.abstraction import make_jobs
    from ltlcomm.abstraction.ondemand import job_step_bound

    found = 0
    for job in make_jobs(_map(seed, 40, 0.5)):
        b = job_step_bound(job)
        res = _rrt(job)
        if res.found:
            found += 1
            assert not b.unreachable and b.steps is not None
            assert res.trajectory.k_M >= b.steps
    assert found >= 6  # the test means something


def test_a_pair_the_bound_rules_out_is_never_found():
    # N_max = 5, L_max = 3: at most 15 steps of 0.3, so the far pairs are ruled out; the
    # RRT run anyway finds none of them, and solve_pair (which skips them) agrees with it
    from ltlcomm.abstraction import make_jobs, solve_pair
    from ltlcomm.abstraction.ondemand import job_step_bound

    seen: Counter[tuple[bool, bool]] = Counter()
    for seed in range(4):
        for job in make_jobs(_map(seed, 5, 1.0)):
            b = job_step_bound(job)
            res = _rrt(job)
            seen[(b.unreachable, bool(res.found))] += 1
            assert not (b.unreachable and res.found)
            quick = solve_pair(job)
            assert quick.found == bool(res.found)
            if b.unreachable:
                assert quick.stats["skipped"].startswith("unreachable by the input bound")
                assert "nodes" not in quick.stats
    assert seen[(True, False)] >= 5
