"""Traces of state trajectories (the paper's Definitions 1 and 2).

A state is labelled with the region of interest that contains it (``h_X`` of (4)), or with
nothing (``pi_0``) when it lies in no region. The *trajectory of interest* drops the states
labelled ``pi_0`` (Definition 1); the *trace* then collapses consecutive repeats of a
letter (Definition 2). Specifications are next-free, so they cannot tell a trace from its
stuttered versions.

Regions are polytopes over the first ``d`` coordinates of the state, ``d`` being the
region's dimension: a 2-D region of a 4-D double integrator constrains the position only.

Examples
--------
>>> import numpy as np
>>> from ltlcomm.control.trace import collapse, trace
>>> collapse(["R1", None, "R1", None, None, "R2", "R2"])
('R1', 'R2')
>>> regions = {"R1": (np.array([[1.0], [-1.0]]), np.array([1.0, 0.0])),
...            "R2": (np.array([[1.0], [-1.0]]), np.array([3.0, -2.0]))}
>>> trace(np.array([[0.5], [1.5], [2.5], [2.7], [0.2]]), regions)
('R1', 'R2', 'R1')
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from typing import TYPE_CHECKING, Union

import numpy as np
from numpy.typing import NDArray

from ltlcomm.errors import ParameterError, ParameterTypeError

if TYPE_CHECKING:  # pragma: no cover
    from numpy.typing import ArrayLike

    from ltlcomm.geometry import HPolytope, Workspace

#: A polytope as the labelling reads it: an H-polytope, or its pair ``(A, b)``.
Polytope = Union["HPolytope", "tuple[ArrayLike, ArrayLike]"]
#: Regions of interest: a workspace (its ``regions``), a mapping ``name -> polytope``, or a
#: :class:`RegionTable` built from either.
Regions = Union["Workspace", "Mapping[str, Polytope]", "RegionTable"]

__all__ = ["RegionTable", "collapse", "label_states", "region_table", "trace"]

#: Tolerance of the region membership test ``A x <= b + tol`` (regions are closed).
MEMBERSHIP_TOL = 1e-9


class RegionTable:
    """Regions of interest as stacked half-space tables, for vectorized labelling.

    Parameters
    ----------
    regions
        ``name -> polytope``. A polytope is anything with ``A`` and ``b`` attributes (an
        :class:`~ltlcomm.geometry.HPolytope`) or a pair ``(A, b)``. A
        :class:`~ltlcomm.geometry.Workspace` (its ``regions``) is accepted too.
    """

    def __init__(self, regions: Workspace | Mapping[str, Polytope]):
        mapping = getattr(regions, "regions", regions)
        if not isinstance(mapping, Mapping):
            raise ParameterTypeError(
                f"regions must be a Workspace or a mapping name -> polytope, got "
                f"{type(regions).__name__}"
            )
        self.names: tuple[str, ...] = tuple(str(name) for name in mapping)
        self._tables: list[tuple[NDArray[np.float64], NDArray[np.float64]]] = []
        for name, poly in mapping.items():
            A, b = _halfspaces(poly, where=f"region {name!r}")
            self._tables.append((A, b))

    def __len__(self) -> int:
        return len(self.names)

    def index(self, name: str) -> int:
        """The position of region ``name`` in :attr:`names` (ValueError if unknown)."""
        try:
            return self.names.index(name)
        except ValueError:
            raise ParameterError(
                f"unknown region {name!r}; the regions are {', '.join(self.names)}"
            ) from None

    def member(self, states: NDArray[np.float64]) -> NDArray[np.bool_]:
        """Boolean table ``(len(states), len(regions))``: does state k lie in region i."""
        X = np.atleast_2d(np.asarray(states, dtype=float))
        out = np.zeros((X.shape[0], len(self._tables)), dtype=bool)
        for i, (A, b) in enumerate(self._tables):
            d = A.shape[1]
            if d > X.shape[1]:
                raise ParameterError(
                    f"region {self.names[i]!r} has dimension {d} but the states have only "
                    f"{X.shape[1]} coordinates"
                )
            out[:, i] = np.all(X[:, :d] @ A.T <= b + MEMBERSHIP_TOL, axis=1)
        return out

    def labels(self, states: NDArray[np.float64]) -> NDArray[np.int64]:
        """Index of the region containing each state, or -1 for ``pi_0`` (no region).

        Regions of interest are disjoint (Section 3.1); if a state lies on a shared
        boundary, the first region in :attr:`names` wins.
        """
        member = self.member(states)
        idx = np.argmax(member, axis=1).astype(np.int64)
        idx[~member.any(axis=1)] = -1
        return idx


def _halfspaces(poly: Polytope, *, where: str) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    A, b = getattr(poly, "A", None), getattr(poly, "b", None)
    if A is None or b is None:
        if not (isinstance(poly, tuple | list) and len(poly) == 2):
            raise ParameterTypeError(
                f"{where}: expected an HPolytope or a pair (A, b), got {type(poly).__name__}"
            )
        A, b = poly
    A = np.atleast_2d(np.asarray(A, dtype=float))
    b = np.asarray(b, dtype=float).reshape(-1)
    if A.shape[0] != b.shape[0]:
        raise ParameterError(f"{where}: A has {A.shape[0]} rows but b has {b.shape[0]} entries")
    return A, b


def region_table(regions: Regions) -> RegionTable:
    """Return ``regions`` as a :class:`RegionTable` (unchanged if it already is one)."""
    return regions if isinstance(regions, RegionTable) else RegionTable(regions)


def label_states(states: NDArray[np.float64], regions: Regions) -> list[str | None]:
    """The label ``h_X(x_k)`` of each state: a region name, or None for ``pi_0``.

    Examples
    --------
    >>> import numpy as np
    >>> regions = {"R1": (np.array([[1.0], [-1.0]]), np.array([1.0, 0.0]))}
    >>> label_states(np.array([[0.5], [2.0]]), regions)
    ['R1', None]
    """
    table = region_table(regions)
    return [None if i < 0 else table.names[i] for i in table.labels(states)]


def collapse(labels: Iterable[str | None]) -> tuple[str, ...]:
    """Definitions 1-2 on a finite label sequence: drop ``None`` (``pi_0``), then repeats.

    Examples
    --------
    >>> collapse([None, "a", "a", "b", None, "b", "a"])
    ('a', 'b', 'a')
    >>> collapse([None, None])
    ()
    """
    out: list[str] = []
    for label in labels:
        if label is None:
            continue
        if not out or out[-1] != label:
            out.append(label)
    return tuple(out)


def trace(
    states: NDArray[np.float64] | Sequence[Sequence[float]], regions: Regions
) -> tuple[str, ...]:
    """The trace (Definition 2) of the finite state trajectory ``states`` (rows).

    Parameters
    ----------
    states
        ``(k + 1, n)`` array, one state per row.
    regions
        A :class:`~ltlcomm.geometry.Workspace` or a mapping ``name -> polytope``.

    Returns
    -------
    tuple of str
        Region names; no name repeats consecutively. A trajectory that stays in one
        region has the one-letter trace.
    """
    return collapse(label_states(np.asarray(states, dtype=float), regions))
