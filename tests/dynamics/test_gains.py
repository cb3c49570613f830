"""dlqr and held_dlqr against the Riccati recursion and by hand."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from ltlcomm.dynamics import dlqr, held_dlqr, held_matrices, spectral_radius
from ltlcomm.errors import LinearSystemError

A2 = np.array([[1.0, 0.5], [0.0, 1.0]])
B2 = np.array([[0.125], [0.5]])


def test_scalar_dlqr_by_hand():
    # a = b = q = r = 1: p = 1 + p - p^2 / (1 + p)  =>  p^2 = 1 + p, p = golden ratio;
    # k = -p / (1 + p).
    p = (1 + 5**0.5) / 2
    K = dlqr([[1.0]], [[1.0]], [[1.0]], [[1.0]])
    assert K.shape == (1, 1)
    assert K[0, 0] == pytest.approx(-p / (1 + p), abs=1e-12)


def _riccati_iteration(A, B, Q, R, steps=5000):
    P = Q.copy()
    for _ in range(steps):
        G = np.linalg.solve(R + B.T @ P @ B, B.T @ P @ A)
        P = Q + A.T @ P @ A - A.T @ P @ B @ G
    return -np.linalg.solve(R + B.T @ P @ B, B.T @ P @ A)


@settings(max_examples=30)
@given(seed=st.integers(0, 2**32 - 1), n=st.integers(1, 4), m=st.integers(1, 2))
def test_dlqr_matches_value_iteration(seed, n, m):
    rng = np.random.default_rng(seed)
    A = rng.normal(size=(n, n))
    A *= 1.1 / max(spectral_radius(A), 1e-6)  # mildly unstable, still stabilisable a.s.
    B = rng.normal(size=(n, m))
    Q = np.eye(n)
    R = np.eye(m) * 0.5
    K = dlqr(A, B, Q, R)
    assert spectral_radius(A + B @ K) < 1
    np.testing.assert_allclose(K, _riccati_iteration(A, B, Q, R), rtol=1e-6, atol=1e-8)


def test_held_dlqr_reproduces_paper_notes_gain():
    K = held_dlqr(A2, B2, 8, np.eye(2), [[1.0]])
    np.testing.assert_allclose(K, [[-0.0807, -0.4098]], atol=5e-5)
    A8, G8 = held_matrices(A2, B2, 8)
    assert spectral_radius(A8 + G8 @ K) < 1
    # L = 1 is plain dlqr
    np.testing.assert_allclose(
        held_dlqr(A2, B2, 1, np.eye(2), [[1.0]]), dlqr(A2, B2, np.eye(2), [[1.0]])
    )


@pytest.mark.parametrize(
    ("Q", "R", "message"),
    [
        (np.eye(3), [[1.0]], "Q must have 2 rows"),
        (np.eye(2), [[0.0]], "R must be positive definite"),
        ([[1.0, 1.0], [0.0, 1.0]], [[1.0]], "Q must be symmetric"),
        (-np.eye(2), [[1.0]], "Q must be positive semidefinite"),
        (np.eye(2), np.eye(2), "R must have 1 rows to match the 1 input"),
    ],
)
def test_bad_weights(Q, R, message):
    with pytest.raises(LinearSystemError, match=message):
        dlqr(A2, B2, Q, R)


def test_unstabilisable_pair_fails_clearly():
    A = np.diag([2.0, 0.5])
    B = np.array([[0.0], [1.0]])
    with pytest.raises(LinearSystemError, match="no stabilising solution"):
        dlqr(A, B, np.eye(2), [[1.0]])
