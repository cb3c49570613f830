"""V-polytopes: convex hulls of finitely many points."""

from __future__ import annotations

from fractions import Fraction
from typing import Any

import numpy as np

from ltlcomm.errors import DimensionError, EmptySetError
from ltlcomm.geometry import _convert
from ltlcomm.geometry._numbers import NumberArray, as_matrix, as_vector, fraction_array, to_float
from ltlcomm.geometry.hpolytope import HPolytope, _empty, _sample, _volume
from ltlcomm.geometry.lazyset import LazySet, Lifted

__all__ = ["VPolytope"]


class VPolytope(LazySet):
    """``conv(points)``, one point per row; ``points`` of shape ``(0, n)`` is the empty set.

    Parameters
    ----------
    points : array_like
        Shape ``(k, n)``.
    exact : bool
        Store Fractions; answers in exact arithmetic.

    Examples
    --------
    >>> V = VPolytope([[0, 0], [2, 0], [0, 2], [0.5, 0.5]])
    >>> V.vertices().tolist()                      # the interior point is dropped
    [[0.0, 0.0], [2.0, 0.0], [0.0, 2.0]]
    >>> V.support([1, 1]), V.contains([1, 1]), V.contains([1.5, 1])
    (2.0, True, False)
    """

    def __init__(
        self, points: NumberArray, *, exact: bool = False, _irredundant: bool = False
    ) -> None:
        self.exact = bool(exact)
        P = as_matrix(points, "points", exact=self.exact)
        if P.shape[1] == 0:
            raise DimensionError(f"points must have at least one column, got shape {P.shape}")
        P.setflags(write=False)
        self._P = P
        self._cache: dict[str, Any] = {}
        if _irredundant:
            self._cache["vertices"] = P

    @property
    def points(self) -> np.ndarray:
        """The points given (rows)."""
        return self._P

    @property
    def dim(self) -> int:
        return int(self._P.shape[1])

    def __repr__(self) -> str:
        mode = ", exact" if self.exact else ""
        return f"VPolytope(dim={self.dim}, {self._P.shape[0]} points{mode})"

    def _points(self, exact: bool) -> np.ndarray:
        P = self.vertices()
        if exact == self.exact:
            return P
        key = f"pts-{exact}"
        if key not in self._cache:
            self._cache[key] = fraction_array(P) if exact else to_float(P)
        return self._cache[key]

    def is_empty(self) -> bool:
        """True when there are no points."""
        return self._P.shape[0] == 0

    def is_bounded(self) -> bool:
        """Always True."""
        return True

    def _support_many(self, D: np.ndarray, exact: bool) -> np.ndarray:
        if self.is_empty():
            return np.array([float("-inf")] * D.shape[0], dtype=object if exact else float)
        vals = (D @ self._points(exact).T).max(axis=1)
        return np.array(list(vals), dtype=object) if exact else vals.astype(float)

    def support_vector(self, d: NumberArray) -> np.ndarray:
        """The point maximizing ``d . x`` (the first one on ties).

        Raises
        ------
        EmptySetError
        """
        dv = as_vector(d, "d", exact=self.exact, size=self.dim)
        if self.is_empty():
            raise EmptySetError("support_vector of an empty VPolytope")
        P = self.vertices()
        return P[int(np.argmax(P @ dv))].copy()

    def _cheap_support_vector(self, d: np.ndarray) -> np.ndarray | None:
        if self.is_empty():
            return None
        P = self._points(False)
        return P[int(np.argmax(P @ d))]

    def _witness(self, exact: bool) -> np.ndarray | None:
        if self.is_empty():
            return None
        P = self._points(exact)
        return P.sum(axis=0) / P.shape[0]

    def _lifted(self, exact: bool) -> Lifted:
        P = self._points(exact)
        k = P.shape[0]
        ones = np.ones((1, k))
        return Lifted(
            P.T,
            fraction_array(np.zeros(self.dim)) if exact else np.zeros(self.dim),
            fraction_array(np.zeros((0, k))) if exact else np.zeros((0, k)),
            fraction_array(np.zeros(0)) if exact else np.zeros(0),
            fraction_array(ones) if exact else ones,
            fraction_array(np.ones(1)) if exact else np.ones(1),
            np.zeros(k),
            np.full(k, np.inf),
        )

    def vertices(self) -> np.ndarray:
        """The points that are vertices of the hull (cdd's redundancy removal; cached)."""
        if "vertices" not in self._cache:
            v = _convert.canonicalize_v(self._P, exact=self.exact)
            v.setflags(write=False)
            self._cache["vertices"] = v
        return self._cache["vertices"]

    def to_v(self) -> VPolytope:
        """This polytope."""
        return self

    def to_h(self) -> HPolytope:
        """The H-representation through cdd (equalities when lower-dimensional)."""
        if "h" not in self._cache:
            if self.is_empty():
                self._cache["h"] = _empty(self.dim, self.exact)
            else:
                V = self.vertices()
                A, b, Aeq, beq = _convert.generators_to_h(V, exact=self.exact)
                H = HPolytope(A, b, Aeq=Aeq, beq=beq, exact=self.exact)
                # the vertices are known: no enumeration needed later (support vectors
                # in any dimension come from them)
                H._cache["gens"] = (V, V[:0], V[:0])
                self._cache["h"] = H
        return self._cache["h"]

    def affine_map(self, M: NumberArray, t: NumberArray | None = None) -> VPolytope:
        """``{M x + t}``: the points mapped."""
        Mm = as_matrix(M, "M", exact=self.exact, cols=self.dim)
        P = self.vertices() @ Mm.T
        if t is not None:
            P = P + as_vector(t, "t", exact=self.exact, size=Mm.shape[0])
        return VPolytope(P, exact=self.exact)

    def translate(self, t: NumberArray) -> VPolytope:
        """``{x + t}``."""
        return VPolytope(
            self.vertices() + as_vector(t, "t", exact=self.exact, size=self.dim),
            exact=self.exact,
            _irredundant=True,
        )

    def minkowski_sum(self, Q: LazySet) -> VPolytope:
        """``conv(P) ⊕ Q`` explicitly: all pairwise sums of vertices, redundancy removed."""
        self._check_dim(Q, "Q")
        mode = self._mode(False, Q)
        P1 = self._points(mode)
        P2 = Q.vertices()
        P2 = fraction_array(P2) if mode else to_float(P2)
        sums = (P1[:, None, :] + P2[None, :, :]).reshape(-1, self.dim)
        return VPolytope(sums, exact=mode)

    def convex_hull(self, Q: VPolytope) -> VPolytope:
        """``conv(P ∪ Q)``."""
        self._check_dim(Q, "Q")
        mode = self._mode(False, Q)
        return VPolytope(np.concatenate([self._points(mode), Q._points(mode)]), exact=mode)

    def volume(self) -> float | Fraction:
        """The n-dimensional volume (see :meth:`HPolytope.volume`)."""
        return _volume(self.vertices(), self.exact)

    def sample(self, n: int, rng: np.random.Generator | int | None = None) -> np.ndarray:
        """``n`` uniform points (see :meth:`HPolytope.sample`)."""
        return _sample(self, n, rng)

    def equals(self, Q: LazySet, tol: float = 1e-9) -> bool:
        """Set equality (exact in exact mode)."""
        return self.to_h().equals(Q, tol=tol)
