"""The never-claim reader: hand-checked claims, real spin output, malformed text."""

from __future__ import annotations

import shutil
import subprocess

import numpy as np
import pytest

from ltlcomm.errors import AutomatonFormatError
from ltlcomm.logic import holds, parse, random_word, spin_names, to_spin
from ltlcomm.omega import read_never

NEVER_F = """never { /* F p */
T0_init:
  if
  :: (p) -> goto accept_all
  :: (1) -> goto T0_init
  fi;
accept_all:
  skip
}"""


def test_never_hand_checked():
    aut = read_never(NEVER_F)
    assert aut.names == ("T0_init", "accept_all")
    assert aut.accepting == {1}
    assert aut.accepts([set(), set()], [{"p"}]) and not aut.accepts([], [set()])


def test_never_spin_assert_form():
    text = """never {    /* p U q */
T0_init:
	do
	:: atomic { ((q)) -> assert(!((q))) }
	:: ((p)) -> goto T0_init
	od;
accept_all:
	skip
}"""
    aut = read_never(text)
    assert aut.accepts([{"p"}], [{"q"}]) and not aut.accepts([], [{"p"}])


@pytest.mark.parametrize(
    ("text", "line", "match"),
    [
        ("never {\nT0: do\n:: (p) -> goto T9\nod;\n}", 3, "goto T9"),
        ("never {\nT0: do\n:: (p) goto T0\nod;\n}", 3, "'->'"),
        ("never {\nT0: do\n:: (p) -> goto T0\n", 3, "'od' or another '::'"),
        ("nevr {}", 1, "'never'"),
        ("never {\nT0: skip;\nT1: skip\n}", 3, "last statement"),
    ],
)
def test_never_malformed(text, line, match):
    with pytest.raises(AutomatonFormatError, match=match) as info:
        read_never(text)
    assert info.value.line == line


FORMULAS = ["p0 U p1", "G F p0 & F G p1", "G(p0 -> F p1)", "(p0 W p1) R p2", "F(p0 M p1)"]


@pytest.mark.skipif(shutil.which("spin") is None, reason="spin not on PATH")
@pytest.mark.parametrize("text", FORMULAS)
def test_never_reads_real_spin_output(text):
    f = parse(text)
    out = subprocess.run(
        ["spin", "-f", to_spin(f, spin_names(f))],
        capture_output=True,
        text=True,
        check=True,
        timeout=30,
    ).stdout
    aut = read_never(out, atoms=tuple(sorted(f.atoms)))
    rng = np.random.default_rng(0)
    for _ in range(40):
        u, v = random_word(rng, sorted(f.atoms), 2, 2)
        assert aut.accepts(u, v) == holds(f, u, v)
