"""``ltlcomm run``, ``simulate`` and ``plan``: plans, closed-loop runs and the whole pipeline."""

from __future__ import annotations

import argparse
import sys
from fractions import Fraction
from pathlib import Path
from typing import TYPE_CHECKING

from ltlcomm.cli._common import (
    EXIT_INPUT,
    EXIT_NO,
    EXIT_OK,
    Subparsers,
    add_build_arguments,
    add_progress_arguments,
    build_keywords,
    check_stop,
    nonneg_int,
    positive_int,
)

if TYPE_CHECKING:  # pragma: no cover
    from ltlcomm.graphs import TransitionSystem
    from ltlcomm.omega import BuchiAutomaton
    from ltlcomm.pipeline import RunResult
    from ltlcomm.problem import Problem


def _add_run(sub: Subparsers) -> None:
    p = sub.add_parser(
        "run",
        help="everything: build T, plan, simulate, draw the figures, write a report",
        description="Build the transition system T of PROBLEM.toml, synthesize the plan for "
        "its formula and rate bound, simulate the plan in closed loop (Algorithm 2) and write "
        "DIR/ts.json, DIR/build.json, DIR/plan.json, DIR/simulation.json, the figures "
        "DIR/fig*.png (or .pdf, .svg), DIR/report.md and, last, DIR/manifest.json (every file "
        "with its sha256). DIR is checked before the build: it must be writable and hold no "
        "outputs of an earlier run (--force replaces them). Exit code 0 when a plan exists "
        "and every simulated run keeps Theorem 1 (formula satisfied, no violation); 1 when "
        "there is no plan (or a run broke a promise); 2 for bad input.",
    )
    p.add_argument("problem", metavar="PROBLEM.toml", help="a problem file")
    p.add_argument("--out", required=True, metavar="DIR", help="output directory")
    add_build_arguments(p, command="run")
    p.add_argument("--no-figures", action="store_true", help="skip the figures")
    p.add_argument(
        "--figure-format",
        choices=("png", "pdf", "svg"),
        default="png",
        help="file format of the figures (default png, 200 dpi)",
    )
    p.add_argument(
        "--save-states",
        action="store_true",
        help="also store every simulated run's states and inputs in simulation.json",
    )
    p.add_argument(
        "--force",
        action="store_true",
        help="replace the outputs of an earlier run in DIR (only the files a run writes)",
    )
    add_progress_arguments(p)
    p.set_defaults(handler=_cmd_run)


def _cmd_run(args: argparse.Namespace) -> int:
    from ltlcomm.cli._progress import Reporter
    from ltlcomm.pipeline import run
    from ltlcomm.problem import Problem

    problem = Problem.from_toml(args.problem)
    refused = check_stop(args, args.transitions or problem.transitions)
    if refused is not None:
        print(f"ltlcomm: error: {refused}", file=sys.stderr)
        return EXIT_INPUT
    with Reporter.for_command(args) as reporter:
        result = run(
            problem,
            Path(args.out),
            **build_keywords(args),
            progress=reporter.build,
            stages=reporter.stage,
            figures=not args.no_figures,
            figure_format=args.figure_format,
            save_states=args.save_states,
            force=args.force,
        )
    print(_run_summary(result, args.figure_format))
    return EXIT_OK if result.ok else EXIT_NO


