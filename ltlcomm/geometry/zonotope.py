"""Zonotopes ``{c + G xi : xi in [-1, 1]^g}``, with a closed-form support function."""

from __future__ import annotations

from typing import Any

import numpy as np

from ltlcomm.errors import GeometryError
from ltlcomm.geometry import _convert
from ltlcomm.geometry._numbers import NumberArray, as_matrix, as_vector, fraction_array, to_float
from ltlcomm.geometry.hpolytope import HPolytope
from ltlcomm.geometry.lazyset import LazySet, Lifted
from ltlcomm.geometry.vpolytope import VPolytope

__all__ = ["Zonotope"]


class Zonotope(LazySet):
    """The zonotope ``c ⊕ G [-1, 1]^g``: a Minkowski sum of segments.

    ``h(d) = d . c + sum_j |d . g_j|``; a Minkowski sum of zonotopes concatenates the
    generators and a linear image maps them, so both stay cheap.

    Parameters
    ----------
    center : array_like
        Shape ``(n,)``.
    generators : array_like
        Shape ``(n, g)``.
        One generator per column (``g = 0`` is the single point ``c``).
    exact : bool

    Examples
    --------
    >>> Z = Zonotope([0, 0], [[1, 1], [0, 1]])   # generators (1, 0) and (1, 1)
    >>> Z.support([1, 0]), Z.support([0, 1])
    (2.0, 1.0)
    >>> len(Z.vertices())
    4
    """

    def __init__(
        self, center: NumberArray, generators: NumberArray | None = None, *, exact: bool = False
    ) -> None:
        self.exact = bool(exact)
        c = as_vector(center, "center", exact=self.exact)
        n = c.shape[0]
        if n == 0:
            raise GeometryError("center must have at least one entry")
        if generators is None:
            G = fraction_array(np.zeros((n, 0))) if self.exact else np.zeros((n, 0))
        else:
            G = as_matrix(generators, "generators", exact=self.exact, rows=n)
        c.setflags(write=False)
        G.setflags(write=False)
        self._c, self._G = c, G
        self._cache: dict[str, Any] = {}

    @classmethod
    def from_box(cls, H: HPolytope | tuple[Any, Any], *, exact: bool | None = None) -> Zonotope:
        """The zonotope equal to an axis-aligned box (an HPolytope made by ``box`` or any
        polytope whose rows are coordinate bounds, or a pair ``(lo, hi)``).

        Raises
        ------
        GeometryError
            If ``H`` is not a non-empty box.
        """
        if isinstance(H, HPolytope):
            mode = H.exact if exact is None else exact
            bounds = H._box_bounds(mode)
            if bounds is None:
                raise GeometryError(
                    f"Zonotope.from_box needs an axis-aligned non-empty box, got {H!r}"
                )
            lo, hi = bounds
        else:
            mode = bool(exact)
            lo = as_vector(H[0], "lo", exact=mode)
            hi = as_vector(H[1], "hi", exact=mode, size=lo.shape[0])
        r = (hi - lo) / 2
        keep = [j for j in range(r.shape[0]) if r[j] != 0]
        G = np.zeros((r.shape[0], len(keep)), dtype=object if mode else float)
        for col, j in enumerate(keep):
            G[:, col] = 0
            G[j, col] = r[j]
        if mode:
            G = fraction_array(G)
        return cls((lo + hi) / 2, G, exact=mode)

    @property
    def center(self) -> np.ndarray:
        """The centre ``c``."""
        return self._c

    @property
    def generators(self) -> np.ndarray:
        """The generator matrix ``G`` (one generator per column)."""
        return self._G

    @property
    def dim(self) -> int:
        return int(self._c.shape[0])

    @property
    def order(self) -> int:
        """The number of generators ``g``."""
        return int(self._G.shape[1])

    def __repr__(self) -> str:
        mode = ", exact" if self.exact else ""
        return f"Zonotope(dim={self.dim}, {self.order} generators{mode})"

    def _data(self, exact: bool) -> tuple[np.ndarray, np.ndarray]:
        if exact == self.exact:
            return self._c, self._G
        key = f"data-{exact}"
        if key not in self._cache:
            conv = fraction_array if exact else to_float
            self._cache[key] = (conv(self._c), conv(self._G))
        return self._cache[key]

    def is_empty(self) -> bool:
        """Always False."""
        return False

    def is_bounded(self) -> bool:
        """Always True."""
        return True

    def _support_many(self, D: np.ndarray, exact: bool) -> np.ndarray:
        c, G = self._data(exact)
        out = D @ c
        if G.shape[1]:
            out = out + np.abs(D @ G).sum(axis=1)
        return out

    def support_vector(self, d: NumberArray) -> np.ndarray:
        """``c + G sign(G^T d)`` (generators orthogonal to ``d`` contribute 0)."""
        dv = as_vector(d, "d", exact=self.exact, size=self.dim)
        s = self._G.T @ dv
        sign = np.array([1 if v > 0 else (-1 if v < 0 else 0) for v in s], dtype=int)
        return self._c + self._G @ sign

    def _cheap_support_vector(self, d: np.ndarray) -> np.ndarray | None:
        c, G = self._data(False)
        return c + G @ np.sign(G.T @ d)

    def _witness(self, exact: bool) -> np.ndarray | None:
        return self._data(exact)[0]

    def _lifted(self, exact: bool) -> Lifted:
        c, G = self._data(exact)
        g = G.shape[1]
        z = fraction_array(np.zeros((0, g))) if exact else np.zeros((0, g))
        e = fraction_array(np.zeros(0)) if exact else np.zeros(0)
        return Lifted(G, c, z, e, z, e, -np.ones(g), np.ones(g))

    def vertices(self) -> np.ndarray:
        """The vertices (segments added one at a time, redundancy removed after each)."""
        if "vertices" not in self._cache:
            pts = self._c.reshape(1, -1)
            for j in range(self.order):
                g = self._G[:, j]
                pts = np.concatenate([pts + g, pts - g])
                pts = _convert.canonicalize_v(pts, exact=self.exact)
            pts.setflags(write=False)
            self._cache["vertices"] = pts
        return self._cache["vertices"]

    def to_v(self) -> VPolytope:
        """The zonotope as a V-polytope."""
        return VPolytope(self.vertices(), exact=self.exact, _irredundant=True)

    def to_h(self) -> HPolytope:
        """The zonotope as an H-polytope (through its vertices)."""
        return self.to_v().to_h()

    def affine_map(self, M: NumberArray, t: NumberArray | None = None) -> Zonotope:
        """``{M x + t}`` = ``Zonotope(M c + t, M G)``."""
        Mm = as_matrix(M, "M", exact=self.exact, cols=self.dim)
        c = Mm @ self._c
        if t is not None:
            c = c + as_vector(t, "t", exact=self.exact, size=Mm.shape[0])
        return Zonotope(c, Mm @ self._G, exact=self.exact)

    def translate(self, t: NumberArray) -> Zonotope:
        """``{x + t}``."""
        return Zonotope(
            self._c + as_vector(t, "t", exact=self.exact, size=self.dim),
            self._G,
            exact=self.exact,
        )

    def minkowski_sum(self, Q: Zonotope) -> Zonotope:
        """``Z ⊕ Q`` for a zonotope ``Q``: centres added, generators concatenated."""
        self._check_dim(Q, "Q")
        mode = self._mode(False, Q)
        c1, G1 = self._data(mode)
        c2, G2 = Q._data(mode)
        return Zonotope(c1 + c2, np.concatenate([G1, G2], axis=1), exact=mode)
