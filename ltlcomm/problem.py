"""The declarative problem file: one TOML file describes a whole ltlcomm problem.

A problem file names the plant, its disturbance and constraints, the map (obstacles and the
regions of interest, whose names are the propositions of the formula), the initial state,
the feedback gain, the parameters of Algorithm 1, the executor that runs it, the
specification (formula, rate bound, objective) and the simulation to run on the result.
:meth:`Problem.from_toml` reads it with :mod:`tomllib` and validates it once, into frozen
typed objects; every error is a :class:`~ltlcomm.errors.ProblemError` whose message starts
with the key path (``regions[2].vertices``) and says what was expected. Unknown keys are
errors, so a misspelt key never goes unnoticed. The format reference is
``docs/problem-format.md``; the JSON Schema of the format (:func:`problem_schema`) is
``docs/problem-schema.json``.

A complete, annotated example (it is :data:`EXAMPLE`; the paper's Section 6 setting with
the deviations of PAPER_NOTES point 6)::

    # ltlcomm problem file. Every section and key is listed here; optional ones say so.
    format = "ltlcomm.problem"      # optional; if given, exactly this string
    version = 1                     # optional; the format version (1 is the only one)
    name = "paper-like"             # optional, free text
    description = "Section 6: double integrator, four 1x1 regions"   # optional

    [system]                        # the plant x+ = A x + B u + w
    time = "continuous"             # "continuous": A, B are Ac, Bc, discretised with a
                                    # zero-order hold of period dt; "discrete": A, B as is
    dt = 0.5                        # sampling period, required iff time = "continuous"
    A = [[0, 0, 1, 0], [0, 0, 0, 1], [0, 0, 0, 0], [0, 0, 0, 0]]
    B = [[0, 0], [0, 0], [1, 0], [0, 1]]

    [disturbance]                   # W, a set of dimension n (see "Sets" below)
    radius = 0.004                  # {w : ||w||_inf <= 0.004}

    [constraints]
    state = { lo = [-10, -10, -2, -2], hi = [10, 10, 2, 2] }   # X (dimension n); it is
                                    # also the outer boundary of the map
    input = { radius = 10 }         # U (dimension m); optional

    [workspace]
    dims = [0, 1]                   # the coordinates the map is drawn in (here the
                                    # position); optional, default: all n coordinates
    velocity = { radius = 0.2 }     # optional default for regions[*].velocity

    [[workspace.obstacles]]         # zero or more obstacles, sets over workspace.dims;
    name = "wall"                   # the state must never enter their interior
    lo = [-1, -6]                   # (name is optional)
    hi = [1, 6]

    [[regions]]                     # two or more disjoint regions of interest
    name = "p1"                     # the proposition of this region (lowercase identifier)
    lo = [-8.5, 7.5]                # a set over workspace.dims (here a 1x1 box)
    hi = [-7.5, 8.5]
    velocity = { radius = 0.2 }     # optional: transitions start (and end) in this region
                                    # x this set over the other coordinates; default:
                                    # workspace.velocity, else the whole region

    [[regions]]
    name = "p2"
    vertices = [[7.5, 7.5], [8.5, 7.5], [8.5, 8.5], [7.5, 8.5]]   # or by vertices

    [[regions]]
    name = "p3"
    lo = [-8.5, -8.5]
    hi = [-7.5, -7.5]

    [[regions]]
    name = "p4"
    A = [[1, 0], [-1, 0], [0, 1], [0, -1]]     # or as {x : A x <= b}
    b = [8.8, -7.8, -7.9, 8.9]

    [initial]
    region = "p4"                   # the region the run starts in
    x0 = [8.3, -8.4, 0, 0]          # must lie in that region's initial set

    [gain]                          # K of u = K (x - xhat) + uhat; A + B K must be stable
    method = "held_dlqr"            # "matrix" (give K = [[...]]), "dlqr" (LQR of (A, B))
    hold = 8                        # or "held_dlqr" (LQR of the hold-step lifted system)
    Q = 1.0                         # number (times I), list (diagonal) or matrix
    R = 1.0

    [rrt]                           # Algorithm 1; every key is optional
    L_max = 20                      # longest hold between two communications
    N_max = 500                     # iterations of the tree
    epsilon = 0.5                   # IfClose tolerance
    sampling = "near"               # "uniform" over X, or "near" the nearest node
    seed = 0                        # the build's seed; each pair's seed derives from it

    [executor]                      # optional: where the region pairs run
    jobs = 2                        # worker processes (default: os.cpu_count())
    # scheduler = "tcp://127.0.0.1:8786"   # a Dask scheduler instead of local processes

    [specification]
    formula = "(F p1 & F p2 & F p3 & F p4) & ((G F p1 & G F p2) | (G F p1 & G F p2 & G F p3))"
    rho_bar = 0.1                   # optional: bound on the average communication rate
    objective = "rate"              # optional: "rate" (default) or "time"

    [simulation]                    # optional; the closed-loop runs on the plan
    periods = 3                     # suffix periods simulated
    disturbance = "uniform"         # "uniform", "vertex" (worst case) or "zero"
    runs = 10                       # number of runs
    seed = 1
    # (end of the example)

**Sets.** Wherever a set is expected (``disturbance``, ``constraints.state``,
``constraints.input``, each obstacle, each region, ``velocity``) it is a table with exactly
one of these forms: ``lo`` and ``hi`` (a box), ``radius`` with an optional ``center`` (the
box ``center +- radius``; ``radius`` is a number or one number per coordinate),
``vertices`` (the convex hull of the listed points) or ``A`` and ``b`` (the polytope
``{x : A x <= b}``). Regions, obstacles and the state set must be bounded and have an
interior. Regions and obstacles live in the coordinates ``workspace.dims``: in the state
space the region is ``{x in X : x[dims] in region}``, and ``velocity`` constrains the other
coordinates of the region's initial set.

Examples
--------
>>> problem = Problem.from_text(EXAMPLE)
>>> problem.region_names, problem.initial_region, problem.system.n
(('p1', 'p2', 'p3', 'p4'), 'p4', 4)
>>> problem.initial_set("p4").contains(problem.x0)
True
>>> Problem.from_text(EXAMPLE.replace("N_max", "Nmax"))
Traceback (most recent call last):
...
ltlcomm.errors.ProblemError: rrt.Nmax: unknown key; expected one of ...
"""

from __future__ import annotations

import json
import math
import re
import tomllib
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any, Literal

import numpy as np
from numpy.typing import NDArray

from ltlcomm.errors import LtlcommError, ProblemError

