"""End to end: a problem file in, a certified plan, simulated runs, figures and a report out.

:func:`run` chains the layers: build the transition system T (Algorithm 1 on every ordered
pair of regions, :func:`~ltlcomm.abstraction.build_transition_system`), synthesize the plan
(:func:`~ltlcomm.synthesis.synthesize`: minimum-rate suffix, or minimum time under the rate
bound), simulate it in closed loop (Algorithm 2, :func:`~ltlcomm.control.simulate_runs`),
and, given an output directory, write

``ts.json``
    T, with each edge's trajectory as payload;
``plan.json``
    prefix, cycle, rate and infimum as ``"p/q"`` strings, attained, steps, communications
    (or the reason there is no plan);
``simulation.json``
    per run: the trace, whether it satisfies the formula, the measured rate, violations;
``*.png``
    the paper's figures: ``fig3b_tree.png``, ``fig3c_runs.png``, ``fig4a_run.png``,
    ``fig4b_rate.png``, ``fig5_cycles.png``;
``report.md``
    all of the above in words and tables, with the paper's Table 1.

Examples
--------
>>> from ltlcomm.pipeline import run
>>> result = run("examples/small.toml", jobs=1)           # doctest: +SKIP
"""

from __future__ import annotations

import itertools
import json
import platform
import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from fractions import Fraction
from pathlib import Path
from types import SimpleNamespace
from typing import Any

import numpy as np

from ltlcomm.control.highlevel import Schedule, segment_from_edge
from ltlcomm.control.simulation import SimulationResult, simulate_runs

