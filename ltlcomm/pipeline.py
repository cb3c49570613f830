"""End to end: a problem file in, a certified plan, simulated runs, figures and a report out.

:func:`run` chains the layers: build the transition system T (Algorithm 1 on every ordered
pair of regions, :func:`~ltlcomm.abstraction.build_transition_system`), synthesize the plan
(:func:`~ltlcomm.synthesis.synthesize`: minimum-rate suffix, or minimum time under the rate
bound), simulate it in closed loop (Algorithm 2, :func:`~ltlcomm.control.simulate_runs`),
list the satisfying simple cycles of T (:func:`~ltlcomm.synthesis.cycle_options`) and, given
an output directory, write the files of :mod:`ltlcomm.outputs` (the JSON documents, the
figures of :mod:`ltlcomm.control.figures`, the report of :mod:`ltlcomm.report`).

With a ``stages`` callback, :func:`run` reports its stages in order (preflight, build,
plan, simulate, figures, report) as :class:`StageProgress` events: each stage's start and
end (with its wall time), and the steps of the long ones (runs checked, figures written).

The figures need more than the run computed: the RRT tree of Fig. 3(b) (Algorithm 1 re-run
for one pair, :func:`tree_for_pair`), 100 runs of one transition for Fig. 3(c) and one run
per cycle for Fig. 5. :func:`figure_data` is that extra step, on its own.

Examples
--------
>>> from ltlcomm.pipeline import run
>>> result = run("examples/small.toml", jobs=1)           # doctest: +SKIP
"""

from __future__ import annotations

import itertools
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Literal

import numpy as np
from numpy.typing import NDArray

from ltlcomm.abstraction import BuildProgress, BuildReport
from ltlcomm.control.figures import FigureData, FigureFormat
from ltlcomm.control.highlevel import Schedule, Segment, segment_from_edge
from ltlcomm.control.simulation import SimulationResult, simulate_runs
from ltlcomm.errors import ProblemError
from ltlcomm.geometry import HPolytope
from ltlcomm.graphs import TransitionSystem
from ltlcomm.problem import Problem
from ltlcomm.reach import TransitionResult
from ltlcomm.synthesis import CycleOption, NoPlan, Plan, PlanEdge, cycle_options

__all__ = [
    "STAGES",
    "RunResult",
    "StageProgress",
    "figure_data",
    "run",
    "schedule_of_walk",
    "simulate_stage",
    "tree_for_pair",
]

#: The pair the paper draws in Fig. 3(b)-(c) (R1 -> R3), by position in the region list.
FIG3_PAIR = (0, 2)
#: Runs drawn in Fig. 3(c) (the paper draws 100).
FIG3_RUNS = 100
#: Cycles longer than this are not simulated for Fig. 5 (they are still listed in the report).
FIG5_MAX_CYCLE = 3
#: Suffix periods simulated per cycle in Fig. 5 (enough for m / k_m to settle).
FIG5_PERIODS = 15


#: The stages of :func:`run`, in the order they run.
STAGES = ("preflight", "build", "plan", "simulate", "figures", "report")
Stage = Literal["preflight", "build", "plan", "simulate", "figures", "report"]


@dataclass(frozen=True)
class StageProgress:
    """One event of a stage of :func:`run` (see :data:`STAGES`).

    Parameters
    ----------
    stage : str
        One of :data:`STAGES`.
    phase : {"start", "step", "done"}
        The stage begins, made one step (a run checked, a figure written), or ended.
    seconds : float or None
        ``"done"``: the stage's wall time; else the time since it began.
    done, total : int or None
        ``"step"``: steps done and their number (runs, figures).
    detail : str
        A short phrase: the stage's outcome (``"done"``), the step's object (a figure's
        file name).

    Examples
    --------
    >>> StageProgress("simulate", "step", 0.4, 3, 10).detail
    ''
    """

    stage: Stage
    phase: Literal["start", "step", "done"]
    seconds: float | None = None
    done: int | None = None
    total: int | None = None
    detail: str = ""


