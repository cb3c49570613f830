"""Random sets for tests and benchmarks (every function takes a numpy Generator).

Examples
--------
>>> import numpy as np
>>> P = random_hpolytope(np.random.default_rng(0), 3)
>>> P.dim, P.is_bounded(), P.is_empty()
(3, True, False)
"""

from __future__ import annotations

import numpy as np

from ltlcomm.geometry.hpolytope import HPolytope
from ltlcomm.geometry.vpolytope import VPolytope
from ltlcomm.geometry.zonotope import Zonotope

__all__ = ["random_hpolytope", "random_vpolytope", "random_zonotope"]


def _grid(rng: np.random.Generator, shape: tuple[int, ...], scale: float, grid: int) -> np.ndarray:
    # values on a coarse dyadic grid: exact in floats and in Fractions, with ties likely
    return np.round(rng.uniform(-scale, scale, size=shape) * grid) / grid


def random_vpolytope(
    rng: np.random.Generator,
    dim: int,
    npoints: int | None = None,
    *,
    scale: float = 2.0,
    exact: bool = False,
    grid: int = 8,
) -> VPolytope:
    """The hull of ``npoints`` (default ``dim + 3``) random points on a ``1/grid`` grid."""
    k = dim + 3 if npoints is None else npoints
    pts = _grid(rng, (k, dim), scale, grid)
    return VPolytope(pts, exact=exact)


def random_hpolytope(
    rng: np.random.Generator,
    dim: int,
    nfacets: int | None = None,
    *,
    scale: float = 2.0,
    exact: bool = False,
    grid: int = 8,
) -> HPolytope:
    """A bounded, full-dimensional polytope ``{A x <= b}`` around a random centre.

    The rows are random normals plus the ``2 dim`` coordinate bounds (so the result is
    bounded); offsets are positive at the centre, so the centre is interior.
    """
    m = dim + 3 if nfacets is None else nfacets
    normals = _grid(rng, (m, dim), 1.0, grid)
    normals = normals[np.any(normals != 0, axis=1)]
    center = _grid(rng, (dim,), scale / 2, grid)
    eye = np.eye(dim)
    A = np.concatenate([normals, eye, -eye])
    offsets = np.round(rng.uniform(0.25, 1.0, size=A.shape[0]) * grid) / grid
    offsets[-2 * dim :] = scale
    b = A @ center + offsets
    return HPolytope(A, b, exact=exact)


def random_zonotope(
    rng: np.random.Generator,
    dim: int,
    ngenerators: int | None = None,
    *,
    scale: float = 1.0,
    exact: bool = False,
    grid: int = 8,
) -> Zonotope:
    """A zonotope with ``ngenerators`` (default ``dim + 1``) random generators."""
    g = dim + 1 if ngenerators is None else ngenerators
    return Zonotope(
        _grid(rng, (dim,), scale, grid), _grid(rng, (dim, g), scale / 2, grid), exact=exact
    )
