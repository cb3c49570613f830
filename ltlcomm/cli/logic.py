"""``ltlcomm parse``, ``check`` and ``translate``: formulas, words and automata."""

from __future__ import annotations

import argparse

from ltlcomm.cli._common import (
    EXIT_NO,
    EXIT_OK,
    Subparsers,
)


def _add_parse(sub: Subparsers) -> None:
    p = sub.add_parser(
        "parse",
        help="parse a formula and print it normalised (Spot syntax)",
        description="Parse FORMULA (Spot's LTL syntax, without X) and print it with the "
        "fewest parentheses Spot needs; --nnf pushes negations to the atoms, --simplify "
        "applies the sound simplification rules. A syntax error names the line and column "
        "(exit code 2).",
    )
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


def _add_check(sub: Subparsers) -> None:
    p = sub.add_parser(
        "check",
        help="evaluate a formula on a lasso word",
        description="Evaluate FORMULA on the infinite word WORD = prefix . cycle^omega, "
        "written as in Spot: letters separated by ';', the repeated part in cycle{...}, "
        "each letter a conjunction of literals or 'true'. Prints 'satisfied' (exit code 0) "
        "or 'not satisfied' (exit code 1).",
    )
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


def _add_translate(sub: Subparsers) -> None:
    from ltlcomm.omega.translate import BACKENDS

    p = sub.add_parser(
        "translate",
        help="translate a formula into a Büchi automaton",
        description="Translate a next-free LTL FORMULA into a state-based Büchi automaton "
        "with the chosen backend (the built-in tableau, Spot, or the external tools "
        "ltl2tgba, ltl2ba, spin, lbt) and print it as HOA, DOT or text. --exclusive: at most "
        "one atom holds per letter (as for the regions of a transition system), which gives "
        "smaller guards.",
    )
    p.add_argument("formula", help="a next-free LTL formula in Spot syntax")
    p.add_argument(
        "--backend",
        default="auto",
        choices=BACKENDS,
        help="translator (default: auto = Spot if installed, else the built-in tableau)",
    )
    p.add_argument("--format", default="hoa", choices=("hoa", "dot", "text"), help="output format")
    p.add_argument(
        "--exclusive",
        action="store_true",
        help="letters are exclusive (at most one proposition true): smaller guards",
    )
    p.add_argument(
        "--timeout",
        type=_seconds,
        default=30.0,
        help="seconds allowed to the translation, tableau or external tool (default 30)",
    )
    p.set_defaults(handler=_cmd_translate)


def _seconds(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"expected a positive number of seconds, got {text!r}"
        ) from None
    if not value > 0:
        raise argparse.ArgumentTypeError(f"expected a positive number of seconds, got {text}")
    return value


def _cmd_translate(args: argparse.Namespace) -> int:
    from ltlcomm.omega import translate

    aut = translate(
        args.formula, backend=args.backend, exclusive=args.exclusive, timeout=args.timeout
    )
    if args.format == "hoa":
        print(aut.to_hoa(), end="")
    elif args.format == "dot":
        print(aut.to_dot())
    else:
        print(aut.to_text())
    return EXIT_OK
