"""The one set interface shared by every set of the geometry layer (LazySets.jl style).

A :class:`LazySet` is a convex, closed set given by its support function
``h_S(d) = max {d . x : x in S}`` and by a *lifted* polyhedral description

    S = { T z + t :  G z <= h,  E z = f,  lo <= z <= hi },

which every set has (an H-polytope is ``z = x``; a V-polytope is ``z = lambda``, the convex
weights; a zonotope is ``z = xi`` in ``[-1, 1]^g``; a lazy sum stacks its parts). From these
two the base class derives the common operations:

- ``subset_of(H)``: one support evaluation per facet of ``H`` (vectorised,
  :meth:`support_many`), exact in exact mode;
- ``disjoint_from(H)``: cheap separating-facet and bounding-box tests, then one LP over the
  lifted description;
- ``contains(x)``, ``is_empty()``: one LP; ``bounding_box()``: ``2 n`` support values.
"""

from __future__ import annotations

import math
from abc import ABC, abstractmethod
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from ltlcomm.errors import DimensionError, EmptySetError, SolverError, UnboundedSetError
from ltlcomm.geometry._numbers import NumberArray, as_matrix, as_vector, fraction_array, to_float
from ltlcomm.geometry.lp import solve_lp

if TYPE_CHECKING:  # pragma: no cover
    from matplotlib.axes import Axes

    from ltlcomm.geometry.hpolytope import HPolytope
    from ltlcomm.geometry.vpolytope import VPolytope

__all__ = ["LazySet", "Lifted"]


@dataclass(frozen=True)
class Lifted:
    """``{T z + t : G z <= h, E z = f, lo <= z <= hi}``; lo/hi are floats (may be inf)."""

    T: np.ndarray
    t: np.ndarray
    G: np.ndarray
    h: np.ndarray
    E: np.ndarray
    f: np.ndarray
    lo: np.ndarray
    hi: np.ndarray


def _is_inf(v: Any) -> bool:
    return isinstance(v, float) and math.isinf(v)


def _leq(value: Any, bound: Any, tol: float, exact: bool) -> bool:
    if _is_inf(value):
        return value < 0
    if exact:
        return bool(value <= bound)
    return bool(float(value) <= float(bound) + tol)


