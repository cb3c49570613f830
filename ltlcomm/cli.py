"""The ``ltlcomm`` command line.

Each subcommand is a pair of functions in this module: ``_add_<name>(subparsers)`` declares
its arguments and sets ``handler``; the handler takes the parsed arguments and returns the
exit code. Errors that ltlcomm raises on purpose (:class:`~ltlcomm.errors.LtlcommError`)
and bad files print one line on standard error, never a traceback.

Exit codes
----------
0
    success (for ``check``: the word satisfies the formula; for ``plan``: a plan exists).
1
    a well-posed question whose answer is no: the word does not satisfy the formula, no
    plan meets the rate bound, no transition was found.
2
    bad input: a syntax error, an invalid file, a missing backend, bad arguments.
130
    interrupted (Ctrl-C).
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Callable, Sequence

from ltlcomm.errors import LtlcommError

EXIT_OK = 0
EXIT_NO = 1
EXIT_INPUT = 2
EXIT_INTERRUPTED = 130

Handler = Callable[[argparse.Namespace], int]


class _Parser(argparse.ArgumentParser):
    """argparse that reports bad arguments in one line with exit code 2."""

    def error(self, message: str) -> None:  # type: ignore[override]
        self.exit(EXIT_INPUT, f"ltlcomm: error: {message} (see '{self.prog} --help')\n")


def _one_line(exc: BaseException) -> str:
    # Messages may carry an indented source excerpt with a caret; the one-line form keeps
    # the words and drops the excerpt.
    lines = [ln.strip() for ln in str(exc).splitlines() if ln.strip() and not ln[:1].isspace()]
    text = " ".join(" ".join(lines).split())
    return text or type(exc).__name__


# --- logic -------------------------------------------------------------------------------


def _add_parse(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("parse", help="parse a formula and print it normalised (Spot syntax)")
    p.add_argument("formula", help="an LTL formula in Spot syntax, e.g. 'G F p1 & F p2'")
    p.add_argument(
        "--simplify", action="store_true", help="also apply the sound simplification rules"
    )
    p.add_argument("--nnf", action="store_true", help="print the negation normal form")
    p.set_defaults(handler=_cmd_parse)


def _cmd_parse(args: argparse.Namespace) -> int:
    from ltlcomm.logic import nnf, parse, simplify

    f = parse(args.formula)
    if args.nnf:
        f = nnf(f)
    if args.simplify:
        f = simplify(f)
    print(f)
    return EXIT_OK


def _add_check(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("check", help="evaluate a formula on a lasso word")
    p.add_argument("formula", help="an LTL formula in Spot syntax")
    p.add_argument("word", help="a lasso word in Spot's syntax, e.g. 'a & !b; b; cycle{a; !a}'")
    p.set_defaults(handler=_cmd_check)


def _cmd_check(args: argparse.Namespace) -> int:
    from ltlcomm.logic import holds, parse, parse_word

    f = parse(args.formula)
    prefix, cycle = parse_word(args.word, atoms=f.atoms)
    result = holds(f, prefix, cycle)
    print("satisfied" if result else "not satisfied")
    return EXIT_OK if result else EXIT_NO


# --- abstraction -------------------------------------------------------------------------


def _positive_int(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a positive integer, got {text!r}") from None
    if value < 1:
        raise argparse.ArgumentTypeError(f"expected a positive integer, got {value}")
    return value


def _nonneg_int(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected an integer >= 0, got {text!r}") from None
    if value < 0:
        raise argparse.ArgumentTypeError(f"expected an integer >= 0, got {value}")
    return value


def _add_build(sub: argparse._SubParsersAction) -> None:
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
        type=_positive_int,
        metavar="N",
        help="worker processes (default: the file's executor.jobs, else all cores)",
    )
    p.add_argument(
        "--seed",
        type=_nonneg_int,
        metavar="S",
        help="seed of the build (default: the file's rrt.seed)",
    )
    p.add_argument(
        "--checkpoint",
        metavar="DIR",
        help="write one checkpoint per finished pair there and reuse valid ones",
    )
    p.set_defaults(handler=_cmd_build)


def _cmd_build(args: argparse.Namespace) -> int:
    import json
    from pathlib import Path

    from ltlcomm.abstraction import BuildProgress, TqdmProgress, build_transition_system
    from ltlcomm.problem import Problem

    problem = Problem.from_toml(args.problem)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    n = len(problem.region_names)
    bar = TqdmProgress(n * (n - 1), file=sys.stderr) if sys.stderr.isatty() else None

    def progress(event: BuildProgress) -> None:
        if bar is not None:
            bar(event)
        elif event.message is not None:
            print(f"ltlcomm: warning: {event.message}", file=sys.stderr)

    try:
        ts, report = build_transition_system(
            problem,
            progress=progress,
            checkpoint_dir=args.checkpoint,
            seed=args.seed,
            jobs=args.jobs,
        )
    finally:
        if bar is not None:
            bar.close()
    ts.write(out / "ts.json")
    (out / "build.json").write_text(json.dumps(report.to_dict(), indent=1) + "\n")
    print(report.table())
    print(f"wrote {out / 'ts.json'}")
    return EXIT_OK if report.found else EXIT_NO


# Subcommands, in the order `ltlcomm --help` lists them. Each layer adds its own.
_SUBCOMMANDS: list[Callable[[argparse._SubParsersAction], None]] = [
    _add_parse,
    _add_check,
    _add_build,
]


def build_parser() -> argparse.ArgumentParser:
    """Return the argument parser of the ``ltlcomm`` command."""
    from ltlcomm import __version__

    parser = _Parser(
        prog="ltlcomm",
        description="Temporal-logic control over a communication network.",
    )
    parser.add_argument("--version", action="version", version=f"ltlcomm {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    sub.required = True
    for add in _SUBCOMMANDS:
        add(sub)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; return the exit code (see the module docstring)."""
    parser = build_parser()
    args = parser.parse_args(argv)
    handler: Handler = args.handler
    try:
        return handler(args)
    except KeyboardInterrupt:
        print("ltlcomm: interrupted", file=sys.stderr)
        return EXIT_INTERRUPTED
    except (LtlcommError, OSError) as exc:
        print(f"ltlcomm: error: {_one_line(exc)}", file=sys.stderr)
        return EXIT_INPUT


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
