"""Sample: the direct samplers of target sets, checked against LPs and exact laws."""

from __future__ import annotations

import dataclasses
from types import SimpleNamespace

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.optimize import linprog

from ltlcomm.errors import ParameterError, UnboundedSetError
from ltlcomm.geometry import box
from ltlcomm.reach import RRTParams, find_transition
from ltlcomm.reach.sampling import (
    HitAndRun,
    Sampler,
    sample_box,
    sample_simplex,
    simplex_vertices,
    target_sampler,
)
from ltlcomm.reach.uset import Halfspaces, as_halfspaces


def in_hull_by_lp(V: np.ndarray, x: np.ndarray, tol: float = 1e-9) -> bool:
    """x in conv(rows of V): weights >= 0, sum 1, V^T w = x (an LP feasibility problem)."""
    k = V.shape[0]
    A_eq = np.vstack([V.T, np.ones((1, k))])
    b_eq = np.concatenate([x, [1.0]])
    res = linprog(np.zeros(k), A_eq=A_eq, b_eq=b_eq, bounds=[(-tol, None)] * k, method="highs")
    return bool(res.status == 0)


def random_simplex(rng: np.random.Generator, n: int) -> np.ndarray:
    while True:
        V = rng.uniform(-3, 3, (n + 1, n))
        if abs(np.linalg.det(V[1:] - V[0])) > 1e-2:
            return V


def simplex_hrep(V: np.ndarray) -> Halfspaces:
    """{x : barycentric weights of x >= 0}: -Minv (x - v0) <= 0, 1^T Minv (x - v0) <= 1."""
    n = V.shape[1]
    Minv = np.linalg.inv((V[1:] - V[0]).T)
    A = np.vstack([-Minv, Minv.sum(axis=0)])
    b = np.concatenate([-Minv @ V[0], [1.0 + Minv.sum(axis=0) @ V[0]]])
    return as_halfspaces(SimpleNamespace(A=A, b=b), n)


def random_polytope(rng: np.random.Generator, n: int) -> tuple[np.ndarray, np.ndarray]:
    """A box [-2, 2]^n cut by random half-spaces that keep the origin inside."""
    extra = rng.standard_normal((n + 2, n))
    A = np.vstack([np.eye(n), -np.eye(n), extra])
    b = np.concatenate([2 * np.ones(2 * n), rng.uniform(0.3, 2.0, n + 2)])
    norms = np.linalg.norm(A, axis=1)
    return A / norms[:, None], b / norms


# --- each sampler draws inside its set ------------------------------------------------


@settings(max_examples=40, deadline=None)
@given(n=st.integers(1, 8), seed=st.integers(0, 2**32 - 1))
def test_simplex_samples_lie_in_the_simplex(n, seed):
    rng = np.random.default_rng(seed)
    V = random_simplex(rng, n)
    for _ in range(5):
        assert in_hull_by_lp(V, sample_simplex(V, rng))


@settings(max_examples=40, deadline=None)
@given(n=st.integers(1, 8), seed=st.integers(0, 2**32 - 1))
def test_hit_and_run_stays_in_the_polytope(n, seed):
    rng = np.random.default_rng(seed)
    A, b = random_polytope(rng, n)
    walk = HitAndRun(A, b, rng)
    for _ in range(20):
        assert np.all(A @ walk.draw() <= b + 1e-9)


@settings(max_examples=30, deadline=None)
@given(n=st.integers(1, 6), seed=st.integers(0, 2**32 - 1))
def test_target_sampler_draws_inside_target_and_bounds(n, seed):
    rng = np.random.default_rng(seed)
    bounds = as_halfspaces(box([-3] * n, [3] * n), n)
    targets = [
        simplex_hrep(random_simplex(rng, n) / 2),  # Dirichlet
        as_halfspaces(box([-1] * n, [2] * n), n),  # uniform in a box
        Halfspaces(*random_polytope(rng, n)),  # hit-and-run
    ]
    for T in targets:
        draw = target_sampler(T, bounds, rng)
        for _ in range(10):
            x = draw()
            assert T.contains(x, tol=1e-9)
            if simplex_vertices(T) is None:  # a simplex may leave the bounds (rejected later)
                assert bounds.contains(x, tol=1e-9)


def test_box_samples_lie_in_the_box():
    rng = np.random.default_rng(0)
    pts = np.array([sample_box([0, -1, 5], [1, 1, 5.5], rng) for _ in range(500)])
    assert np.all(pts >= [0, -1, 5]) and np.all(pts <= [1, 1, 5.5])


