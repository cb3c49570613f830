"""Feedback gains: discrete LQR and LQR for inputs held over several steps.

The convention throughout ltlcomm is ``u = K x``, so ``A + B K`` is the closed loop (the
paper's (25): ``u = K (x - x_hat) + u_hat``).

Examples
--------
>>> import numpy as np
>>> from ltlcomm.dynamics import dlqr
>>> K = dlqr([[1.0]], [[1.0]], [[1.0]], [[1.0]])
>>> round(float(K[0, 0]), 6)                  # scalar DARE: p = (1 + 5**0.5) / 2
-0.618034
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ltlcomm.dynamics.system import as_matrix, held_matrices
from ltlcomm.errors import LinearSystemError

__all__ = ["dlqr", "held_dlqr"]


def _weights(Q: ArrayLike, R: ArrayLike, n: int, m: int) -> tuple[NDArray, NDArray]:
    Q_ = as_matrix(Q, "Q", rows=n, cols=n, context=f"to match A ({n}x{n})")
    R_ = as_matrix(R, "R", rows=m, cols=m, context=f"to match the {m} input(s) of B")
    if not np.allclose(Q_, Q_.T, atol=1e-12):
        raise LinearSystemError("Q must be symmetric")
    if not np.allclose(R_, R_.T, atol=1e-12):
        raise LinearSystemError("R must be symmetric")
    if np.min(np.linalg.eigvalsh(Q_)) < -1e-12:
        raise LinearSystemError("Q must be positive semidefinite")
    if np.min(np.linalg.eigvalsh(R_)) <= 0:
        raise LinearSystemError("R must be positive definite")
    return Q_, R_


def dlqr(A: ArrayLike, B: ArrayLike, Q: ArrayLike, R: ArrayLike) -> NDArray[np.float64]:
    """Return the infinite-horizon discrete LQR gain ``K`` (``u = K x``).

    Minimises ``sum x'Qx + u'Ru`` for ``x+ = A x + B u``: with ``P`` the stabilising
    solution of the discrete algebraic Riccati equation
    (:func:`scipy.linalg.solve_discrete_are`), ``K = -(R + B'PB)^{-1} B'PA``.

    Parameters
    ----------
    A : array_like
        Shape (n, n).
    B : array_like
        Shape (n, m).
    Q : array_like
        Shape (n, n), symmetric positive semidefinite.
    R : array_like
        Shape (m, m), symmetric positive definite.

    Returns
    -------
    (m, n) ndarray
        The gain; ``A + B K`` is Schur stable.

    Raises
    ------
    LinearSystemError
        Bad shapes or weights, or no stabilising Riccati solution (e.g. ``(A, B)`` not
        stabilisable).

    Examples
    --------
    >>> K = dlqr([[1, 0.5], [0, 1]], [[0.125], [0.5]], np.eye(2), [[1.0]])
    >>> from ltlcomm.dynamics import spectral_radius
    >>> spectral_radius(np.array([[1, 0.5], [0, 1]]) + np.array([[0.125], [0.5]]) @ K) < 1
    True
    """
    from scipy.linalg import solve_discrete_are

    A_ = as_matrix(A, "A")
    n = A_.shape[0]
    if A_.shape[1] != n:
        raise LinearSystemError(f"A must be square, got shape {A_.shape[0]}x{A_.shape[1]}")
    B_ = as_matrix(B, "B", rows=n, context=f"to match A ({n}x{n})")
    Q_, R_ = _weights(Q, R, n, B_.shape[1])
    try:
        P = solve_discrete_are(A_, B_, Q_, R_)
    except (np.linalg.LinAlgError, ValueError) as exc:
        raise LinearSystemError(
            f"the discrete Riccati equation has no stabilising solution ({exc}); check that "
            "(A, B) is stabilisable and (A, Q) detectable"
        ) from None
    K = -np.linalg.solve(R_ + B_.T @ P @ B_, B_.T @ P @ A_)
    return np.asarray(K, dtype=float)


def held_dlqr(
    A: ArrayLike, B: ArrayLike, L: int, Q: ArrayLike, R: ArrayLike
) -> NDArray[np.float64]:
    """Return the LQR gain of the lifted ``L``-step system ``x+ = A^L x + Gamma_L u``.

    Between two communications the input is held; a gain designed for the hold length
    ``L`` keeps ``A^L + Gamma_L K`` stable where a one-step LQR gain may not (see
    docs/paper.md, errata 6-7 and :func:`~ltlcomm.dynamics.held_spectral_radii`).

    Parameters
    ----------
    A, B
        The one-step system.
    L : int
        The hold length (``L = 1`` is :func:`dlqr`).
    Q, R
        Weights of the lifted problem (state and input, per ``L``-step period).

    Examples
    --------
    The per-axis gain of docs/paper.md, erratum 6 (double integrator, dt = 0.5, 8-step hold):

    >>> A = [[1, 0.5], [0, 1]]; B = [[0.125], [0.5]]
    >>> held_dlqr(A, B, 8, np.eye(2), [[1.0]]).round(4)
    array([[-0.0807, -0.4098]])
    """
    A_ = as_matrix(A, "A")
    n = A_.shape[0]
    if A_.shape[1] != n:
        raise LinearSystemError(f"A must be square, got shape {A_.shape[0]}x{A_.shape[1]}")
    B_ = as_matrix(B, "B", rows=n, context=f"to match A ({n}x{n})")
    AL, GL = held_matrices(A_, B_, L)
    return dlqr(AL, GL, Q, R)
