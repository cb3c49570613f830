"""Closed-loop simulation of a plan: Algorithm 2 on the plant ``x+ = A x + B u + w``.

:func:`simulate` executes the prefix of a plan once and its suffix ``periods`` times, with a
seeded disturbance model, and checks the run against what Theorem 1 promises:

* the trace (Definition 2) of the state trajectory: each edge ``R_i -> R_j`` of the plan
  must show (C.1) arrival in ``R_j``, (C.2) no other region of interest, no obstacle, no
  exit from the free space, (C.3) no return to ``R_i`` once in ``R_j``;
* the formula, checked with :func:`ltlcomm.logic.holds` on the lasso that the periodic run
  defines: the trace up to the start of the suffix, then the trace of one suffix period
  (all periods must show the same trace);
* the measured average communication rate over whole suffix periods, which must equal
  ``M_suf / K_suf`` (51) exactly;
* the time spent computing each control input (the paper's Table 1).

Examples
--------
A plan by hand in 1-D (``x+ = x + u + w``, ``|w| <= 0.01``): from region ``a = [-0.5, 0.5]``
to ``b = [2.5, 3.5]`` and back, communicating twice on the way out and once on the way back:

>>> import numpy as np
>>> from types import SimpleNamespace as NS
>>> from ltlcomm.control import Schedule, Segment, simulate
>>> out = Segment("a", "b", [[0.0], [1.0], [2.0], [3.0]], [[1.0], [1.0], [1.0]], (0, 2, 3))
>>> back = Segment("b", "a", [[3.0], [1.5], [0.0]], [[-1.5], [-1.5]], (0, 2))
>>> plant = NS(A=np.eye(1), B=np.eye(1), W=(np.array([[1.0], [-1.0]]), np.array([0.01, 0.01])))
>>> regions = {"a": (np.array([[1.0], [-1.0]]), np.array([0.5, 0.5])),
...            "b": (np.array([[1.0], [-1.0]]), np.array([3.5, -2.5]))}
>>> sim = simulate(Schedule((), (out, back)), plant, [[-0.5]], [0.1], periods=4,
...                disturbance="vertex", seed=1, regions=regions, formula="G F a & G F b")
>>> sim.trace
('a', 'b', 'a', 'b', 'a', 'b', 'a', 'b', 'a')
>>> sim.lasso, sim.satisfied, sim.measured_rate, sim.violations
(((), ('a', 'b')), True, Fraction(3, 5), ())
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from fractions import Fraction
from typing import TYPE_CHECKING, Protocol, Union

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ltlcomm._json import JSONDict
from ltlcomm.control.disturbances import DisturbanceModel, disturbance_model
from ltlcomm.control.highlevel import PlanLike, Schedule, Segment, schedule
from ltlcomm.control.lowlevel import LowLevelController
from ltlcomm.control.trace import (
    MEMBERSHIP_TOL,
    Polytope,
    Regions,
    RegionTable,
    _halfspaces,
    collapse,
    region_table,
)
from ltlcomm.errors import SimulationError

if TYPE_CHECKING:  # pragma: no cover
    from ltlcomm.logic import Formula
    from ltlcomm.reach import Trajectory
    from ltlcomm.synthesis import NoPlan

__all__ = ["SimulationResult", "Violation", "simulate", "simulate_runs"]

#: How far inside an obstacle a state must be to count as a collision (its interior).
OBSTACLE_TOL = 1e-9

FloatArray = NDArray[np.float64]


class Plant(Protocol):
    """What the simulation needs of the plant: a :class:`~ltlcomm.dynamics.LinearSystem`
    (or anything with ``A``, ``B`` and the disturbance polytope ``W``)."""

    @property
    def A(self) -> ArrayLike: ...
    @property
    def B(self) -> ArrayLike: ...
    @property
    def W(self) -> Polytope | None: ...


#: What can be simulated: a plan of T, a schedule, or one edge.
Simulable = Union[PlanLike, "NoPlan", Schedule, Segment, "Trajectory"]
#: A disturbance: a model's name, a callable ``f(k, x, rng) -> w`` or a model.
Disturbance = str | Callable[[int, FloatArray, np.random.Generator], FloatArray] | DisturbanceModel


@dataclass(frozen=True)
class Violation:
    """One broken promise of Theorem 1 in a simulated run.

    ``kind`` is ``"free-space"`` (outside the workspace bounds), ``"obstacle"`` (inside an
    obstacle's interior), ``"C.1"`` (an edge ended outside its target region), ``"C.2"``
    (an edge visited a region other than its source and target), ``"C.3"`` (an edge went
    back to its source after reaching its target) or ``"initial-set"`` (an edge started
    outside the initial set its trajectory was certified for).
    """

    k: int
    kind: str
    detail: str


@dataclass(frozen=True, eq=False)
class SimulationResult:
    """One closed-loop run of a plan (see the module docstring)."""

    states: NDArray[np.float64]
    """``(K + 1, n)`` states, ``K = prefix_steps + periods * cycle_steps``."""
    inputs: NDArray[np.float64]
    """``(K, m)`` inputs actually applied (held between communications)."""
    disturbances: NDArray[np.float64]
    """``(K, n)`` disturbances ``w_k``."""
    nominal_states: NDArray[np.float64]
    """``(K + 1, n)``: ``x̂*_k`` that (46) used (at a junction, the next trajectory's
    ``x̂_0``; the last row is the final trajectory's end point)."""
    comm_times: tuple[int, ...]
    """The time steps ``k*_m`` at which the plant communicated."""
    segment_starts: tuple[int, ...]
    """Where each executed edge of T starts."""
    segment_edges: tuple[tuple[str, str], ...]
    """Which edge of T each executed segment is."""
    prefix_steps: int
    """``K_pref``."""
    cycle_steps: int
    """``K_suf`` (0 for a single transition)."""
    cycle_communications: int
    """``M_suf``."""
    periods: int
    """Suffix periods simulated."""
    trace: tuple[str, ...]
    """Definition 2 over the whole finite run."""
    lasso: tuple[tuple[str, ...], tuple[str, ...]] | None
    """``(prefix, cycle)`` of region names that the periodic run defines, or None when the
    suffix periods do not all show the same trace (then ``satisfied`` is False)."""
    satisfied: bool | None
    """Whether the lasso satisfies the formula (None when no formula was given)."""
    follows_plan: bool
    """Whether the lasso is the plan's own word (prefix regions, cycle regions)."""
    measured_rate: Fraction | None
    """Communications over the whole suffix periods divided by their time steps (None for
    ``periods = 0``)."""
    violations: tuple[Violation, ...]
    """Every broken condition found; empty for a run that keeps Theorem 1's promises."""
    compute_times: tuple[float, ...]
    """Seconds spent evaluating (46) at each communication (for a batch of runs one
    evaluation serves all runs: see :attr:`mean_compute_time`)."""
    disturbance: str
    """The disturbance model's name."""
    seed: int | None
    """The seed of the disturbance draws (None when a Generator was passed)."""
    batch_runs: int = 1
    """How many runs were simulated together."""
    labels: tuple[str | None, ...] = field(default=(), repr=False)
    """``h_X(x_k)`` of every state (a region name or None)."""

    @property
    def steps(self) -> int:
        """Total time steps simulated."""
        return self.inputs.shape[0]

    @property
    def plan_rate(self) -> Fraction | None:
        """``M_suf / K_suf`` of the executed plan (51); None without a cycle."""
        if self.cycle_steps == 0:
            return None
        return Fraction(self.cycle_communications, self.cycle_steps)

    @property
    def mean_compute_time(self) -> float:
        """Mean seconds to compute one control input (46), per run."""
        if not self.compute_times:
            return float("nan")
        return float(np.mean(self.compute_times)) / self.batch_runs

    @property
    def median_compute_time(self) -> float:
        """Median seconds to compute one control input (46), per run (robust to the first,
        cold evaluation and to a busy machine)."""
        if not self.compute_times:
            return float("nan")
        return float(np.median(self.compute_times)) / self.batch_runs

    @property
    def ok(self) -> bool:
        """No violation, and the formula (if given) holds on the lasso."""
        return not self.violations and self.satisfied is not False

    def rate_sequence(self) -> NDArray[np.float64]:
        """``m / k*_m`` for m = 1, 2, ... (the paper's Fig. 4(b) and Fig. 5)."""
        k = np.asarray(self.comm_times[1:], dtype=float)
        return np.arange(1, k.size + 1) / k

    def to_dict(self) -> JSONDict:
        """JSON-ready summary (no state arrays): trace, satisfaction, rate, violations."""
        return {
            "trace": list(self.trace),
            "lasso": None
            if self.lasso is None
            else {"prefix": list(self.lasso[0]), "cycle": list(self.lasso[1])},
            "satisfied": self.satisfied,
            "follows_plan": self.follows_plan,
            "measured_rate": None if self.measured_rate is None else str(self.measured_rate),
            "plan_rate": None if self.plan_rate is None else str(self.plan_rate),
            "steps": self.steps,
            "periods": self.periods,
            "communications": len(self.comm_times),
            "violations": [{"k": v.k, "kind": v.kind, "detail": v.detail} for v in self.violations],
            "mean_compute_time_s": self.mean_compute_time,
            "median_compute_time_s": self.median_compute_time,
            "disturbance": self.disturbance,
            "seed": self.seed,
        }


def _free_space(regions: Regions | None) -> tuple[Polytope | None, tuple[Polytope, ...]]:
    """(bounds, obstacles) of a Workspace, or (None, ()) for a plain mapping of regions."""
    if isinstance(regions, Mapping | RegionTable) or regions is None:
        return None, ()
    return regions.bounds, tuple(regions.obstacles)


def _check_free_space(
    X: FloatArray, bounds: Polytope | None, obstacles: tuple[Polytope, ...]
) -> list[Violation]:
    out: list[Violation] = []
    if bounds is not None:
        A, b = _halfspaces(bounds, where="the workspace bounds")
        d = A.shape[1]
        excess = (X[:, :d] @ A.T - b).max(axis=1)
        for k in np.flatnonzero(excess > MEMBERSHIP_TOL):
            out.append(Violation(int(k), "free-space", f"outside the bounds by {excess[k]:.3g}"))
    for i, obs in enumerate(obstacles):
        A, b = _halfspaces(obs, where=f"obstacle {i}")
        d = A.shape[1]
        depth = (b - X[:, :d] @ A.T).min(axis=1)  # > 0: strictly inside
        for k in np.flatnonzero(depth > OBSTACLE_TOL):
            out.append(Violation(int(k), "obstacle", f"inside obstacle {i} by {depth[k]:.3g}"))
    return out


def _check_edges(
    labels: NDArray[np.int64],
    table: RegionTable,
    starts: tuple[int, ...],
    edges: tuple[tuple[str, str], ...],
    steps: tuple[int, ...],
) -> list[Violation]:
    out: list[Violation] = []
    for s, (src, dst), n in zip(starts, edges, steps, strict=True):
        i, j = table.index(src), table.index(dst)
        lab = labels[s : s + n + 1]
        name = f"edge {src} -> {dst} (k = {s}..{s + n})"
        if lab[-1] != j:
            out.append(Violation(s + n, "C.1", f"{name} ends outside {dst}"))
        bad = np.flatnonzero((lab != i) & (lab != j) & (lab != -1))
        for b in bad:
            out.append(Violation(int(s + b), "C.2", f"{name} passes through {table.names[lab[b]]}"))
        hit = np.flatnonzero(lab == j)
        if hit.size:
            back = np.flatnonzero(lab[hit[0] :] == i)
            for b in back:
                out.append(
                    Violation(int(s + hit[0] + b), "C.3", f"{name} returns to {src} after {dst}")
                )
    return out


def _lasso(
    labels: list[str | None], prefix_steps: int, cycle_steps: int, periods: int
) -> tuple[tuple[str, ...], tuple[str, ...]] | None:
    if periods < 1:
        return None
    head = collapse(labels[: prefix_steps + 1])
    windows = [
        collapse(labels[prefix_steps + p * cycle_steps : prefix_steps + (p + 1) * cycle_steps + 1])
        for p in range(periods)
    ]
    first = windows[0]
    if any(w != first for w in windows) or len(first) < 2 or first[0] != first[-1]:
        return None
    if not head or head[-1] != first[0]:
        return None
    return head[:-1], first[:-1]


def _initial_states(x0: ArrayLike, n: int, runs: int | None) -> FloatArray:
    """``x0`` as ``(runs, n)``: one row repeated, or one row per run."""
    X0 = np.atleast_2d(np.asarray(x0, dtype=float))
    if X0.shape[1] != n:
        raise SimulationError(f"x0 must have {n} coordinates, got {X0.shape[1]}")
    if runs is None:
        runs = X0.shape[0]
    if X0.shape[0] == 1:
        return np.repeat(X0, runs, axis=0)
    if X0.shape[0] != runs:
        raise SimulationError(f"x0 has {X0.shape[0]} rows but runs = {runs}")
    return X0


def _check_start(
    X0: FloatArray,
    start_region: str,
    table: RegionTable | None,
    initial_sets: Mapping[str, Polytope] | None,
) -> None:
    """Every run starts in the initial region and in its certified initial set."""
    if table is not None:
        lab0 = table.labels(X0)
        for bad in np.flatnonzero(lab0 != table.index(start_region)):
            raise SimulationError(
                f"x0 = {X0[bad].tolist()} (run {bad}) is not in the initial region {start_region}"
            )
    if initial_sets is not None and start_region in initial_sets:
        Ai, bi = _halfspaces(initial_sets[start_region], where=f"initial set of {start_region}")
        for bad in np.flatnonzero(np.any(bi + MEMBERSHIP_TOL < X0 @ Ai.T, axis=1)):
            raise SimulationError(
                f"x0 = {X0[bad].tolist()} (run {bad}) is outside the initial set of "
                f"{start_region} that the plan's first trajectory was certified for"
            )


@dataclass(frozen=True, eq=False)
class _Runs:
    """The arrays of a batch of closed-loop runs (run index first)."""

    X: FloatArray  # (runs, K + 1, n) states
    U: FloatArray  # (runs, K, m) inputs
    W: FloatArray  # (runs, K, n) disturbances
    Xhat: FloatArray  # (K + 1, n) the nominal states (46) used


def _closed_loop(
    ctl: LowLevelController,
    A: FloatArray,
    B: FloatArray,
    X0: FloatArray,
    model: DisturbanceModel,
    rng: np.random.Generator,
) -> _Runs:
    """Algorithm 2 on ``x+ = A x + B u + w`` for every run at once."""
    runs, n = X0.shape
    T = ctl.total_steps
    X = np.empty((runs, T + 1, n))
    U = np.empty((runs, T, ctl.m))
    Wd = np.empty((runs, T, n))
    Xhat = np.empty((T + 1, n))
    x = X0.copy()
    X[:, 0] = x
    for k in range(T):
        Xhat[k] = ctl.nominal_state()
        u, _ = ctl.step(x)
        w = model(k, x, rng)
        x = x @ A.T + u @ B.T + w
        U[:, k] = u
        Wd[:, k] = w
        X[:, k + 1] = x
    Xhat[T] = ctl.segments[-1][1].states[-1] if ctl.segments else X0[0]
    return _Runs(X, U, Wd, Xhat)


def _measured_rate(comm: tuple[int, ...], sch: Schedule, periods: int) -> Fraction | None:
    """Communications over the whole suffix periods divided by their time steps."""
    if periods < 1:
        return None
    lo, hi = sch.prefix_steps, sch.prefix_steps + periods * sch.cycle_steps
    return Fraction(sum(1 for k in comm if lo <= k < hi), hi - lo)


@dataclass(frozen=True, eq=False)
class _RunChecker:
    """The per-run checks of Theorem 1's promises (see the module docstring)."""

    table: RegionTable | None
    bounds: Polytope | None
    obstacles: tuple[Polytope, ...]
    starts: tuple[int, ...]
    edges: tuple[tuple[str, str], ...]
    seg_steps: tuple[int, ...]
    junctions: list[tuple[int, str, tuple[FloatArray, FloatArray]]]
    prefix_steps: int
    cycle_steps: int
    periods: int
    formula: Formula | None

    def junction_violations(self, Xr: FloatArray) -> list[Violation]:
        """Each edge starts inside the initial set its trajectory was certified for."""
        out = []
        for s, src, (Ai, bi) in self.junctions:
            excess = float((Ai @ Xr[s] - bi).max())
            if excess > MEMBERSHIP_TOL:
                detail = f"edge from {src} starts outside its initial set by {excess:.3g}"
                out.append(Violation(s, "initial-set", detail))
        return out

    def check(
        self, Xr: FloatArray
    ) -> tuple[
        list[str | None],
        list[Violation],
        tuple[str, ...],
        tuple[tuple[str, ...], tuple[str, ...]] | None,
        bool | None,
    ]:
        """``(labels, violations, trace, lasso, satisfied)`` of one run."""
        if self.table is None:
            return [], [], (), None, None
        lab_idx = self.table.labels(Xr)
        labels = [None if i < 0 else self.table.names[i] for i in lab_idx]
        violations = _check_free_space(Xr, self.bounds, self.obstacles)
        violations += _check_edges(lab_idx, self.table, self.starts, self.edges, self.seg_steps)
        violations += self.junction_violations(Xr)
        violations.sort(key=lambda v: (v.k, v.kind))
        lasso = _lasso(labels, self.prefix_steps, self.cycle_steps, self.periods)
        satisfied: bool | None = None
        if self.formula is not None:
            from ltlcomm.logic import holds

            satisfied = lasso is not None and holds(
                self.formula,
                [frozenset({a}) for a in lasso[0]],
                [frozenset({a}) for a in lasso[1]],
            )
        return labels, violations, collapse(labels), lasso, satisfied


def _run_checker(
    ctl: LowLevelController,
    sch: Schedule,
    periods: int,
    regions: Regions | None,
    table: RegionTable | None,
    formula: Formula | str | None,
    initial_sets: Mapping[str, Polytope] | None,
) -> _RunChecker:
    from ltlcomm.logic import parse

    edges = tuple((s.source, s.target) for _, s in ctl.segments)
    f = parse(formula) if isinstance(formula, str) else formula
    bounds, obstacles = _free_space(regions)
    junctions = (
        []
        if initial_sets is None
        else [
            (s, src, _halfspaces(initial_sets[src], where=f"initial set of {src}"))
            for s, (src, _) in zip(ctl.segment_starts, edges, strict=True)
            if src in initial_sets
        ]
    )
    return _RunChecker(
        table=table,
        bounds=bounds,
        obstacles=obstacles,
        starts=ctl.segment_starts,
        edges=edges,
        seg_steps=tuple(s.steps for _, s in ctl.segments),
        junctions=junctions,
        prefix_steps=sch.prefix_steps,
        cycle_steps=sch.cycle_steps,
        periods=periods,
        formula=f,
    )


def simulate_runs(
    plan: Simulable,
    system: Plant,
    K: ArrayLike,
    x0: ArrayLike,
    *,
    runs: int | None = None,
    periods: int = 3,
    disturbance: Disturbance = "uniform",
    seed: int | np.random.Generator | None = 0,
    regions: Regions | None = None,
    formula: Formula | str | None = None,
    initial_sets: Mapping[str, Polytope] | None = None,
    progress: Callable[[int, int], None] | None = None,
) -> tuple[SimulationResult, ...]:
    """Simulate a batch of independent runs of a plan (vectorized; see :func:`simulate`).

    Parameters
    ----------
    x0
        One initial state ``(n,)`` for all ``runs``, or one per run ``(runs, n)``.
    runs
        Number of runs (default: 1, or the number of rows of ``x0``).
    progress
        Called as ``progress(done, total)`` after each run is checked (trace, violations,
        formula): the batch's states are computed together first. Changes no result.

    Returns
    -------
    tuple of SimulationResult
        One per run; the runs draw their disturbances from one seeded generator.
    """
    sch = schedule(plan)
    A = np.atleast_2d(np.asarray(system.A, dtype=float))
    B = np.atleast_2d(np.asarray(system.B, dtype=float))
    n = A.shape[0]
    X0 = _initial_states(x0, n, runs)
    if periods < 0:
        raise SimulationError(f"periods must be >= 0, got {periods}")
    if not sch.cycle:
        periods = 0
    ctl = LowLevelController(sch, K, periods=periods)
    if B.shape != (n, ctl.m):
        raise SimulationError(
            f"the system's B is {B.shape[0]}x{B.shape[1]} but the plan's trajectories have "
            f"{n} states and {ctl.m} inputs"
        )
    model = disturbance_model(disturbance, system.W)
    rng = seed if isinstance(seed, np.random.Generator) else np.random.default_rng(seed)
    table = None if regions is None else region_table(regions)
    _check_start(X0, ctl.segments[0][1].source, table, initial_sets)
    sim = _closed_loop(ctl, A, B, X0, model, rng)
    comm = tuple(ctl.comm_times)
    checker = _run_checker(ctl, sch, periods, regions, table, formula, initial_sets)
    plan_word = (tuple(s.source for s in sch.prefix), tuple(s.source for s in sch.cycle))
    results = []
    for r in range(X0.shape[0]):
        labels, violations, tr, lasso, satisfied = checker.check(sim.X[r])
        results.append(
            SimulationResult(
                states=sim.X[r],
                inputs=sim.U[r],
                disturbances=sim.W[r],
                nominal_states=sim.Xhat,
                comm_times=comm,
                segment_starts=ctl.segment_starts,
                segment_edges=checker.edges,
                prefix_steps=sch.prefix_steps,
                cycle_steps=sch.cycle_steps,
                cycle_communications=sch.cycle_communications,
                periods=periods,
                trace=tr,
                lasso=lasso,
                satisfied=satisfied,
                follows_plan=lasso == plan_word,
                measured_rate=_measured_rate(comm, sch, periods),
                violations=tuple(violations),
                compute_times=tuple(ctl.compute_times),
                disturbance=model.name,
                seed=None if isinstance(seed, np.random.Generator) else seed,
                batch_runs=X0.shape[0],
                labels=tuple(labels),
            )
        )
        if progress is not None:
            progress(r + 1, X0.shape[0])
    return tuple(results)


def simulate(
    plan: Simulable,
    system: Plant,
    K: ArrayLike,
    x0: ArrayLike,
    *,
    periods: int = 3,
    disturbance: Disturbance = "uniform",
    seed: int | np.random.Generator | None = 0,
    regions: Regions | None = None,
    formula: Formula | str | None = None,
    initial_sets: Mapping[str, Polytope] | None = None,
) -> SimulationResult:
    """Run a plan in closed loop: Algorithm 2 on ``x+ = A x + B u + w``.

    Parameters
    ----------
    plan
        A :class:`~ltlcomm.synthesis.Plan` whose edges carry trajectories (or a
        :class:`~ltlcomm.control.highlevel.Schedule`).
    system
        The plant: anything with ``A``, ``B`` and the disturbance polytope ``W`` (a
        :class:`~ltlcomm.dynamics.LinearSystem`).
    K
        ``(m, n)`` gain of (46): the one the trajectories were certified with.
    x0
        Initial state, inside the plan's initial region.
    periods
        Periods of the suffix to run after the prefix.
    disturbance
        ``"uniform"`` (uniform in W), ``"vertex"`` (random vertices of W: worst cases),
        ``"zero"``, or a callable ``f(k, x, rng) -> w`` (see
        :mod:`ltlcomm.control.disturbances`).
    seed
        Seed (or Generator) of the disturbance draws.
    regions
        A :class:`~ltlcomm.geometry.Workspace` (regions, bounds and obstacles are checked)
        or a mapping ``name -> polytope`` (regions only). Without it no trace is computed.
    formula
        The specification (str or Formula); when given, :attr:`SimulationResult.satisfied`
        says whether the run's lasso satisfies it.
    initial_sets
        ``region -> set`` the trajectories leaving that region were certified for (e.g.
        the region times a velocity box); each edge's start is checked against it.

    Returns
    -------
    SimulationResult

    Raises
    ------
    SimulationError
        The plan has no trajectories, shapes disagree, or x0 is outside the initial region.
    """
    return simulate_runs(
        plan,
        system,
        K,
        x0,
        runs=1,
        periods=periods,
        disturbance=disturbance,
        seed=seed,
        regions=regions,
        formula=formula,
        initial_sets=initial_sets,
    )[0]
