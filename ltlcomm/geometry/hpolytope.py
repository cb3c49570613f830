"""H-polytopes (and H-polyhedra): ``{x : A x <= b, Aeq x = beq}``."""

from __future__ import annotations

import math
from fractions import Fraction
from typing import TYPE_CHECKING, Any

import numpy as np

from ltlcomm.errors import DimensionError, EmptySetError, GeometryError, UnboundedSetError
from ltlcomm.geometry import _convert
from ltlcomm.geometry._numbers import (
    NumberArray,
    as_matrix,
    as_vector,
    exact_det,
    exact_solve,
    fraction_array,
    to_float,
)
from ltlcomm.geometry.lazyset import LazySet, Lifted, _is_inf
from ltlcomm.geometry.lp import solve_lp

if TYPE_CHECKING:  # pragma: no cover
    from ltlcomm.geometry.vpolytope import VPolytope

__all__ = ["HPolytope"]

# support functions use the cached vertices when the dimension is at most this
_VERTEX_DIM = 6
_VERTEX_MAX = 4096
# remove_redundancy goes through the vertices (Qhull) up to this dimension
_CHEAP_VERTEX_DIM = 3


class HPolytope(LazySet):
    """The polyhedron ``{x : A x <= b, Aeq x = beq}`` (bounded or not).

    Parameters
    ----------
    A : array_like
        Shape ``(m, n)``.
    b : array_like
        Shape ``(m,)``.
    Aeq : array_like, optional
        Shape ``(p, n)``.
    beq : array_like, optional
        Shape ``(p,)``.
    exact : bool
        Store Fractions and answer every question in exact rational arithmetic
        (``cdd.gmp`` for conversions and LPs). Floats given in exact mode are converted to
        the Fraction of their binary value; pass strings (``"1/3"``) or Fractions for
        other rationals.

    Raises
    ------
    DimensionError
        If the shapes do not fit together.
    NonFiniteError
        If an entry is NaN or infinite.

    Examples
    --------
    >>> P = HPolytope([[1, 0], [0, 1], [-1, -1]], [1, 1, 0])   # a triangle
    >>> P.contains([0.5, 0.25]), P.contains([1.5, 0])
    (True, False)
    >>> P.support([1, 1])
    2.0
    >>> sorted(map(tuple, P.vertices().tolist()))
    [(-1.0, 1.0), (1.0, -1.0), (1.0, 1.0)]
    """

    def __init__(
        self,
        A: NumberArray,
        b: NumberArray,
        *,
        Aeq: NumberArray | None = None,
        beq: NumberArray | None = None,
        exact: bool = False,
    ) -> None:
        self.exact = bool(exact)
        Am = as_matrix(A, "A", exact=self.exact)
        n = Am.shape[1]
        if n == 0:
            raise DimensionError(f"A must have at least one column, got shape {Am.shape}")
        bv = as_vector(b, "b", exact=self.exact, size=Am.shape[0])
        Em = as_matrix([] if Aeq is None else Aeq, "Aeq", exact=self.exact, cols=n)
        fv = as_vector([] if beq is None else beq, "beq", exact=self.exact, size=Em.shape[0])
        for arr in (Am, bv, Em, fv):
            arr.setflags(write=False)
        self._A, self._b, self._Aeq, self._beq = Am, bv, Em, fv
        self._cache: dict[str, Any] = {}

    # --- data -------------------------------------------------------------------------

    @property
    def A(self) -> np.ndarray:
        """Inequality matrix, shape ``(m, n)``."""
        return self._A

    @property
    def b(self) -> np.ndarray:
        """Inequality right-hand side, shape ``(m,)``."""
        return self._b

    @property
    def Aeq(self) -> np.ndarray:
        """Equality matrix, shape ``(p, n)``."""
        return self._Aeq

    @property
    def beq(self) -> np.ndarray:
        """Equality right-hand side, shape ``(p,)``."""
        return self._beq

    @property
    def dim(self) -> int:
        return int(self._A.shape[1])

    def _data(self, exact: bool) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        if exact == self.exact:
            return self._A, self._b, self._Aeq, self._beq
        key = "frac" if exact else "float"
        if key not in self._cache:
            conv = fraction_array if exact else to_float
            self._cache[key] = tuple(conv(a) for a in (self._A, self._b, self._Aeq, self._beq))
        return self._cache[key]

    def __repr__(self) -> str:
        eq = f", {self._Aeq.shape[0]} equalities" if self._Aeq.shape[0] else ""
        mode = ", exact" if self.exact else ""
        return f"HPolytope(dim={self.dim}, {self._A.shape[0]} inequalities{eq}{mode})"

    # --- structure --------------------------------------------------------------------

    def _box_bounds(self, exact: bool) -> tuple[np.ndarray, np.ndarray] | None:
        """(lo, hi) when the set is a non-empty axis-aligned box given by bound rows."""
        key = f"box-{exact}"
        if key in self._cache:
            return self._cache[key]
        A, b, Aeq, _ = self._data(exact)
        out = None
        if Aeq.shape[0] == 0 and A.shape[0] >= 2 * self.dim:
            nz = A != 0
            if np.all(nz.sum(axis=1) == 1):
                cols = np.argmax(nz, axis=1)
                inf = float("inf")
                lo: list[Any] = [-inf] * self.dim
                hi: list[Any] = [inf] * self.dim
                for i, j in enumerate(cols):
                    v = b[i] / A[i, j]
                    if A[i, j] > 0:
                        hi[j] = min(hi[j], v)
                    else:
                        lo[j] = max(lo[j], v)
                if all(not _is_inf(v) for v in lo + hi) and all(
                    lo_ <= hi_ for lo_, hi_ in zip(lo, hi, strict=True)
                ):
                    conv = fraction_array if exact else (lambda x: np.array(x, dtype=float))
                    out = (conv(lo), conv(hi))
        self._cache[key] = out
        return out

    def generators(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``(points, rays, lines)`` of the Minkowski-Weyl form, through cdd (cached).

        All three are empty when the set is empty.
        """
        if "gens" not in self._cache:
            interior = None
            if not self.exact and self._Aeq.shape[0] == 0 and self.dim >= 2:
                try:
                    center, radius = self.chebyshev_center()
                    if radius > 1e-9:
                        interior = center
                except GeometryError:
                    interior = None
            gens = _convert.h_to_generators(
                self._A, self._b, self._Aeq, self._beq, exact=self.exact, interior=interior
            )
            self._cache["gens"] = gens
        return self._cache["gens"]

    def _gens_mode(self, exact: bool) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        gens = self.generators()
        if exact == self.exact:
            return gens
        conv = fraction_array if exact else to_float
        return tuple(conv(g) for g in gens)  # type: ignore[return-value]

    def _use_vertices(self) -> bool:
        if "gens" in self._cache:
            return True
        if self.dim > _VERTEX_DIM or self._A.shape[0] > 40:
            return False
        # upper bound on the vertex count: C(m, n-p)
        m = self._A.shape[0]
        k = max(self.dim - self._Aeq.shape[0], 0)
        return math.comb(m, min(k, m)) <= _VERTEX_MAX

    def is_empty(self) -> bool:
        """True when no point satisfies the constraints (LP; exact in exact mode)."""
        if "empty" not in self._cache:
            if self._box_bounds(self.exact) is not None:
                self._cache["empty"] = False
            elif "gens" in self._cache:
                self._cache["empty"] = self._cache["gens"][0].shape[0] == 0
            else:
                self._cache["empty"] = LazySet.is_empty(self)
        return bool(self._cache["empty"])

    def is_bounded(self) -> bool:
        """True when the set contains no ray (the empty set is bounded)."""
        if "bounded" not in self._cache:
            if self._box_bounds(self.exact) is not None:
                self._cache["bounded"] = True
            elif "gens" in self._cache:
                _, rays, lines = self._cache["gens"]
                self._cache["bounded"] = rays.shape[0] == 0 and lines.shape[0] == 0
            else:
                self._cache["bounded"] = LazySet.is_bounded(self)
        return bool(self._cache["bounded"])

    # --- support ----------------------------------------------------------------------

    def _support_many(self, D: np.ndarray, exact: bool) -> np.ndarray:
        box = self._box_bounds(exact)
        if box is not None:
            lo, hi = box
            c = (lo + hi) / 2
            r = (hi - lo) / 2
            return D @ c + np.abs(D) @ r
        if self.is_empty():
            return np.array([float("-inf")] * D.shape[0], dtype=object if exact else float)
        if self._use_vertices():
            pts, rays, lines = self._gens_mode(exact)
            vals = (D @ pts.T).max(axis=1)
            out = np.array(list(vals), dtype=object) if exact else vals.astype(float)
            unb = np.zeros(D.shape[0], dtype=bool)
            if rays.shape[0]:
                unb |= np.any((D @ rays.T) > 0, axis=1)
            if lines.shape[0]:
                unb |= np.any((D @ lines.T) != 0, axis=1)
            out[unb] = float("inf")
            return out
        out = np.empty(D.shape[0], dtype=object if exact else float)
        A, b, Aeq, beq = self._data(exact)
        for i in range(D.shape[0]):
            res = solve_lp(D[i], A, b, Aeq, beq, maximize=True, exact=exact)
            if res.status == "optimal":
                out[i] = res.value
            elif res.status == "unbounded":
                out[i] = float("inf")
            else:
                out[i] = float("-inf")
        return out

    def support_vector(self, d: NumberArray) -> np.ndarray:
        """A maximizer of ``d . x`` over the set.

        Raises
        ------
        EmptySetError, UnboundedSetError
        """
        dv = as_vector(d, "d", exact=self.exact, size=self.dim)
        box = self._box_bounds(self.exact)
        if box is not None:
            lo, hi = box
            return np.where(dv > 0, hi, np.where(dv < 0, lo, (lo + hi) / 2))
        res = solve_lp(dv, self._A, self._b, self._Aeq, self._beq, maximize=True, exact=self.exact)
        if res.status == "infeasible":
            raise EmptySetError("support_vector of an empty HPolytope")
        if res.status == "unbounded":
            raise UnboundedSetError(f"the HPolytope is unbounded in direction d={dv.tolist()}")
        assert res.x is not None
        return res.x

    def _cheap_support_vector(self, d: np.ndarray) -> np.ndarray | None:
        box = self._box_bounds(False)
        if box is not None:
            lo, hi = box
            return np.where(d > 0, hi, np.where(d < 0, lo, (lo + hi) / 2))
        if self._use_vertices():
            pts, rays, lines = self._gens_mode(False)
            if pts.shape[0] == 0 or rays.shape[0] or lines.shape[0]:
                return None
            return pts[int(np.argmax(pts @ d))]
        return None

    def _witness(self, exact: bool) -> np.ndarray | None:
        box = self._box_bounds(exact)
        if box is not None:
            return (box[0] + box[1]) / 2
        if exact:
            if "gens" in self._cache and self._cache["gens"][0].shape[0]:
                return (
                    fraction_array(self._cache["gens"][0][0])
                    if not self.exact
                    else (self._cache["gens"][0][0])
                )
            return None
        if "witness" not in self._cache:
            try:
                self._cache["witness"] = self.chebyshev_center()[0]
            except GeometryError:
                self._cache["witness"] = None
        return self._cache["witness"]

    def _lifted(self, exact: bool) -> Lifted:
        A, b, Aeq, beq = self._data(exact)
        n = self.dim
        eye = np.eye(n)
        return Lifted(
            fraction_array(eye) if exact else eye,
            fraction_array(np.zeros(n)) if exact else np.zeros(n),
            A,
            b,
            Aeq,
            beq,
            np.full(n, -np.inf),
            np.full(n, np.inf),
        )

    def contains(self, x: NumberArray, tol: float = 1e-9) -> bool:
        """Whether ``A x <= b + tol`` and ``|Aeq x - beq| <= tol`` (exactly, in exact mode).

        Examples
        --------
        >>> from ltlcomm.geometry import box
        >>> box([0, 0], [1, 1]).contains([1, 0.5]), box([0, 0], [1, 1]).contains([1.1, 0])
        (True, False)
        """
        xv = as_vector(x, "x", exact=self.exact, size=self.dim)
        if self.exact:
            return bool(np.all(self._A @ xv <= self._b) and np.all(self._Aeq @ xv == self._beq))
        return bool(
            np.all(self._A @ xv <= self._b + tol)
            and np.all(np.abs(self._Aeq @ xv - self._beq) <= tol)
        )

    # --- conversions ------------------------------------------------------------------

    def to_h(self) -> HPolytope:
        """This polytope (already an H-representation)."""
        return self

    def to_v(self) -> VPolytope:
        """The set as a :class:`VPolytope` of its vertices.

        Raises
        ------
        UnboundedSetError
            If the set contains a ray or a line.
        """
        from ltlcomm.geometry.vpolytope import VPolytope

        pts, rays, lines = self.generators()
        if rays.shape[0] or lines.shape[0]:
            raise UnboundedSetError(
                f"to_v needs a bounded HPolytope; this one (dimension {self.dim}) has "
                f"{rays.shape[0]} rays and {lines.shape[0]} lines"
            )
        return VPolytope(pts, exact=self.exact, _irredundant=True)

    def vertices(self) -> np.ndarray:
        """The vertices, one per row (an empty ``(0, n)`` array for the empty set)."""
        return self.to_v().points

    # --- operations -------------------------------------------------------------------

    def affine_map(self, M: NumberArray, t: NumberArray | None = None) -> HPolytope:
        """The image ``{M x + t}``: directly on (A, b) when ``M`` is square and
        invertible, otherwise through the generators (points, rays, lines).

        Examples
        --------
        >>> from ltlcomm.geometry import box
        >>> Q = box([0, 0], [1, 1]).affine_map([[2, 0], [0, 3]], [1, 1])
        >>> Q.bounding_box()
        (array([1., 1.]), array([3., 4.]))
        """
        Mm = as_matrix(M, "M", exact=self.exact, cols=self.dim)
        p = Mm.shape[0]
        tv = (
            (fraction_array(np.zeros(p)) if self.exact else np.zeros(p))
            if t is None
            else as_vector(t, "t", exact=self.exact, size=p)
        )
        if p == self.dim:
            inv = _inverse(Mm, self.exact)
            if inv is not None:
                A = self._A @ inv
                Aeq = self._Aeq @ inv
                return HPolytope(
                    A, self._b + A @ tv, Aeq=Aeq, beq=self._beq + Aeq @ tv, exact=self.exact
                )
        pts, rays, lines = self.generators()
        if pts.shape[0] == 0:
            return _empty(p, self.exact)
        A, b, Aeq, beq = _convert.generators_to_h(
            pts @ Mm.T + tv, rays @ Mm.T, lines @ Mm.T, exact=self.exact
        )
        return HPolytope(A, b, Aeq=Aeq, beq=beq, exact=self.exact)

    def translate(self, t: NumberArray) -> HPolytope:
        """The translate ``{x + t}`` (``b + A t``)."""
        tv = as_vector(t, "t", exact=self.exact, size=self.dim)
        return HPolytope(
            self._A,
            self._b + self._A @ tv,
            Aeq=self._Aeq,
            beq=self._beq + self._Aeq @ tv,
            exact=self.exact,
        )

    def intersection(self, Q: HPolytope) -> HPolytope:
        """``P ∩ Q`` (constraints stacked; exact if either is exact)."""
        self._check_dim(Q, "Q")
        mode = self._mode(False, Q)
        a1, b1, e1, f1 = self._data(mode)
        a2, b2, e2, f2 = Q._data(mode)
        return HPolytope(
            np.concatenate([a1, a2]),
            np.concatenate([b1, b2]),
            Aeq=np.concatenate([e1, e2]),
            beq=np.concatenate([f1, f2]),
            exact=mode,
        )

    def minkowski_sum(self, Q: LazySet) -> HPolytope:
        """``P ⊕ Q`` explicitly (sums of generators, then cdd's hull; redundancy removed).

        ``Q`` may be any set with vertices (HPolytope, VPolytope, Zonotope, ...).
        """
        self._check_dim(Q, "Q")
        mode = self._mode(False, Q)
        p1, r1, l1 = self._gens_mode(mode)
        if isinstance(Q, HPolytope):
            p2, r2, l2 = Q._gens_mode(mode)
        else:
            p2 = Q.vertices()
            p2 = fraction_array(p2) if mode else to_float(p2)
            r2 = l2 = p2[:0]
        if p1.shape[0] == 0 or p2.shape[0] == 0:
            return _empty(self.dim, mode)
        sums = (p1[:, None, :] + p2[None, :, :]).reshape(-1, self.dim)
        sums = _convert.canonicalize_v(sums, exact=mode) if sums.shape[0] > 1 else sums
        A, b, Aeq, beq = _convert.generators_to_h(
            sums, np.concatenate([r1, r2]), np.concatenate([l1, l2]), exact=mode
        )
        return HPolytope(A, b, Aeq=Aeq, beq=beq, exact=mode)

    def pontryagin_difference(self, Q: LazySet) -> HPolytope:
        """``P ⊖ Q = {x : x + Q ⊆ P}``: ``b_i - h_Q(a_i)`` per facet.

        Raises
        ------
        EmptySetError, UnboundedSetError
            If ``Q`` is empty, or unbounded in the direction of a facet normal.
        """
        self._check_dim(Q, "Q")
        mode = self._mode(False, Q)
        A, b, Aeq, beq = self._data(mode)
        hq = Q._support_many(A, mode) if A.shape[0] else b[:0]
        if any(_is_inf(v) for v in hq):
            if any(_is_inf(v) and v < 0 for v in hq):
                raise EmptySetError("pontryagin_difference: Q is empty")
            raise UnboundedSetError(
                "pontryagin_difference: Q is unbounded in the direction of a facet normal"
            )
        A2, b2, E2, f2 = [A], [b - hq], [], []
        if Aeq.shape[0]:
            up = Q._support_many(Aeq, mode)
            down = Q._support_many(-Aeq, mode)
            for i in range(Aeq.shape[0]):
                width = up[i] + down[i]
                if _is_inf(width):
                    raise UnboundedSetError("pontryagin_difference: Q is unbounded")
                if (width != 0) if mode else (abs(float(width)) > 1e-9):
                    return _empty(self.dim, mode)
                E2.append(Aeq[i : i + 1])
                f2.append(np.array([beq[i] - up[i]], dtype=beq.dtype))
        return HPolytope(
            np.concatenate(A2),
            np.concatenate(b2),
            Aeq=np.concatenate(E2) if E2 else None,
            beq=np.concatenate(f2) if f2 else None,
            exact=mode,
        )

    def chebyshev_center(self) -> tuple[np.ndarray, float]:
        """The centre and radius of the largest Euclidean ball inside the set (within
        its affine hull when there are equalities). Computed in floats (norms are
        irrational), also in exact mode.

        Raises
        ------
        EmptySetError
            If the set is empty.

        Examples
        --------
        >>> from ltlcomm.geometry import box
        >>> c, r = box([0, 0], [4, 2]).chebyshev_center()
        >>> round(r, 9), round(float(c[1]), 9)
        (1.0, 1.0)
        """
        A, b, Aeq, beq = self._data(False)
        n = self.dim
        if Aeq.shape[0]:
            # norms of the rows projected onto the null space of Aeq
            _, s, vt = np.linalg.svd(Aeq)
            rank = int(np.sum(s > 1e-12 * max(1.0, s.max(initial=0.0))))
            N = vt[rank:].T
            norms = np.linalg.norm(A @ N, axis=1) if N.size else np.zeros(A.shape[0])
        else:
            norms = np.linalg.norm(A, axis=1)
        c = np.zeros(n + 1)
        c[-1] = 1.0
        res = solve_lp(
            c,
            np.concatenate([A, norms[:, None]], axis=1),
            b,
            np.concatenate([Aeq, np.zeros((Aeq.shape[0], 1))], axis=1),
            beq,
            lower=np.append(np.full(n, -np.inf), 0.0),
            upper=np.append(np.full(n, np.inf), np.inf),
            maximize=True,
        )
        if res.status == "infeasible":
            raise EmptySetError("chebyshev_center of an empty HPolytope")
        if res.status == "unbounded":
            raise UnboundedSetError("chebyshev_center: the set contains arbitrarily large balls")
        assert res.x is not None
        return res.x[:n], float(res.x[n])

    def remove_redundancy(self, *, canonical: bool = True) -> HPolytope:
        """The set without redundant inequalities.

        Parameters
        ----------
        canonical : bool
            True: the canonical form: redundant rows removed, implicit equalities found,
            each row scaled so its largest absolute coefficient is 1, rows sorted. False:
            only the redundant inequality rows are dropped; the others stay as given, in
            their order (and the equalities untouched).

        Row ``i`` is redundant when the maximum of ``a_i x`` over the other (kept) rows is
        at most ``b_i``: one linear program per row (exact in exact mode). In float mode,
        a bounded polytope of dimension at most 3 is instead reduced through its vertices
        (the facets of their convex hull); cdd's canonicalization handles equalities and
        sets without interior.

        Examples
        --------
        >>> P = HPolytope([[1, 0], [0, 1], [-1, 0], [0, -1], [1, 1]], [1, 1, 0, 0, 5])
        >>> P.remove_redundancy(canonical=False).b.tolist()
        [1.0, 1.0, 0.0, 0.0]
        """
        if not canonical:
            keep = self._irredundant_rows()
            if keep is None or keep.all():
                return self
            return HPolytope(
                self._A[keep], self._b[keep], Aeq=self._Aeq, beq=self._beq, exact=self.exact
            )
        vertices = None
        if not self.exact and self._Aeq.shape[0] == 0:
            if self.dim <= _CHEAP_VERTEX_DIM:
                if self.is_bounded() and not self.is_empty():
                    vertices = self.vertices()
            elif self._has_interior():
                keep = self._irredundant_rows()
                assert keep is not None
                A, b = _normalize_rows(self._A[keep], self._b[keep])
                return HPolytope(A, b, exact=False)
        A, b, Aeq, beq = _convert.canonicalize_h(
            self._A, self._b, self._Aeq, self._beq, exact=self.exact, vertices=vertices
        )
        A, b = _normalize_rows(A, b)
        Aeq, beq = _normalize_rows(Aeq, beq)
        return HPolytope(A, b, Aeq=Aeq, beq=beq, exact=self.exact)

    def _has_interior(self) -> bool:
        """Whether the set contains a ball (relative to its equalities) of radius > 1e-9."""
        try:
            return self.chebyshev_center()[1] > 1e-9
        except (EmptySetError, UnboundedSetError):
            return False

    def _irredundant_rows(self) -> np.ndarray | None:
        """A mask of the inequality rows to keep (one LP per row, dropping each redundant
        row before the next LP); None when the set is empty."""
        A, b = self._A, self._b
        keep = np.ones(A.shape[0], dtype=bool)
        Aeq = self._Aeq if self._Aeq.shape[0] else None
        beq = self._beq if self._Aeq.shape[0] else None
        for i in range(A.shape[0]):
            others = keep.copy()
            others[i] = False
            if not others.any():
                continue
            res = solve_lp(A[i], A[others], b[others], Aeq, beq, maximize=True, exact=self.exact)
            if res.status == "infeasible":
                return None
            if res.status != "optimal":
                continue
            assert res.value is not None
            if self.exact:
                redundant = res.value <= b[i]
            else:
                bi = float(b[i])
                redundant = float(res.value) <= bi + 1e-9 * max(1.0, abs(bi))
            if redundant:
                keep[i] = False
        return keep

    def project(self, dims: Any) -> HPolytope:
        """The projection ``{x[dims] : x in P}`` (through the generators).

        Examples
        --------
        >>> from ltlcomm.geometry import box
        >>> box([0, 1, 2], [1, 2, 3]).project([2, 0]).bounding_box()
        (array([2., 0.]), array([3., 1.]))
        """
        idx = _dims(dims, self.dim)
        pts, rays, lines = self.generators()
        if pts.shape[0] == 0:
            return _empty(len(idx), self.exact)
        A, b, Aeq, beq = _convert.generators_to_h(
            pts[:, idx], rays[:, idx], lines[:, idx], exact=self.exact
        )
        return HPolytope(A, b, Aeq=Aeq, beq=beq, exact=self.exact)

    def volume(self) -> float | Fraction:
        """The n-dimensional volume (0 for lower-dimensional sets). Through a Delaunay
        triangulation of the vertices; the simplex volumes are exact Fractions in exact
        mode.

        Raises
        ------
        UnboundedSetError
            If the set is unbounded.

        Examples
        --------
        >>> from ltlcomm.geometry import box
        >>> box([0, 0, 0], [1, 2, 3], exact=True).volume()
        Fraction(6, 1)
        """
        V = self.vertices()
        return _volume(V, self.exact)

    def sample(self, n: int, rng: np.random.Generator | int | None = None) -> np.ndarray:
        """``n`` points drawn uniformly from the set, shape ``(n, dim)``.

        Rejection from the bounding box, or, when that accepts too rarely, a simplex of a
        Delaunay triangulation chosen by volume and a uniform point in it.

        Raises
        ------
        EmptySetError, UnboundedSetError, GeometryError
            Empty, unbounded, or without interior (zero volume).
        """
        return _sample(self, n, rng)

    def equals(self, Q: LazySet, tol: float = 1e-9) -> bool:
        """Set equality, as two containments (exact, without tolerance, in exact mode)."""
        self._check_dim(Q, "Q")
        mode = self._mode(False, Q)
        if not self.subset_of_set(Q, tol=tol):
            return False
        return Q.subset_of(self, exact=mode, tol=tol)

    def subset_of_set(self, Q: LazySet, tol: float = 1e-9) -> bool:
        """``P ⊆ Q`` for any bounded set ``Q``: every vertex of ``P`` lies in ``Q``."""
        if isinstance(Q, HPolytope):
            return self.subset_of(Q, tol=tol)
        return all(Q.contains(v, tol=tol) for v in self.vertices())


# --- helpers ---------------------------------------------------------------------------


def _empty(n: int, exact: bool) -> HPolytope:
    return HPolytope(np.zeros((1, n), dtype=int), [-1], exact=exact)


def _inverse(M: np.ndarray, exact: bool) -> np.ndarray | None:
    n = M.shape[0]
    if exact:
        return exact_solve(M, fraction_array(np.eye(n, dtype=int)))
    if np.linalg.cond(M) > 1e12:
        return None
    return np.linalg.inv(M)


def _normalize_rows(A: np.ndarray, b: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    if A.shape[0] == 0:
        return A, b
    scale = np.abs(A).max(axis=1)
    scale = np.where(scale == 0, 1, scale)
    A = A / scale[:, None]
    b = b / scale
    # sort on rounded values, so float round-off does not change the order
    order = sorted(
        range(A.shape[0]),
        key=lambda i: (tuple(round(float(v), 7) for v in A[i]), round(float(b[i]), 7)),
    )
    return A[order], b[order]


def _dims(dims: Any, n: int) -> list[int]:
    idx = [int(d) for d in np.atleast_1d(np.asarray(dims))]
    if not idx or any(d < 0 or d >= n for d in idx) or len(set(idx)) != len(idx):
        raise DimensionError(f"dims={list(idx)} must be distinct indices in 0..{n - 1}")
    return idx


def _affine_rank(V: np.ndarray) -> int:
    if V.shape[0] <= 1:
        return 0
    D = to_float(V[1:] - V[0])
    return int(np.linalg.matrix_rank(D))


def _delaunay(V: np.ndarray) -> np.ndarray:
    from scipy.spatial import Delaunay

    Vf = to_float(V)
    if Vf.shape[1] == 1:
        order = np.argsort(Vf[:, 0])
        return np.array([[order[0], order[-1]]])
    return Delaunay(Vf).simplices


def _volume(V: np.ndarray, exact: bool) -> float | Fraction:
    n = V.shape[1]
    if V.shape[0] == 0 or _affine_rank(V) < n:
        return Fraction(0) if exact else 0.0
    simplices = _delaunay(V)
    fact = math.factorial(n)
    if exact:
        total = Fraction(0)
        for s in simplices:
            total += abs(exact_det(V[s[1:]] - V[s[0]]))
        return total / fact
    Vf = to_float(V)
    return float(sum(abs(np.linalg.det(Vf[s[1:]] - Vf[s[0]])) for s in simplices) / fact)


def _sample(S: LazySet, n: int, rng: np.random.Generator | int | None) -> np.ndarray:
    if isinstance(n, bool) or not isinstance(n, int | np.integer) or n < 0:
        raise GeometryError(f"sample: n must be a non-negative integer, got {n!r}")
    gen = rng if isinstance(rng, np.random.Generator) else np.random.default_rng(rng)
    V = to_float(S.vertices())
    d = S.dim
    if V.shape[0] == 0:
        raise EmptySetError("sample from an empty set")
    if _affine_rank(V) < d:
        raise GeometryError(
            f"sample needs a set with interior; this one spans fewer than {d} dimensions"
        )
    lo, hi = V.min(axis=0), V.max(axis=0)
    Hf = S.to_h()
    A, b = to_float(Hf.A), to_float(Hf.b)
    out: list[np.ndarray] = []
    got = 0
    tries = 0
    while got < n and tries < 20:
        batch = gen.uniform(lo, hi, size=(max(64, 2 * (n - got)), d))
        ok = batch[np.all(batch @ A.T <= b, axis=1)]
        tries += 1
        if tries == 1 and ok.shape[0] < 0.05 * batch.shape[0]:
            break
        out.append(ok[: n - got])
        got += out[-1].shape[0]
    if got < n:
        simplices = _delaunay(V)
        vols = np.array([abs(np.linalg.det(V[s[1:]] - V[s[0]])) for s in simplices])
        pick = gen.choice(len(simplices), size=n - got, p=vols / vols.sum())
        w = gen.exponential(size=(n - got, d + 1))
        w /= w.sum(axis=1, keepdims=True)
        pts = np.einsum("kj,kjd->kd", w, V[simplices[pick]])
        out.append(pts)
    if not out:
        return np.zeros((0, d))
    return np.concatenate(out, axis=0)[:n]