def _run_summary(result: RunResult, figure_format: str = "png") -> str:
    from ltlcomm.synthesis import Plan

    plan = result.plan
    reused = [p for p in result.build.pairs if p.from_checkpoint]
    built = f"built in {result.seconds['build']:.1f} s"
    if reused:
        now = len(result.build.pairs) - len(reused)
        built += f" ({now} pairs computed now, {len(reused)} reused from checkpoints)"
    lines = [
        f"T: {result.ts.graph.number_of_nodes()} states, "
        f"{result.ts.graph.number_of_edges()} transitions, {built}"
    ]
    if isinstance(plan, Plan):
        lines.append(
            f"plan: prefix {' '.join(map(str, plan.prefix)) or '(empty)'}, "
            f"cycle {' '.join(map(str, plan.cycle))}, "
            f"rate {plan.rate} = {float(plan.rate):.4f} (rho_bar {result.problem.rho_bar})"
        )
        lines.append(
            f"simulation: {len(result.simulations)} runs, {result.satisfied} satisfy the "
            f"formula, {result.violations} violations"
        )
    else:
        lines.append(f"no plan: {plan.reason}")
    if result.out_dir is not None:
        figs = [p for p in result.files if p.name.startswith("fig")]
        what = "report.md, manifest.json" + (
            f", figures fig*.{figure_format}" if figs else ", no figures"
        )
        lines.append(f"wrote {len(result.files)} files to {result.out_dir}/ ({what})")
    return "\n".join(lines)


# --- simulate ------------------------------------------------------------------------------


def _add_simulate(sub: Subparsers) -> None:
    p = sub.add_parser(
        "simulate",
        help="simulate the plan of DIR (from `ltlcomm run` or `build`) in closed loop",
        description="Read DIR/ts.json (and the plan of DIR/plan.json, or synthesize one for "
        "the problem's formula), simulate it with Algorithm 2 and write "
        "DIR/simulation.json. T must have been built from PROBLEM.toml (checked against the "
        "fingerprint in DIR/build.json). Exit code 0 when every run satisfies the formula "
        "without violations, 1 when there is no plan or a run does not, 2 for bad input.",
    )
    p.add_argument("problem", metavar="PROBLEM.toml", help="the problem file T was built from")
    p.add_argument(
        "--from",
        dest="from_dir",
        metavar="DIR",
        help="directory written by `ltlcomm run` or `ltlcomm build` (ts.json, plan.json)",
    )
    p.add_argument("--out", dest="out_alias", metavar="DIR", help=argparse.SUPPRESS)
    p.add_argument("--runs", type=positive_int, metavar="N", help="runs (default: the file's)")
    p.add_argument(
        "--periods",
        type=positive_int,
        metavar="P",
        help="suffix periods, >= 1 (default: the file's)",
    )
    p.add_argument(
        "--disturbance",
        choices=("uniform", "vertex", "zero"),
        help="disturbance model (default: the file's)",
    )
    p.add_argument("--seed", type=nonneg_int, metavar="S", help="seed (default: the file's)")
    p.add_argument(
        "--save-states",
        action="store_true",
        help="also store every run's states and inputs in simulation.json",
    )
    add_progress_arguments(p)
    p.set_defaults(handler=_cmd_simulate)


def check_built_from(problem: Problem, ts: TransitionSystem, directory: Path) -> None:
    """Refuse a T that was not built from ``problem``: its states must be the problem's
    regions, and the fingerprint in ``directory/build.json`` (when there) must be the
    problem's.

    Raises
    ------
    ProblemError
        Naming what differs and what to do.
    """
    import json

    from ltlcomm.abstraction.build import problem_fingerprint, solve_pair
    from ltlcomm.errors import ProblemError

    regions = set(problem.region_names)
    if set(ts.states) != regions:
        raise ProblemError(
            f"{directory / 'ts.json'}: its states {', '.join(map(str, ts.states))} are not the "
            f"regions of {problem.source or 'the problem'} ({', '.join(problem.region_names)}); "
            "T was built from another problem: run `ltlcomm build` or `ltlcomm run` again"
        )
    build_file = directory / "build.json"
    if not build_file.is_file():
        return
    try:
        build = json.loads(build_file.read_text())
        seed, recorded = int(build["seed"]), str(build["fingerprint"])
    except (ValueError, KeyError, TypeError):
        raise ProblemError(
            f"{build_file}: not a build report (no seed and fingerprint); run `ltlcomm build` "
            "or `ltlcomm run` again"
        ) from None
    if problem_fingerprint(problem, seed, solve_pair) != recorded:
        raise ProblemError(
            f"{build_file}: T was built from another problem (or another ltlcomm version) "
            f"than {problem.source or 'this one'}: the fingerprints differ; rebuild with "
            "`ltlcomm run` or `ltlcomm build`"
        )


