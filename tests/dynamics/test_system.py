"""LinearSystem: discretisation, validation, held-input matrices."""

from __future__ import annotations

import pickle

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from ltlcomm.dynamics import LinearSystem, controllability_matrix, held_matrices
from ltlcomm.errors import LinearSystemError


def test_zoh_double_integrator_matches_closed_form():
    # x'' = u with dt = h: A = [[1, h], [0, 1]], B = [[h^2 / 2], [h]].
    h = 0.5
    s = LinearSystem.from_continuous([[0, 1], [0, 0]], [[0], [1]], dt=h)
    np.testing.assert_allclose(s.A, [[1, h], [0, 1]], atol=1e-14)
    np.testing.assert_allclose(s.B, [[h * h / 2], [h]], atol=1e-14)
    assert (s.n, s.m, s.dt) == (2, 1, h)


def test_zoh_matches_matrix_exponential():
    from scipy.linalg import expm

    Ac = np.array([[0.0, 1.0], [-2.0, -0.3]])
    Bc = np.array([[0.0], [1.0]])
    s = LinearSystem.from_continuous(Ac, Bc, dt=0.2)
    big = np.zeros((3, 3))
    big[:2, :2] = Ac
    big[:2, 2:] = Bc
    E = expm(big * 0.2)
    np.testing.assert_allclose(s.A, E[:2, :2], atol=1e-12)
    np.testing.assert_allclose(s.B, E[:2, 2:], atol=1e-12)


@pytest.mark.parametrize(
    ("A", "B", "message"),
    [
        (np.eye(4), np.zeros((3, 2)), "B must have 4 rows to match A (4x4), got 3"),
        (np.zeros((2, 3)), np.zeros((2, 1)), "A must be square"),
        ([1.0, 2.0], [[1.0]], "A must be a 2-D matrix"),
        ([[np.nan]], [[1.0]], "A holds NaN"),
        ([[1.0]], np.zeros((1, 0)), "at least one column"),
    ],
)
def test_bad_shapes_name_the_argument(A, B, message):
    with pytest.raises(LinearSystemError, match=message.replace("(", r"\(").replace(")", r"\)")):
        LinearSystem(A, B)


def test_uncontrollable_pair_is_rejected_unless_allowed():
    A = np.diag([1.0, 2.0])
    B = np.array([[1.0], [0.0]])
    with pytest.raises(LinearSystemError, match=r"not controllable.*rank 1 < n = 2"):
        LinearSystem(A, B)
    s = LinearSystem(A, B, require_controllable=False)
    assert not s.is_controllable()


def test_set_dimension_is_checked():
    class FakeSet:
        dim = 3

    with pytest.raises(LinearSystemError, match="W must be a set of dimension 2, got dimension 3"):
        LinearSystem([[1, 1], [0, 1]], [[0], [1]], W=FakeSet())


def test_immutable_and_picklable():
    s = LinearSystem([[1, 1], [0, 1]], [[0], [1]], dt=0.1)
    with pytest.raises(AttributeError):
        s.A = np.eye(2)  # type: ignore[misc]
    with pytest.raises(ValueError):
        s.A[0, 0] = 3.0
    t = pickle.loads(pickle.dumps(s))
    np.testing.assert_array_equal(t.A, s.A)
    np.testing.assert_array_equal(t.B, s.B)
    assert t.dt == 0.1


def test_controllability_matrix_by_hand():
    C = controllability_matrix([[1, 1], [0, 1]], [[0], [1]])
    np.testing.assert_array_equal(C, [[0, 1], [1, 1]])


@settings(max_examples=40)
@given(
    seed=st.integers(0, 2**32 - 1),
    n=st.integers(1, 4),
    m=st.integers(1, 3),
    L=st.integers(1, 12),
)
def test_held_matrices_equal_stepping_with_a_held_input(seed, n, m, L):
    # Oracle: step the system L times with the same input.
    rng = np.random.default_rng(seed)
    A = rng.normal(size=(n, n)) / np.sqrt(n)
    B = rng.normal(size=(n, m))
    s = LinearSystem(A, B, require_controllable=False)
    x0 = rng.normal(size=n)
    u = rng.normal(size=m)
    x = x0
    for _ in range(L):
        x = s.step(x, u)
    AL, GL = held_matrices(A, B, L)
    np.testing.assert_allclose(AL @ x0 + GL @ u, x, rtol=1e-9, atol=1e-9)
    AL2, GL2 = s.held(L)
    np.testing.assert_array_equal(AL, AL2)
    np.testing.assert_array_equal(GL, GL2)


def test_held_rejects_bad_hold_length():
    with pytest.raises(LinearSystemError, match="hold length L must be an integer >= 1"):
        held_matrices(np.eye(1), np.eye(1), 0)
