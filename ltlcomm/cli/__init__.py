"""The ``ltlcomm`` command line.

Each subcommand is a pair of functions in a module of this package, one module per command
family (:mod:`ltlcomm.cli.logic`, :mod:`ltlcomm.cli.abstraction`, :mod:`ltlcomm.cli.pipeline`):
``_add_<name>(subparsers)`` declares its arguments and sets ``handler``; the handler takes
the parsed arguments and returns the exit code. Errors that ltlcomm raises on purpose
(:class:`~ltlcomm.errors.LtlcommError`) and bad files print one line on standard error, never
a traceback.

Exit codes
----------
0
    success (for ``check``: the word satisfies the formula; for ``plan``: a plan exists;
    for ``run`` and ``simulate``: a plan exists and every simulated run satisfies the
    formula without violating a constraint).
1
    a well-posed question whose answer is no: the word does not satisfy the formula, no
    plan meets the rate bound, no transition was found, a simulated run broke a promise
    of Theorem 1.
2
    bad input: a syntax error, an invalid file, a missing backend, bad arguments.
130
    interrupted (Ctrl-C).
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Callable, Sequence

from ltlcomm.cli import abstraction, logic, pipeline
from ltlcomm.cli._common import (
    EXIT_INPUT,
    EXIT_INTERRUPTED,
    EXIT_NO,
    EXIT_OK,
    Handler,
    Subparsers,
    _Parser,
    one_line,
)
from ltlcomm.errors import LtlcommError

__all__ = [
    "EXIT_INPUT",
    "EXIT_INTERRUPTED",
    "EXIT_NO",
    "EXIT_OK",
    "build_parser",
    "main",
]

# Subcommands, in the order `ltlcomm --help` lists them. Each command family adds its own.
_SUBCOMMANDS: list[Callable[[Subparsers], None]] = [
    logic._add_parse,
    logic._add_check,
    abstraction._add_build,
    pipeline._add_run,
    pipeline._add_simulate,
    logic._add_translate,
    pipeline._add_plan,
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
        print(f"ltlcomm: error: {one_line(exc)}", file=sys.stderr)
        return EXIT_INPUT
