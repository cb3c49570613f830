"""One parser per section of the problem file, each returning a frozen, typed spec.

Every spec's ``to_dict()`` is the section's canonical, JSON-ready content (numbers as
floats, defaults filled in where the format has them); :class:`ProblemSpec` joins them in
file order, and its ``to_dict()`` is what :meth:`Problem.to_dict
<ltlcomm.problem.Problem.to_dict>` returns and what the fingerprint of a build hashes.
"""

from __future__ import annotations

import dataclasses
import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, Literal, cast

from ltlcomm.errors import LtlcommError
from ltlcomm.problem import _validate as v
from ltlcomm.problem._validate import FloatArray
from ltlcomm.problem.sets import SET_KEYS, SetSpec, parse_set

if TYPE_CHECKING:  # pragma: no cover
    from ltlcomm.reach import RRTParams

__all__ = [
    "FORMAT",
    "VERSION",
    "AbstractionOptions",
    "ConstraintsSpec",
    "ExecutorSpec",
    "GainSpec",
    "HeaderSpec",
    "InitialSpec",
    "ProblemSpec",
    "RRTSpec",
    "RegionSpec",
    "SimulationSpec",
    "SpecificationSpec",
    "SystemSpec",
    "WorkspaceSpec",
    "parse_problem",
]

FORMAT = "ltlcomm.problem"
VERSION = 1

# Region names are the propositions of the formula: an unquoted atom of the LTL grammar.
NAME = re.compile(r"[a-z_][A-Za-z0-9_]*\Z")
RESERVED = frozenset({"true", "false"})
DISTURBANCES = ("uniform", "vertex", "zero")
OBJECTIVES = ("rate", "time")
GAIN_METHODS = ("matrix", "dlqr", "held_dlqr")
TRANSITIONS = ("all", "on-demand")
STOPS = ("optimal", "feasible")


def _rrt_fields() -> tuple[str, ...]:
    from ltlcomm.reach import RRTParams

    return tuple(f.name for f in dataclasses.fields(RRTParams))


# --- the header ------------------------------------------------------------------------


@dataclass(frozen=True)
class HeaderSpec:
    """The top-level keys: ``format``, ``version`` (checked), ``name``, ``description``."""

    name: str = ""
    description: str = ""

    def to_dict(self) -> dict[str, Any]:
        return {
            "format": FORMAT,
            "version": VERSION,
            "name": self.name,
            "description": self.description,
        }


def parse_header(top: Mapping[str, Any]) -> HeaderSpec:
    if "format" in top:
        v.string(top["format"], "format", choices=[FORMAT])
    if "version" in top:
        version = v.integer(top["version"], "version")
        if version != VERSION:
            raise v.err("version", f"this ltlcomm reads format version {VERSION}, got {version}")
    return HeaderSpec(
        v.string(top.get("name", ""), "name"), v.string(top.get("description", ""), "description")
    )


# --- [system] --------------------------------------------------------------------------


@dataclass(frozen=True, eq=False)
class SystemSpec:
    """``[system]``: ``A``, ``B`` as given, continuous (``dt`` the ZOH period) or discrete."""

    time: Literal["continuous", "discrete"]
    A: FloatArray
    B: FloatArray
    dt: float | None

    @property
    def n(self) -> int:
        return int(self.A.shape[0])

    @property
    def m(self) -> int:
        return int(self.B.shape[1])

    def to_dict(self) -> dict[str, Any]:
        d: dict[str, Any] = {"time": self.time, "A": self.A.tolist(), "B": self.B.tolist()}
        if self.dt is not None:
            d["dt"] = self.dt
        return d


