"""Disturbance models: uniform, vertex, zero, callable; all seeded."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from ltlcomm.control.disturbances import disturbance_model
from ltlcomm.errors import SimulationError


def box(r):
    r = np.asarray(r, float)
    return np.vstack([np.eye(r.size), -np.eye(r.size)]), np.concatenate([r, r])


TRIANGLE = (np.array([[-1.0, 0.0], [0.0, -1.0], [1.0, 1.0]]), np.array([0.0, 0.0, 1.0]))


def test_zero():
    w = disturbance_model("zero", box([0.1, 0.2]))(3, np.ones((4, 2)), np.random.default_rng(0))
    assert w.shape == (4, 2) and not w.any()


def test_vertex_draws_only_vertices_and_all_of_them():
    model = disturbance_model("vertex", box([0.1, 0.2]))
    w = model(0, np.zeros((400, 2)), np.random.default_rng(1))
    assert set(map(tuple, np.round(w, 12))) == {
        (0.1, 0.2),
        (0.1, -0.2),
        (-0.1, 0.2),
        (-0.1, -0.2),
    }


def test_vertex_of_a_triangle():
    w = disturbance_model("vertex", TRIANGLE)(0, np.zeros((200, 2)), np.random.default_rng(2))
    assert set(map(tuple, np.round(w, 12) + 0.0)) == {(0.0, 0.0), (1.0, 0.0), (0.0, 1.0)}


def test_uniform_is_seeded_and_in_w():
    model = disturbance_model("uniform", TRIANGLE)
    a = model(0, np.zeros((500, 2)), np.random.default_rng(5))
    b = model(0, np.zeros((500, 2)), np.random.default_rng(5))
    np.testing.assert_array_equal(a, b)
    assert np.all(a @ TRIANGLE[0].T <= TRIANGLE[1] + 1e-12)
    # uniform on the triangle: mean (1/3, 1/3), standard error about 0.01
    assert np.allclose(a.mean(axis=0), [1 / 3, 1 / 3], atol=0.05)


@settings(max_examples=30)
@given(st.lists(st.floats(0.001, 2.0), min_size=1, max_size=4), st.integers(0, 2**32 - 1))
def test_uniform_box_marginals(r, seed):
    W = box(r)
    w = disturbance_model("uniform", W)(0, np.zeros((300, len(r))), np.random.default_rng(seed))
    assert np.all(np.abs(w) <= np.asarray(r) + 1e-12)
    # each marginal is uniform on [-r, r]: about half the draws are positive
    frac = (w > 0).mean(axis=0)
    assert np.all((frac > 0.3) & (frac < 0.7))


def test_callable_is_checked_against_w():
    W = box([0.1])
    ok = disturbance_model(lambda k, x, rng: np.full(1, 0.05 * (-1) ** k), W)
    assert ok(1, np.zeros((2, 1)), np.random.default_rng(0)).tolist() == [[-0.05], [-0.05]]
    bad = disturbance_model(lambda k, x, rng: np.full(1, 0.5), W)
    with pytest.raises(SimulationError, match="outside W at step 7"):
        bad(7, np.zeros((1, 1)), np.random.default_rng(0))
    shape = disturbance_model(lambda k, x, rng: np.zeros(3), W)
    with pytest.raises(SimulationError, match="shape"):
        shape(0, np.zeros((2, 1)), np.random.default_rng(0))


def test_unknown_model_is_named():
    with pytest.raises(SimulationError, match="unknown disturbance model 'gauss'"):
        disturbance_model("gauss", box([0.1]))
    with pytest.raises(SimulationError, match="got int"):
        disturbance_model(3, box([0.1]))  # type: ignore[arg-type]
