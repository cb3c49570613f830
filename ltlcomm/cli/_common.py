"""What every ``ltlcomm`` subcommand shares: exit codes, the argument parser class, the
one-line form of an error, and argument types."""

from __future__ import annotations

import argparse
from collections.abc import Callable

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
