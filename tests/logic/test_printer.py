"""Printers: Spot syntax by hand, Spin and LBT syntax checked by the real tools."""

from __future__ import annotations

import subprocess

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from ltlcomm.errors import NotSupportedError
from ltlcomm.logic import (
    Atom,
    Finally,
    Not,
    Until,
    lbt_names,
    parse,
    random_formula,
    to_lbt,
    to_spin,
    to_str,
)


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        ("G F p1 & (p2 U p3)", "G F p1 & p2 U p3"),
        ("(a & b) U c", "(a & b) U c"),
        ("a U (b U c)", "a U b U c"),
        ("(a U b) U c", "(a U b) U c"),
        ("(a -> b) -> c", "(a -> b) -> c"),
        ("a -> (b <-> c)", "a -> b <-> c"),
        ("(a & b) & c", "a & b & c"),
        ("a & (b & c)", "a & (b & c)"),
        ("(a | b) xor c", "(a | b) xor c"),
        ("a | (b xor c)", "a | b xor c"),
        ("!(a & b)", "!(a & b)"),
        ("!!a", "!!a"),
        ("F !a", "F !a"),
        ("!F a", "!F a"),
        ("F(a U b)", "F(a U b)"),
        ("GFa", "G F a"),
        ("1 U 0", "true U false"),
        ('"R 1" & R1 & "GFa" & "U" & "true" & "X"', '"R 1" & R1 & "GFa" & "U" & "true" & "X"'),
        ('"say \\"hi\\""', '"say \\"hi\\""'),
    ],
)
def test_spot_syntax_by_hand(text, expected):
    assert to_str(parse(text)) == expected
    assert str(parse(text)) == expected


def test_printing_is_linear_in_deep_formulas():
    f = parse("F " * 20_000 + "a")
    assert to_str(f) == "F " * 20_000 + "a"
    g = Atom("a")
    for i in range(20_000):
        g = Until(g, Atom(f"b{i % 7}")) if i % 2 else Until(Atom("c"), g)
    assert parse(to_str(g)) == g
    assert len(to_lbt(g, rename=lbt_names(g)).split()) == g.size  # one token per node
    spin = to_spin(g)
    assert spin.count("(") == spin.count(")") == 20_000 + 20_001  # a pair per U and per atom
    assert to_spin(Not(Finally(Atom("a")))) == "(!(<> (a)))"


def test_spin_and_lbt_by_hand():
    assert to_spin("a U b") == "((a) U (b))"
    assert to_spin("a R b") == "((a) V (b))"
    assert to_spin("a W b") == "((b) V ((a) || (b)))"
    assert to_spin("a M b") == "((b) U ((a) && (b)))"
    assert to_spin("a xor b") == "(!((a) <-> (b)))"
    assert to_spin("true -> !false") == "(true -> (!false))"
    assert to_lbt("p0 U p1") == "U p0 p1"
    assert to_lbt("p0 W p1") == "V p1 | p0 p1"
    assert to_lbt("p0 M p1") == "U p1 & p0 p1"
    assert to_lbt("!(p0 <-> p1) xor (p2 -> true)") == "^ ! e p0 p1 i p2 t"


def test_names_the_translators_cannot_read_are_rejected():
    with pytest.raises(NotSupportedError, match="rename=spin_names"):
        to_spin("F R1")
    with pytest.raises(NotSupportedError, match="rename=lbt_names"):
        to_lbt("F a")
    assert to_spin("F R1", rename={"R1": "r1"}) == "(<> (r1))"
    assert lbt_names("b U a") == {"a": "p0", "b": "p1"}
    assert to_lbt("b U a", rename=lbt_names("b U a")) == "U p1 p0"


# A few formulas, with all operators, checked by running the real translators.
TOOL_CASES = [
    "G F p1 & (p2 U p3)",
    "(F p1 & F p2) & ((G F p1 & G F p2) | (G F p1 & G F p3))",  # the paper's, smaller:
    # spin takes half a minute on the full formula of the paper
    "p1 W (p2 M !p3)",
    "(p1 -> p2) <-> !(p3 xor p1) R p2",
    "G (p0 -> F p1) & true U !false",
]


@pytest.mark.parametrize("text", TOOL_CASES)
def test_spin_accepts_to_spin(spin_path, text):
    f = parse(text)
    out = subprocess.run(
        [spin_path, "-f", to_spin(f)], capture_output=True, text=True, timeout=60, check=False
    )
    assert out.returncode == 0, out.stdout + out.stderr
    assert "never" in out.stdout and "syntax error" not in out.stdout + out.stderr


@pytest.mark.parametrize("text", TOOL_CASES)
def test_lbt_accepts_to_lbt(lbt_path, text):
    f = parse(text)
    out = subprocess.run(
        [lbt_path],
        input=to_lbt(f, rename=lbt_names(f)) + "\n",
        capture_output=True,
        text=True,
        timeout=60,
        check=False,
    )
    assert out.returncode == 0, out.stderr
    assert out.stderr == ""
    first = out.stdout.split()
    assert len(first) >= 2 and int(first[0]) >= 1  # "<states> <acceptance sets>" header


def test_spin_rejects_what_it_cannot_read(spin_path):
    # the check above can fail: spin has no W and no uppercase atoms
    for text in ["a W b", "[]<>R1"]:
        out = subprocess.run(
            [spin_path, "-f", text], capture_output=True, text=True, timeout=60, check=False
        )
        assert out.returncode != 0 or "never" not in out.stdout


def test_lbt_rejects_what_it_cannot_read(lbt_path):
    # the check above can fail: lbt complains about names it does not know
    out = subprocess.run(
        [lbt_path], input='U "a" "b"\n', capture_output=True, text=True, timeout=60, check=False
    )
    assert out.returncode != 0 or out.stderr != ""


formulas = st.builds(
    lambda seed, size: random_formula(np.random.default_rng(seed), size, ["p0", "p1", "p2"]),
    st.integers(0, 2**32 - 1),
    st.integers(1, 12),
)


@pytest.mark.spot
@settings(max_examples=80)
@given(formulas)
def test_spin_and_lbt_texts_mean_the_same_formula(spot_module, f):
    # Spot reads both Spin's infix syntax and LBT's prefix syntax
    spot = spot_module
    original = spot.formula(str(f))
    assert spot.are_equivalent(spot.formula(to_spin(f)), original)
    assert spot.are_equivalent(spot.parse_prefix_ltl(to_lbt(f)).f, original)