if TYPE_CHECKING:  # pragma: no cover
    from ltlcomm.dynamics import LinearSystem
    from ltlcomm.geometry import HPolytope, Workspace
    from ltlcomm.reach import RRTParams

__all__ = [
    "EXAMPLE",
    "FORMAT",
    "VERSION",
    "GainSpec",
    "Problem",
    "RegionSpec",
    "SetSpec",
    "SimulationSpec",
    "problem_schema",
    "schema_json",
]

FORMAT = "ltlcomm.problem"
VERSION = 1

FloatArray = NDArray[np.float64]

# Region names are the propositions of the formula: an unquoted atom of the LTL grammar.
_NAME = re.compile(r"[a-z_][A-Za-z0-9_]*\Z")
_RESERVED = frozenset({"true", "false"})

_RRT_KEYS: dict[str, str] = {
    # key -> kind; all optional, the defaults are RRTParams' defaults (a test checks that
    # these are exactly the fields of ltlcomm.reach.RRTParams)
    "L_max": "int",
    "N_max": "int",
    "epsilon": "float",
    "sampling": "str",
    "sample_radius": "radius",
    "goal_bias": "fraction",
    "max_sample_tries": "int",
    "stop_when_found": "bool",
    "sets": "sets",
    "lp_tol": "fraction",
}
_SAMPLING = ("uniform", "near")
_SETS = ("lazy", "explicit")
_DISTURBANCES = ("uniform", "vertex", "zero")
_OBJECTIVES = ("rate", "time")
_GAIN_METHODS = ("matrix", "dlqr", "held_dlqr")


# --- small validators --------------------------------------------------------------------


def _err(path: str, message: str) -> ProblemError:
    return ProblemError(f"{path}: {message}", path=path)


def _join(path: str, key: str | int) -> str:
    if isinstance(key, int):
        return f"{path}[{key}]"
    return f"{path}.{key}" if path else key


def _describe(value: Any) -> str:
    text = repr(value)
    if len(text) > 60:
        text = text[:57] + "..."
    return f"{type(value).__name__} {text}"


def _table(
    value: Any, path: str, *, required: Sequence[str] = (), optional: Sequence[str] = ()
) -> dict[str, Any]:
    if not isinstance(value, Mapping):
        raise _err(path, f"expected a table, got {_describe(value)}")
    allowed = [*required, *optional]
    for key in value:
        if key not in allowed:
            raise _err(_join(path, key), f"unknown key; expected one of {', '.join(allowed)}")
    for key in required:
        if key not in value:
            raise _err(_join(path, key), "missing required key")
    return dict(value)


def _is_number(v: Any) -> bool:
    return isinstance(v, int | float) and not isinstance(v, bool)


def _number(value: Any, path: str, *, positive: bool = False, nonneg: bool = False) -> float:
    if not _is_number(value) or not math.isfinite(value):
        raise _err(path, f"expected a finite number, got {_describe(value)}")
    if positive and value <= 0:
        raise _err(path, f"expected a positive number, got {value!r}")
    if nonneg and value < 0:
        raise _err(path, f"expected a number >= 0, got {value!r}")
    return float(value)


def _integer(value: Any, path: str, *, minimum: int | None = None) -> int:
    if not isinstance(value, int) or isinstance(value, bool):
        raise _err(path, f"expected an integer, got {_describe(value)}")
    if minimum is not None and value < minimum:
        raise _err(path, f"expected an integer >= {minimum}, got {value}")
    return int(value)


def _string(value: Any, path: str, *, choices: Sequence[str] | None = None) -> str:
    if not isinstance(value, str):
        raise _err(path, f"expected a string, got {_describe(value)}")
    if choices is not None and value not in choices:
        options = ", ".join(f'"{c}"' for c in choices)
        raise _err(path, f"expected one of {options}, got {value!r}")
    return value


def _vector(value: Any, path: str, *, length: int | None = None) -> FloatArray:
    if not isinstance(value, list) or not value:
        raise _err(path, f"expected a non-empty list of numbers, got {_describe(value)}")
    for i, v in enumerate(value):
        _number(v, _join(path, i))
    if length is not None and len(value) != length:
        raise _err(path, f"expected {length} numbers, got {len(value)}")
    return _frozen(np.array(value, dtype=float))


def _matrix(
    value: Any, path: str, *, rows: int | None = None, cols: int | None = None
) -> FloatArray:
    if not isinstance(value, list) or not value or not all(isinstance(r, list) for r in value):
        raise _err(path, f"expected a matrix (a list of rows of numbers), got {_describe(value)}")
    width = len(value[0])
    for i, row in enumerate(value):
        _vector(row, _join(path, i))
        if len(row) != width:
            raise _err(_join(path, i), f"expected {width} numbers like row 0, got {len(row)}")
    if rows is not None and len(value) != rows:
        raise _err(path, f"expected {rows} rows, got {len(value)}")
    if cols is not None and width != cols:
        raise _err(path, f"expected {cols} columns, got {width}")
    return _frozen(np.array(value, dtype=float))


def _frozen(a: FloatArray) -> FloatArray:
    a.setflags(write=False)
    return a


def _weight(value: Any, path: str, size: int) -> FloatArray:
    """A weight matrix: a number (times I), a list (the diagonal) or a matrix."""
    if _is_number(value):
        return _frozen(_number(value, path, positive=True) * np.eye(size))
    if isinstance(value, list) and value and not isinstance(value[0], list):
        return _frozen(np.diag(_vector(value, path, length=size)))
    return _matrix(value, path, rows=size, cols=size)


# --- sets --------------------------------------------------------------------------------

_SET_KEYS = ("lo", "hi", "radius", "center", "vertices", "A", "b")


@dataclass(frozen=True, eq=False)
class SetSpec:
    """A set of the problem file, validated and kept as data (arrays, no cdd objects).

    ``kind`` is ``"box"`` (``lo``, ``hi``; also the ``radius``/``center`` form),
    ``"vertices"`` (``points``, rows) or ``"halfspaces"`` (``A``, ``b``).
    """

    kind: Literal["box", "vertices", "halfspaces"]
    dim: int
    lo: FloatArray | None = None
    hi: FloatArray | None = None
    points: FloatArray | None = None
    A: FloatArray | None = None
    b: FloatArray | None = None

    def halfspaces(self) -> tuple[FloatArray, FloatArray]:
        """Return ``(A, b)`` with the set equal to ``{x : A x <= b}`` (float arrays)."""
        if self.kind == "box":
            assert self.lo is not None and self.hi is not None
            eye = np.eye(self.dim)
            return np.vstack([eye, -eye]), np.concatenate([self.hi, -self.lo])
        if self.kind == "halfspaces":
            assert self.A is not None and self.b is not None
            return np.array(self.A), np.array(self.b)
        from ltlcomm.geometry import VPolytope

        assert self.points is not None
        H = VPolytope(self.points).to_h()
        return np.array(H.A, dtype=float), np.array(H.b, dtype=float)

    def to_dict(self) -> dict[str, Any]:
        """The set as a problem-file table (JSON-ready)."""
        if self.kind == "box":
            assert self.lo is not None and self.hi is not None
            return {"lo": self.lo.tolist(), "hi": self.hi.tolist()}
        if self.kind == "vertices":
            assert self.points is not None
            return {"vertices": self.points.tolist()}
        assert self.A is not None and self.b is not None
        return {"A": self.A.tolist(), "b": self.b.tolist()}


