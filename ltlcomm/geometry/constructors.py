"""Constructors of common polytopes: boxes, simplices, the unit ball of the max-norm."""

from __future__ import annotations

import numpy as np

from ltlcomm.errors import DimensionError, EmptySetError, GeometryError
from ltlcomm.geometry._numbers import NumberArray, as_vector, fraction_array
from ltlcomm.geometry.hpolytope import HPolytope

__all__ = ["box", "simplex", "unit_ball_inf"]


def box(lo: NumberArray, hi: NumberArray, *, exact: bool = False) -> HPolytope:
    """The axis-aligned box ``{x : lo <= x <= hi}``.

    Rows are ``x_j <= hi_j`` for every j, then ``-x_j <= -lo_j``.

    Raises
    ------
    DimensionError
        If ``lo`` and ``hi`` differ in length.
    EmptySetError
        If ``lo_j > hi_j`` for some j.

    Examples
    --------
    >>> B = box([0, 0], [2, 1])
    >>> B.contains([2, 1]), B.support([1, 1])
    (True, 3.0)
    >>> box(["0", "0"], ["1/3", 1], exact=True).support([1, 0])
    Fraction(1, 3)
    """
    lov = as_vector(lo, "lo", exact=exact)
    hiv = as_vector(hi, "hi", exact=exact)
    if lov.shape != hiv.shape:
        raise DimensionError(
            f"lo and hi must have the same length, got {lov.shape} and {hiv.shape}"
        )
    n = lov.shape[0]
    if n == 0:
        raise DimensionError("box needs at least one coordinate")
    bad = [j for j in range(n) if lov[j] > hiv[j]]
    if bad:
        j = bad[0]
        raise EmptySetError(f"box: lo[{j}] = {lov[j]} > hi[{j}] = {hiv[j]}; the box would be empty")
    eye = np.eye(n, dtype=int)
    A = np.concatenate([eye, -eye])
    if exact:
        A = fraction_array(A)
    return HPolytope(A, np.concatenate([hiv, -lov]), exact=exact)


def unit_ball_inf(n: int, radius: NumberArray = 1, *, exact: bool = False) -> HPolytope:
    """The ball ``{x : ||x||_inf <= radius}`` in ``R^n``.

    Examples
    --------
    >>> unit_ball_inf(3).volume()
    8.0
    """
    if isinstance(n, bool) or not isinstance(n, int | np.integer) or n < 1:
        raise DimensionError(f"unit_ball_inf: n must be a positive integer, got {n!r}")
    r = as_vector([radius], "radius", exact=exact)[0]
    if r < 0:
        raise GeometryError(f"unit_ball_inf: radius must be >= 0, got {radius!r}")
    return box([-r] * n, [r] * n, exact=exact)


def simplex(n: int, scale: NumberArray = 1, *, exact: bool = False) -> HPolytope:
    """The simplex ``{x >= 0 : sum(x) <= scale}`` in ``R^n`` (vertices 0 and scale·e_i).

    Examples
    --------
    >>> simplex(2, exact=True).volume()
    Fraction(1, 2)
    """
    if isinstance(n, bool) or not isinstance(n, int | np.integer) or n < 1:
        raise DimensionError(f"simplex: n must be a positive integer, got {n!r}")
    s = as_vector([scale], "scale", exact=exact)[0]
    if s < 0:
        raise EmptySetError(f"simplex: scale must be >= 0, got {scale!r}")
    A = np.concatenate([-np.eye(n, dtype=int), np.ones((1, n), dtype=int)])
    b = [0] * n + [s]
    return HPolytope(fraction_array(A) if exact else A, b, exact=exact)
