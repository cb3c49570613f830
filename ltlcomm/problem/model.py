"""The validated problem: :class:`Problem`, made from the parsed sections."""

from __future__ import annotations

import json
import tomllib
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any, Literal

from ltlcomm.errors import ProblemError
from ltlcomm.problem._validate import FloatArray
from ltlcomm.problem.assemble import assemble
from ltlcomm.problem.sections import (
    GainSpec,
    ProblemSpec,
    RegionSpec,
    SimulationSpec,
    parse_problem,
)
from ltlcomm.problem.sets import SetSpec

if TYPE_CHECKING:  # pragma: no cover
    from ltlcomm.abstraction import AbstractionSpec
    from ltlcomm.dynamics import LinearSystem
    from ltlcomm.geometry import HPolytope, Workspace
    from ltlcomm.reach import RRTParams

__all__ = ["Problem"]


#: Problem files larger than this are refused (the paper's example has about 4 kB).
MAX_PROBLEM_BYTES = 16 * 1024 * 1024


@dataclass(frozen=True, eq=False)
class Problem:
    """A validated problem file (see the module docstring for the format).

    Build one with :meth:`from_toml`, :meth:`from_text` or :meth:`from_dict`. Apart from the
    validated data, it carries the objects the layers below consume: :attr:`system` (a
    :class:`~ltlcomm.dynamics.LinearSystem` with ``W``, ``X`` and ``U``), :attr:`workspace`
    (a :class:`~ltlcomm.geometry.Workspace` whose bounds are X and whose regions and
    obstacles are lifted to the state space), the gain :attr:`K`, and :attr:`rrt` (an
    :class:`~ltlcomm.reach.RRTParams`).
    """

    name: str
    description: str
    source: str | None
    time: Literal["continuous", "discrete"]
    A_input: FloatArray
    B_input: FloatArray
    dt: float | None
    disturbance: SetSpec
    state: SetSpec
    input: SetSpec | None
    dims: tuple[int, ...]
    obstacles: tuple[SetSpec, ...]
    obstacle_names: tuple[str | None, ...]
    regions: tuple[RegionSpec, ...]
    initial_region: str
    x0: FloatArray
    gain: GainSpec
    rrt_options: Mapping[str, Any]
    seed: int
    jobs: int | None
    scheduler: str | None
    formula: str | None
    rho_bar: float | None
    objective: Literal["rate", "time"]
    simulation: SimulationSpec
    sections: ProblemSpec
    # derived, filled by from_dict
    system: LinearSystem
    workspace: Workspace
    lifted_obstacles: tuple[HPolytope, ...]
    K: FloatArray
    rrt: RRTParams
    _initial_sets: Mapping[str, HPolytope]

    # -- constructors ----------------------------------------------------------------------

    @classmethod
    def from_toml(cls, path: str | Path) -> Problem:
        """Read and validate a problem file.

        Raises
        ------
        ProblemError
            The file is not valid TOML or not a valid problem; the message names the key
            path and what was expected.
        OSError
            The file cannot be read.
        """
        from ltlcomm._files import read_text

        p = Path(path)
        # a regular file only (a FIFO would block), bounded in size, UTF-8 with the offset of
        # a bad byte named
        return cls.from_text(
            read_text(p, error=ProblemError, max_bytes=MAX_PROBLEM_BYTES), source=str(p)
        )

    @classmethod
    def from_text(cls, text: str, *, source: str | None = None) -> Problem:
        """Validate a problem given as TOML text (``source`` names it in errors)."""
        where = f"{source}: " if source else ""
        try:
            data = tomllib.loads(text)
        except tomllib.TOMLDecodeError as exc:
            raise ProblemError(f"{where}not valid TOML: {exc}") from None
        except RecursionError:
            # tomllib parses nested arrays and inline tables recursively
            raise ProblemError(
                f"{where}arrays or inline tables nested too deeply for the TOML reader; a "
                "problem file needs at most a matrix (two levels)"
            ) from None
        return cls.from_dict(data, source=source)

    @classmethod
    def from_dict(cls, data: Mapping[str, Any], *, source: str | None = None) -> Problem:
        """Validate a problem given as the dictionary a TOML file parses into."""
        return _build(data, source)

    # -- the seams to the layers below -----------------------------------------------------

    @property
    def transitions(self) -> Literal["all", "on-demand"]:
        """``[abstraction] transitions``: "all" pairs (default) or "on-demand"."""
        return self.sections.abstraction.transitions

    def abstraction_spec(self) -> AbstractionSpec:
        """What :func:`~ltlcomm.abstraction.build_transition_system` needs to build T."""
        from ltlcomm.abstraction import AbstractionSpec

        return AbstractionSpec(
            system=self.system,
            workspace=self.workspace,
            regions=self.region_names,
            initial_sets=dict(self._initial_sets),
            obstacles=self.lifted_obstacles,
            initial_region=self.initial_region,
            K=self.K,
            rrt=self.rrt,
            seed=self.seed,
            jobs=self.jobs,
            scheduler=self.scheduler,
            transitions=self.transitions,
            identity=self.fingerprint_data(),
            formula=self.formula,
            rho_bar=self.rho_bar,
            stop=self.sections.abstraction.stop,
            objective=self.objective,
        )

    # -- derived views ---------------------------------------------------------------------

    @property
    def region_names(self) -> tuple[str, ...]:
        """The region names (the propositions), in file order."""
        return tuple(r.name for r in self.regions)

    @property
    def n(self) -> int:
        """State dimension."""
        return int(self.A_input.shape[0])

    @property
    def m(self) -> int:
        """Input dimension."""
        return int(self.B_input.shape[1])

    def initial_set(self, region: str) -> HPolytope:
        """The set that transitions out of (and into) ``region`` start from (and end in).

        It is ``{x in X : x[dims] in region, x[other] in velocity}``, or the whole region
        when the file gives no ``velocity`` for it.

        Raises
        ------
        ProblemError
            ``region`` is not a region of the problem.
        """
        try:
            return self._initial_sets[region]
        except KeyError:
            raise ProblemError(
                f"no region named {region!r}; the regions are {', '.join(self.region_names)}"
            ) from None

    def to_dict(self) -> dict[str, Any]:
        """The validated file as plain data (JSON-ready, numbers as floats)."""
        return json.loads(json.dumps(self.sections.to_dict()))

    def fingerprint_data(self) -> dict[str, Any]:
        """The part of :meth:`to_dict` that determines the transition system T (everything
        but the specification, the simulation, the executor, the abstraction mode and the
        descriptive keys)."""
        d = self.to_dict()
        for key in (
            "format",
            "version",
            "name",
            "description",
            "abstraction",
            "executor",
            "specification",
            "simulation",
        ):
            d.pop(key, None)
        return d

    def __repr__(self) -> str:
        return (
            f"Problem(name={self.name!r}, n={self.n}, m={self.m}, "
            f"regions={list(self.region_names)}, initial={self.initial_region!r})"
        )


