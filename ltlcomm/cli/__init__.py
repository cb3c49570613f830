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
143
    terminated (SIGTERM, handled like Ctrl-C: the build's worker processes are ended and
    no partial output is left; a second SIGTERM ends the process at once).
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Callable, Sequence

from ltlcomm._signals import Terminated, sigterm_as_interrupt
from ltlcomm.cli import abstraction, checking, logic, pipeline
from ltlcomm.cli._common import (
    EXIT_INPUT,
    EXIT_INTERRUPTED,
    EXIT_NO,
    EXIT_OK,
    EXIT_TERMINATED,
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
    "EXIT_TERMINATED",
    "build_parser",
    "main",
]

EPILOG = """\
examples:
  ltlcomm run examples/paper.toml --out out/paper      # the paper's Section 6 end to end
  ltlcomm build examples/small.toml --out out/small    # T alone: out/small/ts.json
  ltlcomm plan out/small/ts.json "G F a & G F b" --rho-bar 0.2 --json out/small/plan.json
  ltlcomm simulate examples/small.toml --from out/small --runs 5
  ltlcomm check "G F p1" "!p1; cycle{p1; !p1}"         # evaluate a formula on a lasso word
  ltlcomm translate "G F p1 & G F p2" --format dot     # the Büchi automaton
  ltlcomm verify out/small/ts.json "G F a"             # does every run of T satisfy it?
  ltlcomm sat "G F a & F G !a"                         # satisfiable? (with a witness word)
  ltlcomm equiv "F G a" "F G G a"                      # the same words? (or a difference)

exit codes:
  0    success (check: the word satisfies the formula; plan: a plan exists; run, simulate:
       a plan exists and every simulated run keeps Theorem 1; verify: every run satisfies
       the formula; sat, equiv, implies: yes)
  1    a well-posed question whose answer is no: the word does not satisfy the formula, no
       plan meets the rate bound, no transition was found, a run broke a promise
  2    bad input: a syntax error, an invalid file, a missing backend, bad arguments (one
       line on standard error, never a traceback)
  130  interrupted (Ctrl-C)
  143  terminated (SIGTERM), handled like Ctrl-C

'ltlcomm COMMAND --help' describes each command.
"""

# Subcommands, in the order `ltlcomm --help` lists them. Each command family adds its own.
_SUBCOMMANDS: list[Callable[[Subparsers], None]] = [
    logic._add_parse,
    logic._add_check,
    abstraction._add_build,
    pipeline._add_run,
    pipeline._add_simulate,
    logic._add_translate,
    pipeline._add_plan,
    checking._add_commands,
]


def build_parser() -> argparse.ArgumentParser:
    """Return the argument parser of the ``ltlcomm`` command."""
    from ltlcomm import __version__

    parser = _Parser(
        prog="ltlcomm",
        description="Temporal-logic control over a communication network: LTL "
        "specifications, Büchi automata, the abstraction T of a linear plant (Algorithm 1), "
        "plans of least communication rate, closed-loop simulation (Algorithm 2).",
        epilog=EPILOG,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    parser.add_argument("--version", action="version", version=f"ltlcomm {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    sub.required = True
    for add in _SUBCOMMANDS:
        add(sub)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; return the exit code (see the module docstring).

    SIGTERM is handled like Ctrl-C while the command runs (exit code 143).
    """
    parser = build_parser()
    args = parser.parse_args(argv)
    handler: Handler = args.handler
    try:
        with sigterm_as_interrupt():
            return handler(args)
    except Terminated:
        print("ltlcomm: terminated", file=sys.stderr)
        return EXIT_TERMINATED
    except KeyboardInterrupt:
        print("ltlcomm: interrupted", file=sys.stderr)
        return EXIT_INTERRUPTED
    except (LtlcommError, OSError) as exc:
        print(f"ltlcomm: error: {one_line(exc)}", file=sys.stderr)
        return EXIT_INPUT
