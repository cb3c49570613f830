"""The only module that imports pycddlib (3.x API): conversions and exact LPs.

``exact=False`` uses ``cdd`` (float64), ``exact=True`` uses ``cdd.gmp`` (Fractions).
cdd writes an H-representation row as ``[b, -A]`` for ``A x <= b`` (``0 <= b - A x``) and a
V-representation row as ``[1, p]`` for a point and ``[0, r]`` for a ray; rows in
``lin_set`` are equalities (H) or lines (V).
"""

from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction
from typing import Any

import cdd
import cdd.gmp
import numpy as np

from ltlcomm.errors import SolverError
from ltlcomm.geometry._numbers import fraction_array

__all__ = [
    "CddLPResult",
    "canonicalize_h",
    "canonicalize_v",
    "generators_to_h",
    "h_to_generators",
    "solve_lp",
]


def _mod(exact: bool) -> Any:
    return cdd.gmp if exact else cdd


def _arr(rows: Any, ncols: int, exact: bool) -> np.ndarray:
    if len(rows) == 0:
        return np.zeros((0, ncols), dtype=object if exact else float)
    if exact:
        return fraction_array(rows)
    return np.array(rows, dtype=float)


def _cells(a: np.ndarray, exact: bool) -> list[list[Any]]:
    if exact:
        return [[Fraction(v) for v in row] for row in a]
    return [[float(v) for v in row] for row in a]


def _h_matrix(A: np.ndarray, b: np.ndarray, Aeq: np.ndarray, beq: np.ndarray, exact: bool) -> Any:
    n = A.shape[1]
    rows = np.concatenate(
        [
            np.concatenate([b.reshape(-1, 1), -A], axis=1),
            np.concatenate([beq.reshape(-1, 1), -Aeq], axis=1),
        ],
        axis=0,
    )
    if rows.shape[0] == 0:  # the whole space: the trivial inequality 0 <= 1
        rows = np.zeros((1, n + 1), dtype=object if exact else float)
        rows[0, 0] = 1
    lin = set(range(A.shape[0], A.shape[0] + Aeq.shape[0]))
    return _mod(exact).matrix_from_array(
        _cells(rows, exact), lin_set=lin, rep_type=cdd.RepType.INEQUALITY
    )


