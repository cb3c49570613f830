"""Schur checks, the paper's gain (53), and spectral radii of held inputs."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from ltlcomm.dynamics import (
    LinearSystem,
    check_held_schur,
    check_schur,
    held_spectral_radii,
    spectral_radius,
)
from ltlcomm.errors import LinearSystemError, StabilityError

# per axis ZOH double integrator, dt = 0.5
A2 = np.array([[1.0, 0.5], [0.0, 1.0]])
B2 = np.array([[0.125], [0.5]])
K53_AXIS = np.array([[0.004, 0.139]])


def _paper_4d():
    s = LinearSystem.from_continuous(
        np.block([[np.zeros((2, 2)), np.eye(2)], [np.zeros((2, 4))]]),
        np.vstack([np.zeros((2, 2)), np.eye(2)]),
        dt=0.5,
    )
    K = np.array([[0.004, 0, 0.139, 0], [0, 0.004, 0, 0.139]])
    return s, K


def test_paper_gain_53_is_unstable_and_minus_k_is_stable():
    # docs/paper.md, erratum 1: rho(A + BK) = 1.082 for the printed K; rho(A - BK) = 0.980.
    assert spectral_radius(A2 + B2 @ K53_AXIS) == pytest.approx(1.082, abs=5e-4)
    assert spectral_radius(A2 - B2 @ K53_AXIS) == pytest.approx(0.980, abs=5e-4)
    s, K = _paper_4d()
    with pytest.raises(StabilityError) as info:
        check_schur(s.A, s.B, K)
    msg = str(info.value)
    assert "spectral radius 1.082" in msg
    assert "-K would be stable (rho(A - BK) = 0.980)" in msg
    assert check_schur(s.A, s.B, -K) == pytest.approx(0.980, abs=5e-4)


def test_both_signs_unstable_says_so():
    with pytest.raises(StabilityError, match="-K is not stable either"):
        check_schur([[2.0]], [[1.0]], [[0.0]])


def test_gain_shape_is_validated():
    with pytest.raises(LinearSystemError, match=r"K must have 2 columns \(K is m x n = 1x2"):
        check_schur(A2, B2, [[1.0, 2.0, 3.0]])


@settings(max_examples=40)
@given(
    seed=st.integers(0, 2**32 - 1),
    n=st.integers(1, 4),
    m=st.integers(1, 2),
    L_max=st.integers(1, 8),
)
def test_held_radii_match_simulated_deviation_map(seed, n, m, L_max):
    # Oracle: build the deviation map column by column by simulating e+ = A e + B K e0
    # with the feedback input held at its value from the start of the period.
    rng = np.random.default_rng(seed)
    A = rng.normal(size=(n, n)) / np.sqrt(n)
    B = rng.normal(size=(n, m))
    K = rng.normal(size=(m, n)) * 0.3
    radii = held_spectral_radii(A, B, K, L_max)
    for L in range(1, L_max + 1):
        Phi = np.empty((n, n))
        for j in range(n):
            e0 = np.eye(n)[:, j]
            u = K @ e0
            e = e0
            for _ in range(L):
                e = A @ e + B @ u
            Phi[:, j] = e
        assert radii[L - 1] == pytest.approx(spectral_radius(Phi), rel=1e-9, abs=1e-12)


def test_held_radii_of_one_step_lqr_grow_with_the_hold():
    # docs/paper.md, erratum 6: a one-step LQR gain becomes unstable once the input is held
    # for a few steps.
    from ltlcomm.dynamics import dlqr

    K = dlqr(A2, B2, np.eye(2), [[1.0]])
    radii = held_spectral_radii(A2, B2, K, 6)
    assert radii[0] < 1
    assert np.any(radii[1:5] > 1)
    with pytest.raises(StabilityError, match="hold lengths L = "):
        check_held_schur(A2, B2, K, 6)


def test_check_held_schur_passes_for_short_holds_of_the_held_gain():
    from ltlcomm.dynamics import held_dlqr

    K = held_dlqr(A2, B2, 8, np.eye(2), [[1.0]])
    radii = check_held_schur(A2, B2, K, 9)
    assert radii.shape == (9,)
    assert np.all(radii < 1)
