"""``ltlcomm verify``, ``sat``, ``equiv`` and ``implies``: model checking and formula checks.

Verdicts print on the first line; witnesses and counterexamples follow, their words in the
syntax ``ltlcomm check`` reads. Exit code 0 when the answer is yes (holds, satisfiable,
equivalent, implies), 1 when it is no, 2 for bad input.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import TYPE_CHECKING

from ltlcomm.cli._common import EXIT_NO, EXIT_OK, Subparsers

if TYPE_CHECKING:
    from collections.abc import Callable, Hashable

    from ltlcomm.checking.system import System
    from ltlcomm.checking.word import Word
    from ltlcomm.logic import Formula
    from ltlcomm.omega import BuchiAutomaton

_STDIN_USED = "stdin"

_FORMULA_HELP = (
    "an LTL formula in Spot syntax, or a file holding one, or '-' to read it from standard input"
)


def _add_backend(p: argparse.ArgumentParser) -> None:
    from ltlcomm.omega.translate import BACKENDS

    p.add_argument(
        "--backend",
        default="tableau",
        choices=BACKENDS,
        help="translator of the formulas (default: the built-in tableau)",
    )


def _read_text(arg: str, what: str, used: set[str]) -> tuple[str, str]:
    """The text behind a command-line argument: '-' is standard input, an existing file is
    its content, anything else is the text itself. Returns (text, where)."""
    if arg == "-":
        if _STDIN_USED in used:
            from ltlcomm.errors import ModelCheckError

            raise ModelCheckError(f"{what}: standard input ('-') can be read only once")
        used.add(_STDIN_USED)
        return sys.stdin.read(), "standard input"
    path = Path(arg)
    if len(arg) < 4096 and "\n" not in arg and path.is_file():
        return path.read_text(encoding="utf-8"), str(path)
    return arg, ""


def _formula_or_automaton(
    arg: str, used: set[str], *, allow_automaton: bool, what: str
) -> Formula | BuchiAutomaton:
    from ltlcomm.errors import AutomatonFormatError, NotSupportedError
    from ltlcomm.logic import parse
    from ltlcomm.omega import BuchiAutomaton, GeneralizedBuchiAutomaton, read_hoa

    text, where = _read_text(arg, what, used)
    if text.lstrip().startswith("HOA:"):
        if not allow_automaton:
            raise NotSupportedError(
                f"{what}: {where or 'the argument'} is a HOA automaton; this command compares "
                "formulas, give the formula instead"
            )
        try:
            aut = read_hoa(text)
        except AutomatonFormatError as exc:
            raise AutomatonFormatError(f"{where or what}: {exc}", line=exc.line) from None
        if isinstance(aut, GeneralizedBuchiAutomaton):
            aut = aut.degeneralize()
        assert isinstance(aut, BuchiAutomaton)
        return aut
    return parse(text.strip())


def _word_over(word: Word, atoms: frozenset[str] | None) -> str:
    from ltlcomm.logic import format_word

    if atoms is None:
        return str(word)
    return format_word([x & atoms for x in word.prefix], [x & atoms for x in word.cycle])


# --- verify ----------------------------------------------------------------------------


def _add_verify(sub: Subparsers) -> None:
    from ltlcomm.checking.system import DEADLOCK_MODES

    p = sub.add_parser(
        "verify",
        help="model checking: does every run of a transition system satisfy a formula?",
        description="Check that every infinite path of SYSTEM from its initial states "
        "satisfies FORMULA; print 'holds', or 'violated' with a counterexample (its states, "
        "their labels, and its trace as a word 'ltlcomm check' reads). SYSTEM is a ts.json "
        'written by \'ltlcomm build\', or a plain JSON graph {"states": [...], "initial": '
        '..., "labels": {state: [atoms]}, "edges": [[s, t], ...]}. FORMULA may also be a '
        "HOA file of the bad behaviours (like a Spin never claim). Exit code 0 holds, "
        "1 violated, 2 bad input.",
    )
    p.add_argument("system", metavar="SYSTEM", help="ts.json or a plain JSON graph ('-': stdin)")
    p.add_argument(
        "formula",
        metavar="FORMULA",
        help=_FORMULA_HELP + "; or a HOA file of the behaviours to exclude",
    )
    p.add_argument(
        "--initial",
        nargs="+",
        metavar="S",
        help="initial state(s) (default: those of SYSTEM)",
    )
    p.add_argument(
        "--deadlocks",
        default="ignore",
        choices=DEADLOCK_MODES,
        help="states without successors: ignore their finite paths (default), let the last "
        "state repeat forever (stutter), or refuse the system (error)",
    )
    _add_backend(p)
    p.set_defaults(handler=_cmd_verify)


def _load_system(arg: str, used: set[str]) -> tuple[System, list[Hashable] | None]:
    from ltlcomm.checking.system import graph_from_dict
    from ltlcomm.errors import TransitionSystemError
    from ltlcomm.graphs import TransitionSystem

    text, where = _read_text(arg, "SYSTEM", used)
    where = where or "SYSTEM"
    try:
        data = json.loads(text)
    except json.JSONDecodeError as exc:
        raise TransitionSystemError(
            f"{where}: not valid JSON at line {exc.lineno}, column {exc.colno}: {exc.msg}"
        ) from None
    try:
        if isinstance(data, dict) and "format" in data:
            return TransitionSystem.from_dict(data), None
        G, initial = graph_from_dict(data)
    except TransitionSystemError as exc:
        raise TransitionSystemError(f"{where}: {exc}") from None
    return G, initial


def _cmd_verify(args: argparse.Namespace) -> int:
    from ltlcomm.checking import model_check
    from ltlcomm.errors import ModelCheckError
    from ltlcomm.graphs import TransitionSystem

    if args.system == args.formula == "-":
        raise ModelCheckError(
            "SYSTEM and FORMULA cannot both be '-': standard input can be read only once"
        )
    used: set[str] = set()
    system, initial = _load_system(args.system, used)
    spec = _formula_or_automaton(args.formula, used, allow_automaton=True, what="FORMULA")
    if args.initial:
        nodes = system.graph if isinstance(system, TransitionSystem) else system
        by_name = {str(s): s for s in nodes}
        initial = []
        for name in args.initial:
            if name not in by_name:
                raise ModelCheckError(f"--initial {name!r} is not a state of the system")
            initial.append(by_name[name])
    result = model_check(
        system,
        spec,
        initial=initial,
        backend=args.backend,
        deadlocks=args.deadlocks,
    )
    atoms = frozenset(spec.atoms)
    print("holds" if result.holds else "violated")
    cex = result.counterexample
    if cex is not None:
        print("counterexample (the prefix once, then the cycle forever):")
        for line in str(cex).splitlines():
            print("  " + line)
        print(f"trace: {_word_over(cex.trace(), atoms)}")
    if result.deadlocks and args.deadlocks == "ignore":
        shown = ", ".join(str(s) for s in result.deadlocks[:10])
        more = ", ..." if len(result.deadlocks) > 10 else ""
        print(f"deadlocks (their finite paths are ignored): {shown}{more}")
    s = result.stats
    print(
        f"explored {s.product_states} product states ({s.system_states} system states, "
        f"automaton of {s.automaton_states} states) in {s.seconds:.3f} s",
        file=sys.stderr,
    )
    return EXIT_OK if result.holds else EXIT_NO


# --- sat, equiv, implies ---------------------------------------------------------------


def _add_sat(sub: Subparsers) -> None:
    p = sub.add_parser(
        "sat",
        help="is a formula satisfiable? prints a witness word",
        description="Print 'satisfiable' and a word that satisfies FORMULA, or "
        "'unsatisfiable'. FORMULA may also be a HOA automaton (then: is its language "
        "non-empty?). Exit code 0 satisfiable, 1 unsatisfiable, 2 bad input.",
    )
    p.add_argument("formula", metavar="FORMULA", help=_FORMULA_HELP + "; or a HOA file")
    _add_backend(p)
    p.set_defaults(handler=_cmd_sat)


def _cmd_sat(args: argparse.Namespace) -> int:
    from ltlcomm.checking import Word, check_backend, example_word

    check_backend(args.backend)
    spec = _formula_or_automaton(args.formula, set(), allow_automaton=True, what="FORMULA")
    from ltlcomm.omega import BuchiAutomaton

    if isinstance(spec, BuchiAutomaton):
        lasso = spec.accepting_lasso()
        word = None if lasso is None else Word(*lasso)
    else:
        word = example_word(spec, backend=args.backend)
    if word is None:
        print("unsatisfiable")
        return EXIT_NO
    print("satisfiable")
    print(f"witness: {word}")
    return EXIT_OK


def _two_sides(
    args: argparse.Namespace,
) -> tuple[Formula | BuchiAutomaton, Formula | BuchiAutomaton]:
    from ltlcomm.checking import check_backend

    check_backend(args.backend)
    if args.f == args.g == "-":
        from ltlcomm.errors import ModelCheckError

        raise ModelCheckError("F and G cannot both be '-': standard input can be read only once")
    used: set[str] = set()
    f = _formula_or_automaton(args.f, used, allow_automaton=True, what="F")
    g = _formula_or_automaton(args.g, used, allow_automaton=True, what="G")
    return f, g


def _difference(
    a: Formula | BuchiAutomaton, b: Formula | BuchiAutomaton, backend: str
) -> Word | None:
    """A word of ``a`` and not ``b``: the formula check when both are formulas, else
    language inclusion of automata (a formula translated by ``backend``; complemented by
    Spot with ``--backend spot``, else by the built-in construction)."""
    from ltlcomm.checking import Word, difference_word
    from ltlcomm.logic import Formula
    from ltlcomm.omega import BuchiAutomaton, inclusion, translate

    if isinstance(a, Formula) and isinstance(b, Formula):
        return difference_word(a, b, backend=backend)
    aut_a = a if isinstance(a, BuchiAutomaton) else translate(a, backend=backend)
    aut_b = b if isinstance(b, BuchiAutomaton) else translate(b, backend=backend)
    complement_backend = "spot" if backend == "spot" else "builtin"
    lasso = inclusion.difference_word(aut_a, aut_b, backend=complement_backend)
    return None if lasso is None else Word(*lasso)


_SIDE_HELP = _FORMULA_HELP + "; or a HOA file of an automaton (its language is compared)"


def _add_two_sided(
    sub: Subparsers, name: str, handler: Callable[..., int], *, help: str, description: str
) -> None:
    """Declare a command over two formulas or automata F and G."""
    p = sub.add_parser(name, help=help, description=description)
    p.add_argument("f", metavar="F", help=_SIDE_HELP)
    p.add_argument("g", metavar="G", help=_SIDE_HELP)
    _add_backend(p)
    p.set_defaults(handler=handler)


def _add_equiv(sub: Subparsers) -> None:
    _add_two_sided(
        sub,
        "equiv",
        _cmd_equiv,
        help="are two formulas (or automata) equivalent? prints a word that tells them apart",
        description="Print 'equivalent', or 'not equivalent' and a word that satisfies one "
        "side and not the other. F and G are formulas, or HOA automata (files, or '-' for "
        "one of them): a formula is then translated with --backend and the languages are "
        "compared by complementing one side (with Spot under --backend spot). Exit code 0 "
        "equivalent, 1 not, 2 bad input.",
    )


def _cmd_equiv(args: argparse.Namespace) -> int:
    f, g = _two_sides(args)
    for a, b, name in ((f, g, "F and not G"), (g, f, "G and not F")):
        word = _difference(a, b, args.backend)
        if word is not None:
            print("not equivalent")
            print(f"witness ({name}): {word}")
            return EXIT_NO
    print("equivalent")
    return EXIT_OK


def _add_implies(sub: Subparsers) -> None:
    _add_two_sided(
        sub,
        "implies",
        _cmd_implies,
        help="does every word of one formula (or automaton) satisfy another? prints a "
        "counterexample word",
        description="Print 'implies' when every word that satisfies F satisfies G, else "
        "'does not imply' and a word that satisfies F and not G. F and G are formulas, or "
        "HOA automata (files, or '-' for one of them): then 'implies' means the language of "
        "F is contained in that of G (a formula is translated with --backend; G is "
        "complemented, with Spot under --backend spot). Exit code 0 implies, 1 not, 2 bad "
        "input.",
    )


def _cmd_implies(args: argparse.Namespace) -> int:
    f, g = _two_sides(args)
    word = _difference(f, g, args.backend)
    if word is None:
        print("implies")
        return EXIT_OK
    print("does not imply")
    print(f"witness (F and not G): {word}")
    return EXIT_NO


def _add_commands(sub: Subparsers) -> None:
    """Declare ``verify``, ``sat``, ``equiv`` and ``implies``."""
    for add in (_add_verify, _add_sat, _add_equiv, _add_implies):
        add(sub)