def _set(
    value: Any, path: str, dim: int, *, extra: Sequence[str] = (), full: bool = True
) -> SetSpec:
    """Validate a set table of dimension ``dim``; ``full``: it must have an interior."""
    t = _table(value, path, optional=[*_SET_KEYS, *extra])
    groups = {
        "lo": ("lo", "hi"),
        "radius": ("radius", "center"),
        "vertices": ("vertices",),
        "A": ("A", "b"),
    }
    forms = [f for f, keys in groups.items() if any(k in t for k in keys)]
    if len(forms) != 1:
        got = ", ".join(k for k in _SET_KEYS if k in t) or "none"
        raise _err(
            path,
            "expected exactly one set form: lo and hi, radius (and center), "
            f"vertices, or A and b; got keys: {got}",
        )
    form = forms[0]
    for k in groups[form]:
        if k not in t and k != "center":
            raise _err(_join(path, k), f"missing: this set form needs {' and '.join(groups[form])}")
    if form == "lo":
        lo = _vector(t["lo"], _join(path, "lo"), length=dim)
        hi = _vector(t["hi"], _join(path, "hi"), length=dim)
        _box_order(lo, hi, path, full)
        return SetSpec("box", dim, lo=lo, hi=hi)
    if form == "radius":
        r = t["radius"]
        if _is_number(r):
            rad = np.full(dim, _number(r, _join(path, "radius"), nonneg=True))
        else:
            rad = _vector(r, _join(path, "radius"), length=dim)
            for i, v in enumerate(rad):
                _number(v, _join(_join(path, "radius"), i), nonneg=True)
        center = (
            _vector(t["center"], _join(path, "center"), length=dim)
            if "center" in t
            else np.zeros(dim)
        )
        lo, hi = _frozen(center - rad), _frozen(center + rad)
        _box_order(lo, hi, path, full, key="radius")
        return SetSpec("box", dim, lo=lo, hi=hi)
    if form == "vertices":
        pts = _matrix(t["vertices"], _join(path, "vertices"), cols=dim)
        if full:
            rank = np.linalg.matrix_rank(pts[1:] - pts[0]) if len(pts) > 1 else 0
            if rank < dim:
                raise _err(
                    _join(path, "vertices"),
                    f"expected points spanning a {dim}-dimensional polytope (at least "
                    f"{dim + 1} affinely independent points), got rank {rank}",
                )
        return SetSpec("vertices", dim, points=pts)
    A = _matrix(t["A"], _join(path, "A"), cols=dim)
    b = _vector(t["b"], _join(path, "b"), length=A.shape[0])
    return SetSpec("halfspaces", dim, A=A, b=b)


def _box_order(lo: FloatArray, hi: FloatArray, path: str, full: bool, key: str = "hi") -> None:
    bad = np.flatnonzero(hi < lo) if not full else np.flatnonzero(hi <= lo)
    if bad.size:
        i = int(bad[0])
        need = "lo < hi" if full else "lo <= hi"
        raise _err(
            _join(path, key),
            f"expected {need} in every coordinate, got lo[{i}] = {lo[i]:g}, hi[{i}] = {hi[i]:g}",
        )


# --- the typed objects -------------------------------------------------------------------


@dataclass(frozen=True, eq=False)
class RegionSpec:
    """A region of interest: its name (= proposition), its set over ``workspace.dims`` and
    the set over the other coordinates that its initial set uses (``None``: all of X)."""

    name: str
    set: SetSpec
    velocity: SetSpec | None


@dataclass(frozen=True, eq=False)
class GainSpec:
    """How the feedback gain K is given: ``method`` "matrix" (``K``), "dlqr" or
    "held_dlqr" (``Q``, ``R`` and, for held_dlqr, ``hold``)."""

    method: Literal["matrix", "dlqr", "held_dlqr"]
    K: FloatArray | None = None
    Q: FloatArray | None = None
    R: FloatArray | None = None
    hold: int | None = None