def _split_h(
    mat: Any, n: int, exact: bool
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    rows = _arr(mat.array, n + 1, exact)
    lin = sorted(mat.lin_set)
    ineq = [i for i in range(rows.shape[0]) if i not in mat.lin_set]
    A = -rows[ineq, 1:] if ineq else _arr([], n, exact)
    b = rows[ineq, 0] if ineq else _arr([], n, exact)[:, 0]
    Aeq = -rows[lin, 1:] if lin else _arr([], n, exact)
    beq = rows[lin, 0] if lin else _arr([], n, exact)[:, 0]
    # drop trivial rows 0 <= c (c >= 0); keep 0 <= c < 0 (infeasible) as is
    keep = [i for i in range(A.shape[0]) if any(A[i] != 0) or b[i] < 0]
    keep_eq = [i for i in range(Aeq.shape[0]) if any(Aeq[i] != 0) or beq[i] != 0]
    return A[keep], b[keep], Aeq[keep_eq], beq[keep_eq]


def h_to_generators(
    A: np.ndarray, b: np.ndarray, Aeq: np.ndarray, beq: np.ndarray, *, exact: bool
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Points, rays and lines of ``{A x <= b, Aeq x = beq}`` (all empty if the set is)."""
    n = A.shape[1]
    poly = _mod(exact).polyhedron_from_matrix(_h_matrix(A, b, Aeq, beq, exact))
    gen = _mod(exact).copy_generators(poly)
    rows = _arr(gen.array, n + 1, exact)
    pts, rays, lines = [], [], []
    for i in range(rows.shape[0]):
        if i in gen.lin_set:
            lines.append(rows[i, 1:])
        elif rows[i, 0] != 0 and (
            exact or abs(rows[i, 0]) > 1e-10 * max(1.0, float(np.abs(rows[i, 1:]).max()))
        ):
            pts.append(rows[i, 1:] / rows[i, 0])
        else:
            rays.append(rows[i, 1:])
    points = _arr(pts, n, exact)
    if points.shape[0] == 0 and (rays or lines):
        # cdd lists a cone (homogeneous system) by its rays and lines only; the polyhedron
        # is not empty, so add one point of it: the origin when it is feasible, else an LP
        zero = np.zeros(n, dtype=object if exact else float)
        if exact:
            zero = fraction_array(zero)
        if all(v >= 0 for v in b) and all(v == 0 for v in beq):
            points = zero.reshape(1, n)
        else:
            x = _feasible_point(A, b, Aeq, beq, exact)
            if x is not None:
                points = x.reshape(1, n)
    if not exact:
        points = _dedupe(points)
    return points, _arr(rays, n, exact), _arr(lines, n, exact)


def _feasible_point(
    A: np.ndarray, b: np.ndarray, Aeq: np.ndarray, beq: np.ndarray, exact: bool
) -> np.ndarray | None:
    n = A.shape[1]
    mat = _h_matrix(A, b, Aeq, beq, exact)
    mat.obj_type = cdd.LPObjType.MAX
    mat.obj_func = [0] * (n + 1)
    lp = _mod(exact).linprog_from_matrix(mat)
    _mod(exact).linprog_solve(lp)
    if lp.status != cdd.LPStatusType.OPTIMAL:
        return None
    return _arr([list(lp.primal_solution)], n, exact)[0]


def _dedupe(points: np.ndarray) -> np.ndarray:
    """Merge float vertices closer than 1e-9 (relative): cdd's float arithmetic can return
    a degenerate vertex twice with round-off between the copies."""
    if points.shape[0] <= 1:
        return points
    tol = 1e-9 * max(1.0, float(np.abs(points).max()))
    keep: list[int] = []
    for i in range(points.shape[0]):
        if not keep or np.min(np.abs(points[keep] - points[i]).max(axis=1)) > tol:
            keep.append(i)
    return points[keep]


def generators_to_h(
    points: np.ndarray,
    rays: np.ndarray | None = None,
    lines: np.ndarray | None = None,
    *,
    exact: bool,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """``(A, b, Aeq, beq)`` of ``conv(points) + cone(rays) + span(lines)`` (irredundant)."""
    n = points.shape[1]
    zero = np.zeros((0, n), dtype=object if exact else float)
    rays = zero if rays is None else rays
    lines = zero if lines is None else lines
    one = Fraction(1) if exact else 1.0
    nil = Fraction(0) if exact else 0.0
    rows = [[one, *p] for p in points] + [[nil, *r] for r in rays] + [[nil, *r] for r in lines]
    lin = set(range(len(points) + len(rays), len(rows)))
    mat = _mod(exact).matrix_from_array(
        _cells(np.array(rows, dtype=object), exact), lin_set=lin, rep_type=cdd.RepType.GENERATOR
    )
    ineq = _mod(exact).copy_inequalities(_mod(exact).polyhedron_from_matrix(mat))
    _mod(exact).matrix_canonicalize(ineq)
    return _split_h(ineq, n, exact)


def canonicalize_h(
    A: np.ndarray, b: np.ndarray, Aeq: np.ndarray, beq: np.ndarray, *, exact: bool
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Remove redundant rows and detect implicit equalities (cdd's canonical form)."""
    n = A.shape[1]
    mat = _h_matrix(A, b, Aeq, beq, exact)
    _mod(exact).matrix_canonicalize(mat)
    return _split_h(mat, n, exact)


def canonicalize_v(points: np.ndarray, *, exact: bool) -> np.ndarray:
    """The points of ``points`` that are vertices of their convex hull (duplicates removed)."""
    n = points.shape[1]
    if points.shape[0] <= 1:
        return points.copy()
    one = Fraction(1) if exact else 1.0
    rows = [[one, *p] for p in points]
    mat = _mod(exact).matrix_from_array(
        _cells(np.array(rows, dtype=object), exact), rep_type=cdd.RepType.GENERATOR
    )
    _mod(exact).matrix_canonicalize(mat)
    out = _arr(mat.array, n + 1, exact)
    return out[:, 1:] / out[:, :1]


@dataclass(frozen=True)
class CddLPResult:
    """Outcome of an exact LP: ``status`` is "optimal", "infeasible" or "unbounded"."""

    status: str
    value: Fraction | None
    x: np.ndarray | None


def solve_lp(
    c: np.ndarray,
    A: np.ndarray,
    b: np.ndarray,
    Aeq: np.ndarray,
    beq: np.ndarray,
    *,
    maximize: bool,
) -> CddLPResult:
    """Exact LP ``max/min c x  s.t.  A x <= b, Aeq x = beq`` with ``cdd.gmp`` (Fractions)."""
    n = c.shape[0]
    mat = _h_matrix(A, b, Aeq, beq, True)
    mat.obj_type = cdd.LPObjType.MAX if maximize else cdd.LPObjType.MIN
    mat.obj_func = [Fraction(0), *(Fraction(v) for v in c)]
    lp = cdd.gmp.linprog_from_matrix(mat)
    cdd.gmp.linprog_solve(lp)
    status = lp.status
    if status == cdd.LPStatusType.OPTIMAL:
        x = fraction_array(list(lp.primal_solution)) if n else np.zeros(0, dtype=object)
        return CddLPResult("optimal", Fraction(lp.obj_value), x)
    if status in (cdd.LPStatusType.INCONSISTENT, cdd.LPStatusType.STRUC_INCONSISTENT):
        return CddLPResult("infeasible", None, None)
    if status in (
        cdd.LPStatusType.DUAL_INCONSISTENT,
        cdd.LPStatusType.STRUC_DUAL_INCONSISTENT,
        cdd.LPStatusType.UNBOUNDED,
    ):
        # cdd may report dual inconsistency for a problem that is also primal infeasible:
        # decide feasibility with a zero objective before calling it unbounded
        if c.shape[0] and any(v != 0 for v in c):
            check = solve_lp(fraction_array(np.zeros(n)), A, b, Aeq, beq, maximize=maximize)
            if check.status == "infeasible":
                return check
        return CddLPResult("unbounded", None, None)
    raise SolverError(f"cdd.gmp LP ended with status {status!r}")  # pragma: no cover
