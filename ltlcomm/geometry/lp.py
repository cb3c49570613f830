"""Linear programs: scipy's HiGHS in float mode, ``cdd.gmp`` (exact Fractions) in exact mode.

One entry point, :func:`solve_lp`, for ``max`` or ``min`` of ``c x`` subject to
``A_ub x <= b_ub``, ``A_eq x = b_eq`` and ``lower <= x <= upper``. Variables are free unless
bounds are given (unlike ``scipy.optimize.linprog``, whose default is ``x >= 0``).

Examples
--------
>>> r = solve_lp([1, 1], [[1, 0], [0, 1]], [1, 2], maximize=True, lower=[0, 0])
>>> r.status, round(r.value, 9)
('optimal', 3.0)
>>> solve_lp([1, 1], [[1, 0], [0, 1]], [1, 2], maximize=True, exact=True).value
Fraction(3, 1)
"""

from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction

import numpy as np
from scipy.optimize import linprog

from ltlcomm.errors import SolverError
from ltlcomm.geometry import _cdd
from ltlcomm.geometry._numbers import NumberArray, as_matrix, as_vector, fraction_array

__all__ = ["LPResult", "solve_lp"]


@dataclass(frozen=True)
class LPResult:
    """Outcome of :func:`solve_lp`: ``status`` is ``"optimal"``, ``"infeasible"`` or
    ``"unbounded"``; ``value`` the optimal objective value and ``x`` an optimal point
    (Fractions in exact mode), both None unless optimal."""

    status: str
    value: float | Fraction | None
    x: np.ndarray | None


def solve_lp(
    c: NumberArray,
    A_ub: NumberArray | None = None,
    b_ub: NumberArray | None = None,
    A_eq: NumberArray | None = None,
    b_eq: NumberArray | None = None,
    *,
    lower: NumberArray | None = None,
    upper: NumberArray | None = None,
    maximize: bool = False,
    exact: bool = False,
    presolve: bool = True,
) -> LPResult:
    """Solve a linear program; see the module docstring for the form.

    Parameters
    ----------
    c : array_like
        Shape ``(n,)``.
        Objective coefficients.
    A_ub, b_ub : array_like, optional
        Inequalities ``A_ub x <= b_ub``.
    A_eq, b_eq : array_like, optional
        Equalities ``A_eq x = b_eq``.
    lower, upper : array_like, optional
        Shape ``(n,)``.
        Bounds; use ``-inf`` / ``inf`` (or None for the whole argument) for a free side.
    maximize : bool
        Maximize instead of minimize.
    exact : bool
        Solve in exact rational arithmetic with ``cdd.gmp`` (bounds must be finite or
        infinite floats; finite numbers are converted exactly).
    presolve : bool
        Let HiGHS presolve (float mode). Off saves about 40% on the wide, box-bounded
        LPs of ``disjoint_from`` (measured: 24 vs 41 ms at 421 columns, 40 rows).

    Returns
    -------
    LPResult

    Raises
    ------
    DimensionError
        If the shapes do not fit together.
    RuntimeError
        If HiGHS stops for another reason (iteration limit, numerical trouble).
    """
    cv = as_vector(c, "c", exact=exact)
    n = cv.shape[0]
    A = as_matrix([] if A_ub is None else A_ub, "A_ub", exact=exact, cols=n)
    b = as_vector([] if b_ub is None else b_ub, "b_ub", exact=exact, size=A.shape[0])
    E = as_matrix([] if A_eq is None else A_eq, "A_eq", exact=exact, cols=n)
    f = as_vector([] if b_eq is None else b_eq, "b_eq", exact=exact, size=E.shape[0])
    lo = np.full(n, -np.inf) if lower is None else np.asarray(lower, dtype=float).reshape(-1)
    hi = np.full(n, np.inf) if upper is None else np.asarray(upper, dtype=float).reshape(-1)
    if lo.shape != (n,) or hi.shape != (n,):
        from ltlcomm.errors import DimensionError

        raise DimensionError(
            f"lower/upper must have length {n}, got shapes {lo.shape} and {hi.shape}"
        )
    if exact:
        return _solve_exact(cv, A, b, E, f, lower, upper, lo, hi, n, maximize)
    return _solve_float(cv, A, b, E, f, lo, hi, maximize, presolve)


def _solve_float(c, A, b, E, f, lo, hi, maximize: bool, presolve: bool = True) -> LPResult:
    res = linprog(
        -c if maximize else c,
        A_ub=A if A.shape[0] else None,
        b_ub=b if A.shape[0] else None,
        A_eq=E if E.shape[0] else None,
        b_eq=f if E.shape[0] else None,
        bounds=np.column_stack([lo, hi]) if c.shape[0] else None,
        method="highs",
        options={"presolve": presolve},
    )
    if res.status == 0:
        value = float(-res.fun if maximize else res.fun)
        return LPResult("optimal", value, np.asarray(res.x, dtype=float))
    if res.status == 2:
        return LPResult("infeasible", None, None)
    if res.status == 3:
        return LPResult("unbounded", None, None)
    raise SolverError(f"HiGHS stopped with status {res.status}: {res.message}")


def _solve_exact(c, A, b, E, f, lower, upper, lo, hi, n, maximize: bool) -> LPResult:
    rows = [A]
    rhs = [b]
    eye = np.eye(n)
    if upper is not None:
        raw = np.asarray(upper, dtype=object).reshape(-1)
        idx = [i for i in range(n) if np.isfinite(hi[i])]
        if idx:
            rows.append(fraction_array(eye[idx]))
            rhs.append(fraction_array(raw[idx]))
    if lower is not None:
        raw = np.asarray(lower, dtype=object).reshape(-1)
        idx = [i for i in range(n) if np.isfinite(lo[i])]
        if idx:
            rows.append(fraction_array(-eye[idx]))
            rhs.append(-fraction_array(raw[idx]))
    res = _cdd.solve_lp(
        c, np.concatenate(rows, axis=0), np.concatenate(rhs), E, f, maximize=maximize
    )
    return LPResult(res.status, res.value, res.x)
