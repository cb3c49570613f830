"""``ltlcomm run``, ``simulate`` and ``plan``: plans, closed-loop runs and the whole pipeline."""

from __future__ import annotations

import argparse
import sys

from ltlcomm.cli._common import (
    EXIT_INPUT,
    EXIT_NO,
    EXIT_OK,
    Subparsers,
    nonneg_int,
    positive_int,
)


def _add_run(sub: Subparsers) -> None:
    p = sub.add_parser(
        "run",
        help="everything: build T, plan, simulate, draw the figures, write a report",
        description="Build the transition system T of PROBLEM.toml, synthesize the plan for "
        "its formula and rate bound, simulate the plan in closed loop (Algorithm 2) and write "
        "DIR/ts.json, DIR/plan.json, DIR/simulation.json, the figures DIR/*.png and "
        "DIR/report.md. Exit code 0 when a plan exists and every simulated run keeps "
        "Theorem 1 (formula satisfied, no violation); 1 when there is no plan (or a run "
        "broke a promise); 2 for bad input.",
    )
    p.add_argument("problem", metavar="PROBLEM.toml", help="a problem file")
    p.add_argument("--out", required=True, metavar="DIR", help="output directory")
    p.add_argument(
        "--jobs",
        type=positive_int,
        metavar="N",
        help="worker processes for the build (default: the file's executor.jobs)",
    )
    p.add_argument(
        "--seed", type=nonneg_int, metavar="S", help="seed of the build (default: rrt.seed)"
    )
    p.add_argument(
        "--checkpoint",
        metavar="DIR",
        help="write one checkpoint per finished pair there and reuse valid ones",
    )
    p.add_argument("--no-figures", action="store_true", help="skip the PNG figures")
    p.set_defaults(handler=_cmd_run)


def _cmd_run(args: argparse.Namespace) -> int:
    from pathlib import Path

    from ltlcomm.abstraction import BuildProgress, TqdmProgress
    from ltlcomm.pipeline import run
    from ltlcomm.problem import Problem

    problem = Problem.from_toml(args.problem)
    n = len(problem.region_names)
    bar = TqdmProgress(n * (n - 1), file=sys.stderr) if sys.stderr.isatty() else None

    def progress(event: BuildProgress) -> None:
        if bar is not None:
            bar(event)
        elif event.message is not None:
            print(f"ltlcomm: warning: {event.message}", file=sys.stderr)

    try:
        result = run(
            problem,
            Path(args.out),
            jobs=args.jobs,
            seed=args.seed,
            checkpoint_dir=args.checkpoint,
            progress=progress,
            figures=not args.no_figures,
        )
    finally:
        if bar is not None:
            bar.close()
    print(_run_summary(result))
    return EXIT_OK if result.ok else EXIT_NO


def _run_summary(result: object) -> str:
    from ltlcomm.pipeline import RunResult

    assert isinstance(result, RunResult)
    plan = result.plan
    lines = [
        f"T: {result.ts.graph.number_of_nodes()} states, "
        f"{result.ts.graph.number_of_edges()} transitions, built in "
        f"{result.seconds['build']:.1f} s"
    ]
    if result.has_plan:
        lines.append(
            f"plan: prefix {' '.join(plan.prefix) or '(empty)'}, cycle {' '.join(plan.cycle)}, "
            f"rate {plan.rate} = {float(plan.rate):.4f} (rho_bar {result.problem.rho_bar})"
        )
        lines.append(
            f"simulation: {len(result.simulations)} runs, {result.satisfied} satisfy the "
            f"formula, {result.violations} violations"
        )
    else:
        lines.append(f"no plan: {getattr(plan, 'reason', plan)}")
    if result.out_dir is not None:
        lines.append(f"wrote {len(result.files)} files to {result.out_dir}/ (report.md, *.png)")
    return "\n".join(lines)


def _add_simulate(sub: Subparsers) -> None:
    p = sub.add_parser(
        "simulate",
        help="simulate the plan of DIR (from `ltlcomm run` or `build`) in closed loop",
        description="Read DIR/ts.json (and the plan of DIR/plan.json, or synthesize one for "
        "the problem's formula), simulate it with Algorithm 2 and write "
        "DIR/simulation.json. Exit code 0 when every run satisfies the formula without "
        "violations, 1 when there is no plan or a run does not, 2 for bad input.",
    )
    p.add_argument("problem", metavar="PROBLEM.toml", help="the problem file T was built from")
    p.add_argument("--out", required=True, metavar="DIR", help="directory with ts.json")
    p.add_argument("--runs", type=positive_int, metavar="N", help="runs (default: the file's)")
    p.add_argument(
        "--periods", type=nonneg_int, metavar="P", help="suffix periods (default: the file's)"
    )
    p.add_argument(
        "--disturbance",
        choices=("uniform", "vertex", "zero"),
        help="disturbance model (default: the file's)",
    )
    p.add_argument("--seed", type=nonneg_int, metavar="S", help="seed (default: the file's)")
    p.set_defaults(handler=_cmd_simulate)