def parse_system(value: Any) -> SystemSpec:
    t = v.table(value, "system", required=["time", "A", "B"], optional=["dt"])
    time = v.string(t["time"], "system.time", choices=["continuous", "discrete"])
    A = v.matrix(t["A"], "system.A")
    n = A.shape[0]
    if A.shape[1] != n:
        raise v.err("system.A", f"expected a square matrix, got {A.shape[0]}x{A.shape[1]}")
    B = v.matrix(t["B"], "system.B", rows=n)
    dt: float | None = None
    if time == "continuous" and "dt" not in t:
        raise v.err("system.dt", 'missing: time = "continuous" needs the sampling period')
    if "dt" in t:
        dt = v.number(t["dt"], "system.dt", positive=True)
    return SystemSpec(cast(Literal["continuous", "discrete"], time), A, B, dt)


# --- [constraints] ---------------------------------------------------------------------


@dataclass(frozen=True, eq=False)
class ConstraintsSpec:
    """``[constraints]``: the state set X (also the map's boundary) and the input set U."""

    state: SetSpec
    input: SetSpec | None

    def to_dict(self) -> dict[str, Any]:
        d = {"state": self.state.to_dict()}
        if self.input is not None:
            d["input"] = self.input.to_dict()
        return d


def parse_constraints(value: Any, n: int, m: int) -> ConstraintsSpec:
    t = v.table(value, "constraints", required=["state"], optional=["input"])
    X = parse_set(t["state"], "constraints.state", n)
    U = parse_set(t["input"], "constraints.input", m) if "input" in t else None
    return ConstraintsSpec(X, U)


# --- [workspace] -----------------------------------------------------------------------


@dataclass(frozen=True, eq=False)
class WorkspaceSpec:
    """``[workspace]``: the map's coordinates ``dims`` (``rest``: the others), the default
    velocity set of the regions, and the obstacles (sets over ``dims``, optional names)."""

    dims: tuple[int, ...]
    rest: tuple[int, ...]
    velocity: SetSpec | None
    obstacles: tuple[SetSpec, ...]
    obstacle_names: tuple[str | None, ...]

    def to_dict(self) -> dict[str, Any]:
        # the default velocity is recorded in each region that uses it
        return {
            "dims": list(self.dims),
            "obstacles": [
                {**o.to_dict(), **({"name": nm} if nm else {})}
                for o, nm in zip(self.obstacles, self.obstacle_names, strict=True)
            ],
        }

    def velocity_set(self, value: Any, path: str) -> SetSpec:
        """Parse a velocity set (over the coordinates ``rest``) at ``path``."""
        if not self.rest:
            raise v.err(
                path,
                "workspace.dims covers every coordinate, so there is nothing "
                "left for a velocity set; remove it or set workspace.dims",
            )
        return parse_set(value, path, len(self.rest))


def _dims(t: Mapping[str, Any], n: int) -> tuple[int, ...]:
    if "dims" not in t:
        return tuple(range(n))
    raw = t["dims"]
    if not isinstance(raw, list) or not raw:
        raise v.err(
            "workspace.dims",
            f"expected a non-empty list of coordinate indices, got {v.describe(raw)}",
        )
    dims = tuple(v.integer(d, v.join("workspace.dims", i), minimum=0) for i, d in enumerate(raw))
    if any(d >= n for d in dims) or list(dims) != sorted(set(dims)):
        raise v.err(
            "workspace.dims",
            f"expected increasing, distinct indices in 0..{n - 1}, got {list(dims)}",
        )
    return dims


def parse_workspace(value: Any, n: int) -> WorkspaceSpec:
    t = v.table(value, "workspace", optional=["dims", "obstacles", "velocity"])
    dims = _dims(t, n)
    rest = tuple(i for i in range(n) if i not in dims)
    ws = WorkspaceSpec(dims, rest, None, (), ())
    velocity = ws.velocity_set(t["velocity"], "workspace.velocity") if "velocity" in t else None
    raw = t.get("obstacles", [])
    if not isinstance(raw, list):
        raise v.err(
            "workspace.obstacles",
            f"expected an array of tables ([[workspace.obstacles]]), got {v.describe(raw)}",
        )
    obstacles, names = [], []
    for i, o in enumerate(raw):
        path = v.join("workspace.obstacles", i)
        obstacles.append(parse_set(o, path, len(dims), extra=["name"]))
        names.append(v.string(o["name"], v.join(path, "name")) if "name" in o else None)
    return WorkspaceSpec(dims, rest, velocity, tuple(obstacles), tuple(names))


