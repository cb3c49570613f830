"""Lazy reachable sets: ``c + sum_j M_j P_j ⊕ Z`` without computing the Minkowski sum.

The uncertain sets of the paper, (14) inside the RRT tree and (23) along the final path,
are

    X_l = x̂_l + Phi_l (X_0 - x̂_0) ⊕ sum_{l' = 0}^{l-1} A^{l'} W,
    Phi_l = A^l + sum_{l' = 1}^{l} A^{l'-1} B K,

where ``X_0`` is itself such a set (the region ``R_i`` at the root). A
:class:`ReachSet` keeps exactly this structure: a centre ``c``, polytopic *terms*
``(M_j, P_j)`` (linear images of polytopes, e.g. ``Phi_l R_i``) and one zonotope part
``Z = G [-1, 1]^g`` into which every box or zonotope summand is folded (a linear image of a
box is a zonotope, and a sum of zonotopes concatenates generators). Its support function
is a sum of closed forms (boxes, zonotopes), vertex maxima (polytopes with few vertices)
and LPs (the rest), so ``subset_of`` costs one support evaluation per facet and
``disjoint_from`` one LP, both in the dimension of the state, never in the (exponential)
number of vertices of the explicit sum.

:class:`DisturbanceSums` computes the disturbance parts ``D_l = sum_{l'<l} A^{l'} W``
incrementally (``D_{l+1}`` appends the generators ``A^l G_W`` of ``D_l``), and
:func:`uncertain_set` is the map (14) itself.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ltlcomm.errors import DimensionError, GeometryError
from ltlcomm.geometry._numbers import NumberArray, as_matrix, as_vector, fraction_array, to_float
from ltlcomm.geometry.hpolytope import HPolytope
from ltlcomm.geometry.lazyset import LazySet, Lifted, _is_inf
from ltlcomm.geometry.vpolytope import VPolytope
from ltlcomm.geometry.zonotope import Zonotope

__all__ = ["DisturbanceSums", "ReachSet", "uncertain_set"]


def _conv(a: np.ndarray, exact: bool) -> np.ndarray:
    if exact:
        return a if a.dtype == object else fraction_array(a)
    return a if a.dtype != object else to_float(a)


class ReachSet(LazySet):
    """The lazy set ``c + sum_j M_j P_j ⊕ G [-1, 1]^g``.

    Build it with :meth:`from_set` and grow it with :meth:`affine_map`,
    :meth:`minkowski_sum` and :meth:`translate`; every operation returns a new ReachSet
    and shares the (read-only) parts.

    Parameters
    ----------
    center : array_like
        Shape ``(n,)``.
    terms : sequence of (M_j, P_j)
        ``M_j`` of shape ``(n, P_j.dim)``, ``P_j`` an HPolytope, VPolytope or Zonotope.
    generators : array_like, optional
        Shape ``(n, g)``.
        The zonotope part.
    exact : bool
        Answers in exact arithmetic (every number converted to a Fraction).

    Examples
    --------
    >>> from ltlcomm.geometry import box
    >>> R = ReachSet.from_set(box([-1, -1], [1, 1]))
    >>> X = R.affine_map([[1, 1], [0, 1]]).minkowski_sum(box([-0.1, -0.1], [0.1, 0.1]))
    >>> round(X.support([1, 0]), 9)      # 2 from the sheared square, 0.1 from the box
    2.1
    >>> X.subset_of(box([-3, -3], [3, 3])), X.disjoint_from(box([2.2, -3], [3, 3]))
    (True, True)
    """

    def __init__(
        self,
        center: NumberArray,
        terms: Any = (),
        generators: NumberArray | None = None,
        *,
        exact: bool = False,
    ) -> None:
        self.exact = bool(exact)
        c = as_vector(center, "center", exact=self.exact)
        n = c.shape[0]
        if n == 0:
            raise DimensionError("ReachSet: center must have at least one entry")
        parts = []
        for j, (M, P) in enumerate(terms):
            if not isinstance(P, HPolytope | VPolytope | Zonotope):
                raise GeometryError(
                    f"terms[{j}]: the set must be an HPolytope, VPolytope or Zonotope, "
                    f"got {type(P).__name__}"
                )
            Mm = as_matrix(M, f"terms[{j}] matrix", exact=self.exact, rows=n, cols=P.dim)
            Mm.setflags(write=False)
            parts.append((Mm, P))
        if generators is None:
            G = fraction_array(np.zeros((n, 0))) if self.exact else np.zeros((n, 0))
        else:
            G = as_matrix(generators, "generators", exact=self.exact, rows=n)
        c.setflags(write=False)
        G.setflags(write=False)
        self._c = c
        self._terms: tuple[tuple[np.ndarray, LazySet], ...] = tuple(parts)
        self._G = G
        self._cache: dict[str, Any] = {}

    @classmethod
    def _raw(cls, c: np.ndarray, terms: tuple, G: np.ndarray, exact: bool) -> ReachSet:
        # trusted constructor for internal use (arrays already validated)
        obj = cls.__new__(cls)
        obj.exact = exact
        c.setflags(write=False)
        G.setflags(write=False)
        obj._c, obj._terms, obj._G = c, terms, G
        obj._cache = {}
        return obj

    @classmethod
    def from_set(cls, B: LazySet, *, exact: bool | None = None) -> ReachSet:
        """The ReachSet equal to ``B`` (a box or zonotope becomes the zonotope part, any
        other polytope a term ``(I, B)``, a ReachSet is returned as is)."""
        mode = B.exact if exact is None else bool(exact)
        n = B.dim
        zero = fraction_array(np.zeros(n)) if mode else np.zeros(n)
        if isinstance(B, ReachSet):
            return B if mode == B.exact else B._converted(mode)
        if isinstance(B, HPolytope) and B._box_bounds(mode) is not None:
            B = Zonotope.from_box(B, exact=mode)
        if isinstance(B, Zonotope):
            c, G = B._data(mode)
            return cls._raw(c.copy(), (), G.copy(), mode)
        if not isinstance(B, HPolytope | VPolytope):
            raise GeometryError(f"ReachSet.from_set: unsupported set type {type(B).__name__}")
        eye = np.eye(n)
        return cls._raw(zero, ((_conv(eye, mode), B),), _conv(np.zeros((n, 0)), mode), mode)

    def _converted(self, exact: bool) -> ReachSet:
        terms = tuple((_conv(M, exact), P) for M, P in self._terms)
        return ReachSet._raw(_conv(self._c, exact), terms, _conv(self._G, exact), exact)

    # --- data -------------------------------------------------------------------------

    @property
    def dim(self) -> int:
        return int(self._c.shape[0])

    @property
    def center(self) -> np.ndarray:
        """The translation ``c``."""
        return self._c

    @property
    def terms(self) -> tuple[tuple[np.ndarray, LazySet], ...]:
        """The polytopic terms ``(M_j, P_j)``."""
        return self._terms

    @property
    def generators(self) -> np.ndarray:
        """The generators of the zonotope part, one per column."""
        return self._G

    def __repr__(self) -> str:
        mode = ", exact" if self.exact else ""
        return (
            f"ReachSet(dim={self.dim}, {len(self._terms)} polytope terms, "
            f"{self._G.shape[1]} zonotope generators{mode})"
        )

    def _parts(
        self, exact: bool
    ) -> tuple[np.ndarray, list[tuple[np.ndarray, LazySet]], np.ndarray]:
        if exact == self.exact:
            return self._c, list(self._terms), self._G
        key = f"parts-{exact}"
        if key not in self._cache:
            self._cache[key] = (
                _conv(self._c, exact),
                [(_conv(M, exact), P) for M, P in self._terms],
                _conv(self._G, exact),
            )
        return self._cache[key]

    # --- support ----------------------------------------------------------------------

    def _support_many(self, D: np.ndarray, exact: bool) -> np.ndarray:
        c, terms, G = self._parts(exact)
        out = D @ c
        if G.shape[1]:
            out = out + np.abs(D @ G).sum(axis=1)
        for M, P in terms:
            vals = P._support_many(D @ M, exact)
            if exact:
                out = np.array(
                    [_add_extended(v, w) for v, w in zip(out, vals, strict=True)], dtype=object
                )
            else:
                out = out + np.asarray(vals, dtype=float)
        return out

    def support_vector(self, d: NumberArray) -> np.ndarray:
        """A maximizer: the sum of the parts' maximizers."""
        dv = as_vector(d, "d", exact=self.exact, size=self.dim)
        x = self._c.copy()
        if self._G.shape[1]:
            s = self._G.T @ dv
            sign = np.array([1 if v > 0 else (-1 if v < 0 else 0) for v in s], dtype=int)
            x = x + self._G @ sign
        for M, P in self._terms:
            y = P.support_vector(_conv(M.T @ dv, P.exact))
            x = x + M @ _conv(np.asarray(y), self.exact)
        return x

    def _cheap_support_vector(self, d: np.ndarray) -> np.ndarray | None:
        c, terms, G = self._parts(False)
        x = c + G @ np.sign(G.T @ d) if G.shape[1] else c.copy()
        for M, P in terms:
            y = P._cheap_support_vector(M.T @ d)
            if y is None:
                return None
            x = x + M @ y
        return x

    def _witness(self, exact: bool) -> np.ndarray | None:
        c, terms, _ = self._parts(exact)
        x = c
        for M, P in terms:
            w = P._witness(exact)
            if w is None:
                return None
            x = x + M @ _conv(np.asarray(w), exact)
        return x

    def _lifted(self, exact: bool) -> Lifted:
        key = f"lifted-{exact}"
        if key in self._cache:
            return self._cache[key]
        c, terms, G = self._parts(exact)
        g = G.shape[1]
        Ts = [G]
        t = c.copy()
        blocks_G: list[np.ndarray] = []
        blocks_h: list[np.ndarray] = []
        blocks_E: list[np.ndarray] = []
        blocks_f: list[np.ndarray] = []
        los = [-np.ones(g)]
        his = [np.ones(g)]
        sizes = [g]
        for M, P in terms:
            L = P._lifted(exact)
            Ts.append(M @ L.T)
            t = t + M @ L.t
            blocks_G.append(L.G)
            blocks_h.append(L.h)
            blocks_E.append(L.E)
            blocks_f.append(L.f)
            los.append(L.lo)
            his.append(L.hi)
            sizes.append(L.T.shape[1])
        k = sum(sizes)
        offs = np.cumsum([0, *sizes])
        dtype = object if exact else float

        def stack(blocks: list[np.ndarray]) -> np.ndarray:
            rows = sum(b.shape[0] for b in blocks)
            out = np.zeros((rows, k), dtype=dtype)
            if exact:
                out[:] = fraction_array(np.zeros((rows, k)))
            r = 0
            for j, bl in enumerate(blocks):
                out[r : r + bl.shape[0], offs[j + 1] : offs[j + 2]] = bl
                r += bl.shape[0]
            return out

        zero = fraction_array(np.zeros(0)) if exact else np.zeros(0)
        L = Lifted(
            np.concatenate(Ts, axis=1),
            t,
            stack(blocks_G),
            np.concatenate(blocks_h) if blocks_h else zero,
            stack(blocks_E),
            np.concatenate(blocks_f) if blocks_f else zero,
            np.concatenate(los),
            np.concatenate(his),
        )
        self._cache[key] = L
        return L

    def is_empty(self) -> bool:
        """True when a polytopic term is empty."""
        return any(P.is_empty() for _, P in self._terms)

    def is_bounded(self) -> bool:
        """True when every term is bounded."""
        return all(P.is_bounded() for _, P in self._terms)

    # --- lazy operations --------------------------------------------------------------

    def affine_map(self, M: NumberArray, t: NumberArray | None = None) -> ReachSet:
        """``{M x + t}``: maps the centre, the term matrices and the generators."""
        Mm = as_matrix(M, "M", exact=self.exact, cols=self.dim)
        p = Mm.shape[0]
        c = Mm @ self._c
        if t is not None:
            c = c + as_vector(t, "t", exact=self.exact, size=p)
        terms = tuple((Mm @ Mj, P) for Mj, P in self._terms)
        return ReachSet._raw(c, terms, Mm @ self._G, self.exact)

    def translate(self, t: NumberArray) -> ReachSet:
        """``{x + t}``."""
        tv = as_vector(t, "t", exact=self.exact, size=self.dim)
        return ReachSet._raw(self._c + tv, self._terms, self._G, self.exact)

    def minkowski_sum(self, X: LazySet) -> ReachSet:
        """``S ⊕ X`` lazily: a zonotope or box is folded into the zonotope part
        (generators concatenated), a ReachSet merged, any other polytope appended as a
        term ``(I, X)``."""
        self._check_dim(X, "X")
        mode = self.exact
        other = ReachSet.from_set(X, exact=mode)
        c = self._c + other._c
        G = np.concatenate([self._G, other._G], axis=1)
        return ReachSet._raw(c, self._terms + other._terms, G, mode)

    # --- explicit conversions (small cases only) ---------------------------------------

    def vertices(self) -> np.ndarray:
        """The vertices of the explicit Minkowski sum (exponential in general: for tests,
        plots and small cases)."""
        return self.to_v().points

    def to_v(self) -> VPolytope:
        """The explicit V-polytope (vertex enumeration of every part, pairwise sums with
        redundancy removal after each part)."""
        if "v" not in self._cache:
            V = VPolytope(self._c.reshape(1, -1), exact=self.exact)
            V = V.minkowski_sum(Zonotope(np.zeros(self.dim), self._G, exact=self.exact))
            for M, P in self._terms:
                W = VPolytope(_conv(P.vertices(), self.exact) @ M.T, exact=self.exact)
                V = V.minkowski_sum(W)
            self._cache["v"] = VPolytope(V.vertices(), exact=self.exact, _irredundant=True)
        return self._cache["v"]

    def to_h(self) -> HPolytope:
        """The explicit H-polytope (through :meth:`to_v`)."""
        return self.to_v().to_h()

    def to_zonotope(self) -> Zonotope:
        """The set as a Zonotope (only when there are no polytopic terms).

        Raises
        ------
        GeometryError
            If a polytopic term is present.
        """
        if self._terms:
            raise GeometryError("to_zonotope: this ReachSet has polytopic terms")
        return Zonotope(self._c, self._G, exact=self.exact)


