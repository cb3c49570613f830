"""Workspaces: a bounded state set minus convex obstacles, with labelled regions."""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from types import MappingProxyType
from typing import TYPE_CHECKING, Any

import numpy as np

from ltlcomm.errors import DimensionError, GeometryError, UnboundedSetError
from ltlcomm.geometry._numbers import NumberArray, as_vector, to_float
from ltlcomm.geometry.hpolytope import HPolytope
from ltlcomm.geometry.lazyset import LazySet

if TYPE_CHECKING:  # pragma: no cover
    from matplotlib.axes import Axes

__all__ = ["Workspace"]


class Workspace:
    """The free space ``X \\ (O_1 ∪ ... ∪ O_k)`` and the regions of interest.

    Parameters
    ----------
    bounds : HPolytope
        The bounded state constraint set ``X`` (e.g. a position box times a velocity box).
    obstacles : iterable of HPolytope
        Convex obstacles; a state may touch an obstacle's boundary but not its interior.
    regions : mapping str -> HPolytope
        Labelled regions of interest (their names are the propositions); they must be
        pairwise disjoint as closed sets, which is checked here.
    free_cells : iterable of HPolytope, optional
        Convex cells whose union is the free space, for a non-convex free space given
        directly (a corridor map). When given, a point is free only inside some cell, and
        a set only when it lies inside one cell (a sufficient test: a convex set spanning
        two overlapping cells is rejected).

    Raises
    ------
    DimensionError
        If a set's dimension differs from ``bounds.dim``.
    UnboundedSetError
        If ``bounds`` is unbounded.
    GeometryError
        If two regions intersect (both names are in the message) or a region is empty.

    Examples
    --------
    >>> from ltlcomm.geometry import box
    >>> ws = Workspace(box([0, 0], [10, 10]), obstacles=[box([4, 0], [6, 6])],
    ...                regions={"R1": box([1, 1], [2, 2]), "R2": box([8, 1], [9, 2])})
    >>> ws.contains([5, 3]), ws.contains([5, 8]), ws.region_of([1.5, 1.5])
    (False, True, 'R1')
    >>> ws.set_in_free_space(box([1, 7], [3, 9])), ws.set_in_free_space(box([3, 1], [5, 2]))
    (True, False)
    """

    def __init__(
        self,
        bounds: HPolytope,
        obstacles: Iterable[HPolytope] = (),
        regions: Mapping[str, HPolytope] | None = None,
        *,
        free_cells: Iterable[HPolytope] = (),
    ) -> None:
        if not isinstance(bounds, HPolytope):
            raise GeometryError(f"bounds must be an HPolytope, got {type(bounds).__name__}")
        if not bounds.is_bounded():
            raise UnboundedSetError("Workspace: bounds must be a bounded polytope")
        self.bounds = bounds
        self.dim = bounds.dim
        obs = tuple(obstacles)
        for k, O in enumerate(obs):
            self._check_set(O, f"obstacles[{k}]")
        regs = dict(regions or {})
        for name, R in regs.items():
            if not isinstance(name, str):
                raise GeometryError(f"region names must be strings, got {name!r}")
            self._check_set(R, f"regions[{name!r}]")
            if R.is_empty():
                raise GeometryError(f"regions[{name!r}] is empty")
        cells = tuple(free_cells)
        for k, C in enumerate(cells):
            self._check_set(C, f"free_cells[{k}]")
        self.obstacles: tuple[HPolytope, ...] = obs
        self.free_cells: tuple[HPolytope, ...] = cells
        self._regions = regs
        self.check_regions_disjoint()

    def _check_set(self, S: Any, what: str) -> None:
        if not isinstance(S, HPolytope):
            raise GeometryError(f"{what} must be an HPolytope, got {type(S).__name__}")
        if S.dim != self.dim:
            raise DimensionError(f"{what} has dimension {S.dim}, but bounds has {self.dim}")

    @property
    def regions(self) -> Mapping[str, HPolytope]:
        """The labelled regions (read-only mapping, in the order given)."""
        return MappingProxyType(self._regions)

    def __repr__(self) -> str:
        return (
            f"Workspace(dim={self.dim}, {len(self.obstacles)} obstacles, "
            f"regions={list(self._regions)})"
        )

    def check_regions_disjoint(self) -> None:
        """Raise GeometryError naming the first pair of regions that share a point."""
        names = list(self._regions)
        for a in range(len(names)):
            for b in range(a + 1, len(names)):
                Ra, Rb = self._regions[names[a]], self._regions[names[b]]
                if not Ra.disjoint_from(Rb):
                    raise GeometryError(
                        f"regions {names[a]!r} and {names[b]!r} overlap; regions of interest "
                        "must be pairwise disjoint (each state satisfies at most one)"
                    )

    def in_obstacle(self, x: NumberArray, tol: float = 1e-9) -> bool:
        """Whether ``x`` lies in the interior of some obstacle (boundary is free)."""
        xv = as_vector(x, "x", size=self.dim)
        for O in self.obstacles:
            A, b, Aeq, _ = O._data(False)
            if Aeq.shape[0]:
                continue
            if np.all(A @ xv < b - tol):
                return True
        return False

    def contains(self, x: NumberArray, tol: float = 1e-9) -> bool:
        """Whether ``x`` is in the free space: inside ``bounds`` and in no obstacle's
        interior."""
        if not self.bounds.contains(x, tol=tol) or self.in_obstacle(x, tol=tol):
            return False
        return not self.free_cells or any(C.contains(x, tol=tol) for C in self.free_cells)

    def region_of(self, x: NumberArray, tol: float = 1e-9) -> str | None:
        """The name of the region containing ``x``, or None."""
        for name, R in self._regions.items():
            if R.contains(x, tol=tol):
                return name
        return None

    def set_in_free_space(
        self,
        S: LazySet,
        *,
        avoid_regions: Iterable[str] = (),
        exact: bool = False,
        tol: float = 1e-9,
    ) -> bool:
        """Whether the convex set ``S`` lies in the free space: ``S ⊆ bounds`` (one
        support evaluation per facet), ``S`` misses every obstacle's interior (one LP
        each, after cheap separation tests), ``S`` lies inside one free cell (when cells
        are given), and ``S`` is disjoint (closed) from every region named in
        ``avoid_regions``.

        Raises
        ------
        GeometryError
            If a name in ``avoid_regions`` is not a region.
        """
        avoid = list(avoid_regions)
        unknown = [r for r in avoid if r not in self._regions]
        if unknown:
            raise GeometryError(
                f"avoid_regions names unknown regions {unknown}; known: {list(self._regions)}"
            )
        if S.dim != self.dim:
            raise DimensionError(f"S has dimension {S.dim}, but the workspace has {self.dim}")
        if not S.subset_of(self.bounds, exact=exact, tol=tol):
            return False
        if self.free_cells and not any(
            S.subset_of(C, exact=exact, tol=tol) for C in self.free_cells
        ):
            return False
        for O in self.obstacles:
            if not S.disjoint_from(O, interior=True, exact=exact, tol=tol):
                return False
        return all(
            S.disjoint_from(self._regions[r], interior=False, exact=exact, tol=tol) for r in avoid
        )

    def plot(
        self,
        ax: Axes | None = None,
        dims: tuple[int, int] = (0, 1),
        *,
        labels: bool = True,
    ) -> Axes:
        """Draw bounds (outline), obstacles (grey) and regions (coloured, labelled) projected
        onto ``dims``; returns the Axes."""
        import matplotlib.pyplot as plt

        from ltlcomm.geometry.plotting import polygon_2d

        if ax is None:
            _, ax = plt.subplots()
        outline = polygon_2d(self.bounds, dims)
        closed = np.vstack([outline, outline[:1]])
        ax.plot(closed[:, 0], closed[:, 1], color="black", linewidth=1)
        for C in self.free_cells:
            C.plot(ax=ax, dims=dims, color="0.9", alpha=0.5)
        for O in self.obstacles:
            O.plot(ax=ax, dims=dims, color="0.4", alpha=0.8)
        for name, R in self._regions.items():
            R.plot(ax=ax, dims=dims, alpha=0.5)
            if labels:
                poly = to_float(polygon_2d(R, dims))
                cx, cy = poly.mean(axis=0)
                ax.annotate(name, (cx, cy), ha="center", va="center")
        ax.set_aspect("equal", adjustable="datalim")
        return ax