__all__ = [
    "CycleOption",
    "RunResult",
    "cycle_options",
    "draw_figures",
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
#: Above this many states of T the report skips the enumeration of simple cycles.
CYCLE_ENUMERATION_LIMIT = 8


@dataclass(frozen=True)
class CycleOption:
    """A simple cycle of T as the suffix of a run that satisfies the formula (Fig. 5).

    ``prefix`` is the cheapest (fewest time steps) simple path from the initial state that
    makes ``prefix . cycle^omega`` satisfy the formula; ``rate`` is M_suf / K_suf over all
    the cycle's edges.
    """

    prefix: tuple[str, ...]
    cycle: tuple[str, ...]
    rate: Fraction
    cycle_steps: int
    cycle_communications: int
    chosen: bool = False

    def to_dict(self) -> dict[str, Any]:
        return {
            "prefix": list(self.prefix),
            "cycle": list(self.cycle),
            "rate": str(self.rate),
            "cycle_steps": self.cycle_steps,
            "cycle_communications": self.cycle_communications,
            "chosen": self.chosen,
        }


@dataclass(frozen=True, eq=False)
class RunResult:
    """Everything :func:`run` computed."""

    problem: Any
    """The validated :class:`~ltlcomm.problem.Problem`."""
    ts: Any
    """The transition system T."""
    build: Any
    """The :class:`~ltlcomm.abstraction.BuildReport` of T's construction."""
    plan: Any
    """A :class:`~ltlcomm.synthesis.Plan` or a :class:`~ltlcomm.synthesis.NoPlan`."""
    simulations: tuple[SimulationResult, ...]
    """The closed-loop runs of the problem's ``[simulation]`` section (empty without a
    plan)."""
    timing_run: SimulationResult | None
    """One extra single run (same seed) whose per-input compute time is Table 1's."""
    options: tuple[CycleOption, ...]
    """Satisfying simple cycles of T with their rates (Fig. 5), when T is small enough."""
    seconds: Mapping[str, float]
    """Wall time per stage: ``build``, ``synthesis``, ``simulation``, ``figures``."""
    out_dir: Path | None = None
    """Where the outputs went (None: nothing written)."""
    files: tuple[Path, ...] = field(default=())
    """The files written."""

    @property
    def has_plan(self) -> bool:
        """Whether synthesis found a plan."""
        return hasattr(self.plan, "cycle_edges")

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


def _load(problem: Any) -> Any:
    from ltlcomm.problem import Problem

    if isinstance(problem, Problem):
        return problem
    return Problem.from_toml(problem)


def _initial_sets(problem: Any) -> dict[str, Any]:
    return {name: problem.initial_set(name) for name in problem.region_names}


def simulate_stage(
    problem: Any,
    plan: Any,
    *,
    runs: int | None = None,
    periods: int | None = None,
    disturbance: str | None = None,
    seed: int | None = None,
) -> tuple[tuple[SimulationResult, ...], SimulationResult]:
    """Run the problem's ``[simulation]`` (or the given overrides) on a plan.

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
    sims = simulate_runs(plan, problem.system, problem.K, problem.x0, runs=n_runs, **kw)
    timing = simulate_runs(plan, problem.system, problem.K, problem.x0, runs=1, **kw)[0]
    return sims, timing


def _edge(ts: Any, src: str, dst: str) -> Any:
    data = ts.graph.edges[src, dst]
    return SimpleNamespace(src=src, dst=dst, w1=data["w1"], w2=data["w2"], payload=data["payload"])


def schedule_of_walk(ts: Any, prefix: Sequence[str], cycle: Sequence[str]) -> Schedule:
    """The :class:`~ltlcomm.control.Schedule` of the run ``prefix . cycle^omega`` of T."""
    walk = [*prefix, *cycle, cycle[0]]
    edges = [_edge(ts, a, b) for a, b in itertools.pairwise(walk)]
    segs = [segment_from_edge(e) for e in edges]
    return Schedule(tuple(segs[: len(prefix)]), tuple(segs[len(prefix) :]))


def cycle_options(ts: Any, formula: Any, plan: Any = None) -> tuple[CycleOption, ...]:
    """Every simple cycle of T that is the suffix of some run satisfying ``formula``.

    For each simple cycle (each rotation), the prefix is the simple path from T's initial
    state with the fewest time steps such that the lasso satisfies the formula (checked with
    :func:`ltlcomm.logic.holds`). Sorted by rate. Empty when T has more than
    :data:`CYCLE_ENUMERATION_LIMIT` states.
    """
    import networkx as nx

    from ltlcomm.logic import as_formula, holds

    G = ts.graph
    if G.number_of_nodes() > CYCLE_ENUMERATION_LIMIT:
        return ()
    f = as_formula(formula)
    init = ts.initial

    def letters(nodes: Sequence[str]) -> list[frozenset[str]]:
        return [frozenset(G.nodes[s]["label"]) for s in nodes]

    def steps(path: Sequence[str]) -> int:
        return sum(int(G.edges[a, b]["w2"]) for a, b in itertools.pairwise(path))

    chosen = None if plan is None or not hasattr(plan, "cycle") else tuple(plan.cycle)
    out: dict[tuple[str, ...], CycleOption] = {}
    for cyc in nx.simple_cycles(G):
        best: tuple[int, tuple[str, ...], tuple[str, ...]] | None = None
        for r in range(len(cyc)):
            rot = tuple(cyc[r:] + cyc[:r])
            paths = [[init]] if init == rot[0] else []
            if init != rot[0]:
                paths += [p for p in nx.all_simple_paths(G, init, rot[0])]
            for path in paths:
                prefix = tuple(path[:-1])
                if holds(f, letters(prefix), letters(rot)):
                    cost = steps(path)
                    if best is None or cost < best[0]:
                        best = (cost, prefix, rot)
        if best is None:
            continue
        _, prefix, rot = best
        walk = [*rot, rot[0]]
        M = sum(int(G.edges[a, b]["w1"]) for a, b in itertools.pairwise(walk))
        K = steps(walk)
        is_chosen = chosen is not None and _same_cycle(rot, chosen)
        key = _canonical(rot)
        out[key] = CycleOption(prefix, rot, Fraction(M, K), K, M, is_chosen)
    return tuple(sorted(out.values(), key=lambda o: (o.rate, len(o.cycle), o.cycle)))


def _canonical(cycle: Sequence[str]) -> tuple[str, ...]:
    i = min(range(len(cycle)), key=lambda j: cycle[j])
    return tuple(cycle[i:]) + tuple(cycle[:i])


def _same_cycle(a: Sequence[str], b: Sequence[str]) -> bool:
    return len(a) == len(b) and _canonical(a) == _canonical(b)


# --- outputs -----------------------------------------------------------------------------


def _frac(x: Any) -> str | None:
    return None if x is None else str(Fraction(x))


def plan_dict(plan: Any, problem: Any) -> dict[str, Any]:
    """``plan.json``: the plan (or why there is none) with the rate bound it was made for."""
    head = {
        "formula": problem.formula,
        "rho_bar": problem.rho_bar,
        "objective": problem.objective,
    }
    if not hasattr(plan, "cycle_edges"):
        return {
            **head,
            "found": False,
            "kind": getattr(plan, "kind", None),
            "reason": getattr(plan, "reason", str(plan)),
            "best_rate": _frac(getattr(plan, "best_rate", None)),
        }
    d = plan.to_dict() if hasattr(plan, "to_dict") else {}
    d = {k: v for k, v in d.items() if k not in ("prefix_edges", "cycle_edges")}
    d.update(
        {
            "found": True,
            "prefix": list(plan.prefix),
            "cycle": list(plan.cycle),
            "rate": str(plan.rate),
            "infimum": str(plan.infimum),
            "attained": bool(plan.attained),
            "prefix_steps": int(plan.prefix_steps),
            "prefix_communications": int(plan.prefix_communications),
            "cycle_steps": int(plan.cycle_steps),
            "cycle_communications": int(plan.cycle_communications),
            "edges": [
                {"src": e.src, "dst": e.dst, "communications": e.w1, "steps": e.w2}
                for e in (*plan.prefix_edges, *plan.cycle_edges)
            ],
        }
    )
    return {**head, **d}


def simulation_dict(
    sims: Sequence[SimulationResult], timing: SimulationResult | None, problem: Any
) -> dict[str, Any]:
    """``simulation.json``: per run the trace, satisfaction, measured rate, violations."""
    return {
        "x0": np.asarray(problem.x0).tolist(),
        "rho_bar": problem.rho_bar,
        "runs": [s.to_dict() for s in sims],
        "violations": sum(len(s.violations) for s in sims),
        "satisfied": sum(bool(s.satisfied) for s in sims),
        "mean_compute_time_s": None if timing is None else timing.mean_compute_time,
        "median_compute_time_s": None if timing is None else timing.median_compute_time,
    }


def _write_json(path: Path, data: Any) -> Path:
    path.write_text(json.dumps(data, indent=1) + "\n")
    return path


# --- the whole pipeline ------------------------------------------------------------------


def run(
    problem: Any,
    out_dir: str | Path | None = None,
    *,
    jobs: int | None = None,
    seed: int | None = None,
    checkpoint_dir: str | Path | None = None,
    progress: Callable[[Any], None] | None = None,
    figures: bool = True,
    transitions: str | None = None,
) -> RunResult:
    """Build T, synthesize a plan, simulate it; with ``out_dir``, write files and figures.

    Parameters
    ----------
    problem
        A :class:`~ltlcomm.problem.Problem` or the path of a problem file.
    out_dir
        Where to write ``ts.json``, ``plan.json``, ``simulation.json``, the figures and
        ``report.md`` (created if missing). None: compute only.
    jobs
        Worker processes for the build (default: the file's ``executor.jobs``).
    seed
        Seed of the build (default: the file's ``rrt.seed``).
    checkpoint_dir
        One checkpoint file per finished region pair; an interrupted build resumes there.
    progress
        Called with each :class:`~ltlcomm.abstraction.BuildProgress` of the build.
    figures
        Draw the PNG figures (only with ``out_dir``).
    transitions
        ``"all"`` pairs or ``"on-demand"`` (default: the file's ``[abstraction]``).

    Returns
    -------
    RunResult

    Raises
    ------
    ProblemError
        The problem file is invalid.
    """
    from ltlcomm.abstraction import build_transition_system
    from ltlcomm.problem.checks import preflight
    from ltlcomm.synthesis import synthesize

    prob = _load(problem)
    if prob.formula is None:
        from ltlcomm.errors import ProblemError

        raise ProblemError(
            "specification.formula: missing; `run` needs a formula to plan for (use "
            "`ltlcomm build` to build T alone)",
            path="specification.formula",
        )
    preflight(prob, progress=progress)  # fail fast, before any tree grows
    seconds: dict[str, float] = {}
    t0 = time.perf_counter()
    ts, build = build_transition_system(
        prob.abstraction_spec(),
        progress=progress,
        checkpoint_dir=checkpoint_dir,
        seed=seed,
        transitions=transitions,
        jobs=jobs,
    )
    seconds["build"] = time.perf_counter() - t0

    t0 = time.perf_counter()
    plan = synthesize(ts, prob.formula, rho_bar=prob.rho_bar, objective=prob.objective)
    seconds["synthesis"] = time.perf_counter() - t0

    t0 = time.perf_counter()
    sims: tuple[SimulationResult, ...] = ()
    timing: SimulationResult | None = None
    if hasattr(plan, "cycle_edges"):
        sims, timing = simulate_stage(prob, plan)
    options = cycle_options(ts, prob.formula, plan)
    seconds["simulation"] = time.perf_counter() - t0

    result = RunResult(prob, ts, build, plan, sims, timing, options, seconds)
    if out_dir is None:
        return result
    return write_outputs(result, Path(out_dir), figures=figures)


def write_outputs(result: RunResult, out: Path, *, figures: bool = True) -> RunResult:
    """Write every output file of :func:`run` into ``out``; return the result with them."""
    out.mkdir(parents=True, exist_ok=True)
    files = [
        _ts_write(result.ts, out / "ts.json"),
        _write_json(out / "build.json", result.build.to_dict()),
        _write_json(out / "plan.json", plan_dict(result.plan, result.problem)),
    ]
    seconds = dict(result.seconds)
    if result.has_plan:
        files.append(
            _write_json(
                out / "simulation.json",
                simulation_dict(result.simulations, result.timing_run, result.problem),
            )
        )
    figs: dict[str, Path] = {}
    if figures:
        t0 = time.perf_counter()
        figs = draw_figures(result, out)
        files += list(figs.values())
        seconds["figures"] = time.perf_counter() - t0
    new = RunResult(
        result.problem,
        result.ts,
        result.build,
        result.plan,
        result.simulations,
        result.timing_run,
        result.options,
        seconds,
        out,
        tuple(files),
    )
    report = out / "report.md"
    report.write_text(report_markdown(new, figs))
    return RunResult(
        new.problem,
        new.ts,
        new.build,
        new.plan,
        new.simulations,
        new.timing_run,
        new.options,
        seconds,
        out,
        (*files, report),
    )


def _ts_write(ts: Any, path: Path) -> Path:
    ts.write(path)
    return path


def _fmt_rate(r: Any) -> str:
    if r is None:
        return "-"
    fr = Fraction(r)
    return f"{fr} = {float(fr):.4f}"


def report_markdown(result: RunResult, figs: Mapping[str, Path] | None = None) -> str:
    """``report.md``: the run in words and tables."""
    prob, plan, build = result.problem, result.plan, result.build
    figs = dict(figs or {})
    lines = [
        f"# ltlcomm run: {prob.name or prob.source or 'problem'}",
        "",
        f"- formula: `{prob.formula}`",
        f"- rate bound rho_bar: {prob.rho_bar}; objective: {prob.objective}",
        f"- regions: {', '.join(prob.region_names)}; initial region {prob.initial_region}, "
        f"x0 = {np.asarray(prob.x0).tolist()}",
        f"- machine: {platform.platform()}, Python {platform.python_version()}",
        "",
        "## Transition system T",
        "",
        f"{result.ts.graph.number_of_nodes()} states, {result.ts.graph.number_of_edges()} "
        f"transitions out of {len(build.pairs)} ordered pairs; built in "
        f"{result.seconds['build']:.1f} s (paper: 4 states, 4398 s for its T).",
        "",
        "| pair | found | M | k_M | k_M / M | tree nodes | seconds |",
        "|---|---|---|---|---|---|---|",
    ]
    for p in build.pairs:
        ratio = f"{p.steps / p.communications:.1f}" if p.found else "-"
        lines.append(
            f"| {p.source} -> {p.target} | {'yes' if p.found else 'no'} | "
            f"{p.communications if p.found else '-'} | {p.steps if p.found else '-'} | "
            f"{ratio} | {p.nodes} | {p.seconds:.1f} |"
        )
    lines += ["", "## Plan", ""]
    if result.has_plan:
        lines += [
            f"- prefix: {' '.join(plan.prefix) or '(empty)'}; cycle: {' '.join(plan.cycle)}",
            f"- rate of the cycle M_suf / K_suf = {plan.cycle_communications} / "
            f"{plan.cycle_steps} = {_fmt_rate(plan.rate)} (rho_bar = {prob.rho_bar})",
            f"- infimum over suffixes: {_fmt_rate(plan.infimum)}; attained: {plan.attained}",
            f"- prefix: {plan.prefix_communications} communications over {plan.prefix_steps} steps",
        ]
    else:
        lines += [f"No plan: {getattr(plan, 'reason', plan)}"]
    if result.options:
        lines += [
            "",
            "### Simple cycles of T usable as the suffix (Fig. 5)",
            "",
            "| cycle | prefix | M_suf | K_suf | rate | below rho_bar | chosen |",
            "|---|---|---|---|---|---|---|",
        ]
        for o in result.options:
            below = "-" if prob.rho_bar is None else ("yes" if o.rate < prob.rho_bar else "no")
            lines.append(
                f"| {' '.join(o.cycle)} | {' '.join(o.prefix) or '(empty)'} | "
                f"{o.cycle_communications} | {o.cycle_steps} | {_fmt_rate(o.rate)} | {below} | "
                f"{'yes' if o.chosen else ''} |"
            )
    if result.simulations:
        sims = result.simulations
        s0 = sims[0]
        rates = {s.measured_rate for s in sims}
        lines += [
            "",
            "## Closed-loop simulation (Algorithm 2)",
            "",
            f"- {len(sims)} runs from x0, disturbance {s0.disturbance!r} (seed "
            f"{s0.seed}), prefix + {s0.periods} suffix periods = {s0.steps} steps",
            f"- violations of (C.1)-(C.3), free space, obstacles, initial sets: "
            f"{result.violations}",
            f"- runs whose trace satisfies the formula: {result.satisfied} / {len(sims)}",
            f"- measured rate over whole suffix periods: "
            f"{', '.join(_fmt_rate(r) for r in sorted(rates, key=lambda r: r or 0))}",
            f"- trace of run 0: {' '.join(s0.trace)}",
        ]
    if result.timing_run is not None:
        t = result.timing_run.mean_compute_time
        pair = _fig3_pair(result)
        k13 = None
        if pair is not None:
            k13 = result.ts.graph.edges[pair]["w2"]
        lines += [
            "",
            "## Table 1",
            "",
            "| | paper | ltlcomm |",
            "|---|---|---|",
            f"| time to compute one control input (46) [s] | 5.0e-4 | {t:.1e} (median "
            f"{result.timing_run.median_compute_time:.1e}) |",
            f"| time steps of the transition {pair[0] if pair else 'R1'} -> "
            f"{pair[1] if pair else 'R3'} | 78 | {k13 if k13 is not None else '-'} |",
        ]
    if figs:
        lines += ["", "## Figures", ""]
        for name, path in figs.items():
            lines.append(f"- {name}: ![{name}]({path.name})")
    return "\n".join(lines) + "\n"


def _fig3_pair(result: RunResult) -> tuple[str, str] | None:
    """The pair of Fig. 3(b)-(c): (R1, R3) by position when it is an edge of T, else the
    first edge of the plan's cycle, else any edge."""
    names = result.problem.region_names
    G = result.ts.graph
    if len(names) > max(FIG3_PAIR):
        pair = (names[FIG3_PAIR[0]], names[FIG3_PAIR[1]])
        if G.has_edge(*pair):
            return pair
    if result.has_plan:
        e = result.plan.cycle_edges[0]
        return (e.src, e.dst)
    edges = list(G.edges)
    return (edges[0][0], edges[0][1]) if edges else None


# --- figures -----------------------------------------------------------------------------


def _sample_set(S: Any, count: int, rng: np.random.Generator) -> np.ndarray:
    """Uniform samples of a bounded polytope (rejection from its bounding box)."""
    lo, hi = (np.asarray(v, dtype=float) for v in S.bounding_box())
    A, b = np.asarray(S.A, dtype=float), np.asarray(S.b, dtype=float)
    out: list[np.ndarray] = []
    while sum(len(o) for o in out) < count:
        draw = rng.uniform(lo, hi, size=(4 * count, lo.size))
        out.append(draw[np.all(draw @ A.T <= b + 1e-12, axis=1)])
    return np.vstack(out)[:count]


def _fig3_edge(result: RunResult) -> Any:
    pair = _fig3_pair(result)
    if pair is None:
        return None, None
    return pair, segment_from_edge(_edge(result.ts, *pair))


def draw_figures(result: RunResult, out: Path) -> dict[str, Path]:
    """Draw the paper's figures for a run into ``out``; return ``{name: path}``.

    ``fig3b_tree`` (the tree of Algorithm 1 and the nominal trajectory of the pair R1 -> R3,
    communication instants as red circles), ``fig3c_runs`` (100 closed-loop runs of that
    transition from random initial states, with the uncertain sets at the communication
    instants), ``fig4a_run`` (the closed-loop run of the plan over the map),
    ``fig4b_rate`` (its inputs and communication instants, and m / k_m against rho_bar),
    ``fig5_cycles`` (m / k_m for the satisfying cycles of T, the chosen one and the others).
    """
    import matplotlib

    matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt

    from ltlcomm.control import figures as lplot

    prob, ws = result.problem, result.problem.workspace
    dims = (0, 1)
    figs: dict[str, Path] = {}

    def save(fig: Any, name: str) -> None:
        path = out / f"{name}.png"
        fig.savefig(path, dpi=110, bbox_inches="tight")
        plt.close(fig)
        figs[name] = path

    pair, seg = _fig3_edge(result)
    if pair is not None:
        from ltlcomm.reach import Trajectory

        data = result.ts.graph.edges[pair]["payload"]
        traj = Trajectory.from_dict(dict(data)) if isinstance(data, Mapping) else data
        rerun = tree_for_pair(prob, result.build.seed, *pair)
        tree = None if rerun is None else rerun.tree
        fig, ax = plt.subplots(figsize=(6, 6))
        ws.plot(ax=ax, dims=dims)
        if tree is not None:
            lplot.plot_tree(tree, prob.system, ax=ax, dims=dims)
        lplot.plot_nominal(seg, ax=ax, dims=dims)
        ax.set_title(
            f"Fig. 3(b): {pair[0]} -> {pair[1]}, M = {seg.communications}, k_M = {seg.steps}"
        )
        save(fig, "fig3b_tree")

        rng = np.random.default_rng(prob.simulation.seed)
        x0s = _sample_set(prob.initial_set(pair[0]), FIG3_RUNS, rng)
        runs = simulate_runs(
            seg,
            prob.system,
            prob.K,
            x0s,
            disturbance=prob.simulation.disturbance,
            seed=prob.simulation.seed,
            regions=ws,
        )
        fig, ax = plt.subplots(figsize=(6, 6))
        ws.plot(ax=ax, dims=dims)
        lplot.plot_uncertain_sets(traj, ax=ax, dims=dims, steps=seg.comm_times)
        for sim in runs:
            lplot.plot_run(sim, ax=ax, dims=dims, comm=False, linewidth=0.5, alpha=0.5)
        bad = sum(len(s.violations) for s in runs)
        ax.set_title(f"Fig. 3(c): {len(runs)} runs {pair[0]} -> {pair[1]}, {bad} violations")
        save(fig, "fig3c_runs")

    if result.simulations:
        sim = result.timing_run or result.simulations[0]
        fig, ax = plt.subplots(figsize=(6, 6))
        ws.plot(ax=ax, dims=dims)
        lplot.plot_run(sim, ax=ax, dims=dims)
        ax.set_title(f"Fig. 4(a): closed loop, trace {' '.join(sim.trace[:8])} ...")
        save(fig, "fig4a_run")

        fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(8, 6))
        lplot.plot_inputs(sim, ax=ax1)
        lplot.plot_rate(
            {"this run": sim.rate_sequence()},
            rho_bar=prob.rho_bar,
            limit=sim.plan_rate,
            ax=ax2,
        )
        ax1.set_title("Fig. 4(b): inputs (held between communications) and m / k_m")
        fig.tight_layout()
        save(fig, "fig4b_rate")

    if result.options:
        curves: dict[str, np.ndarray] = {}
        spec = prob.simulation
        for o in result.options:
            if len(o.cycle) > FIG5_MAX_CYCLE and not o.chosen:
                continue
            sch = schedule_of_walk(result.ts, o.prefix, o.cycle)
            sim = simulate_runs(
                sch,
                prob.system,
                prob.K,
                prob.x0,
                periods=max(spec.periods, FIG5_PERIODS),
                disturbance=spec.disturbance,
                seed=spec.seed,
                regions=ws,
            )[0]
            label = f"{' '.join(o.cycle)} (rate {float(o.rate):.3f})" + (
                " chosen" if o.chosen else ""
            )
            curves[label] = sim.rate_sequence()
        fig, ax = plt.subplots(figsize=(8, 4))
        lplot.plot_rate(curves, rho_bar=prob.rho_bar, ax=ax)
        ax.set_title("Fig. 5: m / k_m for the suffix cycles of T that satisfy the formula")
        save(fig, "fig5_cycles")
    return figs


def tree_for_pair(problem: Any, seed: int, source: str, target: str) -> Any:
    """Re-run Algorithm 1 for one pair as the build did, to get its tree (Fig. 3(b)).

    The search is deterministic given the pair's seed (:func:`~ltlcomm.abstraction.pair_seed`
    of the build's seed), so this is the tree that produced T's edge; returns the
    :class:`~ltlcomm.reach.TransitionResult` (``.tree``, ``.trajectory``).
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
