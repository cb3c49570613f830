"""H <-> V conversions: ``cdd.gmp`` in exact mode; in float mode Qhull for
full-dimensional polytopes (verified, see :mod:`ltlcomm.geometry._qhull`) and cdd (float)
for the rest (unbounded or lower-dimensional sets, or when Qhull fails)."""

from __future__ import annotations

import numpy as np

from ltlcomm.geometry import _cdd, _qhull

__all__ = ["canonicalize_v", "generators_to_h", "h_to_generators"]


def h_to_generators(
    A: np.ndarray,
    b: np.ndarray,
    Aeq: np.ndarray,
    beq: np.ndarray,
    *,
    exact: bool,
    interior: np.ndarray | None = None,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Points, rays, lines of ``{A x <= b, Aeq x = beq}``; ``interior`` (a strictly interior
    point, float mode) enables the verified Qhull path for bounded sets."""
    pts, rays, lines = _cdd.h_to_generators(A, b, Aeq, beq, exact=exact)
    if (
        not exact
        and interior is not None
        and pts.shape[0] > A.shape[1] + 1
        and rays.shape[0] == 0
        and lines.shape[0] == 0
        and Aeq.shape[0] == 0
    ):
        better = _qhull.halfspace_vertices(A, b, interior, also=pts)
        if better is not None:
            pts = better
    return pts, rays, lines


def generators_to_h(
    points: np.ndarray,
    rays: np.ndarray | None = None,
    lines: np.ndarray | None = None,
    *,
    exact: bool,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """``(A, b, Aeq, beq)`` of ``conv(points) + cone(rays) + span(lines)``."""
    n = points.shape[1]
    bounded = (rays is None or rays.shape[0] == 0) and (lines is None or lines.shape[0] == 0)
    if not exact and bounded and _qhull.full_rank(points):
        facets = _qhull.hull_facets(points)
        if facets is not None:
            A, b = facets
            return A, b, np.zeros((0, n)), np.zeros(0)
    return _cdd.generators_to_h(points, rays, lines, exact=exact)


def canonicalize_v(points: np.ndarray, *, exact: bool) -> np.ndarray:
    """The points that are vertices of their convex hull."""
    if not exact and _qhull.full_rank(points):
        v = _qhull.hull_vertices(points)
        if v is not None:
            return v
    return _cdd.canonicalize_v(points, exact=exact)


def canonicalize_h(
    A: np.ndarray,
    b: np.ndarray,
    Aeq: np.ndarray,
    beq: np.ndarray,
    *,
    exact: bool,
    vertices: np.ndarray | None = None,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Irredundant rows and implicit equalities. Float mode with the vertices of a bounded
    full-dimensional polytope given: the facets of their hull (Qhull, verified)."""
    if not exact and vertices is not None and _qhull.full_rank(vertices):
        facets = _qhull.hull_facets(vertices)
        if facets is not None:
            n = A.shape[1]
            return facets[0], facets[1], np.zeros((0, n)), np.zeros(0)
    return _cdd.canonicalize_h(A, b, Aeq, beq, exact=exact)
