"""``ltlcomm build``: the transition system T of a problem file (Algorithm 1 on every pair)."""

from __future__ import annotations

import argparse
import sys

from ltlcomm.cli._common import (
    EXIT_INPUT,
    EXIT_NO,
    EXIT_OK,
    Subparsers,
    add_build_arguments,
    add_progress_arguments,
    build_keywords,
    check_stop,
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
    add_build_arguments(p, command="build")
    add_progress_arguments(p)
    p.set_defaults(handler=_cmd_build)


def _cmd_build(args: argparse.Namespace) -> int:
    import json
    from pathlib import Path

    from ltlcomm._write import atomic_write_text, check_writable_dir
    from ltlcomm.abstraction import build_transition_system
    from ltlcomm.cli._progress import Reporter
    from ltlcomm.problem import Problem, preflight

    problem = Problem.from_toml(args.problem)
    refused = check_stop(args, args.transitions or problem.transitions)
    if refused is not None:
        print(f"ltlcomm: error: {refused}", file=sys.stderr)
        return EXIT_INPUT
    out = check_writable_dir(Path(args.out), "output directory")  # before any tree grows
    if args.checkpoint is not None:
        check_writable_dir(Path(args.checkpoint), "checkpoint directory")
    with Reporter.for_command(args) as reporter:
        preflight(problem, progress=reporter.build)  # fail fast, before any tree grows
        ts, report = build_transition_system(
            problem.abstraction_spec(), progress=reporter.build, **build_keywords(args)
        )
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
