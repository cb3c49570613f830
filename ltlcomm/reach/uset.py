"""The uncertain sets of Algorithm 1, kept as arrays for a fast search.

An :class:`UncertainSet` is ``c + G [-1, 1]^g + conv(P_1) + ... + conv(P_r)``: a centre,
a zonotope part (generators, columns of ``G``) and polytopes given by their vertices
(rows of ``P_j``), all summed. That is closed under the operations of the paper's (14)
and (23): an affine map (``A^l + Gamma_l K``), a translation (the nominal state) and a
Minkowski sum with ``sum_{l'} A^{l'} W`` (a zonotope when ``W`` is a box, which is the
common case). The support function is closed-form and vectorised over directions; the
questions "does the set meet a polytope (or its interior)?" and "does it contain x?" are
one linear program each.

This module is the search's own arithmetic. The certifier (:mod:`ltlcomm.reach.certificate`)
recomputes the sets from scratch with :mod:`ltlcomm.geometry` instead.

Examples
--------
>>> import numpy as np
>>> from ltlcomm.reach.uset import UncertainSet
>>> S = UncertainSet.box([0.0, 0.0], [1.0, 2.0])          # [-1, 1] x [-2, 2]
>>> S.support_many(np.array([[1.0, 0.0], [1.0, 1.0]])).tolist()
[1.0, 3.0]
>>> T = S.affine_map(np.array([[0.0, 1.0], [1.0, 0.0]]), [5.0, 0.0])
>>> T.bounding_box()[0].tolist(), T.bounding_box()[1].tolist()
([3.0, -1.0], [7.0, 1.0])
>>> T.contains([6.9, 0.5]), T.contains([7.1, 0.0])
(True, False)
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Protocol, runtime_checkable

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.optimize import OptimizeResult, linprog

from ltlcomm.errors import DimensionError, GeometryError, SolverError

__all__ = ["HRep", "Halfspaces", "UncertainSet", "VRep", "as_halfspaces"]

FloatArray = NDArray[np.float64]


@runtime_checkable
class HRep(Protocol):
    """``{x : A x <= b}`` given by its arrays (an :class:`~ltlcomm.geometry.HPolytope`)."""

    @property
    def A(self) -> ArrayLike: ...
    @property
    def b(self) -> ArrayLike: ...


@runtime_checkable
class VRep(Protocol):
    """A polytope that lists its vertices (an HPolytope or a VPolytope)."""

    def vertices(self) -> ArrayLike: ...


@dataclass(frozen=True, eq=False)
class Halfspaces:
    """``{x in R^n : A x <= b}`` as plain arrays (rows normalised to unit length).

    Built from an :class:`~ltlcomm.geometry.HPolytope` (or anything with ``A`` and
    ``b``) by :func:`as_halfspaces`, lifted to the state dimension when the polytope
    constrains only the first coordinates (a position region of a 4-D state).
    """

    A: FloatArray
    b: FloatArray
    vertices: FloatArray | None = None  # in the lifted coordinates' first p dims
    p: int = 0  # the number of leading coordinates the polytope constrains
    name: str = ""
    center: FloatArray | None = field(default=None)

    @property
    def dim(self) -> int:
        return int(self.A.shape[1])

    def contains(self, x: ArrayLike, tol: float = 1e-9) -> bool:
        return bool(np.all(self.A @ np.asarray(x, dtype=float) <= self.b + tol))


def _vertices_of(P: HRep | VRep) -> FloatArray | None:
    if isinstance(P, VRep):
        try:
            V = np.asarray(P.vertices(), dtype=float)
        except Exception:  # unbounded or no backend: screening only loses a shortcut
            return None
        return V if V.ndim == 2 and V.shape[0] > 0 else None
    return None


def as_halfspaces(P: HRep, n: int, *, name: str = "") -> Halfspaces:
    """Return ``P`` (with ``.A`` and ``.b``, dimension ``p <= n``) as :class:`Halfspaces`.

    A polytope of dimension ``p < n`` constrains the first ``p`` state coordinates (a
    position region of a state ``[position; velocity]``): its rows get zero columns.

    Examples
    --------
    >>> from types import SimpleNamespace
    >>> sq = SimpleNamespace(A=np.array([[1.0, 0], [-1, 0], [0, 2], [0, -2]]),
    ...                      b=np.array([1.0, 0, 2, 0]))
    >>> H = as_halfspaces(sq, 4)
    >>> H.A.shape, H.contains([0.5, 0.5, 7.0, -7.0])
    ((4, 4), True)
    """
    A = np.asarray(P.A, dtype=float)
    b = np.asarray(P.b, dtype=float).reshape(-1)
    Aeq = getattr(P, "Aeq", None)
    if Aeq is not None and np.asarray(Aeq).size:
        beq = np.asarray(getattr(P, "beq"), dtype=np.float64).reshape(-1)  # noqa: B009
        Aeq_ = np.asarray(Aeq, dtype=np.float64)
        A = np.vstack([A, Aeq_, -Aeq_])
        b = np.concatenate([b, beq, -beq])
    p = A.shape[1]
    if p > n:
        raise DimensionError(f"{name or 'a polytope'} has dimension {p} > state dimension {n}")
    norms = np.linalg.norm(A, axis=1)
    keep = norms > 0
    A = A[keep] / norms[keep, None]
    b = b[keep] / norms[keep]
    V = None
    # A cylinder over its leading coordinates (a position region of a [pos; vel] state,
    # written in the full dimension) is screened by the vertices of its base.
    used = np.flatnonzero(np.any(np.abs(A) > 0, axis=0))
    q = int(used.max()) + 1 if used.size else 0
    # Vertices only serve the cheap screening tests; enumerate them only when that is
    # cheap (a base of dimension <= 3, or a simplex), never the 2^n corners of a box.
    if 0 < q < p:
        if q <= 3 or A.shape[0] <= q + 1:
            V = _vertices_of(_Base(A[:, :q], b))
        p = q
    elif p == A.shape[1] and (p <= 3 or A.shape[0] <= p + 1):
        V = _vertices_of(P)
    if A.shape[1] < n:
        A = np.hstack([A, np.zeros((A.shape[0], n - A.shape[1]))])
    center = V.mean(axis=0) if V is not None else None
    A.setflags(write=False)
    b.setflags(write=False)
    return Halfspaces(A=A, b=b, vertices=V, p=p, name=name, center=center)


@dataclass(frozen=True, eq=False)
class _Base:
    """The base of a cylinder, as an H-polytope for vertex enumeration."""

    A: FloatArray
    b: FloatArray

    def vertices(self) -> FloatArray:
        from ltlcomm.geometry import HPolytope

        return np.asarray(HPolytope(self.A, self.b).vertices(), dtype=float)


def _box_of(A: FloatArray, b: FloatArray) -> tuple[FloatArray, FloatArray] | None:
    """``(lo, hi)`` if ``{A x <= b}`` is an axis-aligned box given by its facets, else None."""
    n = A.shape[1]
    lo = np.full(n, -np.inf)
    hi = np.full(n, np.inf)
    for row, rhs in zip(A, b, strict=True):
        nz = np.flatnonzero(np.abs(row) > 1e-14)
        if nz.size != 1:
            return None
        i = int(nz[0])
        if row[i] > 0:
            hi[i] = min(hi[i], rhs / row[i])
        else:
            lo[i] = max(lo[i], rhs / row[i])
    if not (np.all(np.isfinite(lo)) and np.all(np.isfinite(hi))) or np.any(lo > hi):
        return None
    return lo, hi


@dataclass(frozen=True, eq=False)
class UncertainSet:
    """``c + G [-1, 1]^g + conv(P_1) + ... + conv(P_r)`` (see the module docstring)."""

    c: FloatArray
    G: FloatArray
    parts: tuple[FloatArray, ...] = ()

    # --- construction --------------------------------------------------------------
    @classmethod
    def box(cls, center: ArrayLike, halfwidths: ArrayLike) -> UncertainSet:
        """The box ``center + [-h, h]`` (zero half-widths are dropped as generators)."""
        c = np.asarray(center, dtype=float).copy()
        h = np.asarray(halfwidths, dtype=float)
        keep = np.flatnonzero(h > 0)
        G = np.zeros((c.size, keep.size))
        G[keep, np.arange(keep.size)] = h[keep]
        return cls(c, G)

    @classmethod
    def point(cls, x: ArrayLike) -> UncertainSet:
        c = np.asarray(x, dtype=float).copy()
        return cls(c, np.zeros((c.size, 0)))

    @classmethod
    def from_polytope(cls, P: HRep | VRep) -> UncertainSet:
        """From an H-polytope (``A``, ``b``; a box is recognised) or a ``VPolytope``.

        A polytope that is not a box needs its vertices (``P.vertices()``).
        """
        if isinstance(P, HRep):
            A = np.asarray(P.A, dtype=float)
            b = np.asarray(P.b, dtype=float).reshape(-1)
            Aeq = getattr(P, "Aeq", None)
            if Aeq is None or not np.asarray(Aeq).size:
                bx = _box_of(A, b)
                if bx is not None:
                    lo, hi = bx
                    return cls.box((lo + hi) / 2, (hi - lo) / 2)
        if not isinstance(P, VRep):
            raise GeometryError(
                f"a {type(P).__name__} that is not a box needs its vertices (P.vertices())"
            )
        V = np.asarray(P.vertices(), dtype=float)
        c = V.mean(axis=0)
        return cls(c, np.zeros((c.size, 0)), (V - c,))

    # --- operations ----------------------------------------------------------------
    @property
    def dim(self) -> int:
        return int(self.c.size)

    def affine_map(self, M: ArrayLike, t: ArrayLike | None = None) -> UncertainSet:
        """``{M x + t : x in self}``."""
        M_ = np.asarray(M, dtype=float)
        c = M_ @ self.c
        if t is not None:
            c = c + np.asarray(t, dtype=float)
        return UncertainSet(c, M_ @ self.G, tuple(P @ M_.T for P in self.parts))

    def translate(self, t: ArrayLike) -> UncertainSet:
        return UncertainSet(self.c + np.asarray(t, dtype=float), self.G, self.parts)

    def minkowski_sum(self, other: UncertainSet) -> UncertainSet:
        return UncertainSet(
            self.c + other.c, np.hstack([self.G, other.G]), self.parts + other.parts
        )

    # --- queries -------------------------------------------------------------------
    def support_many(self, D: ArrayLike) -> FloatArray:
        """``h(d) = max_{x in S} d . x`` for each row ``d`` of ``D``."""
        D_ = np.atleast_2d(np.asarray(D, dtype=float))
        h = D_ @ self.c
        if self.G.shape[1]:
            h = h + np.abs(D_ @ self.G).sum(axis=1)
        for P in self.parts:
            h = h + (D_ @ P.T).max(axis=1)
        return np.asarray(h, dtype=float)

    def support(self, d: ArrayLike) -> float:
        return float(self.support_many(np.asarray(d, dtype=float)[None, :])[0])

    def bounding_box(self) -> tuple[FloatArray, FloatArray]:
        E = np.eye(self.dim)
        return -self.support_many(-E), self.support_many(E)

    def subset_of(self, H: Halfspaces, tol: float = 1e-9) -> bool:
        """Whether ``S`` is inside ``{A x <= b}`` (one support evaluation per facet)."""
        return bool(np.all(self.support_many(H.A) <= H.b + tol))

    def _lp_columns(self) -> tuple[FloatArray, list[tuple[int, int]]]:
        # x = c + [G, P_1^T, ..., P_r^T] z with z = (xi, lambda_1, ..., lambda_r)
        cols = [self.G] + [P.T for P in self.parts]
        spans = []
        start = self.G.shape[1]
        for P in self.parts:
            spans.append((start, start + P.shape[0]))
            start += P.shape[0]
        return np.hstack(cols), spans

    def _lp(
        self,
        c_obj: FloatArray,
        A_ub: FloatArray | None,
        b_ub: FloatArray | None,
        extra: int,
        A_eq_x: FloatArray | None = None,
        b_eq_x: FloatArray | None = None,
    ) -> OptimizeResult:
        Z, spans = self._lp_columns()
        nz = Z.shape[1]
        bounds: list[tuple[float | None, float | None]] = [(-1.0, 1.0)] * self.G.shape[1]
        bounds += [(0.0, None)] * (nz - self.G.shape[1])
        bounds += [(None, None)] * extra
        A_eq = np.zeros((len(spans), nz + extra))
        for row, (a, b) in enumerate(spans):
            A_eq[row, a:b] = 1.0
        b_eq = np.ones(len(spans))
        if A_eq_x is not None and b_eq_x is not None:
            A_eq = np.vstack([A_eq, A_eq_x])
            b_eq = np.concatenate([b_eq, b_eq_x])
        return linprog(
            c_obj,
            A_ub=A_ub,
            b_ub=b_ub,
            A_eq=A_eq if A_eq.shape[0] else None,
            b_eq=b_eq if A_eq.shape[0] else None,
            bounds=bounds,
            method="highs",
        )

    def depth_into(self, H: Halfspaces) -> float:
        """``max_{x in S} min_i (b_i - a_i . x)``: how deep ``S`` reaches into ``H``.

        Positive: ``S`` meets the interior of ``H``; zero: it touches ``H``; negative:
        the (unit-normal) distance by which every point of ``S`` violates some facet,
        i.e. ``S`` and ``H`` are disjoint. One linear program.
        """
        Z, _ = self._lp_columns()
        nz = Z.shape[1]
        # maximise s  s.t.  A (c + Z z) + s <= b,  s <= 1e6
        A_ub = np.hstack([H.A @ Z, np.ones((H.A.shape[0], 1))])
        b_ub = H.b - H.A @ self.c
        A_ub = np.vstack([A_ub, np.concatenate([np.zeros(nz), [1.0]])[None, :]])
        b_ub = np.concatenate([b_ub, [1e6]])
        obj = np.zeros(nz + 1)
        obj[-1] = -1.0
        res = self._lp(obj, A_ub, b_ub, 1)
        if res.status != 0:  # pragma: no cover - the LP is always feasible and bounded
            raise SolverError(f"depth LP failed: {res.message}")
        return float(-res.fun)

    def contains(self, x: ArrayLike, tol: float = 1e-9) -> bool:
        """Whether ``x`` lies in ``S`` (up to ``tol`` in the max norm). One LP."""
        x_ = np.asarray(x, dtype=float)
        Z, _ = self._lp_columns()
        nz = Z.shape[1]
        n = self.dim
        # minimise t  s.t.  -t <= x - c - Z z <= t
        ones = np.ones((n, 1))
        A_ub = np.vstack([np.hstack([-Z, -ones]), np.hstack([Z, -ones])])
        r = x_ - self.c
        b_ub = np.concatenate([-r, r])
        obj = np.zeros(nz + 1)
        obj[-1] = 1.0
        res = self._lp(obj, A_ub, b_ub, 1)
        return bool(res.status == 0 and res.fun <= tol)

    def project_polygon(self, dims: Sequence[int] = (0, 1)) -> FloatArray:
        """The vertices (counter-clockwise) of the projection onto ``dims``, for plots.

        Exact: the projected zonotope part by sorting its generators by angle, the vertex
        summands by a planar hull of pairwise sums.

        Examples
        --------
        >>> UncertainSet.box([0.0, 0.0, 5.0], [1.0, 2.0, 3.0]).project_polygon((0, 1)).tolist()
        [[-1.0, -2.0], [1.0, -2.0], [1.0, 2.0], [-1.0, 2.0]]
        """
        i, j = int(dims[0]), int(dims[1])
        c = self.c[[i, j]]
        gens = self.G[[i, j], :].T
        gens = gens[np.linalg.norm(gens, axis=1) > 1e-15]
        # orient every generator into the upper half-plane, sort by angle
        flip = (gens[:, 1] < 0) | ((gens[:, 1] == 0) & (gens[:, 0] < 0))
        gens = np.where(flip[:, None], -gens, gens)
        gens = gens[np.argsort(np.arctan2(gens[:, 1], gens[:, 0]), kind="stable")]
        start = c - gens.sum(axis=0)
        lower = start + np.vstack([np.zeros((1, 2)), np.cumsum(2 * gens, axis=0)])
        pts = np.vstack([lower, 2 * c - lower[1:-1]]) if gens.shape[0] else c[None, :]
        for P in self.parts:
            Q = P[:, [i, j]]
            pts = (pts[:, None, :] + Q[None, :, :]).reshape(-1, 2)
        return _planar_hull(pts)


def _planar_hull(pts: FloatArray) -> FloatArray:
    """Counter-clockwise hull vertices of planar points (monotone chain)."""
    P = np.unique(np.round(pts, 12), axis=0)
    if P.shape[0] <= 2:
        return P

    def cross(o: FloatArray, a: FloatArray, b: FloatArray) -> float:
        return float((a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]))

    lower: list[FloatArray] = []
    for p in P:
        while len(lower) >= 2 and cross(lower[-2], lower[-1], p) <= 0:
            lower.pop()
        lower.append(p)
    upper: list[FloatArray] = []
    for p in P[::-1]:
        while len(upper) >= 2 and cross(upper[-2], upper[-1], p) <= 0:
            upper.pop()
        upper.append(p)
    return np.array(lower[:-1] + upper[:-1])


def disturbance_sums(A: FloatArray, W: HRep | VRep | None, L_max: int) -> list[UncertainSet]:
    """``[D_0, ..., D_{L_max}]`` with ``D_l = sum_{l'=0..l-1} A^{l'} W`` (``D_0 = {0}``).

    The disturbance term of (14) and (23). ``W = None`` means no disturbance.

    Examples
    --------
    >>> from types import SimpleNamespace
    >>> W = SimpleNamespace(A=np.array([[1.0], [-1.0]]), b=np.array([0.1, 0.1]))
    >>> [round(D.support(np.array([1.0])), 3) for D in disturbance_sums(np.array([[2.0]]), W, 3)]
    [0.0, 0.1, 0.3, 0.7]
    """
    n = A.shape[0]
    Wset = UncertainSet.point(np.zeros(n)) if W is None else UncertainSet.from_polytope(W)
    out = [UncertainSet.point(np.zeros(n))]
    power = np.eye(n)
    for _ in range(int(L_max)):
        out.append(out[-1].minkowski_sum(Wset.affine_map(power)))
        power = A @ power
    return out


def closed_loop_maps(
    A: FloatArray, B: FloatArray, K: FloatArray, L_max: int
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """``(A^l, Gamma_l, A^l + Gamma_l K)`` for ``l = 0..L_max``, stacked along axis 0."""
    n, m = B.shape
    Apow = np.empty((L_max + 1, n, n))
    Gam = np.empty((L_max + 1, n, m))
    Apow[0] = np.eye(n)
    Gam[0] = 0.0
    for l in range(1, L_max + 1):
        Gam[l] = Gam[l - 1] + Apow[l - 1] @ B
        Apow[l] = Apow[l - 1] @ A
    Phi = Apow + Gam @ K
    return Apow, Gam, Phi


def rollout(A: FloatArray, B: FloatArray, x0: FloatArray, u: FloatArray, L: int) -> FloatArray:
    """The nominal states ``x_0..x_L`` of GenTraj: ``x_{l+1} = A x_l + B u`` ((22))."""
    xs = np.empty((L + 1, x0.size))
    xs[0] = x0
    Bu = B @ u
    for l in range(L):
        xs[l + 1] = A @ xs[l] + Bu
    return xs


def path_sets(
    A: FloatArray,
    B: FloatArray,
    K: FloatArray,
    W: HRep | VRep | None,
    X0: UncertainSet,
    states: FloatArray,
    comm_times: Sequence[int],
) -> list[UncertainSet]:
    """The uncertain sets ``X_0..X_{k_M}`` of (23) along a nominal trajectory.

    ``X_0`` is the initial set; for ``k = k_m + l`` (``0 < l <= k_{m+1} - k_m``),
    ``X_k = x_k + (A^l + Gamma_l K)(X_{k_m} - x_{k_m}) + sum_{l' < l} A^{l'} W``.
    """
    holds = np.diff(np.asarray(comm_times, dtype=int))
    L_max = int(holds.max()) if holds.size else 0
    _, _, Phi = closed_loop_maps(A, B, K, L_max)
    D = disturbance_sums(A, W, L_max)
    sets = [X0]
    E = X0.translate(-states[0])
    for m_, L in enumerate(holds):
        k0 = int(comm_times[m_])
        dev = E
        for l in range(1, int(L) + 1):
            dev = propagate(E, Phi[l], D[l])
            sets.append(dev.translate(states[k0 + l]))
        E = dev
    return sets


def propagate(E: UncertainSet, Phi_l: FloatArray, D_l: UncertainSet) -> UncertainSet:
    """The deviation set ``Phi_l E + D_l`` after ``l`` held steps (the core of (14))."""
    return E.affine_map(Phi_l).minkowski_sum(D_l)


# --- the explicit baseline (vertex enumeration, as TuLiP/MPT do) --------------------------


def _hull_vertices(points: FloatArray) -> FloatArray:
    from scipy.spatial import ConvexHull, QhullError

    pts = np.unique(np.round(points, 12), axis=0)
    if pts.shape[0] <= pts.shape[1] + 1:
        return pts
    try:
        hull = ConvexHull(pts)
    except QhullError:  # flat point sets: keep them all (correct, just not reduced)
        return pts
    return np.asarray(pts[hull.vertices], dtype=float)


def explicit(S: UncertainSet) -> UncertainSet:
    """``S`` as one V-polytope: all vertices enumerated, reduced by a convex hull.

    Exponential in the number of zonotope generators; the baseline, not the method.
    """
    pts = np.zeros((1, S.dim))
    if S.G.shape[1]:
        signs = np.array(np.meshgrid(*[[-1.0, 1.0]] * S.G.shape[1])).reshape(S.G.shape[1], -1)
        pts = _hull_vertices((S.G @ signs).T)
    for P in S.parts:
        pts = _hull_vertices((pts[:, None, :] + P[None, :, :]).reshape(-1, S.dim))
    return UncertainSet(S.c.copy(), np.zeros((S.dim, 0)), (pts,))


def explicit_sum(S: UncertainSet, T: UncertainSet) -> UncertainSet:
    """The Minkowski sum of two explicit sets by pairwise vertex sums and a hull."""
    return explicit(S.minkowski_sum(T))


def explicit_disturbance_sums(
    A: FloatArray, W: HRep | VRep | None, L_max: int
) -> list[UncertainSet]:
    """:func:`disturbance_sums` with every ``D_l`` an explicit V-polytope."""
    lazy = disturbance_sums(A, W, 1)
    Wset = explicit(lazy[1])
    n = A.shape[0]
    out = [explicit(UncertainSet.point(np.zeros(n)))]
    power = np.eye(n)
    for _ in range(int(L_max)):
        out.append(explicit_sum(out[-1], Wset.affine_map(power)))
        power = A @ power
    return out
