"""Fixtures and oracles shared by the geometry tests (scipy.spatial, brute force)."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial import ConvexHull, HalfspaceIntersection


def _hull_vertices(points: np.ndarray) -> np.ndarray:
    """Oracle: vertices of conv(points) by Qhull (full-dimensional input)."""
    pts = np.asarray(points, dtype=float)
    hull = ConvexHull(pts)
    # Qhull may list points in the middle of an edge as vertices (collinear input): keep
    # the candidates whose active facet normals have full rank, the definition of a vertex
    eq = hull.equations
    n = pts.shape[1]
    out = []
    for i in hull.vertices:
        active = np.abs(pts[i] @ eq[:, :-1].T + eq[:, -1]) <= 1e-9
        if np.linalg.matrix_rank(eq[active, :-1], tol=1e-7) == n:
            out.append(pts[i])
    return np.array(out)


def _halfspace_vertices(A: np.ndarray, b: np.ndarray, interior: np.ndarray) -> np.ndarray:
    """Oracle: vertices of {A x <= b} by Qhull's halfspace intersection."""
    hs = np.concatenate([np.asarray(A, float), -np.asarray(b, float)[:, None]], axis=1)
    pts = HalfspaceIntersection(hs, np.asarray(interior, float)).intersections
    return _dedupe(pts)


def _dedupe(points: np.ndarray, tol: float = 1e-7) -> np.ndarray:
    out: list[np.ndarray] = []
    for p in np.asarray(points, dtype=float):
        if not any(np.max(np.abs(p - q)) <= tol for q in out):
            out.append(p)
    return np.array(out)


def _same_points(P: np.ndarray, Q: np.ndarray, tol: float = 1e-6) -> bool:
    P = np.asarray(P, dtype=float)
    Q = np.asarray(Q, dtype=float)
    if P.shape != Q.shape:
        return False
    return all(np.min(np.max(np.abs(Q - p), axis=1)) <= tol for p in P) and all(
        np.min(np.max(np.abs(P - q), axis=1)) <= tol for q in Q
    )


def _in_hull(points: np.ndarray, x: np.ndarray, tol: float = 1e-9) -> np.ndarray:
    """Oracle: membership of each row of x in conv(points) by the hull's facet equations."""
    eq = ConvexHull(np.asarray(points, dtype=float)).equations
    return np.all(np.asarray(x, float) @ eq[:, :-1].T + eq[:, -1] <= tol, axis=1)


class Oracles:
    hull_vertices = staticmethod(_hull_vertices)
    halfspace_vertices = staticmethod(_halfspace_vertices)
    dedupe = staticmethod(_dedupe)
    same_points = staticmethod(_same_points)
    in_hull = staticmethod(_in_hull)


@pytest.fixture(scope="session")
def oracle() -> type[Oracles]:
    """Independent geometric oracles (Qhull through scipy.spatial)."""
    return Oracles
