"""``ltlcomm build``: the transition system T of a problem file (Algorithm 1 on every pair)."""

from __future__ import annotations

import argparse
import os
import sys

from ltlcomm.cli._common import (
    EXIT_NO,
    EXIT_OK,
    Subparsers,
    nonneg_int,
    positive_int,
)


def _add_build(sub: Subparsers) -> None:
    p = sub.add_parser(
        "build",
        help="build the transition system T of a problem file (Algorithm 1 on every pair)",
        description="Run Algorithm 1 on every ordered pair of regions of PROBLEM.toml and "
        "write the transition system T to OUT/ts.json (and the per-pair report to "
        "OUT/build.json). Exit code 1 when no pair gave a transition.",
    )
    p.add_argument("problem", metavar="PROBLEM.toml", help="a problem file")
    p.add_argument("--out", required=True, metavar="DIR", help="output directory")
    p.add_argument(
        "--jobs",
        type=positive_int,
        metavar="N",
        help="worker processes (default: the file's executor.jobs, else all cores)",
    )
    p.add_argument(
        "--seed",
        type=nonneg_int,
        metavar="S",
        help="seed of the build (default: the file's rrt.seed)",
    )
    p.add_argument(
        "--checkpoint",
        metavar="DIR",
        help="write one checkpoint per finished pair there and reuse valid ones",
    )
    p.add_argument(
        "--scheduler",
        metavar="ADDRESS",
        default=os.environ.get("LTLCOMM_SCHEDULER") or None,
        help="run the pairs on this Dask scheduler (tcp://host:port; default: the "
        "environment variable LTLCOMM_SCHEDULER, else local processes)",
    )
    p.add_argument(
        "--trust-problem-scheduler",
        action="store_true",
        help="use the problem file's [executor] scheduler (a scheduler runs code on this "
        "machine, so a file's address is refused without this flag)",
    )
    p.add_argument(
        "--transitions",
        choices=["all", "on-demand"],
        help="compute every ordered pair, or only the pairs a plan for the formula can use "
        "(default: the file's [abstraction] transitions, else all)",
    )
    p.set_defaults(handler=_cmd_build)


def _cmd_build(args: argparse.Namespace) -> int:
    import json
    from pathlib import Path

    from ltlcomm._write import atomic_write_text, check_writable_dir
    from ltlcomm.abstraction import BuildProgress, TqdmProgress, build_transition_system
    from ltlcomm.problem import Problem, preflight

    problem = Problem.from_toml(args.problem)
    out = check_writable_dir(Path(args.out), "output directory")  # before any tree grows
    if args.checkpoint is not None:
        check_writable_dir(Path(args.checkpoint), "checkpoint directory")
    n = len(problem.region_names)
    bar = TqdmProgress(n * (n - 1), file=sys.stderr) if sys.stderr.isatty() else None

    def progress(event: BuildProgress) -> None:
        if bar is not None:
            bar(event)
        elif event.message is not None:
            print(f"ltlcomm: warning: {event.message}", file=sys.stderr)

    preflight(problem, progress=progress)  # fail fast, before any tree grows
    try:
        ts, report = build_transition_system(
            problem.abstraction_spec(),
            progress=progress,
            checkpoint_dir=args.checkpoint,
            seed=args.seed,
            jobs=args.jobs,
            transitions=args.transitions,
            scheduler=args.scheduler,
            trust_problem_scheduler=args.trust_problem_scheduler,
        )
    finally:
        if bar is not None:
            bar.close()
    ts.write(out / "ts.json")
    atomic_write_text(out / "build.json", json.dumps(report.to_dict(), indent=1) + "\n")
    print(report.table())
    missing = report.rejections()
    if missing:
        print(f"no transition for {len(missing)} pairs; their most frequent rejections:")
        for line in missing:
            print(f"  {line}")
    print(f"wrote {out / 'ts.json'}")
    return EXIT_OK if report.found else EXIT_NO