# --- [[regions]] -----------------------------------------------------------------------


@dataclass(frozen=True, eq=False)
class RegionSpec:
    """A region of interest: its name (= proposition), its set over ``workspace.dims`` and
    the set over the other coordinates that its initial set uses (``None``: all of X)."""

    name: str
    set: SetSpec
    velocity: SetSpec | None

    def to_dict(self) -> dict[str, Any]:
        d: dict[str, Any] = {"name": self.name, **self.set.to_dict()}
        if self.velocity is not None:
            d["velocity"] = self.velocity.to_dict()
        return d


def parse_regions(value: Any, ws: WorkspaceSpec) -> tuple[RegionSpec, ...]:
    if not isinstance(value, list):
        raise v.err(
            "regions", f"expected an array of tables ([[regions]]), got {v.describe(value)}"
        )
    if len(value) < 2:
        raise v.err("regions", f"expected at least 2 regions, got {len(value)}")
    regions: list[RegionSpec] = []
    for i, r in enumerate(value):
        path = v.join("regions", i)
        t = v.table(r, path, required=["name"], optional=[*SET_KEYS, "velocity"])
        name = v.string(t["name"], v.join(path, "name"))
        if not NAME.match(name) or name in RESERVED:
            raise v.err(
                v.join(path, "name"),
                "expected a lowercase identifier usable as a "
                f"proposition in the formula ([a-z_][A-Za-z0-9_]*, not true/false), "
                f"got {name!r}",
            )
        if name in (q.name for q in regions):
            raise v.err(v.join(path, "name"), f"duplicate region name {name!r}")
        rset = parse_set(
            {k: x for k, x in t.items() if k not in ("name", "velocity")}, path, len(ws.dims)
        )
        vel = (
            ws.velocity_set(t["velocity"], v.join(path, "velocity"))
            if "velocity" in t
            else ws.velocity
        )
        regions.append(RegionSpec(name, rset, vel))
    return tuple(regions)


# --- [initial] -------------------------------------------------------------------------


@dataclass(frozen=True, eq=False)
class InitialSpec:
    """``[initial]``: the region the run starts in and the initial state ``x0``."""

    region: str
    x0: FloatArray

    def to_dict(self) -> dict[str, Any]:
        return {"region": self.region, "x0": self.x0.tolist()}


def parse_initial(value: Any, names: Sequence[str], n: int) -> InitialSpec:
    t = v.table(value, "initial", required=["region", "x0"])
    region = v.string(t["region"], "initial.region")
    if region not in names:
        raise v.err(
            "initial.region",
            f"expected one of the region names {', '.join(names)}, got {region!r}",
        )
    return InitialSpec(region, v.vector(t["x0"], "initial.x0", length=n))


# --- [gain] ----------------------------------------------------------------------------


@dataclass(frozen=True, eq=False)
class GainSpec:
    """How the feedback gain K is given: ``method`` "matrix" (``K``), "dlqr" or
    "held_dlqr" (``Q``, ``R`` and, for held_dlqr, ``hold``)."""

    method: Literal["matrix", "dlqr", "held_dlqr"]
    K: FloatArray | None = None
    Q: FloatArray | None = None
    R: FloatArray | None = None
    hold: int | None = None

    def to_dict(self) -> dict[str, Any]:
        if self.method == "matrix":
            assert self.K is not None
            return {"method": "matrix", "K": self.K.tolist()}
        assert self.Q is not None and self.R is not None
        out: dict[str, Any] = {"method": self.method, "Q": self.Q.tolist(), "R": self.R.tolist()}
        if self.hold is not None:
            out["hold"] = self.hold
        return out