class LazySet(ABC):
    """Abstract base: a closed convex set in ``R^dim`` with a support function.

    Subclasses implement :attr:`dim`, :meth:`_support_many`, :meth:`support_vector`,
    :meth:`_lifted`, :meth:`to_v`, :meth:`affine_map`; the rest follows.
    """

    exact: bool = False

    # --- to implement -----------------------------------------------------------------

    @property
    @abstractmethod
    def dim(self) -> int:
        """The ambient dimension ``n``."""

    @abstractmethod
    def _support_many(self, D: np.ndarray, exact: bool) -> np.ndarray:
        """Support values for the rows of ``D`` (already validated, in the given mode)."""

    @abstractmethod
    def support_vector(self, d: NumberArray) -> np.ndarray:
        """A point of the set that maximizes ``d . x``."""

    @abstractmethod
    def _lifted(self, exact: bool) -> Lifted:
        """The lifted polyhedral description (see the module docstring)."""

    @abstractmethod
    def to_v(self) -> VPolytope:
        """The set as a V-polytope (bounded sets only)."""

    @abstractmethod
    def affine_map(self, M: NumberArray, t: NumberArray | None = None) -> LazySet:
        """The image ``{M x + t : x in S}``."""

    # --- derived ----------------------------------------------------------------------

    def support(self, d: NumberArray) -> Any:
        """The support function ``max {d . x : x in S}`` (``inf`` if unbounded in ``d``,
        ``-inf`` if the set is empty); a Fraction in exact mode."""
        dv = as_vector(d, "d", exact=self.exact, size=self.dim)
        value = self._support_many(dv.reshape(1, -1), self.exact)[0]
        return value if self.exact else float(value)

    def support_many(self, D: NumberArray) -> np.ndarray:
        """Support values for every row of ``D`` (shape ``(k, dim)``) -> shape ``(k,)``."""
        Dm = as_matrix(D, "D", exact=self.exact, cols=self.dim)
        return self._support_many(Dm, self.exact)

    def _mode(self, exact: bool, *others: LazySet) -> bool:
        return bool(exact or self.exact or any(o.exact for o in others))

    def _check_dim(self, other: LazySet, name: str) -> None:
        if other.dim != self.dim:
            raise DimensionError(
                f"{name} has dimension {other.dim}, but this {type(self).__name__} has "
                f"dimension {self.dim}"
            )

    def is_empty(self) -> bool:
        """True when the set has no point (one feasibility LP; exact in exact mode)."""
        L = self._lifted(self.exact)
        k = L.T.shape[1]
        zero = fraction_array(np.zeros(k)) if self.exact else np.zeros(k)
        res = solve_lp(zero, L.G, L.h, L.E, L.f, lower=L.lo, upper=L.hi, exact=self.exact)
        return res.status == "infeasible"

    def is_bounded(self) -> bool:
        """True when every support value in the ``2 n`` coordinate directions is finite."""
        eye = np.eye(self.dim)
        vals = self._support_many(
            fraction_array(np.vstack([eye, -eye])) if self.exact else np.vstack([eye, -eye]),
            self.exact,
        )
        return not any(_is_inf(v) and v > 0 for v in vals)

    def contains(self, x: NumberArray, tol: float = 1e-9) -> bool:
        """Whether the point ``x`` lies in the set (within ``tol``; exactly in exact mode).

        One LP over the lifted description: in float mode it minimizes the largest
        coordinate distance ``|T z + t - x|_inf`` and compares it with ``tol``.
        """
        xv = as_vector(x, "x", exact=self.exact, size=self.dim)
        L = self._lifted(self.exact)
        n, k = L.T.shape
        if self.exact:
            res = solve_lp(
                fraction_array(np.zeros(k)),
                L.G,
                L.h,
                np.concatenate([L.E, L.T], axis=0),
                np.concatenate([L.f, xv - L.t]),
                lower=L.lo,
                upper=L.hi,
                exact=True,
            )
            return res.status == "optimal"
        # variables (z, s): min s  s.t.  -s <= T z + t - x <= s
        G = np.block(
            [
                [L.G, np.zeros((L.G.shape[0], 1))],
                [L.T, -np.ones((n, 1))],
                [-L.T, -np.ones((n, 1))],
            ]
        )
        h = np.concatenate([L.h, xv - L.t, L.t - xv])
        E = np.concatenate([L.E, np.zeros((L.E.shape[0], 1))], axis=1)
        c = np.zeros(k + 1)
        c[-1] = 1.0
        res = solve_lp(c, G, h, E, L.f, lower=np.append(L.lo, 0.0), upper=np.append(L.hi, np.inf))
        return res.status == "optimal" and res.value is not None and float(res.value) <= tol

    def bounding_box(self) -> tuple[np.ndarray, np.ndarray]:
        """The smallest axis-aligned box ``(lo, hi)`` containing the set.

        Raises
        ------
        EmptySetError, UnboundedSetError
        """
        n = self.dim
        eye = np.eye(n)
        D = np.vstack([eye, -eye])
        vals = self._support_many(fraction_array(D) if self.exact else D, self.exact)
        if any(_is_inf(v) and v < 0 for v in vals):
            raise EmptySetError(f"bounding_box of an empty {type(self).__name__}")
        if any(_is_inf(v) for v in vals):
            raise UnboundedSetError(
                f"bounding_box of an unbounded {type(self).__name__} (dimension {n})"
            )
        hi = vals[:n]
        lo = -vals[n:]
        if not self.exact:
            return to_float(lo) + 0.0, to_float(hi) + 0.0  # no -0.0
        return lo, hi

    def subset_of(self, H: HPolytope, *, exact: bool = False, tol: float = 1e-9) -> bool:
        """Whether this set lies inside the H-polytope ``H``.

        One support evaluation per facet: ``S ⊆ {A x <= b, Aeq x = beq}`` iff
        ``h_S(a_i) <= b_i`` for every row and ``h_S(±a_eq) <= ±b_eq``. Float mode allows
        ``tol`` of slack; exact mode (``exact=True`` or either set exact) compares
        Fractions, computed from the stored numbers, with no tolerance.
        """
        self._check_dim(H, "H")
        mode = self._mode(exact, H)
        A, b, Aeq, beq = H._data(mode)
        D = np.concatenate([A, Aeq, -Aeq], axis=0)
        rhs = np.concatenate([b, beq, -beq])
        if D.shape[0] == 0:
            return True
        vals = self._support_many(D, mode)
        if not mode:
            v = np.asarray(vals, dtype=float)
            return bool(np.all(v <= rhs + tol))
        return all(_leq(v, r, tol, True) for v, r in zip(vals, rhs, strict=True))

    def disjoint_from(
        self, H: HPolytope, *, interior: bool = False, exact: bool = False, tol: float = 1e-9
    ) -> bool:
        """Whether this set and the H-polytope ``H`` are disjoint.

        ``interior=False``: the closed sets share no point (for regions of interest).
        ``interior=True``: the set does not meet the interior of ``H``, touching allowed
        (for obstacles); an ``H`` with equalities has empty interior.

        First the cheap tests (a facet of ``H`` whose halfspace misses the set, computed
        with :meth:`support_many`), then one LP: maximize ``tau`` with
        ``a_i . x + tau <= b_i`` (rows of ``H`` scaled to unit length in float mode) over
        ``x`` in the set, ``tau <= 1``. Closed sets are disjoint iff ``tau* < 0``
        (float: ``< -tol``), the set misses the interior iff ``tau* <= 0`` (float:
        ``<= tol``), or if the LP is infeasible.
        """
        self._check_dim(H, "H")
        mode = self._mode(exact, H)
        A, b, Aeq, beq = H._data(mode)
        if interior and Aeq.shape[0] > 0:
            return True
        if not mode:
            norms = np.linalg.norm(A, axis=1)
            zero = norms == 0
            if np.any(zero & (b < 0)):
                return True  # H is empty
            A = A[~zero] / norms[~zero, None]
            b = b[~zero] / norms[~zero]
        if A.shape[0] > 0:
            # min over S of a_i x = -h_S(-a_i); the facet separates when it exceeds b_i
            low = self._support_many(-A, mode)
            for v, bi in zip(low, b, strict=True):
                if _is_inf(v):
                    if v < 0:
                        return True  # S is empty
                    continue
                gap = -v - bi
                if mode and (gap >= 0 if interior else gap > 0):
                    return True
                if not mode and (float(gap) >= -tol if interior else float(gap) > tol):
                    return True
        # a cheap witness: a known point of the set inside H (its interior) decides too
        w = self._witness(mode)
        if w is not None and w.shape == (self.dim,):
            slack = b - A @ w
            eq_ok = Aeq.shape[0] == 0 or (
                bool(np.all(Aeq @ w == beq)) if mode else bool(np.all(np.abs(Aeq @ w - beq) <= tol))
            )
            if mode:
                inside = bool(np.all(slack > 0)) if interior else bool(np.all(slack >= 0))
            else:
                sf = np.asarray(slack, dtype=float)
                inside = bool(np.all(sf > tol)) if interior else bool(np.all(sf >= -tol))
            if inside and eq_ok:
                return False
        # needs cheap support vectors of both sets (bounded ones), else gives up at once
        if not mode and _gilbert_separation(self, H, interior=interior, tol=tol):
            return True
        return self._disjoint_lp(A, b, Aeq, beq, interior=interior, mode=mode, tol=tol)

    def _disjoint_lp(
        self,
        A: np.ndarray,
        b: np.ndarray,
        Aeq: np.ndarray,
        beq: np.ndarray,
        *,
        interior: bool,
        mode: bool,
        tol: float,
    ) -> bool:
        """The LP of :meth:`disjoint_from` alone (rows of ``A`` already scaled in float
        mode); the benchmark times it separately."""
        L = self._lifted(mode)
        k = L.T.shape[1]
        # variables (z, tau)
        rows = [np.concatenate([L.G, np.zeros((L.G.shape[0], 1), dtype=L.G.dtype)], axis=1)]
        rhs = [L.h]
        ones = np.ones((A.shape[0], 1))
        rows.append(np.concatenate([A @ L.T, fraction_array(ones) if mode else ones], axis=1))
        rhs.append(b - A @ L.t)
        eq_rows = [np.concatenate([L.E, np.zeros((L.E.shape[0], 1), dtype=L.E.dtype)], axis=1)]
        eq_rhs = [L.f]
        if Aeq.shape[0]:
            eq_rows.append(
                np.concatenate([Aeq @ L.T, np.zeros((Aeq.shape[0], 1), dtype=Aeq.dtype)], axis=1)
            )
            eq_rhs.append(beq - Aeq @ L.t)
        c = np.zeros(k + 1)
        c[-1] = 1.0
        res = solve_lp(
            fraction_array(c) if mode else c,
            np.concatenate(rows, axis=0),
            np.concatenate(rhs),
            np.concatenate(eq_rows, axis=0),
            np.concatenate(eq_rhs),
            lower=np.append(L.lo, -np.inf),
            upper=np.append(L.hi, 1.0),
            maximize=True,
            exact=mode,
            presolve=False,
        )
        if res.status == "infeasible":
            return True
        if res.status != "optimal":  # pragma: no cover - tau <= 1 keeps the LP bounded
            raise SolverError(f"disjointness LP ended with status {res.status}")
        tau = res.value
        assert tau is not None
        if mode:
            return bool(tau <= 0) if interior else bool(tau < 0)
        return float(tau) <= tol if interior else float(tau) < -tol

    def _cheap_support_vector(self, d: np.ndarray) -> np.ndarray | None:
        """A float maximizer of ``d . x`` when one is cheap (closed form or vertices), else
        None. Used by the separation search of :meth:`disjoint_from`."""
        return None

    def _witness(self, exact: bool) -> np.ndarray | None:
        """A point of the set that is cheap to get (or None): used to answer "not
        disjoint" without an LP. Must be exact in exact mode."""
        return None

    def to_h(self) -> HPolytope:
        """The set as an H-polytope (through its vertices; bounded sets only)."""
        return self.to_v().to_h()

    def vertices(self) -> np.ndarray:
        """The vertices, one per row (bounded sets only)."""
        return self.to_v().points

    def translate(self, t: NumberArray) -> LazySet:
        """The translate ``{x + t : x in S}``."""
        return self.affine_map(np.eye(self.dim, dtype=int), t)

    def plot(self, ax: Axes | None = None, dims: tuple[int, int] = (0, 1), **style: Any) -> Axes:
        """Draw the projection of the set onto coordinates ``dims`` as a filled polygon.

        Returns the matplotlib Axes (a new figure's when ``ax`` is None).
        """
        from ltlcomm.geometry.plotting import plot_set

        return plot_set(self, ax=ax, dims=dims, **style)