def _cmd_simulate(args: argparse.Namespace) -> int:
    import json

    from ltlcomm._write import atomic_write_text
    from ltlcomm.errors import ProblemError
    from ltlcomm.graphs import TransitionSystem
    from ltlcomm.outputs import simulation_dict, update_manifest
    from ltlcomm.pipeline import simulate_stage
    from ltlcomm.problem import Problem
    from ltlcomm.synthesis import NoPlan, read_plan, synthesize

    if args.from_dir is None and args.out_alias is None:
        print(
            "ltlcomm: error: simulate needs --from DIR, the directory of `ltlcomm run` "
            "(see 'ltlcomm simulate --help')",
            file=sys.stderr,
        )
        return EXIT_INPUT
    if args.from_dir is None:
        print("ltlcomm: warning: --out is deprecated here, say --from DIR", file=sys.stderr)
    directory = Path(args.from_dir or args.out_alias)
    problem = Problem.from_toml(args.problem)
    if problem.formula is None:
        raise ProblemError(
            f"{args.problem}: no [specification] formula; simulate checks every run against "
            "it (add the section, see docs/problem-format.md)",
            path="specification.formula",
        )
    ts = TransitionSystem.read(directory / "ts.json")
    check_built_from(problem, ts, directory)
    plan_file = directory / "plan.json"
    if plan_file.exists():
        plan = read_plan(plan_file, ts=ts)
    else:
        plan = synthesize(ts, problem.formula, rho_bar=problem.rho_bar, objective=problem.objective)
    if isinstance(plan, NoPlan):
        print(f"no plan: {plan.reason}")
        return EXIT_NO
    from ltlcomm.cli._progress import Reporter

    with Reporter.for_command(args) as reporter:
        sims, timing = simulate_stage(
            problem,
            plan,
            runs=args.runs,
            periods=args.periods,
            disturbance=args.disturbance,
            seed=args.seed,
            progress=reporter.runs,
        )
    out = directory / "simulation.json"
    data = simulation_dict(sims, timing, problem, save_states=args.save_states)
    atomic_write_text(out, json.dumps(data, indent=1) + "\n")
    update_manifest(directory, [out])
    bad = sum(1 for s in sims if not s.ok)
    rates = sorted({str(s.measured_rate) for s in sims})
    print(
        f"{len(sims)} runs: {sum(bool(s.satisfied) for s in sims)} satisfy the formula, "
        f"{sum(len(s.violations) for s in sims)} violations; measured rate "
        f"{', '.join(rates)}; wrote {out}"
    )
    return EXIT_OK if bad == 0 else EXIT_NO


# --- plan ----------------------------------------------------------------------------------


def _rate_bound(text: str) -> Fraction | None:
    from ltlcomm.synthesis import as_rate_bound

    try:
        value = as_rate_bound(text)
    except ValueError as exc:
        raise argparse.ArgumentTypeError(str(exc)) from None
    if value is not None and value > 1:
        raise argparse.ArgumentTypeError(
            f"rho_bar must be in (0, 1], got {text}: the plant communicates at most once per "
            "time step, so every rate is at most 1"
        )
    return value


def _tolerance(text: str) -> Fraction:
    from ltlcomm.synthesis import as_rate_bound

    try:
        value = as_rate_bound(text)
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"expected a positive number like 0.001 or 1/1000, got {text!r}"
        ) from None
    assert value is not None
    return value