StageCallback = Callable[[StageProgress], None]


class _Stages:
    """Times the stages of a run and sends their events to a callback (or nowhere)."""

    def __init__(self, callback: StageCallback | None) -> None:
        self._callback = callback
        self._stage: Stage | None = None
        self._t0 = 0.0

    def start(self, stage: Stage, already: float = 0.0) -> None:
        """Begin `stage` (`already`: seconds of its work done before, counted in it)."""
        self._stage, self._t0 = stage, time.perf_counter() - already
        self._send("start")

    def step(self, done: int, total: int, detail: str = "") -> None:
        self._send("step", done=done, total=total, detail=detail)

    def done(self, detail: str = "") -> float:
        """End the stage; return its wall time."""
        seconds = time.perf_counter() - self._t0
        self._send("done", seconds=seconds, detail=detail)
        return seconds

    def _send(self, phase: Literal["start", "step", "done"], **kw: Any) -> None:
        if self._callback is not None and self._stage is not None:
            kw.setdefault("seconds", time.perf_counter() - self._t0)
            self._callback(StageProgress(self._stage, phase, **kw))


@dataclass(frozen=True, eq=False)
class RunResult:
    """Everything :func:`run` computed."""

    problem: Problem
    """The validated problem."""
    ts: TransitionSystem
    """The transition system T."""
    build: BuildReport
    """How T was built: every pair's result, seeds, times, the fingerprint."""
    plan: Plan | NoPlan
    """The plan, or why there is none."""
    simulations: tuple[SimulationResult, ...]
    """The closed-loop runs of the problem's ``[simulation]`` section (empty without a
    plan)."""
    timing_run: SimulationResult | None
    """One extra single run (same seed) whose per-input compute time is Table 1's."""
    options: tuple[CycleOption, ...]
    """Satisfying simple cycles of T with their rates (Fig. 5), when T is small enough."""
    seconds: dict[str, float]
    """Wall time per stage: ``build``, ``synthesis``, ``simulation``, ``figures``."""
    out_dir: Path | None = None
    """Where the outputs went (None: nothing written)."""
    files: tuple[Path, ...] = field(default=())
    """The files written."""

    @property
    def has_plan(self) -> bool:
        """Whether synthesis found a plan."""
        return isinstance(self.plan, Plan)

    @property
    def violations(self) -> int:
        """Total violations over all simulated runs (Theorem 1 says 0)."""
        return sum(len(s.violations) for s in self.simulations)

    @property
    def satisfied(self) -> int:
        """How many simulated runs satisfy the formula."""
        return sum(bool(s.satisfied) for s in self.simulations)

    @property
    def ok(self) -> bool:
        """A plan exists and every run keeps Theorem 1's promises."""
        return self.has_plan and all(s.ok for s in self.simulations)


# --- stages ------------------------------------------------------------------------------


def _load(problem: Problem | str | Path) -> Problem:
    if isinstance(problem, Problem):
        return problem
    return Problem.from_toml(problem)


def _initial_sets(problem: Problem) -> dict[str, HPolytope]:
    return {name: problem.initial_set(name) for name in problem.region_names}


def simulate_stage(
    problem: Problem,
    plan: Plan | Schedule,
    *,
    runs: int | None = None,
    periods: int | None = None,
    disturbance: str | None = None,
    seed: int | None = None,
    progress: Callable[[int, int], None] | None = None,
) -> tuple[tuple[SimulationResult, ...], SimulationResult]:
    """Run the problem's ``[simulation]`` (or the given overrides) on a plan.

    ``progress(done, total)`` is called after each run of the batch is checked.

    Returns
    -------
    (runs, timing_run)
        The batch of runs from the problem's ``x0``, and one single run with the same seed
        whose per-input compute times are not shared with other runs (Table 1).
    """
    spec = problem.simulation
    kw: dict[str, Any] = {
        "periods": spec.periods if periods is None else periods,
        "disturbance": spec.disturbance if disturbance is None else disturbance,
        "seed": spec.seed if seed is None else seed,
        "regions": problem.workspace,
        "formula": problem.formula,
        "initial_sets": _initial_sets(problem),
    }
    n_runs = spec.runs if runs is None else runs
    sims = simulate_runs(
        plan, problem.system, problem.K, problem.x0, runs=n_runs, progress=progress, **kw
    )
    timing = simulate_runs(plan, problem.system, problem.K, problem.x0, runs=1, **kw)[0]
    return sims, timing