#: The longest hold a held gain is designed for: the lifted system A^hold is computed by
#: repeated products at load time (10,000,000 took a minute), and holds beyond a few hundred
#: steps have no use for a plant that must communicate to stay inside a region.
MAX_HOLD = 10_000


def _hold(value: Any) -> int:
    hold = v.integer(value, "gain.hold", minimum=1)
    if hold > MAX_HOLD:
        raise v.err("gain.hold", f"must be at most {MAX_HOLD} steps, got {hold}")
    return hold


def parse_gain(value: Any, n: int, m: int) -> GainSpec:
    g = v.table(value, "gain", optional=["method", "K", "Q", "R", "hold"])
    method = v.string(
        g.get("method", "matrix" if "K" in g else "dlqr"), "gain.method", choices=GAIN_METHODS
    )
    if method == "matrix":
        allowed = {"method", "K"}
        if "K" not in g:
            raise v.err("gain.K", 'missing: method = "matrix" needs the gain matrix K (m x n)')
        gain = GainSpec("matrix", K=v.matrix(g["K"], "gain.K", rows=m, cols=n))
    else:
        held = method == "held_dlqr"
        allowed = {"method", "Q", "R"} | ({"hold"} if held else set())
        for key in ("Q", "R", *(["hold"] if held else [])):
            if key not in g:
                raise v.err(v.join("gain", key), f'missing: method = "{method}" needs {key}')
        gain = GainSpec(
            cast(Literal["dlqr", "held_dlqr"], method),
            Q=v.weight(g["Q"], "gain.Q", n),
            R=v.weight(g["R"], "gain.R", m),
            hold=_hold(g["hold"]) if held else None,
        )
    for key in g:
        if key not in allowed:
            raise v.err(
                v.join("gain", key),
                f'not used with method = "{method}"; expected only {", ".join(sorted(allowed))}',
            )
    return gain


# --- [rrt] -----------------------------------------------------------------------------


@dataclass(frozen=True, eq=False)
class RRTSpec:
    """``[rrt]``: the given options of :class:`~ltlcomm.reach.RRTParams` (``options``; the
    others keep RRTParams' defaults), the validated ``params``, and the build's ``seed``."""

    options: Mapping[str, Any]
    params: RRTParams
    seed: int

    def to_dict(self) -> dict[str, Any]:
        return {**self.options, "seed": self.seed}


def _rrt_params(options: Mapping[str, Any], path: str) -> RRTParams:
    """``RRTParams(**options)``, its error re-raised as a ProblemError at ``path``."""
    from ltlcomm.reach import RRTParams

    try:
        return RRTParams(**options)
    except (LtlcommError, TypeError, ValueError) as exc:
        message = str(exc)
        for key in options:
            message = message.removeprefix(f"RRTParams.{key} ")
        raise v.err(path, message) from None


def _rrt_value(key: str, value: Any, default: Any, path: str, n: int) -> Any:
    """Check the TOML type of one RRT option (its range is RRTParams' business)."""
    if isinstance(default, bool):
        if not isinstance(value, bool):
            raise v.err(path, f"expected true or false, got {v.describe(value)}")
        return value
    if isinstance(default, str):
        return v.string(value, path)
    if isinstance(default, int):
        return v.integer(value, path)
    if key == "sample_radius" and isinstance(value, list):
        radii = [v.number(x, v.join(path, i)) for i, x in enumerate(value)]
        for i, r in enumerate(radii):
            _rrt_params({key: r}, v.join(path, i))
        if len(radii) != n:
            raise v.err(path, f"expected one radius per state coordinate ({n}), got {len(radii)}")
        return radii
    return v.number(value, path)


