"""Drawing sets: the 2-D projection of any LazySet as a filled polygon."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

from ltlcomm.errors import DimensionError
from ltlcomm.geometry._numbers import NumberArray, to_float

if TYPE_CHECKING:  # pragma: no cover
    from matplotlib.axes import Axes

    from ltlcomm.geometry.lazyset import LazySet

__all__ = ["hull_2d", "plot_set", "polygon_2d"]


def hull_2d(points: NumberArray) -> np.ndarray:
    """Vertices of the convex hull of 2-D points, counter-clockwise (Andrew's monotone
    chain; a segment or a single point for degenerate input).

    Examples
    --------
    >>> hull_2d([[0, 0], [1, 0], [1, 1], [0, 1], [0.5, 0.5]]).tolist()
    [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]]
    """
    pts = np.unique(np.asarray(points, dtype=float).reshape(-1, 2), axis=0)
    if pts.shape[0] <= 2:
        return pts

    def cross(o: np.ndarray, a: np.ndarray, b: np.ndarray) -> float:
        return float((a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]))

    lower: list[np.ndarray] = []
    for p in pts:
        while len(lower) >= 2 and cross(lower[-2], lower[-1], p) <= 1e-12:
            lower.pop()
        lower.append(p)
    upper: list[np.ndarray] = []
    for p in pts[::-1]:
        while len(upper) >= 2 and cross(upper[-2], upper[-1], p) <= 1e-12:
            upper.pop()
        upper.append(p)
    return np.array(lower[:-1] + upper[:-1])


def _zonotope_polygon(c: np.ndarray, G: np.ndarray) -> np.ndarray:
    """Vertices of a 2-D zonotope, O(g log g): sort generators by angle and walk."""
    G = G[:, np.linalg.norm(G, axis=0) > 0]
    if G.shape[1] == 0:
        return c.reshape(1, 2)
    G = np.where((G[1] < 0) | ((G[1] == 0) & (G[0] < 0)), -G, G)  # upper half-plane
    order = np.argsort(np.arctan2(G[1], G[0]))
    G = G[:, order]
    start = c - G.sum(axis=1)
    steps = np.concatenate([G, -G], axis=1).T * 2
    pts = start + np.cumsum(np.vstack([np.zeros(2), steps]), axis=0)
    return hull_2d(pts)


def polygon_2d(S: LazySet, dims: tuple[int, int] = (0, 1)) -> np.ndarray:
    """The vertices (counter-clockwise) of the projection of ``S`` onto ``dims``.

    A ReachSet is projected part by part (the zonotope part in closed form), so large
    sets in high dimension stay cheap to draw.
    """
    from ltlcomm.geometry.reachset import ReachSet

    n = S.dim
    i, j = (int(dims[0]), int(dims[1]))
    if not (0 <= i < n and 0 <= j < n) or i == j:
        raise DimensionError(f"dims={dims} must be two distinct indices in 0..{n - 1}")
    E = np.zeros((2, n))
    E[0, i] = 1.0
    E[1, j] = 1.0
    R = ReachSet.from_set(S, exact=False) if not isinstance(S, ReachSet) else S
    if not isinstance(S, ReachSet) and R.terms and not R.generators.shape[1]:
        # a plain polytope: project its vertices
        return hull_2d(to_float(S.vertices())[:, [i, j]])
    c = E @ to_float(R.center)
    poly = _zonotope_polygon(c, E @ to_float(R.generators))
    for M, P in R.terms:
        V = to_float(P.vertices()) @ (E @ to_float(M)).T
        poly = hull_2d((poly[:, None, :] + V[None, :, :]).reshape(-1, 2))
    return poly


def plot_set(
    S: LazySet, ax: Axes | None = None, dims: tuple[int, int] = (0, 1), **style: Any
) -> Axes:
    """Fill the 2-D projection of ``S`` onto ``dims``; returns the Axes.

    ``style`` goes to :meth:`matplotlib.axes.Axes.fill` (defaults: ``alpha=0.4``);
    degenerate projections (segments, points) are drawn as lines or markers.
    """
    import matplotlib.pyplot as plt

    if ax is None:
        _, ax = plt.subplots()
    poly = polygon_2d(S, dims)
    style = {"alpha": 0.4, **style}
    if poly.shape[0] >= 3:
        ax.fill(poly[:, 0], poly[:, 1], **style)
    else:
        line_style = {k: v for k, v in style.items() if k in {"color", "alpha", "label"}}
        ax.plot(poly[:, 0], poly[:, 1], marker="o", **line_style)
    return ax