def _add_plan(sub: Subparsers) -> None:
    from ltlcomm.omega.translate import BACKENDS

    p = sub.add_parser(
        "plan",
        help="find a plan on a transition system: least rate, or least time under a bound",
        description="Read the transition system TS.json (as written by 'ltlcomm build') and "
        "print an accepting run for FORMULA: the run of least average communication rate "
        "(objective rate, (35)), or of least total time with rate below --rho-bar (objective "
        "time, (37)). When the least rate (the infimum) is not attained by any run, the "
        "suffix repeats the best cycle k times and detours through an accepting state; k is "
        "the least that gets the rate below --rho-bar (the shortest such suffix, not the "
        "least rate): --rate-tolerance asks for a rate that close to the infimum, "
        "--max-cycle-steps caps the suffix length. Every atom of FORMULA must label some "
        "state of T. Exit code 1, with the reason, when there is no such plan; 2 for bad "
        "input.",
    )
    p.add_argument("ts", metavar="TS.json", help="a transition-system file")
    p.add_argument(
        "formula",
        help="a next-free LTL formula over the region names, or a HOA file of an automaton of "
        "the specification ('-': read the HOA from standard input)",
    )
    p.add_argument(
        "--rho-bar",
        type=_rate_bound,
        default=None,
        metavar="R",
        help="bound on the average communication rate, in (0, 1], e.g. 0.1 or 1/10 (the "
        "plan's rate must be below it; required for --objective time)",
    )
    p.add_argument(
        "--objective",
        choices=("rate", "time"),
        default="rate",
        help="rate: least communication rate; time: least time with rate < rho_bar",
    )
    p.add_argument(
        "--rate-tolerance",
        type=_tolerance,
        metavar="EPS",
        help="objective rate, infimum not attained: repeat the best cycle until the rate is "
        "within EPS of the infimum (default: the least repetitions under rho_bar)",
    )
    p.add_argument(
        "--max-cycle-steps",
        type=positive_int,
        metavar="N",
        help="objective rate: refuse suffixes of more than N time steps per period",
    )
    p.add_argument(
        "--backend", default="auto", choices=BACKENDS, help="LTL translator (default: auto)"
    )
    p.add_argument("--json", metavar="FILE", help="also write the plan document (plan.json)")
    p.set_defaults(handler=_cmd_plan)


def _check_automaton_atoms(ts: TransitionSystem, aut: BuchiAutomaton) -> None:
    """Refuse an automaton over atoms that label no state of `ts` (as check_atoms does)."""
    from ltlcomm.errors import UnknownAtomError

    labels: set[str] = set().union(*ts.labels.values())
    unknown = sorted(set(aut.atoms) - labels)
    if unknown:
        raise UnknownAtomError(
            f"the automaton reads {', '.join(unknown)}, which label no state of T "
            f"(its labels: {', '.join(sorted(labels))})"
        )


def _cmd_plan(args: argparse.Namespace) -> int:
    from ltlcomm.graphs import TransitionSystem
    from ltlcomm.synthesis import Plan, check_atoms, synthesize, write_plan

    if args.objective == "time" and args.rho_bar is None:
        print("ltlcomm: error: --objective time needs --rho-bar", file=sys.stderr)
        return EXIT_INPUT
    if args.objective == "time" and (args.rate_tolerance or args.max_cycle_steps):
        print(
            "ltlcomm: error: --rate-tolerance and --max-cycle-steps refine --objective rate "
            "only (objective time already takes the suffix of least time)",
            file=sys.stderr,
        )
        return EXIT_INPUT
    ts = TransitionSystem.read(args.ts)
    from ltlcomm.cli.checking import _formula_or_automaton
    from ltlcomm.omega import BuchiAutomaton

    # a formula, or a HOA file ('-': stdin) holding an automaton of the specification
    spec = _formula_or_automaton(args.formula, set(), allow_automaton=True, what="FORMULA")
    if isinstance(spec, BuchiAutomaton):
        _check_automaton_atoms(ts, spec)
    else:
        check_atoms(ts, spec)
    result = synthesize(
        ts,
        spec,
        rho_bar=args.rho_bar,
        objective=args.objective,
        backend=args.backend,
        rate_tolerance=args.rate_tolerance,
        max_cycle_steps=args.max_cycle_steps,
    )
    if args.json:
        write_plan(result, args.json)
    if isinstance(result, Plan):
        print(result.summary())
        return EXIT_OK
    print(f"no plan ({result.kind}): {result.reason}")
    return EXIT_NO