def _edge(ts: TransitionSystem, src: str, dst: str) -> PlanEdge:
    w1, w2, payload = ts.edge(src, dst)
    return PlanEdge(src, dst, w1, w2, payload)


def schedule_of_walk(ts: TransitionSystem, prefix: Sequence[str], cycle: Sequence[str]) -> Schedule:
    """The :class:`~ltlcomm.control.Schedule` of the run ``prefix . cycle^omega`` of T."""
    walk = [*prefix, *cycle, cycle[0]]
    segs = [segment_from_edge(_edge(ts, a, b)) for a, b in itertools.pairwise(walk)]
    return Schedule(tuple(segs[: len(prefix)]), tuple(segs[len(prefix) :]))


def run(
    problem: Problem | str | Path,
    out_dir: str | Path | None = None,
    *,
    jobs: int | None = None,
    seed: int | None = None,
    checkpoint_dir: str | Path | None = None,
    progress: Callable[[BuildProgress], None] | None = None,
    figures: bool = True,
    transitions: str | None = None,
    figure_format: FigureFormat = "png",
    save_states: bool = False,
    force: bool = False,
    scheduler: str | None = None,
    trust_problem_scheduler: bool = False,
    stop: str | None = None,
    stages: StageCallback | None = None,
) -> RunResult:
    """Build T, synthesize a plan, simulate it; with ``out_dir``, write files and figures.

    Parameters
    ----------
    problem
        A :class:`~ltlcomm.problem.Problem` or the path of a problem file.
    out_dir
        Where to write ``ts.json``, ``plan.json``, ``simulation.json``, the figures and
        ``report.md`` (created if missing; see :func:`ltlcomm.outputs.write_outputs`).
        None: compute only.
    jobs
        Worker processes for the build (default: the file's ``executor.jobs``).
    seed
        Seed of the build (default: the file's ``rrt.seed``).
    checkpoint_dir
        One checkpoint file per finished region pair; an interrupted build resumes there.
    progress
        Called with each :class:`~ltlcomm.abstraction.BuildProgress` of the build.
    figures
        Draw the figures (only with ``out_dir``).
    transitions
        ``"all"`` pairs or ``"on-demand"`` (default: the file's ``[abstraction]``).
    figure_format
        ``"png"`` (200 dpi), ``"pdf"`` or ``"svg"``.
    save_states
        Also store each simulated run's states and inputs in ``simulation.json``.
    force
        Replace the outputs of an earlier run in ``out_dir`` (otherwise refused, before the
        build starts).
    scheduler
        A Dask scheduler address to build T on (trusted code: it comes from the caller).
    trust_problem_scheduler
        Use the problem file's ``[executor] scheduler`` when `scheduler` is None (refused
        otherwise; see :func:`~ltlcomm.abstraction.build_transition_system`).
    stop
        When an on-demand build stops, ``"optimal"`` or ``"feasible"`` (default: the
        file's ``[abstraction] stop``; ignored by a build of all pairs).
    stages
        Called with a :class:`StageProgress` at the start and end of each stage (and per
        run checked, per figure written). Progress never changes a result.

    Returns
    -------
    RunResult

    Raises
    ------
    ProblemError
        The problem file is invalid.
    OutputError
        ``out_dir`` cannot be written, or holds earlier outputs and ``force`` is False
        (checked before the build).
    """
    from ltlcomm.abstraction import build_transition_system
    from ltlcomm.problem.checks import preflight
    from ltlcomm.synthesis import synthesize

    prob = _load(problem)
    if prob.formula is None:
        raise ProblemError(
            "specification.formula: missing; `run` needs a formula to plan for (use "
            "`ltlcomm build` to build T alone)",
            path="specification.formula",
        )
    stage = _Stages(stages)
    # preflight: the problem's checks and the output directory, before any tree grows
    stage.start("preflight")
    preflight(prob, progress=progress)
    if out_dir is not None:
        from ltlcomm.outputs import prepare_out_dir

        prepare_out_dir(out_dir, force=force)
    stage.done()
    seconds: dict[str, float] = {}
    stage.start("build")
    ts, build = build_transition_system(
        prob.abstraction_spec(),
        progress=progress,
        checkpoint_dir=checkpoint_dir,
        seed=seed,
        transitions=transitions,
        stop=stop,
        jobs=jobs,
        scheduler=scheduler,
        trust_problem_scheduler=trust_problem_scheduler,
    )
    seconds["build"] = stage.done(
        f"{len(build.found)} transitions from {build.pairs_computed} of "
        f"{build.pairs_total or build.pairs_computed} pairs"
    )

    stage.start("plan")
    plan = synthesize(ts, prob.formula, rho_bar=prob.rho_bar, objective=prob.objective)
    seconds["synthesis"] = stage.done(
        f"rate {plan.rate}" if isinstance(plan, Plan) else f"no plan: {plan.reason}"
    )

    stage.start("simulate")
    sims: tuple[SimulationResult, ...] = ()
    timing: SimulationResult | None = None
    if isinstance(plan, Plan):
        sims, timing = simulate_stage(prob, plan, progress=stage.step)
    options = cycle_options(ts, prob.formula, plan)
    bad = sum(len(s.violations) for s in sims)
    seconds["simulation"] = stage.done(
        f"{len(sims)} runs, {sum(bool(s.satisfied) for s in sims)} satisfy the formula, "
        f"{bad} violations"
        if sims
        else "no plan to simulate"
    )

    result = RunResult(prob, ts, build, plan, sims, timing, options, seconds)
    if out_dir is None:
        return result
    from ltlcomm.outputs import write_outputs

    return write_outputs(
        result,
        Path(out_dir),
        figures=figures,
        figure_format=figure_format,
        save_states=save_states,
        force=force,
        stages=stages,
    )