def _cmd_simulate(args: argparse.Namespace) -> int:
    import json
    from pathlib import Path

    from ltlcomm.graphs import TransitionSystem
    from ltlcomm.pipeline import schedule_of_walk, simulate_stage, simulation_dict
    from ltlcomm.problem import Problem

    problem = Problem.from_toml(args.problem)
    out = Path(args.out)
    ts = TransitionSystem.read(out / "ts.json")
    plan_file = out / "plan.json"
    if plan_file.exists():
        saved = json.loads(plan_file.read_text())
        if not saved.get("found"):
            print(f"no plan: {saved.get('reason')}")
            return EXIT_NO
        plan: object = schedule_of_walk(ts, saved["prefix"], saved["cycle"])
    else:
        from ltlcomm.synthesis import synthesize

        plan = synthesize(ts, problem.formula, rho_bar=problem.rho_bar, objective=problem.objective)
        if not hasattr(plan, "cycle_edges"):
            print(f"no plan: {getattr(plan, 'reason', plan)}")
            return EXIT_NO
    sims, timing = simulate_stage(
        problem,
        plan,
        runs=args.runs,
        periods=args.periods,
        disturbance=args.disturbance,
        seed=args.seed,
    )
    (out / "simulation.json").write_text(
        json.dumps(simulation_dict(sims, timing, problem), indent=1) + "\n"
    )
    bad = sum(1 for s in sims if not s.ok)
    rates = sorted({str(s.measured_rate) for s in sims})
    print(
        f"{len(sims)} runs: {sum(bool(s.satisfied) for s in sims)} satisfy the formula, "
        f"{sum(len(s.violations) for s in sims)} violations; measured rate "
        f"{', '.join(rates)}; wrote {out / 'simulation.json'}"
    )
    return EXIT_OK if bad == 0 else EXIT_NO


def _rate_bound(text: str) -> object:
    from ltlcomm.synthesis import as_rate_bound

    try:
        return as_rate_bound(text)
    except ValueError as exc:
        raise argparse.ArgumentTypeError(str(exc)) from None


def _add_plan(sub: Subparsers) -> None:
    p = sub.add_parser(
        "plan",
        help="find a plan on a transition system: least rate, or least time under a bound",
        description="Read the transition system TS.json (as written by 'ltlcomm build') and "
        "print an accepting run for FORMULA: the run of least average communication rate "
        "(objective rate, (35)), or of least total time with rate below --rho-bar (objective "
        "time, (37)). Exit code 1, with the reason, when there is no such plan.",
    )
    p.add_argument("ts", metavar="TS.json", help="a transition-system file")
    p.add_argument("formula", help="a next-free LTL formula over the region names")
    p.add_argument(
        "--rho-bar",
        type=_rate_bound,
        default=None,
        metavar="R",
        help="bound on the average communication rate, e.g. 0.1 or 1/10 (the plan's rate "
        "must be below it; required for --objective time)",
    )
    p.add_argument(
        "--objective",
        choices=("rate", "time"),
        default="rate",
        help="rate: least communication rate; time: least time with rate < rho_bar",
    )
    p.add_argument(
        "--backend", default="auto", help="LTL translator (auto, tableau, spot, ltl2tgba, ...)"
    )
    p.add_argument("--json", metavar="FILE", help="also write the plan (or the reason) as JSON")
    p.set_defaults(handler=_cmd_plan)


def _cmd_plan(args: argparse.Namespace) -> int:
    import json
    from pathlib import Path

    from ltlcomm.graphs import TransitionSystem
    from ltlcomm.synthesis import Plan, synthesize

    if args.objective == "time" and args.rho_bar is None:
        print("ltlcomm: error: --objective time needs --rho-bar", file=sys.stderr)
        return EXIT_INPUT
    ts = TransitionSystem.read(args.ts)
    result = synthesize(
        ts, args.formula, rho_bar=args.rho_bar, objective=args.objective, backend=args.backend
    )
    if args.json:
        Path(args.json).write_text(json.dumps(result.to_dict(), indent=1) + "\n")
    if isinstance(result, Plan):
        print(result.summary())
        return EXIT_OK
    print(f"no plan ({result.kind}): {result.reason}")
    return EXIT_NO
