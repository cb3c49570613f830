"""The LBT reader: hand-checked automata, real lbt output, malformed text."""

from __future__ import annotations

import shutil
import subprocess

import numpy as np
import pytest

from ltlcomm.errors import AutomatonFormatError
from ltlcomm.logic import holds, parse, random_word, to_lbt
from ltlcomm.omega import read_lbt

LBT_TGBA = """1 2t
0 1
0 -1 & ! "a" ! "b"
0 0 -1 & "a" ! "b"
0 1 -1 & ! "a" "b"
0 0 1 -1 & "a" "b"
-1
"""


def test_lbt_hand_checked_transition_based():
    aut = read_lbt(LBT_TGBA, generalized=True)
    assert aut.num_sets == 2 and aut.num_states == 1
    assert aut.accepts([], [{"a"}, {"b"}]) and not aut.accepts([], [{"a"}])
    ba = read_lbt(LBT_TGBA)
    assert ba.accepts([], [{"a", "b"}]) and not ba.accepts([{"b"}], [{"a"}])


@pytest.mark.parametrize(
    ("text", "line", "match"),
    [
        ("2 1\n0 1 -1\n5 p0\n-1\n1 0 -1\n-1\n", 6, "undefined states"),
        ("1 1\n0 1 -1\n0 & p0\n", 3, "end of input"),
        ("1 x\n", 1, "number of acceptance sets"),
        ("1 1\n0 1 3 -1\n-1\n", 2, "acceptance set 3"),
        ("1 1\n0 1 -1\n0 q\n-1\n", 3, "unexpected 'q'"),
    ],
)
def test_lbt_malformed(text, line, match):
    with pytest.raises(AutomatonFormatError, match=match) as info:
        read_lbt(text)
    assert info.value.line == line


FORMULAS = ["p0 U p1", "G F p0 & F G p1", "G(p0 -> F p1)", "(p0 W p1) R p2", "F(p0 M p1)"]


@pytest.mark.skipif(shutil.which("lbt") is None, reason="lbt not on PATH")
@pytest.mark.parametrize("text", FORMULAS)
def test_lbt_reads_real_lbt_output(text):
    f = parse(text)
    out = subprocess.run(
        ["lbt"], input=to_lbt(f) + "\n", capture_output=True, text=True, check=True, timeout=30
    ).stdout
    aut = read_lbt(out, atoms=tuple(sorted(f.atoms)))
    rng = np.random.default_rng(0)
    for _ in range(40):
        u, v = random_word(rng, sorted(f.atoms), 2, 2)
        assert aut.accepts(u, v) == holds(f, u, v)
