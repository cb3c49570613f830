"""Schur stability of the closed loop, with the input held or not.

The paper's printed gain (53) is not stabilising as printed (docs/paper.md, erratum 1): the
check reports the spectral radius and says when ``-K`` would be stable, but never flips
the sign itself.

Examples
--------
>>> import numpy as np
>>> from ltlcomm.dynamics import check_schur
>>> A = [[1, 0.5], [0, 1]]; B = [[0.125], [0.5]]
>>> round(check_schur(A, B, [[-0.004, -0.139]]), 3)     # -K of the paper's (53)
0.98
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ltlcomm.dynamics.system import as_matrix
from ltlcomm.errors import StabilityError

__all__ = ["check_held_schur", "check_schur", "held_spectral_radii", "spectral_radius"]


def spectral_radius(M: ArrayLike) -> float:
    """The largest modulus of the eigenvalues of a square matrix.

    Examples
    --------
    >>> spectral_radius([[0, 2], [-2, 0]])
    2.0
    """
    M_ = np.asarray(M, dtype=float)
    return float(np.max(np.abs(np.linalg.eigvals(M_))))


def _shapes(A: ArrayLike, B: ArrayLike, K: ArrayLike) -> tuple[NDArray, NDArray, NDArray]:
    A_ = as_matrix(A, "A")
    n = A_.shape[0]
    if A_.shape[1] != n:
        raise StabilityError(f"A must be square, got shape {A_.shape[0]}x{A_.shape[1]}")
    B_ = as_matrix(B, "B", rows=n, context=f"to match A ({n}x{n})")
    m = B_.shape[1]
    K_ = as_matrix(K, "K", rows=m, cols=n, context=f"(K is m x n = {m}x{n}, u = K x)")
    return A_, B_, K_


def check_schur(A: ArrayLike, B: ArrayLike, K: ArrayLike) -> float:
    """Return ``rho(A + B K)``; raise :class:`StabilityError` if it is not below 1.

    Raises
    ------
    StabilityError
        With the spectral radius, and, when ``A - B K`` is stable, a note that ``-K``
        would be (the gain was probably written for the convention ``u = -K x``).

    Examples
    --------
    The paper's gain (53), per axis, against the ZOH double integrator with dt = 0.5:

    >>> A = [[1, 0.5], [0, 1]]; B = [[0.125], [0.5]]
    >>> from ltlcomm.errors import StabilityError
    >>> try:
    ...     check_schur(A, B, [[0.004, 0.139]])
    ... except StabilityError as exc:
    ...     print(exc)
    A + BK is not Schur stable: spectral radius 1.082 >= 1 (u = K x). -K would be stable
    (rho(A - BK) = 0.980): the gain was probably written for u = -K x; pass -K
    """
    A_, B_, K_ = _shapes(A, B, K)
    rho = spectral_radius(A_ + B_ @ K_)
    if rho < 1.0:
        return rho
    msg = f"A + BK is not Schur stable: spectral radius {rho:.3f} >= 1 (u = K x)."
    rho_neg = spectral_radius(A_ - B_ @ K_)
    if rho_neg < 1.0:
        msg += (
            f" -K would be stable (rho(A - BK) = {rho_neg:.3f}): the gain was probably "
            "written for u = -K x; pass -K"
        )
    else:
        msg += f" -K is not stable either (rho(A - BK) = {rho_neg:.3f}); design a new gain"
    raise StabilityError(msg)


def held_spectral_radii(
    A: ArrayLike, B: ArrayLike, K: ArrayLike, L_max: int
) -> NDArray[np.float64]:
    """Return ``rho(A^L + Gamma_L K)`` for ``L = 1..L_max`` (entry ``L - 1``).

    With the input ``u = K (x - x_hat) + u_hat`` held for ``L`` steps, the deviation from
    the nominal trajectory is multiplied by ``A^L + Gamma_L K`` between two
    communications, ``Gamma_L = sum_{l=1..L} A^(l-1) B`` (docs/paper.md, erratum 7).

    Examples
    --------
    >>> A = [[1, 0.5], [0, 1]]; B = [[0.125], [0.5]]
    >>> held_spectral_radii(A, B, [[-0.0807, -0.4098]], 10).round(3).tolist()
    [0.897, 0.794, 0.69, 0.585, 0.477, 0.366, 0.245, 0.26, 0.7, 1.095]
    """
    A_, B_, K_ = _shapes(A, B, K)
    if isinstance(L_max, bool) or int(L_max) != L_max or L_max < 1:
        raise StabilityError(f"L_max must be an integer >= 1, got {L_max!r}")
    n = A_.shape[0]
    out = np.empty(int(L_max))
    power = np.eye(n)
    gamma = np.zeros_like(B_)
    for L in range(1, int(L_max) + 1):
        gamma = gamma + power @ B_
        power = power @ A_
        out[L - 1] = spectral_radius(power + gamma @ K_)
    return out


def check_held_schur(A: ArrayLike, B: ArrayLike, K: ArrayLike, L_max: int) -> NDArray[np.float64]:
    """Return :func:`held_spectral_radii`; raise if any hold length is unstable.

    Raises
    ------
    StabilityError
        Naming the hold lengths ``L`` whose ``A^L + Gamma_L K`` has spectral radius >= 1.

    Examples
    --------
    >>> A = [[1, 0.5], [0, 1]]; B = [[0.125], [0.5]]
    >>> from ltlcomm.errors import StabilityError
    >>> try:
    ...     check_held_schur(A, B, [[-0.0807, -0.4098]], 12)
    ... except StabilityError as exc:
    ...     print(exc)
    A^L + Gamma_L K is not Schur stable for hold lengths L = 10, 11, 12 (spectral radii
    1.095, 1.497, 1.915); use a gain designed for holds (held_dlqr) or a smaller L_max
    """
    radii = held_spectral_radii(A, B, K, L_max)
    bad = [L for L in range(1, len(radii) + 1) if radii[L - 1] >= 1.0]
    if bad:
        ls = ", ".join(str(L) for L in bad[:10]) + (", ..." if len(bad) > 10 else "")
        rs = ", ".join(f"{radii[L - 1]:.3f}" for L in bad[:10]) + (", ..." if len(bad) > 10 else "")
        raise StabilityError(
            f"A^L + Gamma_L K is not Schur stable for hold lengths L = {ls} (spectral radii "
            f"{rs}); use a gain designed for holds (held_dlqr) or a smaller L_max"
        )
    return radii
