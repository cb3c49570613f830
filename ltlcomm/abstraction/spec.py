"""What a build of T needs, and nothing more: :class:`AbstractionSpec`.

The problem file's :class:`~ltlcomm.problem.Problem` produces one
(:meth:`~ltlcomm.problem.Problem.abstraction_spec`); so can any other front end. The
abstraction layer depends only on the layers below (dynamics, geometry, reach), never on
the file format.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, Literal, Protocol, runtime_checkable

import numpy as np
from numpy.typing import NDArray

from ltlcomm.errors import ProblemError

if TYPE_CHECKING:  # pragma: no cover
    from ltlcomm.dynamics import LinearSystem
    from ltlcomm.geometry import HPolytope, Workspace
    from ltlcomm.reach import RRTParams

__all__ = ["TRANSITIONS", "AbstractionSpec", "SupportsAbstractionSpec", "as_abstraction_spec"]

FloatArray = NDArray[np.float64]
Transitions = Literal["all", "on-demand"]
TRANSITIONS: tuple[str, ...] = ("all", "on-demand")


@dataclass(frozen=True, eq=False)
class AbstractionSpec:
    """The input of :func:`~ltlcomm.abstraction.build_transition_system`.

    Parameters
    ----------
    system : LinearSystem
        The plant with its sets ``W``, ``X`` and ``U``.
    workspace : Workspace
        The free space: bounds X, obstacles and regions lifted to the state space.
    regions : tuple of str
        The region names (the states of T), in order; the pairs are built in this order.
    initial_sets : mapping of str to HPolytope
        Per region, the set its outgoing transitions start from and its incoming ones end in.
    obstacles : tuple of HPolytope
        The obstacles in the state space (those of ``workspace``).
    initial_region : str
        The initial state of T.
    K : ndarray
        The feedback gain (``u = K (x - xhat) + uhat``).
    rrt : RRTParams
        The parameters of Algorithm 1.
    seed : int
        The build's seed; each pair's seed derives from it.
    jobs, scheduler : int or None, str or None
        The default executor: local worker processes, or a Dask scheduler address.
    transitions : {"all", "on-demand"}
        The default mode of the build: every ordered pair, or only the pairs a plan for
        ``formula`` can use (:mod:`ltlcomm.abstraction.ondemand`).
    formula, rho_bar : str or None, number or None
        The specification an on-demand build plans for (unused by a full build).
    stop : {"optimal", "feasible"}
        When an on-demand build stops: at the optimum, or at the first plan whose rate
        is below ``rho_bar``.
    objective : {"rate", "time"}
        What the optimum of an on-demand build is: the least rate, or the least time
        subject to ``rate < rho_bar``.
    identity : mapping
        JSON-ready data that determines T (for a problem file: its canonical content less
        the specification, simulation and executor); the checkpoints' fingerprint hashes it.
    """

    system: LinearSystem
    workspace: Workspace
    regions: tuple[str, ...]
    initial_sets: Mapping[str, HPolytope]
    obstacles: tuple[HPolytope, ...]
    initial_region: str
    K: FloatArray
    rrt: RRTParams
    seed: int = 0
    jobs: int | None = None
    scheduler: str | None = None
    transitions: Transitions = "all"
    identity: Mapping[str, Any] = field(default_factory=dict, repr=False)
    formula: str | None = None
    rho_bar: float | None = None
    stop: Literal["optimal", "feasible"] = "optimal"
    objective: Literal["rate", "time"] = "rate"

    def __post_init__(self) -> None:
        missing = [r for r in self.regions if r not in self.initial_sets]
        if missing or self.initial_region not in self.regions:
            raise ProblemError(
                f"AbstractionSpec: regions {list(self.regions)} need an initial set each "
                f"(missing: {missing}) and must contain initial_region {self.initial_region!r}"
            )
        if self.transitions not in TRANSITIONS:
            raise ProblemError(
                f"AbstractionSpec.transitions must be 'all' or 'on-demand', got "
                f"{self.transitions!r}"
            )

    def initial_set(self, region: str) -> HPolytope:
        """The initial set of ``region``."""
        return self.initial_sets[region]

    @property
    def pairs(self) -> list[tuple[str, str]]:
        """All ordered pairs of distinct regions, in region order."""
        return [(s, t) for s in self.regions for t in self.regions if s != t]


@runtime_checkable
class SupportsAbstractionSpec(Protocol):
    """Anything that can describe a build (a :class:`~ltlcomm.problem.Problem`)."""

    def abstraction_spec(self) -> AbstractionSpec: ...


def as_abstraction_spec(source: AbstractionSpec | SupportsAbstractionSpec) -> AbstractionSpec:
    """``source`` itself, or ``source.abstraction_spec()``.

    Raises
    ------
    ProblemError
        ``source`` is neither.
    """
    if isinstance(source, AbstractionSpec):
        return source
    if isinstance(source, SupportsAbstractionSpec):
        return source.abstraction_spec()
    raise ProblemError(
        f"expected an AbstractionSpec or an object with abstraction_spec() (a Problem), "
        f"got {type(source).__name__}"
    )
