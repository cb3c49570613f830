"""IfFeasible (15) of Algorithm 1: is every uncertain set of an extension inside ``X_ij``?

``X_ij`` is the free space between regions ``R_i`` and ``R_j``: inside the workspace
bounds (and the system's state constraint, and one of the workspace's free cells when it
has them), disjoint (closed) from every region other than ``R_i`` and ``R_j``, and not
meeting the interior of any obstacle. :class:`FeasibilityChecker` answers that for the
sets of one extension at once: the supports of every set over the fixed facet
directions come precomputed, containment is a comparison of supports, and the
intersection tests try cheap separations (a facet, the direction between the centres,
an exact planar test for position boxes) before one linear program.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray
from scipy.optimize import linprog

from ltlcomm.reach.uset import Halfspaces, UncertainSet, as_halfspaces

__all__ = ["FeasibilityChecker", "bounding_box_by_lp", "drop_implied"]

FloatArray = NDArray[np.float64]


@dataclass
class FeasibilityChecker:
    """IfFeasible (15) and the region tests, with the fixed directions' supports cached.

    ``dirs`` stacks the facet normals of every set tested against (``contain`` rows,
    then the negated rows of ``avoid`` and ``obstacles``, then the ``cells`` rows);
    ``slices[key]`` says where each set's block lies. ``lps`` counts the linear programs
    solved so far.
    """

    n: int
    tol: float
    contain: list[Halfspaces]  # sets must lie inside each of these (bounds, X)
    avoid: list[Halfspaces]  # closed-disjoint from these (other regions)
    obstacles: list[Halfspaces]  # interior-disjoint from these
    cells: list[Halfspaces] = field(default_factory=list)  # inside one of these, if any
    lps: int = 0
    dirs: FloatArray = field(init=False)
    slices: dict[str, slice] = field(init=False)

    def __post_init__(self) -> None:
        blocks: list[tuple[str, FloatArray]] = []
        blocks += [(f"c{i}", H.A) for i, H in enumerate(self.contain)]
        blocks += [(f"r{i}", -H.A) for i, H in enumerate(self.avoid)]
        blocks += [(f"o{i}", -H.A) for i, H in enumerate(self.obstacles)]
        blocks += [(f"f{i}", H.A) for i, H in enumerate(self.cells)]
        self.slices = {}
        pos = 0
        for key, D in blocks:
            self.slices[key] = slice(pos, pos + D.shape[0])
            pos += D.shape[0]
        self.dirs = np.vstack([D for _, D in blocks]) if blocks else np.zeros((0, self.n))

    # A set S with precomputed supports h (over self.dirs) meets H ...
    def _separated(
        self, S: UncertainSet, H: Halfspaces, h_neg: FloatArray, x_hat: FloatArray, closed: bool
    ) -> bool | None:
        """True: certainly separated; False: certainly meeting; None: undecided."""
        # min_S a_i x = -h(-a_i); separated if it exceeds b_i (closed) or reaches it
        # (interior only).
        low = -h_neg
        if closed:
            if np.any(low > H.b + self.tol):
                return True
            if np.all(H.A @ x_hat <= H.b):
                return False
        else:
            if np.any(low >= H.b - self.tol):
                return True
            if np.all(H.A @ x_hat < H.b - self.tol):
                return False
        if H.p == 2 and H.vertices is not None and not S.parts:
            return _separated_planar(S, H, self.tol, closed)
        if H.vertices is not None and H.center is not None:
            d = np.zeros(self.n)
            d[: H.p] = x_hat[: H.p] - H.center
            nrm = float(np.linalg.norm(d))
            if nrm > 0:
                d /= nrm
                h_H = float(np.max(H.vertices @ d[: H.p]))
                lo = -S.support(-d)
                if (closed and lo > h_H + self.tol) or (not closed and lo >= h_H - self.tol):
                    return True
        return None

    def meets(
        self, S: UncertainSet, H: Halfspaces, h_neg: FloatArray, x_hat: FloatArray, *, closed: bool
    ) -> bool:
        sep = self._separated(S, H, h_neg, x_hat, closed)
        if sep is not None:
            return not sep
        self.lps += 1
        depth = S.depth_into(H)
        return depth >= -self.tol if closed else depth > self.tol

    def feasible(self, sets: list[UncertainSet], x_hats: FloatArray, H: FloatArray) -> str | None:
        """None if every set is inside ``X_ij``; otherwise the rejection reason.

        ``H[l]`` are the supports of ``sets[l]`` over ``self.dirs``.
        """
        for i, C in enumerate(self.contain):
            if np.any(H[:, self.slices[f"c{i}"]] > C.b + self.tol):
                return "outside the bounds" if i == 0 else "outside the state constraint"
        if self.cells:
            inside = np.zeros(H.shape[0], dtype=bool)
            for i, C in enumerate(self.cells):
                inside |= np.all(H[:, self.slices[f"f{i}"]] <= C.b + self.tol, axis=1)
            if not np.all(inside):
                return "outside the free cells"
        for l, S in enumerate(sets):
            for i, R in enumerate(self.avoid):
                if self.meets(S, R, H[l, self.slices[f"r{i}"]], x_hats[l], closed=True):
                    return f"meets region {R.name}"
            for i, O in enumerate(self.obstacles):
                if self.meets(S, O, H[l, self.slices[f"o{i}"]], x_hats[l], closed=False):
                    return f"meets obstacle {O.name}"
        return None


def _separated_planar(S: UncertainSet, H: Halfspaces, tol: float, closed: bool) -> bool:
    """Exact test for a zonotope ``S`` and a cylinder over a polygon ``H`` (2 leading axes).

    ``S`` meets ``H`` iff the projection of ``S`` on the two axes meets the polygon, and
    two convex polygons are disjoint iff an edge normal of one of them separates them.
    The polygon's normals were tried already; a zonotope's edge normals are the normals
    of its generators.
    """
    assert H.vertices is not None
    Gp = S.G[:2, :]
    N = np.stack([-Gp[1], Gp[0]], axis=1)
    nrm = np.linalg.norm(N, axis=1)
    N = N[nrm > 1e-12] / nrm[nrm > 1e-12, None]
    if N.shape[0] == 0:
        return False
    mid = N @ S.c[:2]
    rad = np.abs(N @ Gp).sum(axis=1)
    proj = H.vertices @ N.T  # (nv, k)
    lo_h, hi_h = proj.min(axis=0), proj.max(axis=0)
    if closed:
        sep = (mid + rad < lo_h - tol) | (mid - rad > hi_h + tol)
    else:
        sep = (mid + rad <= lo_h + tol) | (mid - rad >= hi_h - tol)
    return bool(np.any(sep))


def drop_implied(H: Halfspaces, bounds: Halfspaces, n: int) -> Halfspaces:
    """``H`` without the rows that ``bounds`` implies (one LP per row).

    Every set is checked inside the bounds first, so the intersection of a set with
    ``H`` is unchanged; a position box that spans the whole velocity range becomes a
    cylinder over its position base, which has an exact planar test.
    """
    keep = []
    for a, b in zip(H.A, H.b, strict=True):
        res = linprog(-a, A_ub=bounds.A, b_ub=bounds.b, bounds=[(None, None)] * n, method="highs")
        keep.append(not (res.status == 0 and -res.fun <= b + 1e-12))
    if all(keep) or not any(keep):
        return H
    idx = np.flatnonzero(keep)
    base = _Rows(H.A[idx], H.b[idx])
    return as_halfspaces(base, n, name=H.name)


@dataclass(frozen=True, eq=False)
class _Rows:
    A: FloatArray
    b: FloatArray

    @property
    def dim(self) -> int:
        return int(self.A.shape[1])


def bounding_box_by_lp(H: Halfspaces, n: int) -> tuple[FloatArray | None, FloatArray | None]:
    """The bounding box of ``{A x <= b}`` by 2 n linear programs (None if unbounded)."""
    lo = np.empty(n)
    hi = np.empty(n)
    for i in range(n):
        for sign, arr in ((1.0, hi), (-1.0, lo)):
            c = np.zeros(n)
            c[i] = -sign
            res = linprog(c, A_ub=H.A, b_ub=H.b, bounds=[(None, None)] * n, method="highs")
            if res.status != 0:
                return None, None
            arr[i] = sign * -res.fun
    return lo, hi
