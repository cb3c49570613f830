"""What every ``ltlcomm`` subcommand shares: exit codes, the argument parser class, the
one-line form of an error, and argument types."""

from __future__ import annotations

import argparse
from collections.abc import Callable
from typing import Any

from ltlcomm._signals import EXIT_TERMINATED as EXIT_TERMINATED  # 143 = 128 + SIGTERM

EXIT_OK = 0
EXIT_NO = 1
EXIT_INPUT = 2
EXIT_INTERRUPTED = 130

Handler = Callable[[argparse.Namespace], int]
Subparsers = argparse._SubParsersAction


class _Parser(argparse.ArgumentParser):
    """argparse that reports bad arguments in one line with exit code 2."""

    def error(self, message: str) -> None:  # type: ignore[override]
        self.exit(EXIT_INPUT, f"ltlcomm: error: {message} (see '{self.prog} --help')\n")


def one_line(exc: BaseException) -> str:
    """Return the words of an error message on one line (source excerpts dropped)."""
    # Messages may carry an indented source excerpt with a caret; the one-line form keeps
    # the words and drops the excerpt.
    lines = [ln.strip() for ln in str(exc).splitlines() if ln.strip() and not ln[:1].isspace()]
    text = " ".join(" ".join(lines).split())
    return text or type(exc).__name__


def positive_int(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a positive integer, got {text!r}") from None
    if value < 1:
        raise argparse.ArgumentTypeError(f"expected a positive integer, got {value}")
    return value


def nonneg_int(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected an integer >= 0, got {text!r}") from None
    if value < 0:
        raise argparse.ArgumentTypeError(f"expected an integer >= 0, got {value}")
    return value


def add_build_arguments(p: argparse.ArgumentParser, *, command: str) -> None:
    """Declare the options of a build that ``ltlcomm build`` and ``ltlcomm run`` share:
    ``--jobs``, ``--seed``, ``--checkpoint``, ``--scheduler``, ``--trust-problem-scheduler``,
    ``--transitions``, ``--stop`` (``command`` only words the help texts)."""
    import os

    where = "the pairs" if command == "build" else "T"
    p.add_argument(
        "--jobs",
        type=positive_int,
        metavar="N",
        help="worker processes for the build (default: the file's executor.jobs, else all cores)",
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
        help=f"{'run' if command == 'build' else 'build'} {where} on this Dask scheduler "
        "(tcp://host:port; default: the environment variable LTLCOMM_SCHEDULER, else local "
        "processes)",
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
    p.add_argument(
        "--stop",
        choices=["optimal", "feasible"],
        help="on-demand only: stop at the least-rate plan, or at the first plan under "
        "rho_bar (default: the file's [abstraction] stop, else optimal)",
    )


def check_stop(args: argparse.Namespace, transitions: str) -> str | None:
    """The error line for ``--stop`` given with a build of every pair, else None.

    ``transitions`` is the build's mode (``--transitions``, else the problem file's).
    """
    if getattr(args, "stop", None) is not None and transitions != "on-demand":
        how = "--transitions all" if args.transitions == "all" else "[abstraction] transitions"
        return (
            f"--stop {args.stop} needs an on-demand build, but this build computes every pair "
            f"({how}); add --transitions on-demand or drop --stop"
        )
    return None


def add_progress_arguments(p: argparse.ArgumentParser) -> None:
    """Declare ``--quiet`` and ``--progress-interval`` (where progress goes: see
    :mod:`ltlcomm.cli._progress`)."""
    p.add_argument(
        "--quiet",
        action="store_true",
        help="no progress on standard error (errors and warnings are still printed)",
    )
    p.add_argument(
        "--progress-interval",
        type=positive_float,
        default=5.0,
        metavar="SECONDS",
        help="when standard error is not a terminal: one status line every SECONDS "
        "(default 5), besides one line per finished pair",
    )


def positive_float(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a positive number, got {text!r}") from None
    if not value > 0 or value == float("inf"):
        raise argparse.ArgumentTypeError(f"expected a positive number, got {text}")
    return value


def build_keywords(args: argparse.Namespace) -> dict[str, Any]:
    """The keywords of a build that :func:`add_build_arguments` declared, by their names in
    :func:`~ltlcomm.abstraction.build_transition_system` and :func:`~ltlcomm.pipeline.run`."""
    return {
        "jobs": args.jobs,
        "seed": args.seed,
        "checkpoint_dir": args.checkpoint,
        "transitions": args.transitions,
        "stop": args.stop,
        "scheduler": args.scheduler,
        "trust_problem_scheduler": args.trust_problem_scheduler,
    }