# --- the extra computations behind the figures -------------------------------------------


def fig3_pair(result: RunResult) -> tuple[str, str] | None:
    """The pair of Fig. 3(b)-(c): (R1, R3) by position when it is an edge of T, else the
    first edge of the plan's cycle, else any edge."""
    names = result.problem.region_names
    G = result.ts.graph
    if len(names) > max(FIG3_PAIR):
        pair = (names[FIG3_PAIR[0]], names[FIG3_PAIR[1]])
        if G.has_edge(*pair):
            return pair
    if isinstance(result.plan, Plan):
        e = result.plan.cycle_edges[0]
        return (str(e.src), str(e.dst))
    edges = list(G.edges)
    return (str(edges[0][0]), str(edges[0][1])) if edges else None


def _sample_set(S: HPolytope, count: int, rng: np.random.Generator) -> NDArray[np.float64]:
    """Uniform samples of a bounded polytope (rejection from its bounding box)."""
    lo, hi = (np.asarray(v, dtype=float) for v in S.bounding_box())
    A, b = np.asarray(S.A, dtype=float), np.asarray(S.b, dtype=float)
    out: list[NDArray[np.float64]] = []
    while sum(len(o) for o in out) < count:
        draw = rng.uniform(lo, hi, size=(4 * count, lo.size))
        out.append(draw[np.all(draw @ A.T <= b + 1e-12, axis=1)])
    return np.vstack(out)[:count]