def test_simplex_vertices_recognises_simplices_only():
    V = np.array([[0.0, 0], [2, 0], [0, 1]])
    found = simplex_vertices(simplex_hrep(V))
    assert found is not None
    assert sorted(map(tuple, np.round(found, 12))) == sorted(map(tuple, V))
    assert simplex_vertices(as_halfspaces(box([0, 0], [1, 1]), 2)) is None


def test_hit_and_run_needs_an_interior():
    A = np.array([[1.0], [-1.0]])
    with pytest.raises(UnboundedSetError):
        HitAndRun(A, np.array([0.0, 0.0]), np.random.default_rng(0))  # the point {0}


# --- reproducible by seed ----------------------------------------------------------------


def test_samplers_are_reproducible_by_seed():
    V = random_simplex(np.random.default_rng(1), 4)
    A, b = random_polytope(np.random.default_rng(2), 4)
    for make in (
        lambda rng: [sample_simplex(V, rng) for _ in range(5)],
        lambda rng: [sample_box([0] * 4, [1] * 4, rng) for _ in range(5)],
        lambda rng: [HitAndRun(A, b, rng).draw() for _ in range(5)],
    ):
        np.testing.assert_array_equal(
            make(np.random.default_rng(7)), make(np.random.default_rng(7))
        )
        assert not np.array_equal(make(np.random.default_rng(7)), make(np.random.default_rng(8)))


# --- the laws, where checkable --------------------------------------------------------


def test_dirichlet_over_a_triangle_is_uniform():
    rng = np.random.default_rng(2026)
    V = np.array([[0.0, 0.0], [4.0, 0.0], [1.0, 3.0]])
    N = 20000
    pts = np.array([sample_simplex(V, rng) for _ in range(N)])
    # the mean is the centroid, within 4 standard errors
    se = pts.std(axis=0) / np.sqrt(N)
    assert np.all(np.abs(pts.mean(axis=0) - V.mean(axis=0)) < 4 * se)
    # the middle triangle (midpoints of the edges) holds a quarter of the area
    M = (V + np.roll(V, -1, axis=0)) / 2
    inside = sum(in_hull_by_lp(M, x) for x in pts[:2000])
    p, k = 0.25, 2000
    assert abs(inside / k - p) < 4 * np.sqrt(p * (1 - p) / k)


def test_hit_and_run_on_a_square_is_near_uniform():
    rng = np.random.default_rng(5)
    A = np.vstack([np.eye(2), -np.eye(2)])
    b = np.array([1.0, 1.0, 0.0, 0.0])  # [0, 1]^2
    walk = HitAndRun(A, b, rng, steps=10)
    pts = np.array([walk.draw() for _ in range(4000)])
    assert np.allclose(pts.mean(axis=0), [0.5, 0.5], atol=0.03)
    quarter = np.mean(np.all(pts <= 0.5, axis=1))
    assert abs(quarter - 0.25) < 0.03


# --- the options in Algorithm 1 ---------------------------------------------------------


def test_new_options_default_to_the_old_behaviour():
    p = RRTParams()
    assert (p.goal_sampling, p.prune_unreachable) == ("box", False)
    with pytest.raises(ParameterError, match="goal_sampling must be 'box' or 'direct'"):
        RRTParams(goal_sampling="dirichlet")
    with pytest.raises(ParameterError, match="prune_unreachable must be true or false"):
        RRTParams(prune_unreachable=1)


def test_direct_goal_samples_land_in_a_high_dimensional_simplex():
    """At n = 10 a simplex fills ~1e-6 of its bounding box: rejection sampling fails, the
    direct sampler never does."""
    n = 10
    rng = np.random.default_rng(0)
    V = np.vstack([np.zeros(n), np.eye(n)]) * 3.0 + 1.0
    T = simplex_hrep(V)
    bounds = as_halfspaces(box([-5] * n, [5] * n), n)
    for mode, expect_all in (("direct", True), ("box", False)):
        params = RRTParams(goal_bias=0.5, goal_sampling=mode, max_sample_tries=200)
        sampler = Sampler(rng, bounds, n, lambda x: bool(bounds.contains(x, 0.0)), params, T)
        goals = [sampler.goal() for _ in range(20)]
        hits = [g for g in goals if g is not None]
        assert all(T.contains(g, tol=0.0) for g in hits)
        assert (len(hits) == 20) == expect_all


def test_direct_goal_sampling_finds_transitions(plane):
    p = dataclasses.replace(
        plane.params, sampling="uniform", goal_bias=0.2, goal_sampling="direct", N_max=200
    )
    res = find_transition(plane.system, plane.workspace, "a", "b", plane.K, p, seed=3)
    assert res.found and res.certificate.ok
    again = find_transition(plane.system, plane.workspace, "a", "b", plane.K, p, seed=3)
    np.testing.assert_array_equal(res.tree.states, again.tree.states)