def _add_extended(v: Any, w: Any) -> Any:
    """``v + w`` with -inf (empty) absorbing and +inf (unbounded) next."""
    if (_is_inf(v) and v < 0) or (_is_inf(w) and w < 0):
        return float("-inf")
    if _is_inf(v) or _is_inf(w):
        return float("inf")
    return v + w


class DisturbanceSums:
    """The disturbance parts ``D_l = sum_{l'=0}^{l-1} A^{l'} W`` of (14), incrementally.

    ``sums[l]`` is ``D_l`` as a ReachSet (``D_0 = {0}``); going from ``l`` to ``l+1``
    costs one product ``A · (A^{l-1} G_W)`` for a box or zonotope ``W`` (generators
    appended), or one more term ``(A^l, W)`` for a general polytope. Powers ``A^l`` are
    cached too (:meth:`power`).

    Parameters
    ----------
    A : array_like
        Shape ``(n, n)``.
    W : HPolytope, VPolytope or Zonotope in ``R^n``
    exact : bool, optional
        Defaults to ``W.exact``.

    Examples
    --------
    >>> from ltlcomm.geometry import box
    >>> sums = DisturbanceSums([[1, 1], [0, 1]], box([-1, -1], [1, 1]))
    >>> sums[0].support([1, 0]), sums[1].support([1, 0]), sums[2].support([1, 0])
    (0.0, 1.0, 3.0)
    """

    def __init__(self, A: NumberArray, W: LazySet, *, exact: bool | None = None) -> None:
        self.exact = W.exact if exact is None else bool(exact)
        self._A = as_matrix(A, "A", exact=self.exact, rows=W.dim, cols=W.dim)
        self.W = W
        self.n = W.dim
        eye = np.eye(self.n)
        self._powers = [_conv(eye, self.exact)]
        base = ReachSet.from_set(W, exact=self.exact)
        self._box = not base.terms  # W folded into generators
        self._WG = base.generators
        self._Wc = base.center
        g = self._WG.shape[1]
        self._g = g
        self._Gbuf = np.zeros((self.n, 0), dtype=object if self.exact else float)
        self._centers = [_conv(np.zeros(self.n), self.exact)]
        self._sets: list[ReachSet] = []

    @property
    def A(self) -> np.ndarray:
        """The matrix ``A``."""
        return self._A

    def power(self, l: int) -> np.ndarray:
        """``A^l`` (cached)."""
        if l < 0:
            raise GeometryError(f"power: l must be >= 0, got {l}")
        while len(self._powers) <= l:
            self._powers.append(self._A @ self._powers[-1])
        return self._powers[l]

    def __getitem__(self, l: int) -> ReachSet:
        if isinstance(l, bool) or not isinstance(l, int | np.integer) or l < 0:
            raise GeometryError(f"DisturbanceSums index must be an integer >= 0, got {l!r}")
        while len(self._sets) <= l:
            self._extend()
        return self._sets[int(l)]

    def _extend(self) -> None:
        k = len(self._sets)  # build D_k
        if k == 0:
            zero = _conv(np.zeros(self.n), self.exact)
            self._sets.append(
                ReachSet._raw(zero, (), _conv(np.zeros((self.n, 0)), self.exact), self.exact)
            )
            return
        prev = self._sets[-1]
        Ak = self.power(k - 1)  # the new summand is A^{k-1} W
        center = prev.center + Ak @ self._Wc
        if self._box:
            if self._Gbuf.shape[1] < k * self._g:
                # grow the buffer geometrically so that slices stay cheap
                cap = max(2 * self._Gbuf.shape[1], k * self._g)
                buf = np.zeros((self.n, cap), dtype=object if self.exact else float)
                buf[:, : self._Gbuf.shape[1]] = self._Gbuf
                self._Gbuf = buf
            start = (k - 1) * self._g
            self._Gbuf[:, start : start + self._g] = Ak @ self._WG
            G = self._Gbuf[:, : k * self._g].copy()
            self._sets.append(ReachSet._raw(center, (), G, self.exact))
        else:
            base = ReachSet.from_set(self.W, exact=self.exact)
            new_terms = tuple((Ak @ M, P) for M, P in base.terms)
            G = np.concatenate([prev.generators, Ak @ self._WG], axis=1)
            self._sets.append(ReachSet._raw(center, prev.terms + new_terms, G, self.exact))