@dataclass(frozen=True)
class SimulationSpec:
    """The closed-loop simulation of the plan: suffix ``periods``, the ``disturbance``
    model ("uniform", "vertex" or "zero"), the number of ``runs`` and their ``seed``."""

    periods: int = 3
    disturbance: Literal["uniform", "vertex", "zero"] = "uniform"
    runs: int = 10
    seed: int = 0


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
    # derived, filled by from_dict
    system: LinearSystem
    workspace: Workspace
    lifted_obstacles: tuple[HPolytope, ...]
    K: FloatArray
    rrt: RRTParams
    _initial_sets: Mapping[str, HPolytope]
    _data: Mapping[str, Any]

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
        p = Path(path)
        with p.open("rb") as fh:
            raw = fh.read()
        return cls.from_text(raw.decode("utf-8"), source=str(p))

    @classmethod
    def from_text(cls, text: str, *, source: str | None = None) -> Problem:
        """Validate a problem given as TOML text (``source`` names it in errors)."""
        try:
            data = tomllib.loads(text)
        except tomllib.TOMLDecodeError as exc:
            where = f"{source}: " if source else ""
            raise ProblemError(f"{where}not valid TOML: {exc}") from None
        return cls.from_dict(data, source=source)

    @classmethod
    def from_dict(cls, data: Mapping[str, Any], *, source: str | None = None) -> Problem:
        """Validate a problem given as the dictionary a TOML file parses into."""
        return _build(data, source)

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
        return json.loads(json.dumps(self._data))

    def fingerprint_data(self) -> dict[str, Any]:
        """The part of :meth:`to_dict` that determines the transition system T (everything
        but the specification, the simulation, the executor and the descriptive keys)."""
        d = self.to_dict()
        for key in (
            "format",
            "version",
            "name",
            "description",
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


# --- validation --------------------------------------------------------------------------


def _lift(
    A: FloatArray, b: FloatArray, cols: Sequence[int], n: int
) -> tuple[FloatArray, FloatArray]:
    full = np.zeros((A.shape[0], n))
    full[:, list(cols)] = A
    return full, np.asarray(b, dtype=float)


def _hpoly(A: FloatArray, b: FloatArray, path: str) -> HPolytope:
    from ltlcomm.geometry import HPolytope

    try:
        return HPolytope(A, b)
    except LtlcommError as exc:
        raise _err(path, str(exc)) from None


def _reduced(P: HPolytope, path: str) -> HPolytope:
    """Drop the rows that lifting and intersecting with X made redundant (fewer rows, faster
    LPs later). One LP per row: row i is redundant when max a_i x over the other rows is
    <= b_i. (HPolytope.remove_redundancy enumerates vertices, which is exponential for a
    simplex cut by a box in 15+ dimensions.)"""
    from scipy.optimize import linprog

    A, b = np.array(P.A, dtype=float), np.array(P.b, dtype=float)
    keep = np.ones(len(b), dtype=bool)
    for i in range(len(b)):
        others = keep.copy()
        others[i] = False
        if not others.any():
            continue
        res = linprog(-A[i], A_ub=A[others], b_ub=b[others], bounds=(None, None), method="highs")
        if res.status == 0 and -res.fun <= b[i] + 1e-9 * max(1.0, abs(b[i])):
            keep[i] = False
    if keep.all():
        return P
    return _hpoly(A[keep], b[keep], path)


def _halfspaces(spec: SetSpec, path: str) -> tuple[FloatArray, FloatArray]:
    try:
        return spec.halfspaces()
    except LtlcommError as exc:
        raise _err(path, str(exc)) from None


def _build(data: Mapping[str, Any], source: str | None) -> Problem:
    top = _table(
        data,
        "",
        required=["system", "disturbance", "constraints", "regions", "initial", "gain"],
        optional=[
            "format",
            "version",
            "name",
            "description",
            "workspace",
            "rrt",
            "executor",
            "specification",
            "simulation",
        ],
    )
    if "format" in top:
        _string(top["format"], "format", choices=[FORMAT])
    if "version" in top:
        v = _integer(top["version"], "version")
        if v != VERSION:
            raise _err("version", f"this ltlcomm reads format version {VERSION}, got {v}")
    name = _string(top.get("name", ""), "name")
    description = _string(top.get("description", ""), "description")

    # system
    sys_t = _table(top["system"], "system", required=["time", "A", "B"], optional=["dt"])
    time = _string(sys_t["time"], "system.time", choices=["continuous", "discrete"])
    A = _matrix(sys_t["A"], "system.A")
    n = A.shape[0]
    if A.shape[1] != n:
        raise _err("system.A", f"expected a square matrix, got {A.shape[0]}x{A.shape[1]}")
    B = _matrix(sys_t["B"], "system.B", rows=n)
    m = B.shape[1]
    dt: float | None = None
    if time == "continuous":
        if "dt" not in sys_t:
            raise _err("system.dt", 'missing: time = "continuous" needs the sampling period')
        dt = _number(sys_t["dt"], "system.dt", positive=True)
    elif "dt" in sys_t:
        dt = _number(sys_t["dt"], "system.dt", positive=True)

    W = _set(top["disturbance"], "disturbance", n, full=False)
    con = _table(top["constraints"], "constraints", required=["state"], optional=["input"])
    X = _set(con["state"], "constraints.state", n)
    U = _set(con["input"], "constraints.input", m) if "input" in con else None

    # workspace
    ws = _table(top.get("workspace", {}), "workspace", optional=["dims", "obstacles", "velocity"])
    if "dims" in ws:
        raw_dims = ws["dims"]
        if not isinstance(raw_dims, list) or not raw_dims:
            raise _err(
                "workspace.dims",
                f"expected a non-empty list of coordinate indices, got {_describe(raw_dims)}",
            )
        dims = tuple(
            _integer(d, _join("workspace.dims", i), minimum=0) for i, d in enumerate(raw_dims)
        )
        if any(d >= n for d in dims) or list(dims) != sorted(set(dims)):
            raise _err(
                "workspace.dims",
                f"expected increasing, distinct indices in 0..{n - 1}, got {list(dims)}",
            )
    else:
        dims = tuple(range(n))
    rest = tuple(i for i in range(n) if i not in dims)
    d = len(dims)

    def velocity(value: Any, path: str) -> SetSpec:
        if not rest:
            raise _err(
                path,
                "workspace.dims covers every coordinate, so there is nothing "
                "left for a velocity set; remove it or set workspace.dims",
            )
        return _set(value, path, len(rest))

    default_velocity = velocity(ws["velocity"], "workspace.velocity") if "velocity" in ws else None
    obstacles: list[SetSpec] = []
    obstacle_names: list[str | None] = []
    raw_obs = ws.get("obstacles", [])
    if not isinstance(raw_obs, list):
        raise _err(
            "workspace.obstacles",
            f"expected an array of tables ([[workspace.obstacles]]), got {_describe(raw_obs)}",
        )
    for i, o in enumerate(raw_obs):
        path = _join("workspace.obstacles", i)
        obstacles.append(_set(o, path, d, extra=["name"]))
        obstacle_names.append(_string(o["name"], _join(path, "name")) if "name" in o else None)

    # regions
    raw_regions = top["regions"]
    if not isinstance(raw_regions, list):
        raise _err(
            "regions", f"expected an array of tables ([[regions]]), got {_describe(raw_regions)}"
        )
    if len(raw_regions) < 2:
        raise _err("regions", f"expected at least 2 regions, got {len(raw_regions)}")
    regions: list[RegionSpec] = []
    for i, r in enumerate(raw_regions):
        path = _join("regions", i)
        t = _table(r, path, required=["name"], optional=[*_SET_KEYS, "velocity"])
        rname = _string(t["name"], _join(path, "name"))
        if not _NAME.match(rname) or rname in _RESERVED:
            raise _err(
                _join(path, "name"),
                "expected a lowercase identifier usable as a "
                f"proposition in the formula ([a-z_][A-Za-z0-9_]*, not true/false), "
                f"got {rname!r}",
            )
        if rname in (q.name for q in regions):
            raise _err(_join(path, "name"), f"duplicate region name {rname!r}")
        rset = _set({k: v for k, v in t.items() if k not in ("name", "velocity")}, path, d)
        vel = (
            velocity(t["velocity"], _join(path, "velocity"))
            if "velocity" in t
            else default_velocity
        )
        regions.append(RegionSpec(rname, rset, vel))
    names = [r.name for r in regions]

    # initial state
    ini = _table(top["initial"], "initial", required=["region", "x0"])
    initial_region = _string(ini["region"], "initial.region")
    if initial_region not in names:
        raise _err(
            "initial.region",
            f"expected one of the region names {', '.join(names)}, got {initial_region!r}",
        )
    x0 = _vector(ini["x0"], "initial.x0", length=n)

    # gain
    g = _table(top["gain"], "gain", optional=["method", "K", "Q", "R", "hold"])
    method = _string(
        g.get("method", "matrix" if "K" in g else "dlqr"), "gain.method", choices=_GAIN_METHODS
    )
    if method == "matrix":
        allowed = {"method", "K"}
        if "K" not in g:
            raise _err("gain.K", 'missing: method = "matrix" needs the gain matrix K (m x n)')
        gain = GainSpec("matrix", K=_matrix(g["K"], "gain.K", rows=m, cols=n))
    else:
        allowed = {"method", "Q", "R"} | ({"hold"} if method == "held_dlqr" else set())
        for key in ("Q", "R", *(["hold"] if method == "held_dlqr" else [])):
            if key not in g:
                raise _err(_join("gain", key), f'missing: method = "{method}" needs {key}')
        gain = GainSpec(
            method,  # type: ignore[arg-type]
            Q=_weight(g["Q"], "gain.Q", n),
            R=_weight(g["R"], "gain.R", m),
            hold=(_integer(g["hold"], "gain.hold", minimum=1) if method == "held_dlqr" else None),
        )
    for key in g:
        if key not in allowed:
            raise _err(
                _join("gain", key),
                f'not used with method = "{method}"; expected only {", ".join(sorted(allowed))}',
            )

    # Algorithm 1
    rrt_t = _table(top.get("rrt", {}), "rrt", optional=[*_RRT_KEYS, "seed"])
    rrt_options: dict[str, Any] = {}
    for key, kind in _RRT_KEYS.items():
        if key not in rrt_t:
            continue
        path = _join("rrt", key)
        if kind == "int":
            rrt_options[key] = _integer(rrt_t[key], path, minimum=1)
        elif kind == "float":
            rrt_options[key] = _number(rrt_t[key], path, positive=True)
        elif kind == "fraction":
            value = _number(rrt_t[key], path, nonneg=True)
            if value >= 1:
                raise _err(path, f"expected a number in [0, 1), got {value:g}")
            rrt_options[key] = value
        elif kind == "radius":
            value = rrt_t[key]
            if isinstance(value, list):
                rrt_options[key] = [
                    _number(v, _join(path, i), positive=True) for i, v in enumerate(value)
                ]
                if len(value) != n:
                    raise _err(
                        path, f"expected one radius per state coordinate ({n}), got {len(value)}"
                    )
            else:
                rrt_options[key] = _number(value, path, positive=True)
        elif kind == "sets":
            rrt_options[key] = _string(rrt_t[key], path, choices=_SETS)
        elif kind == "bool":
            if not isinstance(rrt_t[key], bool):
                raise _err(path, f"expected true or false, got {_describe(rrt_t[key])}")
            rrt_options[key] = rrt_t[key]
        else:
            rrt_options[key] = _string(rrt_t[key], path, choices=_SAMPLING)
    seed = _integer(rrt_t.get("seed", 0), "rrt.seed", minimum=0)

    ex = _table(top.get("executor", {}), "executor", optional=["jobs", "scheduler"])
    jobs = _integer(ex["jobs"], "executor.jobs", minimum=1) if "jobs" in ex else None
    scheduler = _string(ex["scheduler"], "executor.scheduler") if "scheduler" in ex else None

    spec = _table(
        top.get("specification", {}), "specification", optional=["formula", "rho_bar", "objective"]
    )
    formula = _string(spec["formula"], "specification.formula") if "formula" in spec else None
    if formula is not None:
        _check_formula(formula, names)
    rho_bar = None
    if "rho_bar" in spec:
        rho_bar = _number(spec["rho_bar"], "specification.rho_bar", positive=True)
        if rho_bar > 1:
            raise _err("specification.rho_bar", f"expected a rate in (0, 1], got {rho_bar:g}")
    objective = _string(
        spec.get("objective", "rate"), "specification.objective", choices=_OBJECTIVES
    )

    sim_t = _table(
        top.get("simulation", {}), "simulation", optional=["periods", "disturbance", "runs", "seed"]
    )
    simulation = SimulationSpec(
        periods=_integer(sim_t.get("periods", 3), "simulation.periods", minimum=1),
        disturbance=_string(
            sim_t.get("disturbance", "uniform"), "simulation.disturbance", choices=_DISTURBANCES
        ),  # type: ignore[arg-type]
        runs=_integer(sim_t.get("runs", 10), "simulation.runs", minimum=1),
        seed=_integer(sim_t.get("seed", 0), "simulation.seed", minimum=0),
    )

    # normalised data (JSON-ready): the canonical content, for fingerprints and records
    norm: dict[str, Any] = {
        "format": FORMAT,
        "version": VERSION,
        "name": name,
        "description": description,
        "system": {
            "time": time,
            "A": A.tolist(),
            "B": B.tolist(),
            **({"dt": dt} if dt is not None else {}),
        },
        "disturbance": W.to_dict(),
        "constraints": {"state": X.to_dict(), **({"input": U.to_dict()} if U else {})},
        "workspace": {
            "dims": list(dims),
            "obstacles": [
                {**o.to_dict(), **({"name": nm} if nm else {})}
                for o, nm in zip(obstacles, obstacle_names, strict=True)
            ],
        },
        "regions": [
            {
                "name": r.name,
                **r.set.to_dict(),
                **({"velocity": r.velocity.to_dict()} if r.velocity else {}),
            }
            for r in regions
        ],
        "initial": {"region": initial_region, "x0": x0.tolist()},
        "gain": _gain_dict(gain),
        "rrt": {**rrt_options, "seed": seed},
        "executor": {k: v for k, v in (("jobs", jobs), ("scheduler", scheduler)) if v},
        "specification": {
            k: v
            for k, v in (("formula", formula), ("rho_bar", rho_bar), ("objective", objective))
            if v is not None
        },
        "simulation": {
            "periods": simulation.periods,
            "disturbance": simulation.disturbance,
            "runs": simulation.runs,
            "seed": simulation.seed,
        },
    }

    # the objects of the layers below
    system, workspace, lifted_obstacles, K, rrt, initial_sets = _assemble(
        time,
        A,
        B,
        dt,
        W,
        X,
        U,
        dims,
        rest,
        obstacles,
        regions,
        initial_region,
        x0,
        gain,
        rrt_options,
    )

    return Problem(
        name=name,
        description=description,
        source=source,
        time=time,  # type: ignore[arg-type]
        A_input=A,
        B_input=B,
        dt=dt,
        disturbance=W,
        state=X,
        input=U,
        dims=dims,
        obstacles=tuple(obstacles),
        obstacle_names=tuple(obstacle_names),
        regions=tuple(regions),
        initial_region=initial_region,
        x0=x0,
        gain=gain,
        rrt_options=rrt_options,
        seed=seed,
        jobs=jobs,
        scheduler=scheduler,
        formula=formula,
        rho_bar=rho_bar,
        objective=objective,  # type: ignore[arg-type]
        simulation=simulation,
        system=system,
        workspace=workspace,
        lifted_obstacles=lifted_obstacles,
        K=K,
        rrt=rrt,
        _initial_sets=initial_sets,
        _data=norm,
    )


def _gain_dict(g: GainSpec) -> dict[str, Any]:
    if g.method == "matrix":
        assert g.K is not None
        return {"method": "matrix", "K": g.K.tolist()}
    assert g.Q is not None and g.R is not None
    out: dict[str, Any] = {"method": g.method, "Q": g.Q.tolist(), "R": g.R.tolist()}
    if g.hold is not None:
        out["hold"] = g.hold
    return out


def _check_formula(formula: str, names: Sequence[str]) -> None:
    from ltlcomm.logic import parse

    try:
        f = parse(formula)
    except LtlcommError as exc:
        raise _err("specification.formula", str(exc).splitlines()[0]) from None
    unknown = sorted(set(f.atoms) - set(names))
    if unknown:
        raise _err(
            "specification.formula",
            f"proposition(s) {', '.join(unknown)} name no "
            f"region; the regions are {', '.join(names)}",
        )


def _assemble(
    time: str,
    A: FloatArray,
    B: FloatArray,
    dt: float | None,
    W: SetSpec,
    X: SetSpec,
    U: SetSpec | None,
    dims: tuple[int, ...],
    rest: tuple[int, ...],
    obstacles: Sequence[SetSpec],
    regions: Sequence[RegionSpec],
    initial_region: str,
    x0: FloatArray,
    gain: GainSpec,
    rrt_options: Mapping[str, Any],
) -> tuple[Any, Any, tuple[Any, ...], FloatArray, Any, dict[str, Any]]:
    from ltlcomm.dynamics import LinearSystem, check_schur, dlqr, held_dlqr
    from ltlcomm.geometry import Workspace
    from ltlcomm.reach import RRTParams

    n = A.shape[0]
    XA, Xb = _halfspaces(X, "constraints.state")
    X_poly = _hpoly(XA, Xb, "constraints.state")
    if not X_poly.is_bounded():
        raise _err("constraints.state", "expected a bounded set")
    if X_poly.is_empty():
        raise _err("constraints.state", "expected a non-empty set")
    W_poly = _hpoly(*_halfspaces(W, "disturbance"), "disturbance")
    if W_poly.is_empty():
        raise _err("disturbance", "expected a non-empty set")
    U_poly = _hpoly(*_halfspaces(U, "constraints.input"), "constraints.input") if U else None

    try:
        if time == "continuous":
            assert dt is not None
            system = LinearSystem.from_continuous(A, B, dt, W=W_poly, X=X_poly, U=U_poly)
        else:
            system = LinearSystem(A, B, W_poly, X_poly, U_poly, dt=dt)
    except LtlcommError as exc:
        raise _err("system", str(exc)) from None

    try:
        if gain.method == "matrix":
            assert gain.K is not None
            K = np.array(gain.K)
        else:
            assert gain.Q is not None and gain.R is not None
            if gain.method == "dlqr":
                K = np.asarray(dlqr(system.A, system.B, gain.Q, gain.R), dtype=np.float64)
            else:
                assert gain.hold is not None
                K = np.asarray(
                    held_dlqr(system.A, system.B, gain.hold, gain.Q, gain.R), dtype=np.float64
                )
    except LtlcommError as exc:
        raise _err("gain", str(exc)) from None
    try:
        check_schur(system.A, system.B, K)
    except LtlcommError as exc:
        raise _err("gain", str(exc)) from None
    K = _frozen(K)

    def lifted(spec: SetSpec, path: str) -> tuple[FloatArray, FloatArray]:
        a, b = _halfspaces(spec, path)
        return _lift(a, b, dims, n)

    region_polys: dict[str, Any] = {}
    initial_sets: dict[str, Any] = {}
    for i, r in enumerate(regions):
        path = _join("regions", i)
        ra, rb = lifted(r.set, path)
        RA, Rb = np.vstack([ra, XA]), np.concatenate([rb, Xb])
        region = _hpoly(RA, Rb, path)
        if region.is_empty():
            raise _err(path, "the region does not meet constraints.state")
        region = _reduced(region, path)
        region_polys[r.name] = region
        if r.velocity is not None:
            vpath = _join(path, "velocity")
            va, vb = _halfspaces(r.velocity, vpath)
            la, lb = _lift(va, vb, rest, n)
            init = _hpoly(np.vstack([RA, la]), np.concatenate([Rb, lb]), vpath)
            if init.is_empty():
                raise _err(vpath, "the initial set (region x velocity) is empty")
            initial_sets[r.name] = _reduced(init, vpath)
        else:
            initial_sets[r.name] = region
    obstacle_polys = []
    for i, o in enumerate(obstacles):
        path = _join("workspace.obstacles", i)
        oa, ob = lifted(o, path)
        obstacle = _hpoly(np.vstack([oa, XA]), np.concatenate([ob, Xb]), path)
        if obstacle.is_empty():
            raise _err(path, "the obstacle does not meet constraints.state")
        obstacle_polys.append(_reduced(obstacle, path))
    try:
        workspace = Workspace(X_poly, obstacles=obstacle_polys, regions=region_polys)
    except LtlcommError as exc:
        raise _err("regions", str(exc)) from None

    if not initial_sets[initial_region].contains(x0):
        raise _err(
            "initial.x0",
            f"x0 = {x0.tolist()} is not in the initial set of region "
            f"{initial_region!r} (the region, times its velocity set if given)",
        )
    try:
        rrt = RRTParams(**rrt_options)
    except (LtlcommError, TypeError, ValueError) as exc:
        raise _err("rrt", str(exc)) from None
    return system, workspace, tuple(obstacle_polys), K, rrt, initial_sets


# --- the JSON Schema of the format -------------------------------------------------------


def _num() -> dict[str, Any]:
    return {"type": "number"}


def _vec() -> dict[str, Any]:
    return {"type": "array", "items": _num(), "minItems": 1}


def _mat() -> dict[str, Any]:
    return {"type": "array", "items": {"$ref": "#/$defs/vector"}, "minItems": 1}


def problem_schema() -> dict[str, Any]:
    """Return the JSON Schema (draft 2020-12) of the problem-file format.

    The schema checks the structure (sections, keys, types, enumerations); the checks
    that relate sections to each other (dimensions, region names, stability of the gain)
    are done by :meth:`Problem.from_dict`. ``docs/problem-schema.json`` is this schema,
    written by :func:`schema_json`.

    Examples
    --------
    >>> s = problem_schema()
    >>> s["required"]
    ['system', 'disturbance', 'constraints', 'regions', 'initial', 'gain']
    """
    set_forms = [
        {
            "required": ["lo", "hi"],
            "not": {
                "anyOf": [{"required": [k]} for k in ("radius", "center", "vertices", "A", "b")]
            },
        },
        {
            "required": ["radius"],
            "not": {"anyOf": [{"required": [k]} for k in ("lo", "hi", "vertices", "A", "b")]},
        },
        {
            "required": ["vertices"],
            "not": {
                "anyOf": [{"required": [k]} for k in ("lo", "hi", "radius", "center", "A", "b")]
            },
        },
        {
            "required": ["A", "b"],
            "not": {
                "anyOf": [{"required": [k]} for k in ("lo", "hi", "radius", "center", "vertices")]
            },
        },
    ]
    set_props: dict[str, Any] = {
        "lo": {"$ref": "#/$defs/vector", "description": "lower corner of a box"},
        "hi": {"$ref": "#/$defs/vector", "description": "upper corner of a box"},
        "radius": {
            "oneOf": [
                {"type": "number", "minimum": 0},
                {"type": "array", "items": {"type": "number", "minimum": 0}, "minItems": 1},
            ],
            "description": "half-widths of the box center +- radius",
        },
        "center": {"$ref": "#/$defs/vector", "description": "center (with radius; default 0)"},
        "vertices": {"$ref": "#/$defs/matrix", "description": "points; the set is their hull"},
        "A": {"$ref": "#/$defs/matrix", "description": "the set is {x : A x <= b}"},
        "b": {"$ref": "#/$defs/vector"},
    }

    def set_schema(
        description: str, extra: Mapping[str, Any] | None = None, required: Sequence[str] = ()
    ) -> dict[str, Any]:
        props = {**set_props, **(extra or {})}
        s: dict[str, Any] = {
            "type": "object",
            "description": description,
            "properties": props,
            "additionalProperties": False,
            "oneOf": set_forms,
        }
        if required:
            s["required"] = list(required)
        return s

    weight = {
        "oneOf": [
            {"type": "number", "exclusiveMinimum": 0},
            {"$ref": "#/$defs/vector"},
            {"$ref": "#/$defs/matrix"},
        ],
        "description": "a number (times the identity), a diagonal, or a matrix",
    }

    def table(
        props: Mapping[str, Any], required: Sequence[str] = (), description: str = ""
    ) -> dict[str, Any]:
        s: dict[str, Any] = {
            "type": "object",
            "properties": dict(props),
            "additionalProperties": False,
        }
        if required:
            s["required"] = list(required)
        if description:
            s["description"] = description
        return s

    pos_int = {"type": "integer", "minimum": 1}
    nonneg_int = {"type": "integer", "minimum": 0}
    return {
        "$schema": "https://json-schema.org/draft/2020-12/schema",
        "$id": "https://ltlcomm.invalid/problem-schema.json",
        "title": "ltlcomm problem file",
        "description": "Generated by ltlcomm.problem.schema_json(); do not edit by hand.",
        "type": "object",
        "additionalProperties": False,
        "required": ["system", "disturbance", "constraints", "regions", "initial", "gain"],
        "properties": {
            "format": {"const": FORMAT},
            "version": {"const": VERSION},
            "name": {"type": "string"},
            "description": {"type": "string"},
            "system": {
                **table(
                    {
                        "time": {"enum": ["continuous", "discrete"]},
                        "A": {"$ref": "#/$defs/matrix"},
                        "B": {"$ref": "#/$defs/matrix"},
                        "dt": {"type": "number", "exclusiveMinimum": 0},
                    },
                    ["time", "A", "B"],
                    "the plant x+ = A x + B u + w",
                ),
                "if": {"properties": {"time": {"const": "continuous"}}},
                "then": {"required": ["dt"]},
            },
            "disturbance": {"$ref": "#/$defs/set"},
            "constraints": table(
                {"state": {"$ref": "#/$defs/set"}, "input": {"$ref": "#/$defs/set"}}, ["state"]
            ),
            "workspace": table(
                {
                    "dims": {
                        "type": "array",
                        "items": nonneg_int,
                        "minItems": 1,
                        "uniqueItems": True,
                    },
                    "velocity": {"$ref": "#/$defs/set"},
                    "obstacles": {
                        "type": "array",
                        "items": set_schema(
                            "an obstacle over workspace.dims", {"name": {"type": "string"}}
                        ),
                    },
                }
            ),
            "regions": {
                "type": "array",
                "minItems": 2,
                "items": set_schema(
                    "a region of interest over workspace.dims",
                    {
                        "name": {
                            "type": "string",
                            "pattern": "^[a-z_][A-Za-z0-9_]*$",
                            "not": {"enum": sorted(_RESERVED)},
                        },
                        "velocity": {"$ref": "#/$defs/set"},
                    },
                    ["name"],
                ),
            },
            "initial": table(
                {"region": {"type": "string"}, "x0": {"$ref": "#/$defs/vector"}}, ["region", "x0"]
            ),
            "gain": {
                **table(
                    {
                        "method": {"enum": list(_GAIN_METHODS)},
                        "K": {"$ref": "#/$defs/matrix"},
                        "Q": weight,
                        "R": weight,
                        "hold": pos_int,
                    }
                ),
                "oneOf": [
                    {
                        "required": ["K"],
                        "properties": {"method": {"const": "matrix"}},
                        "not": {"anyOf": [{"required": [k]} for k in ("Q", "R", "hold")]},
                    },
                    {
                        "required": ["method", "Q", "R"],
                        "properties": {"method": {"const": "dlqr"}},
                        "not": {"anyOf": [{"required": [k]} for k in ("K", "hold")]},
                    },
                    {
                        "required": ["Q", "R"],
                        "not": {"anyOf": [{"required": [k]} for k in ("K", "hold", "method")]},
                    },
                    {
                        "required": ["method", "Q", "R", "hold"],
                        "properties": {"method": {"const": "held_dlqr"}},
                        "not": {"required": ["K"]},
                    },
                ],
            },
            "rrt": table(
                {
                    "L_max": pos_int,
                    "N_max": pos_int,
                    "epsilon": {"type": "number", "exclusiveMinimum": 0},
                    "sampling": {"enum": list(_SAMPLING)},
                    "sample_radius": {
                        "oneOf": [
                            {"type": "number", "exclusiveMinimum": 0},
                            {
                                "type": "array",
                                "items": {"type": "number", "exclusiveMinimum": 0},
                                "minItems": 1,
                            },
                        ]
                    },
                    "sets": {"enum": list(_SETS)},
                    "goal_bias": {"type": "number", "minimum": 0, "exclusiveMaximum": 1},
                    "max_sample_tries": pos_int,
                    "stop_when_found": {"type": "boolean"},
                    "lp_tol": {"type": "number", "minimum": 0, "exclusiveMaximum": 1},
                    "seed": nonneg_int,
                }
            ),
            "executor": table({"jobs": pos_int, "scheduler": {"type": "string"}}),
            "specification": table(
                {
                    "formula": {"type": "string"},
                    "rho_bar": {"type": "number", "exclusiveMinimum": 0, "maximum": 1},
                    "objective": {"enum": list(_OBJECTIVES)},
                }
            ),
            "simulation": table(
                {
                    "periods": pos_int,
                    "disturbance": {"enum": list(_DISTURBANCES)},
                    "runs": pos_int,
                    "seed": nonneg_int,
                }
            ),
        },
        "$defs": {
            "vector": _vec(),
            "matrix": _mat(),
            "set": set_schema("a set: lo/hi, radius (center), vertices, or A/b"),
        },
    }


def schema_json() -> str:
    """The schema as the text of ``docs/problem-schema.json`` (stable formatting)."""
    return json.dumps(problem_schema(), indent=2) + "\n"


EXAMPLE = """\
# ltlcomm problem file. Every section and key is listed here; optional ones say so.
format = "ltlcomm.problem"      # optional; if given, exactly this string
version = 1                     # optional; the format version (1 is the only one)
name = "paper-like"             # optional, free text
description = "Section 6: double integrator, four 1x1 regions"   # optional

[system]                        # the plant x+ = A x + B u + w
time = "continuous"             # "continuous": A, B are Ac, Bc, discretised with a
                                # zero-order hold of period dt; "discrete": A, B as is
dt = 0.5                        # sampling period, required iff time = "continuous"
A = [[0, 0, 1, 0], [0, 0, 0, 1], [0, 0, 0, 0], [0, 0, 0, 0]]
B = [[0, 0], [0, 0], [1, 0], [0, 1]]

[disturbance]                   # W, a set of dimension n (see "Sets" below)
radius = 0.004                  # {w : ||w||_inf <= 0.004}

[constraints]
state = { lo = [-10, -10, -2, -2], hi = [10, 10, 2, 2] }   # X (dimension n); it is
                                # also the outer boundary of the map
input = { radius = 10 }         # U (dimension m); optional

[workspace]
dims = [0, 1]                   # the coordinates the map is drawn in (here the
                                # position); optional, default: all n coordinates
velocity = { radius = 0.2 }     # optional default for regions[*].velocity

[[workspace.obstacles]]         # zero or more obstacles, sets over workspace.dims;
name = "wall"                   # the state must never enter their interior
lo = [-1, -6]                   # (name is optional)
hi = [1, 6]

[[regions]]                     # two or more disjoint regions of interest
name = "p1"                     # the proposition of this region (lowercase identifier)
lo = [-8.5, 7.5]                # a set over workspace.dims (here a 1x1 box)
hi = [-7.5, 8.5]
velocity = { radius = 0.2 }     # optional: transitions start (and end) in this region
                                # x this set over the other coordinates; default:
                                # workspace.velocity, else the whole region

[[regions]]
name = "p2"
vertices = [[7.5, 7.5], [8.5, 7.5], [8.5, 8.5], [7.5, 8.5]]   # or by vertices

[[regions]]
name = "p3"
lo = [-8.5, -8.5]
hi = [-7.5, -7.5]

[[regions]]
name = "p4"
A = [[1, 0], [-1, 0], [0, 1], [0, -1]]     # or as {x : A x <= b}
b = [8.8, -7.8, -7.9, 8.9]

[initial]
region = "p4"                   # the region the run starts in
x0 = [8.3, -8.4, 0, 0]          # must lie in that region's initial set

[gain]                          # K of u = K (x - xhat) + uhat; A + B K must be stable
method = "held_dlqr"            # "matrix" (give K = [[...]]), "dlqr" (LQR of (A, B))
hold = 8                        # or "held_dlqr" (LQR of the hold-step lifted system)
Q = 1.0                         # number (times I), list (diagonal) or matrix
R = 1.0

[rrt]                           # Algorithm 1; every key is optional
L_max = 20                      # longest hold between two communications
N_max = 500                     # iterations of the tree
epsilon = 0.5                   # IfClose tolerance
sampling = "near"               # "uniform" over X, or "near" the nearest node
seed = 0                        # the build's seed; each pair's seed derives from it

[executor]                      # optional: where the region pairs run
jobs = 2                        # worker processes (default: os.cpu_count())
# scheduler = "tcp://127.0.0.1:8786"   # a Dask scheduler instead of local processes

[specification]
formula = "(F p1 & F p2 & F p3 & F p4) & ((G F p1 & G F p2) | (G F p1 & G F p2 & G F p3))"
rho_bar = 0.1                   # optional: bound on the average communication rate
objective = "rate"              # optional: "rate" (default) or "time"

[simulation]                    # optional; the closed-loop runs on the plan
periods = 3                     # suffix periods simulated
disturbance = "uniform"         # "uniform", "vertex" (worst case) or "zero"
runs = 10                       # number of runs
seed = 1
# (end of the example)
"""
"""The annotated example of the module docstring, as TOML text."""


if __name__ == "__main__":  # pragma: no cover
    import sys

    if sys.argv[1:] == ["--schema"]:
        sys.stdout.write(schema_json())
    else:
        sys.exit("usage: python -m ltlcomm.problem --schema  (prints the JSON Schema)")