def parse_rrt(value: Any, n: int) -> RRTSpec:
    from ltlcomm.reach import RRTParams

    defaults = RRTParams()
    keys = _rrt_fields()
    t = v.table(value, "rrt", optional=[*keys, "seed"])
    options: dict[str, Any] = {}
    for key in keys:
        if key in t:
            path = v.join("rrt", key)
            options[key] = _rrt_value(key, t[key], getattr(defaults, key), path, n)
            _rrt_params({key: options[key]}, path)
    seed = v.integer(t.get("seed", 0), "rrt.seed", minimum=0)
    return RRTSpec(options, _rrt_params(options, "rrt"), seed)


# --- [executor], [abstraction], [specification], [simulation] ----------------------------


@dataclass(frozen=True)
class ExecutorSpec:
    """``[executor]``: worker processes (``jobs``) or a Dask ``scheduler`` address."""

    jobs: int | None = None
    scheduler: str | None = None

    def to_dict(self) -> dict[str, Any]:
        return {k: x for k, x in (("jobs", self.jobs), ("scheduler", self.scheduler)) if x}


def parse_executor(value: Any) -> ExecutorSpec:
    t = v.table(value, "executor", optional=["jobs", "scheduler"])
    return ExecutorSpec(
        v.integer(t["jobs"], "executor.jobs", minimum=1) if "jobs" in t else None,
        v.string(t["scheduler"], "executor.scheduler") if "scheduler" in t else None,
    )


@dataclass(frozen=True)
class AbstractionOptions:
    r"""``[abstraction]``: ``transitions`` = "all" (every ordered pair, the paper's) or
    "on-demand" (only the pairs a plan can use), and when an on-demand build stops (``stop``):
    "optimal" (the least rate) or "feasible" (the first plan below rho_bar). ``given``
    says whether the file had the section (it is recorded only then)."""

    transitions: Literal["all", "on-demand"] = "all"
    stop: Literal["optimal", "feasible"] = "optimal"
    given: bool = False

    def to_dict(self) -> dict[str, Any]:
        return {"transitions": self.transitions, "stop": self.stop}


def parse_abstraction(top: Mapping[str, Any]) -> AbstractionOptions:
    if "abstraction" not in top:
        return AbstractionOptions()
    t = v.table(top["abstraction"], "abstraction", optional=["transitions", "stop"])
    mode = v.string(t.get("transitions", "all"), "abstraction.transitions", choices=TRANSITIONS)
    stop = v.string(t.get("stop", "optimal"), "abstraction.stop", choices=STOPS)
    return AbstractionOptions(
        cast(Literal["all", "on-demand"], mode),
        cast(Literal["optimal", "feasible"], stop),
        given=True,
    )


@dataclass(frozen=True)
class SpecificationSpec:
    """``[specification]``: the formula, the rate bound ``rho_bar`` and the objective."""

    formula: str | None = None
    rho_bar: float | None = None
    objective: Literal["rate", "time"] = "rate"

    def to_dict(self) -> dict[str, Any]:
        items = (
            ("formula", self.formula),
            ("rho_bar", self.rho_bar),
            ("objective", self.objective),
        )
        return {k: x for k, x in items if x is not None}


def _check_formula(formula: str, names: Sequence[str]) -> None:
    from ltlcomm.logic import parse

    try:
        f = parse(formula)
    except LtlcommError as exc:
        raise v.err("specification.formula", str(exc).splitlines()[0]) from None
    unknown = sorted(set(f.atoms) - set(names))
    if unknown:
        raise v.err(
            "specification.formula",
            f"proposition(s) {', '.join(unknown)} name no "
            f"region; the regions are {', '.join(names)}",
        )


def parse_specification(value: Any, names: Sequence[str]) -> SpecificationSpec:
    t = v.table(value, "specification", optional=["formula", "rho_bar", "objective"])
    formula = v.string(t["formula"], "specification.formula") if "formula" in t else None
    if formula is not None:
        _check_formula(formula, names)
    rho_bar = None
    if "rho_bar" in t:
        rho_bar = v.number(t["rho_bar"], "specification.rho_bar", positive=True)
        if rho_bar > 1:
            raise v.err("specification.rho_bar", f"expected a rate in (0, 1], got {rho_bar:g}")
    objective = v.string(t.get("objective", "rate"), "specification.objective", choices=OBJECTIVES)
    return SpecificationSpec(formula, rho_bar, cast(Literal["rate", "time"], objective))


