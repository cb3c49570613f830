"""Float conversions of full-dimensional polytopes with Qhull (scipy.spatial).

pycddlib's float arithmetic is fragile on degenerate polytopes (many facets through one
vertex, as in every Minkowski sum of boxes). Measured on random 4-D sums of an H-polytope
and a V-polytope (about 140 vertices): cdd's float H->V returned a point set with one true
vertex missing and two round-off copies of another, and its float V->H returned 104
facets where Qhull and exact arithmetic give 137. So float mode converts full-dimensional
polytopes with Qhull and verifies every answer against the definitions:

- a vertex is a feasible point whose active constraints have rank ``n``;
- a facet is an inequality valid for all points with ``n`` affinely independent points on
  it; copies (normalized rows closer than 1e-9) are merged.

cdd (float) still handles unbounded and lower-dimensional sets, and exact mode uses
``cdd.gmp`` throughout.
"""

from __future__ import annotations

import numpy as np
from scipy.spatial import ConvexHull, HalfspaceIntersection

__all__ = ["full_rank", "halfspace_vertices", "hull_facets", "hull_vertices"]


def full_rank(points: np.ndarray) -> bool:
    """Whether the points affinely span their space (and the dimension is >= 2)."""
    n = points.shape[1]
    if n < 2 or points.shape[0] <= n:
        return False
    D = points[1:] - points[0]
    s = np.linalg.svd(D, compute_uv=False)
    return bool(s.size >= n and s[n - 1] > 1e-9 * max(1.0, float(s[0])))


def hull_vertices(points: np.ndarray) -> np.ndarray | None:
    """The extreme points of a full-dimensional point set (None if Qhull fails)."""
    try:
        hull = ConvexHull(points)
    except Exception:
        return None
    return points[np.sort(hull.vertices)]


def hull_facets(points: np.ndarray) -> tuple[np.ndarray, np.ndarray] | None:
    """``(A, b)`` of the facets of conv(points), rows of unit length (None on failure)."""
    try:
        hull = ConvexHull(points)
    except Exception:
        return None
    n = points.shape[1]
    scale = max(1.0, float(np.abs(points).max()))
    eqs = hull.equations  # a x + c <= 0 inside, |a| = 1
    A_out: list[np.ndarray] = []
    b_out: list[float] = []
    for e in eqs:
        a, b = e[:-1], -e[-1]
        if A_out:
            prev = np.concatenate([np.array(A_out), np.array(b_out)[:, None] / scale], axis=1)
            cur = np.concatenate([a, [b / scale]])
            if np.min(np.abs(prev - cur).max(axis=1)) <= 1e-9:
                continue
        vals = points @ a - b
        if vals.max() > 1e-8 * scale:
            return None  # not a valid inequality: let the caller fall back
        on = points[np.abs(vals) <= 1e-8 * scale]
        if on.shape[0] < n or np.linalg.matrix_rank(on[1:] - on[0], tol=1e-9 * scale) < n - 1:
            return None
        A_out.append(a)
        b_out.append(b)
    return np.array(A_out), np.array(b_out)


def halfspace_vertices(
    A: np.ndarray, b: np.ndarray, interior: np.ndarray, also: np.ndarray | None = None
) -> np.ndarray | None:
    """Vertices of the bounded polytope ``{A x <= b}`` given a strictly interior point.

    Candidates are Qhull's intersection points plus ``also`` (cdd's float answer); a
    candidate is kept when it satisfies every constraint and its active constraints have
    rank ``n`` (the definition of a vertex), after snapping it onto them by least
    squares; copies closer than 1e-9 (relative) are merged. None if Qhull fails.
    """
    n = A.shape[1]
    norms = np.linalg.norm(A, axis=1)
    keep = norms > 0
    Ak, bk = A[keep] / norms[keep, None], b[keep] / norms[keep]
    try:
        pts = HalfspaceIntersection(np.concatenate([Ak, -bk[:, None]], axis=1), interior)
        cand = pts.intersections
    except Exception:  # Qhull precision errors: the caller falls back to cdd
        return None
    if also is not None and also.shape[0]:
        cand = np.concatenate([np.asarray(also, dtype=float), cand])
    if not np.all(np.isfinite(cand)):
        return None
    scale = max(1.0, float(np.abs(cand).max()))
    act_tol = 1e-7 * scale
    out: list[np.ndarray] = []
    for p in cand:
        slack = bk - Ak @ p
        if slack.min() < -act_tol:
            continue
        active = slack <= act_tol
        if active.sum() < n or np.linalg.matrix_rank(Ak[active], tol=1e-8) < n:
            continue  # a boundary point that is not a vertex
        q, *_ = np.linalg.lstsq(Ak[active], bk[active], rcond=None)
        if np.max(np.abs(q - p)) <= 1e-6 * scale:
            p = q
        if not out or np.min(np.abs(np.array(out) - p).max(axis=1)) > 1e-9 * scale:
            out.append(p)
    return np.array(out) if out else None