def _build(data: Mapping[str, Any], source: str | None) -> Problem:
    spec = parse_problem(data)
    objects = assemble(spec)
    ws, spec_ = spec.workspace, spec.specification
    return Problem(
        name=spec.header.name,
        description=spec.header.description,
        source=source,
        time=spec.system.time,
        A_input=spec.system.A,
        B_input=spec.system.B,
        dt=spec.system.dt,
        disturbance=spec.disturbance,
        state=spec.constraints.state,
        input=spec.constraints.input,
        dims=ws.dims,
        obstacles=ws.obstacles,
        obstacle_names=ws.obstacle_names,
        regions=spec.regions,
        initial_region=spec.initial.region,
        x0=spec.initial.x0,
        gain=spec.gain,
        rrt_options=spec.rrt.options,
        seed=spec.rrt.seed,
        jobs=spec.executor.jobs,
        scheduler=spec.executor.scheduler,
        formula=spec_.formula,
        rho_bar=spec_.rho_bar,
        objective=spec_.objective,
        simulation=spec.simulation,
        sections=spec,
        system=objects.system,
        workspace=objects.workspace,
        lifted_obstacles=objects.lifted_obstacles,
        K=objects.K,
        rrt=spec.rrt.params,
        _initial_sets=objects.initial_sets,
    )