@dataclass(frozen=True)
class SimulationSpec:
    """The closed-loop simulation of the plan: suffix ``periods``, the ``disturbance``
    model ("uniform", "vertex" or "zero"), the number of ``runs`` and their ``seed``."""

    periods: int = 3
    disturbance: Literal["uniform", "vertex", "zero"] = "uniform"
    runs: int = 10
    seed: int = 0

    def to_dict(self) -> dict[str, Any]:
        return dataclasses.asdict(self)


def parse_simulation(value: Any) -> SimulationSpec:
    t = v.table(value, "simulation", optional=["periods", "disturbance", "runs", "seed"])
    disturbance = v.string(
        t.get("disturbance", "uniform"), "simulation.disturbance", choices=DISTURBANCES
    )
    return SimulationSpec(
        periods=v.integer(t.get("periods", 3), "simulation.periods", minimum=1),
        disturbance=cast(Literal["uniform", "vertex", "zero"], disturbance),
        runs=v.integer(t.get("runs", 10), "simulation.runs", minimum=1),
        seed=v.integer(t.get("seed", 0), "simulation.seed", minimum=0),
    )


# --- the whole file --------------------------------------------------------------------

REQUIRED = ("system", "disturbance", "constraints", "regions", "initial", "gain")
OPTIONAL = (
    "format",
    "version",
    "name",
    "description",
    "workspace",
    "rrt",
    "abstraction",
    "executor",
    "specification",
    "simulation",
)


@dataclass(frozen=True, eq=False)
class ProblemSpec:
    """Every section of a problem file, parsed (before the sets become polytopes)."""

    header: HeaderSpec
    system: SystemSpec
    disturbance: SetSpec
    constraints: ConstraintsSpec
    workspace: WorkspaceSpec
    regions: tuple[RegionSpec, ...]
    initial: InitialSpec
    gain: GainSpec
    rrt: RRTSpec
    abstraction: AbstractionOptions
    executor: ExecutorSpec
    specification: SpecificationSpec
    simulation: SimulationSpec

    def to_dict(self) -> dict[str, Any]:
        """The canonical content of the file (JSON-ready), sections in file order."""
        d: dict[str, Any] = self.header.to_dict()
        for f in dataclasses.fields(self):
            if f.name == "header":
                continue
            section = getattr(self, f.name)
            if f.name == "regions":
                d["regions"] = [r.to_dict() for r in section]
            elif f.name == "abstraction":
                if section.given:
                    d["abstraction"] = section.to_dict()
            else:
                d[f.name] = section.to_dict()
        return d


def parse_problem(data: Mapping[str, Any]) -> ProblemSpec:
    """Parse every section of ``data`` (a parsed TOML file), in dependency order."""
    top = v.table(data, "", required=REQUIRED, optional=OPTIONAL)
    header = parse_header(top)
    system = parse_system(top["system"])
    n, m = system.n, system.m
    disturbance = parse_set(top["disturbance"], "disturbance", n, full=False)
    constraints = parse_constraints(top["constraints"], n, m)
    workspace = parse_workspace(top.get("workspace", {}), n)
    regions = parse_regions(top["regions"], workspace)
    names = [r.name for r in regions]
    return ProblemSpec(
        header=header,
        system=system,
        disturbance=disturbance,
        constraints=constraints,
        workspace=workspace,
        regions=regions,
        initial=parse_initial(top["initial"], names, n),
        gain=parse_gain(top["gain"], n, m),
        rrt=parse_rrt(top.get("rrt", {}), n),
        abstraction=parse_abstraction(top),
        executor=parse_executor(top.get("executor", {})),
        specification=parse_specification(top.get("specification", {}), names),
        simulation=parse_simulation(top.get("simulation", {})),
    )