def uncertain_set(
    X0: LazySet,
    x0_hat: NumberArray,
    x_hat: NumberArray,
    Phi: NumberArray,
    disturbance: LazySet | None = None,
) -> ReachSet:
    """The set (14): ``x_hat + Phi (X0 - x0_hat) ⊕ disturbance``.

    Parameters
    ----------
    X0 : LazySet
        The uncertain set at the start of the hold (a ReachSet, a region, ...).
    x0_hat, x_hat : array_like
        Shape ``(n,)``.
        Nominal states at the start and at step ``l``.
    Phi : array_like
        Shape ``(n, n)``.
        ``A^l + sum_{l'=1}^{l} A^{l'-1} B K``.
    disturbance : LazySet, optional
        ``sum_{l'<l} A^{l'} W``, e.g. ``DisturbanceSums(A, W)[l]``.

    Examples
    --------
    >>> from ltlcomm.geometry import box
    >>> X0 = box([0, 0], [1, 1])
    >>> X1 = uncertain_set(X0, [0.5, 0.5], [2, 0], 0.5 * np.eye(2), box([-0.1, -0.1], [0.1, 0.1]))
    >>> [round(float(v), 9) for v in X1.bounding_box()[1]]
    [2.35, 0.35]
    """
    R = ReachSet.from_set(X0)
    Pm = as_matrix(Phi, "Phi", exact=R.exact, rows=R.dim, cols=R.dim)
    x0 = as_vector(x0_hat, "x0_hat", exact=R.exact, size=R.dim)
    xl = as_vector(x_hat, "x_hat", exact=R.exact, size=R.dim)
    out = R.affine_map(Pm, xl - Pm @ x0)
    if disturbance is not None:
        out = out.minkowski_sum(disturbance)
    return out