def _gilbert_separation(
    S: LazySet, H: LazySet, *, interior: bool = False, tol: float = 1e-9, iterations: int = 80
) -> bool:
    """Float search for a hyperplane separating ``S`` and ``H`` (Gilbert's algorithm on
    the Minkowski difference ``S - H``, support vectors only).

    Returns True only with a certificate: a unit direction ``d`` with
    ``g = h_S(d) + h_H(-d) < -tol`` (closed sets; ``<= tol`` for ``interior=True``), the
    support values recomputed by :meth:`support_many`. Any unit ``d`` bounds the LP value
    of :meth:`LazySet.disjoint_from` from above, ``tau* <= g`` (if ``x`` in ``S`` has the
    ball of radius ``tau`` around it inside ``H``, then ``x - tau d`` is in ``H``), so the
    certificate gives the LP's answer. False means "not decided" (the caller then solves
    the LP); it also gives up at once without cheap support vectors of both sets.
    """
    wS = S._witness(False)
    wH = H._witness(False)
    if wS is None or wH is None:
        return False
    z = np.asarray(wS, dtype=float) - np.asarray(wH, dtype=float)
    for _ in range(iterations):
        nz = float(np.sqrt(z @ z))
        if nz <= 1e-15:
            return False  # the difference reaches 0: they meet (or touch)
        d = -z / nz
        a = S._cheap_support_vector(d)
        b = H._cheap_support_vector(-d)
        if a is None or b is None:
            return False
        s = a - b  # support vector of S - H in direction d
        g = float(d @ s)  # = h_S(d) + h_H(-d)
        if (g <= tol) if interior else (g < -tol):
            # certificate, recomputed from the support functions
            hs = float(S._support_many(d.reshape(1, -1), False)[0])
            hh = float(H._support_many(-d.reshape(1, -1), False)[0])
            gg = hs + hh
            if (gg <= tol) if interior else (gg < -tol):
                return True
        step = s - z
        den = float(step @ step)
        if den <= 1e-30:
            return False
        gamma = min(1.0, max(0.0, float(-(z @ step)) / den))
        if gamma == 0.0:
            return False  # no progress: z is (numerically) the closest point
        z = z + gamma * step
    return False
