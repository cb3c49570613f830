"""The logic subcommands of the command line: ltlcomm parse and ltlcomm check."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

from ltlcomm.cli import EXIT_INPUT, EXIT_NO, EXIT_OK, main


def run(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def test_parse_prints_the_normalised_formula(capsys):
    code, out, err = run(capsys, "parse", "[]<> p1 && (p2 U p3) /* the spec */")
    assert (code, out, err) == (EXIT_OK, "G F p1 & p2 U p3\n", "")


def test_parse_nnf_and_simplify(capsys):
    assert run(capsys, "parse", "--nnf", "!(a U F b)")[1] == "!a R G !b\n"
    assert run(capsys, "parse", "--simplify", "F F a | F b")[1] == "F(a | b)\n"
    assert run(capsys, "parse", "--nnf", "--simplify", "!(F F a | b)")[1] == "G !a & !b\n"


@pytest.mark.parametrize(
    ("formula", "fragment"),
    [
        ("G (X p1)", "X (next) is not allowed at line 1, column 4"),
        ("a &", "unexpected end of the formula"),
        ("(a", "never closed"),
        ("a b", "after a complete formula"),
        ("", "the formula is empty"),
        ("a $", "unexpected character '$'"),
    ],
)
def test_parse_errors_are_one_line_with_exit_code_2(capsys, formula, fragment):
    code, out, err = run(capsys, "parse", formula)
    assert code == EXIT_INPUT and out == ""
    assert err.startswith("ltlcomm: error: ") and err.endswith("\n")
    assert err.count("\n") == 1, err  # one line: the caret excerpt is dropped
    assert fragment in err


def test_check_answers_with_the_exit_code(capsys):
    assert run(capsys, "check", "G F a & (b U a)", "b; cycle{a; !a}") == (
        EXIT_OK,
        "satisfied\n",
        "",
    )
    assert run(capsys, "check", "F G a", "a; cycle{a; !a}") == (EXIT_NO, "not satisfied\n", "")


@pytest.mark.parametrize(
    ("formula", "word", "fragment"),
    [
        ("F a", "a; cycle{a", "unexpected end of the word"),
        ("F a", "a; b", "the word has no cycle"),
        ("F a", "a & !a; cycle{a}", "both a and !a"),
        ("F a", "c; cycle{a}", "unknown atom 'c'"),
        ("F X a", "cycle{a}", "X (next) is not allowed"),
    ],
)
def test_check_errors_are_one_line_with_exit_code_2(capsys, formula, word, fragment):
    code, out, err = run(capsys, "check", formula, word)
    assert code == EXIT_INPUT and out == ""
    assert err.count("\n") == 1 and fragment in err


def test_missing_arguments_exit_2(capsys):
    with pytest.raises(SystemExit) as info:
        main(["check", "F a"])
    assert info.value.code == EXIT_INPUT
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "ltlcomm: error:" in err


def test_console_script_runs():
    # the installed entry point, in a subprocess, as a user runs it
    script = Path(sys.executable).with_name("ltlcomm")
    command = [str(script)] if script.exists() else [sys.executable, "-m", "ltlcomm.cli"]
    ok = subprocess.run(
        [*command, "check", "a U b", "a; a; cycle{b}"], capture_output=True, text=True, timeout=120
    )
    assert (ok.returncode, ok.stdout, ok.stderr) == (0, "satisfied\n", "")
    bad = subprocess.run(
        [*command, "parse", "G (X p1)"], capture_output=True, text=True, timeout=120
    )
    assert bad.returncode == 2 and bad.stdout == ""
    assert bad.stderr.startswith("ltlcomm: error: X (next) is not allowed")
    assert bad.stderr.count("\n") == 1 and "Traceback" not in bad.stderr