def tree_for_pair(problem: Problem, seed: int, source: str, target: str) -> TransitionResult | None:
    """Re-run Algorithm 1 for one pair as the build did, to get its tree (Fig. 3(b)).

    The search is deterministic given the pair's seed (:func:`~ltlcomm.abstraction.pair_seed`
    of the build's seed), so this is the tree that produced T's edge; returns the
    :class:`~ltlcomm.reach.TransitionResult` (``.tree``, ``.trajectory``), or None when the
    pair is not one of the problem's.
    """
    import inspect

    from ltlcomm.abstraction import make_jobs
    from ltlcomm.reach import RRTParams, find_transition

    for job in make_jobs(problem, seed):
        if (job.source, job.target) != (source, target):
            continue
        kwargs: dict[str, Any] = {"initial_set": problem.initial_set(source)}
        if "target_set" in inspect.signature(find_transition).parameters:
            kwargs["target_set"] = problem.initial_set(target)
        return find_transition(
            problem.system,
            problem.workspace,
            source=source,
            target=target,
            K=problem.K,
            params=RRTParams(**job.rrt),
            seed=job.seed,
            **kwargs,
        )
    return None


def _transition_runs(
    problem: Problem, pair: tuple[str, str], seg: Segment
) -> tuple[SimulationResult, ...]:
    """Fig. 3(c): closed-loop runs of one transition from random initial states."""
    rng = np.random.default_rng(problem.simulation.seed)
    x0s = _sample_set(problem.initial_set(pair[0]), FIG3_RUNS, rng)
    return simulate_runs(
        seg,
        problem.system,
        problem.K,
        x0s,
        disturbance=problem.simulation.disturbance,
        seed=problem.simulation.seed,
        regions=problem.workspace,
    )


def _cycle_curves(result: RunResult) -> tuple[dict[str, NDArray[np.float64]], str | None]:
    """Fig. 5: ``m / k_m`` of one closed-loop run per short satisfying cycle."""
    prob, spec = result.problem, result.problem.simulation
    curves: dict[str, NDArray[np.float64]] = {}
    chosen: str | None = None
    for o in result.options:
        if len(o.cycle) > FIG5_MAX_CYCLE and not o.chosen:
            continue
        sch = schedule_of_walk(result.ts, [str(s) for s in o.prefix], [str(s) for s in o.cycle])
        sim = simulate_runs(
            sch,
            prob.system,
            prob.K,
            prob.x0,
            periods=max(spec.periods, FIG5_PERIODS),
            disturbance=spec.disturbance,
            seed=spec.seed,
            regions=prob.workspace,
        )[0]
        label = f"{' '.join(str(s) for s in o.cycle)} (rate {float(o.rate):.3f})" + (
            " chosen" if o.chosen else ""
        )
        curves[label] = sim.rate_sequence()
        if o.chosen:
            chosen = label
    return curves, chosen


def figure_data(result: RunResult) -> FigureData:
    """Compute what the paper's figures draw beyond the run itself.

    Re-runs Algorithm 1 for the pair of Fig. 3(b) to get its tree (:func:`tree_for_pair`),
    simulates :data:`FIG3_RUNS` runs of that transition from random initial states
    (Fig. 3(c)) and one run per satisfying cycle of T of at most :data:`FIG5_MAX_CYCLE`
    states, plus the chosen one (Fig. 5). Deterministic given the problem's seeds.
    """
    from ltlcomm.reach import Trajectory

    prob = result.problem
    pair = fig3_pair(result)
    seg = traj = tree = None
    runs: tuple[SimulationResult, ...] = ()
    if pair is not None:
        edge = _edge(result.ts, *pair)
        seg = segment_from_edge(edge)
        payload = edge.payload
        traj = Trajectory.from_dict(dict(payload)) if isinstance(payload, dict) else payload
        rerun = tree_for_pair(prob, result.build.seed, *pair)
        tree = None if rerun is None else rerun.tree
        runs = _transition_runs(prob, pair, seg)
    curves, chosen = _cycle_curves(result) if result.options else ({}, None)
    return FigureData(
        workspace=prob.workspace,
        system=prob.system,
        rho_bar=None if prob.rho_bar is None else float(prob.rho_bar),
        pair=pair,
        segment=seg,
        trajectory=traj,
        tree=tree,
        transition_runs=runs,
        run=result.timing_run or (result.simulations[0] if result.simulations else None),
        cycle_curves=curves,
        chosen_curve=chosen,
    )
