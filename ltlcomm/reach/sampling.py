"""Sample, the first step of Algorithm 1's loop: seeded draws of ``x_samp``.

The paper draws ``x_samp`` uniformly from the free space ``X_ij``; :class:`Sampler` does
that by rejection from the bounding box of the workspace bounds. With ``goal_bias > 0``
a share of the samples is drawn in the target set instead, either by rejection from the
target's bounding box (``goal_sampling="box"``, the original heuristic) or directly
(``goal_sampling="direct"``) with one of the samplers below, which stay efficient in
high dimension where a simplex fills a vanishing part of its bounding box (5e-6 at
``n = 10``):

:func:`sample_simplex`
    uniform in a simplex (Dirichlet(1, ..., 1) weights over its vertices);
:func:`sample_box`
    uniform in an axis-aligned box;
:class:`HitAndRun`
    a hit-and-run random walk in an H-polytope (uniform as its stationary law).

:func:`target_sampler` picks the right one for a set given by half-spaces.

Every draw comes from the seeded :class:`numpy.random.Generator` passed in, so a seed
fixes the samples.

Examples
--------
>>> import numpy as np
>>> rng = np.random.default_rng(0)
>>> x = sample_simplex(np.array([[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]]), rng)
>>> bool(x.min() >= 0 and x.sum() <= 1)
True
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ltlcomm.errors import GeometryError, UnboundedSetError
from ltlcomm.reach.feasibility import bounding_box_by_lp
from ltlcomm.reach.params import RRTParams
from ltlcomm.reach.uset import Halfspaces, _box_of

__all__ = ["HitAndRun", "Sampler", "sample_box", "sample_simplex", "target_sampler"]

FloatArray = NDArray[np.float64]
Draw = Callable[[], FloatArray]


def sample_simplex(vertices: ArrayLike, rng: np.random.Generator) -> FloatArray:
    """One point uniformly distributed in the simplex with the given vertices (rows).

    The weights are Dirichlet(1, ..., 1), the uniform law on the standard simplex, so
    ``weights @ vertices`` is uniform on the simplex (an affine image).

    Examples
    --------
    >>> rng = np.random.default_rng(1)
    >>> V = np.array([[0.0, 0.0], [3.0, 0.0], [0.0, 3.0]])
    >>> m = np.mean([sample_simplex(V, rng) for _ in range(4000)], axis=0)
    >>> bool(np.allclose(m, [1.0, 1.0], atol=0.05))          # the centroid
    True
    """
    V = np.asarray(vertices, dtype=float)
    w = rng.dirichlet(np.ones(V.shape[0]))
    return np.asarray(w @ V, dtype=float)


def sample_box(lo: ArrayLike, hi: ArrayLike, rng: np.random.Generator) -> FloatArray:
    """One point uniformly distributed in the box ``[lo, hi]``.

    Examples
    --------
    >>> x = sample_box([0.0, 5.0], [1.0, 6.0], np.random.default_rng(0))
    >>> bool(0 <= x[0] <= 1 and 5 <= x[1] <= 6)
    True
    """
    return np.asarray(rng.uniform(np.asarray(lo, float), np.asarray(hi, float)), dtype=float)


def simplex_vertices(H: Halfspaces) -> FloatArray | None:
    """The ``n + 1`` vertices of ``{A x <= b}`` if it is a full-dimensional simplex.

    Vertex ``k`` solves the ``n`` facet equations other than ``k``; the set is a simplex
    when it has ``n + 1`` rows, every such system is regular and each vertex satisfies
    the remaining inequality strictly.
    """
    A, b = H.A, H.b
    n = A.shape[1]
    if A.shape[0] != n + 1:
        return None
    V = np.empty((n + 1, n))
    for k in range(n + 1):
        rows = np.delete(np.arange(n + 1), k)
        M = A[rows]
        if np.linalg.matrix_rank(M) < n:
            return None
        V[k] = np.linalg.solve(M, b[rows])
        if not A[k] @ V[k] < b[k]:
            return None
    return V


def chebyshev_center(A: FloatArray, b: FloatArray) -> tuple[FloatArray, float]:
    """The centre and radius of the largest ball in ``{A x <= b}`` (rows of unit length).

    Raises
    ------
    UnboundedSetError
        The set is unbounded (no largest ball) or empty.
    """
    from scipy.optimize import linprog

    n = A.shape[1]
    c = np.zeros(n + 1)
    c[-1] = -1.0
    norms = np.linalg.norm(A, axis=1)
    res = linprog(
        c,
        A_ub=np.hstack([A, norms[:, None]]),
        b_ub=b,
        bounds=[(None, None)] * n + [(0, None)],
        method="highs",
    )
    if res.status != 0 or res.x[-1] <= 0:
        raise UnboundedSetError(
            "hit-and-run needs a bounded polytope with an interior point; the target set "
            f"(with the bounds) has none (LP status {res.status})"
        )
    return np.asarray(res.x[:n], dtype=float), float(res.x[-1])


class HitAndRun:
    """A hit-and-run random walk in ``{A x <= b}``, uniform as its stationary law.

    Each step draws a uniformly random direction ``d``, the chord of the polytope through
    the current point along ``d``, and a uniform point on that chord. :meth:`draw` makes
    ``steps`` such moves (default: the dimension) and returns the new point; the walk
    continues from there on the next call. It starts at the Chebyshev centre.

    Parameters
    ----------
    A, b : array_like
        The half-spaces; the polytope must be bounded with an interior.
    rng : numpy.random.Generator
        The source of randomness.
    steps : int, optional
        Moves per draw.

    Examples
    --------
    >>> A = np.vstack([np.eye(2), -np.eye(2)]); b = np.array([1.0, 1.0, 1.0, 1.0])
    >>> walk = HitAndRun(A, b, np.random.default_rng(0))
    >>> pts = np.array([walk.draw() for _ in range(2000)])
    >>> bool(np.all(pts @ A.T <= b + 1e-12)), bool(np.allclose(pts.mean(axis=0), 0, atol=0.06))
    (True, True)
    """

    def __init__(
        self, A: ArrayLike, b: ArrayLike, rng: np.random.Generator, *, steps: int | None = None
    ) -> None:
        self.A = np.asarray(A, dtype=float)
        self.b = np.asarray(b, dtype=float).reshape(-1)
        self.rng = rng
        n = self.A.shape[1]
        self.steps = n if steps is None else int(steps)
        self.x, _ = chebyshev_center(self.A, self.b)

    def draw(self) -> FloatArray:
        x = self.x
        for _ in range(self.steps):
            d = self.rng.standard_normal(x.size)
            d /= np.linalg.norm(d)
            Ad = self.A @ d
            slack = np.maximum(self.b - self.A @ x, 0.0)  # x is inside: t_lo <= 0 <= t_hi
            with np.errstate(divide="ignore", invalid="ignore"):
                t = slack / Ad
            t_hi = float(np.min(t[Ad > 1e-15], initial=np.inf))
            t_lo = float(np.max(t[Ad < -1e-15], initial=-np.inf))
            if not (np.isfinite(t_hi) and np.isfinite(t_lo)):  # pragma: no cover - bounded
                raise UnboundedSetError("hit-and-run left a bounded polytope (rounding)")
            x = x + self.rng.uniform(t_lo, t_hi) * d
        self.x = x
        return x.copy()


def target_sampler(target: Halfspaces, bounds: Halfspaces, rng: np.random.Generator) -> Draw:
    """A direct sampler of ``target`` (intersected with ``bounds`` where needed).

    A full-dimensional simplex: :func:`sample_simplex` (points outside the bounds are
    rejected by the caller); a box (every row axis-aligned, bounds included):
    :func:`sample_box` on the intersection; anything else: :class:`HitAndRun` in
    ``target`` and ``bounds``.
    """
    V = simplex_vertices(target)
    if V is not None:
        return lambda: sample_simplex(V, rng)
    A = np.vstack([bounds.A, target.A])
    b = np.concatenate([bounds.b, target.b])
    box = _box_of(A, b)
    if box is not None:
        lo, hi = box
        return lambda: sample_box(lo, hi, rng)
    return HitAndRun(A, b, rng).draw


class Sampler:
    """Sample in Algorithm 1: the draws of ``x_samp`` for one pair.

    ``free(x)`` says whether a point lies in ``X_ij``; ``bounds`` are the workspace bounds
    (their bounding box is the uniform sampler's box) and ``target`` the set FindTraj
    aims at (the goal-biased draws). Calling the sampler returns a sample, or None
    when ``max_sample_tries`` draws all missed (counted as ``"no free sample"``).

    Raises
    ------
    GeometryError
        The bounds are unbounded.
    """

    def __init__(
        self,
        rng: np.random.Generator,
        bounds: Halfspaces,
        n: int,
        free: Callable[[FloatArray], bool],
        params: RRTParams,
        target: Halfspaces,
    ) -> None:
        self.rng = rng
        self.free = free
        self.params = params
        self.target = target
        lo, hi = bounding_box_by_lp(bounds, n)
        if lo is None or hi is None:
            raise GeometryError(
                "the workspace bounds must be a bounded polytope of the state space; add "
                "bounds for every state coordinate"
            )
        self.lo, self.hi = lo, hi
        self._goal: Draw | None = None
        if params.goal_sampling == "direct" and params.goal_bias > 0:
            self._goal = target_sampler(target, bounds, rng)
            self.t_lo, self.t_hi = lo, hi
        else:
            # goal-biased samples come from the bounding box of (target and bounds)
            both = Halfspaces(np.vstack([bounds.A, target.A]), np.concatenate([bounds.b, target.b]))
            t_lo, t_hi = bounding_box_by_lp(both, n)
            self.t_lo, self.t_hi = (lo, hi) if t_lo is None or t_hi is None else (t_lo, t_hi)

    def _draw(self, draw: Draw, accept: Callable[[FloatArray], bool]) -> FloatArray | None:
        for _ in range(self.params.max_sample_tries):
            x = draw()
            if accept(x):
                return x
        return None

    def uniform(self) -> FloatArray | None:
        """A uniform sample of ``X_ij`` (the paper's Sample)."""
        return self._draw(lambda: self.rng.uniform(self.lo, self.hi), self.free)

    def goal(self) -> FloatArray | None:
        """A sample of the target set that is free."""
        if self._goal is not None:
            return self._draw(self._goal, self._in_goal)
        return self._draw(lambda: self.rng.uniform(self.t_lo, self.t_hi), self._in_goal)

    def _in_goal(self, x: FloatArray) -> bool:
        return self.free(x) and self.target.contains(x, tol=0.0)

    def __call__(self) -> FloatArray | None:
        if self.params.goal_bias > 0 and self.rng.random() < self.params.goal_bias:
            return self.goal()
        return self.uniform()
