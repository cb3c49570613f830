from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings

from ltlcomm.errors import AutomatonFormatError, NotSupportedError
from ltlcomm.logic import holds, parse, random_word
from ltlcomm.omega import (
    BuchiAutomaton,
    GeneralizedBuchiAutomaton,
    read_hoa,
    read_hoa_all,
    to_hoa,
    write_hoa,
)

CORPUS = sorted((Path(__file__).resolve().parents[2] / "automata" / "corpus").glob("*.hoa"))

TBA = """HOA: v1
name: "G F a"
States: 1
Start: 0
AP: 1 "a"
Acceptance: 1 Inf(0)
--BODY--
State: 0
[0] 0 {0}
[!0] 0
--END--
"""


def test_hand_checked_transition_based_buchi():
    aut = read_hoa(TBA)
    assert isinstance(aut, BuchiAutomaton)
    assert aut.metadata["formula"] == "G F a"
    assert aut.accepts([], [{"a"}, set()]) and not aut.accepts([{"a"}], [set()])
    assert aut.num_states == 2  # one state per level


def test_aliases_state_labels_implicit_labels_and_streams():
    text = """HOA: v1 /* a comment /* nested */ */
States: 2
Start: 0
AP: 2 "a" "b"
Alias: @both 0 & 1
Alias: @any @both | !0
acc-name: generalized-Buchi 2
Acceptance: 2 Inf(0) & Inf(1)
--BODY--
State: 0 "start"
[@both] 0 {0 1}
[!@any] 1
State: [0] 1 {1}
0
--END--
HOA: v1
States: 1
Start: 0
AP: 2 "a" "b"
Acceptance: 1 Inf(0)
--BODY--
State: 0 {0}
0
0
1 /* not reached: a third implicit edge would be an error */
--ABORT--
HOA: v1
States: 1
Start: 0
AP: 2 "a" "b"
Acceptance: 0 t
--BODY--
State: 0
0
0
0
0
--END--
"""
    auts = read_hoa_all(text, generalized=True)
    assert len(auts) == 2
    g, t = auts
    assert isinstance(g, GeneralizedBuchiAutomaton) and g.num_sets == 2
    assert g.names == ("start", "1")
    assert [str(e.guard) for e in g.edges] == ["a & b", "a & !b", "a"]
    assert g.marks == (frozenset({0, 1}), frozenset(), frozenset({1}))
    assert g.accepts([], [{"a", "b"}]) and not g.accepts([{"a"}], [{"a"}])
    # implicit labels: edge k reads the letter with bits k (AP 0 least significant)
    assert [str(e.guard) for e in t.edges] == ["!a & !b", "a & !b", "!a & b", "a & b"]
    # read_hoa returns one automaton, like Spot's automaton(); several are an error
    with pytest.raises(AutomatonFormatError, match="holds 2 automata; use read_hoa_all") as info:
        read_hoa(text)
    # the second automaton read is the third in the text (the second was aborted)
    assert info.value.line == len(text.splitlines()) - 11


def test_round_trip_of_a_stream():
    a = read_hoa(TBA)
    g = read_hoa(TBA, generalized=True)
    again = read_hoa_all(write_hoa([a, g]), generalized=True)
    assert again[0] == a.to_generalized()
    assert again[1] == g


@pytest.mark.parametrize(
    ("text", "line", "match"),
    [
        (
            'HOA: v1\nStates: 1\nStart: 0\nAP: 1 "a"\nAcceptance: 1 Inf(0)\n--BODY--\nState: 0\n[0] 3\n--END--',  # noqa: E501
            8,
            "state 3 is out of range",
        ),
        ('HOA: v1\nStates: 1\nAP: 2 "a"\n', 3, "announces 2 propositions"),
        (
            'HOA: v1\nStates: 1\nStart: 0\nAP: 1 "a"\nAcceptance: 1 Inf(0)\n--BODY--\nState: 0\n[3] 0\n--END--',  # noqa: E501
            8,
            "atomic proposition 3 is not declared",
        ),
        (
            'HOA: v1\nStates: 1\nStart: 0\nAP: 1 "a"\nAcceptance: 1 Inf(0)\n--BODY--\nState: 0\n[0 0\n--END--',  # noqa: E501
            8,
            "expected ']'",
        ),
        (
            'HOA: v1\nStates: 1\nStart: 0\nAP: 1 "a"\nAcceptance: 1 Inf(0)\n--BODY--\nState: 0\n[@x] 0\n--END--',  # noqa: E501
            8,
            "alias @x is not defined",
        ),
        ("HOA: v1\nStates: 1\n--BODY--\nState: 0\n", 4, "missing --END--"),
        ("HOA: v1\nStates: 1 $\n", 2, "unexpected character"),
        ("States: 1\n", 1, "expected 'HOA:'"),
    ],
)
def test_malformed_text_names_the_line(text, line, match):
    with pytest.raises(AutomatonFormatError, match=match) as info:
        read_hoa(text)
    assert info.value.line == line
    assert f"line {line}" in str(info.value)


@pytest.mark.parametrize(
    ("acceptance", "match"),
    [
        ("1 Fin(0)", "Fin\\(0\\)"),
        ("2 Fin(0) & Inf(1)", "Fin\\(0\\) & Inf\\(1\\)"),
        ("1 Inf(!0)", "Inf\\(!0\\)"),
    ],
)
def test_non_buchi_acceptance_is_not_supported(acceptance, match):
    text = f"HOA: v1\nStates: 1\nStart: 0\nAP: 0\nacc-name: co-Buchi\nAcceptance: {acceptance}\n--BODY--\nState: 0\n[t] 0\n--END--"  # noqa: E501
    with pytest.raises(NotSupportedError, match=match):
        read_hoa(text)


def test_alternation_is_not_supported():
    with pytest.raises(NotSupportedError, match="alternating"):
        read_hoa("HOA: v1\nStart: 0&1\n")


@pytest.mark.parametrize("path", CORPUS, ids=[p.stem for p in CORPUS])
def test_reference_corpus(path):
    aut = read_hoa(path.read_text())
    f = parse(aut.metadata["formula"])
    assert read_hoa(to_hoa(aut)) == aut
    rng = np.random.default_rng(len(path.stem))
    atoms = sorted(f.atoms)
    for _ in range(40):
        u, v = random_word(rng, atoms, int(rng.integers(0, 4)), int(rng.integers(1, 4)))
        assert aut.accepts(u, v) == holds(f, u, v)


def test_paper_formula_is_in_the_corpus():
    assert CORPUS[0].name == "00-paper.hoa"


@settings(max_examples=60)
@given(data=__import__("hypothesis").strategies.data())
def test_round_trip_property(data, automaton_strategy):
    aut = data.draw(automaton_strategy(max_states=4, atoms=("a", "b", "c")))
    assert read_hoa(to_hoa(aut)) == aut
    gba = data.draw(automaton_strategy(max_states=3, generalized=True))
    assert read_hoa(to_hoa(gba), generalized=True) == gba


@pytest.mark.skipif(not __import__("ltlcomm").omega.spot_available(), reason="no Spot")
def test_reads_spot_generalized_and_implicit_output(corpus):
    # Spot's default output: transition-based generalized Büchi; with option "i",
    # implicit labels where Spot can use them; "s" state labels; "m" mixed acceptance.
    import spot

    rng = np.random.default_rng(11)
    for f, atoms in corpus[:120]:
        small = spot.translate(str(f), "small", "high")
        complete = spot.translate(str(f), "deterministic", "complete")
        for tgba, opt in [(small, ""), (small, "s"), (small, "k"), (complete, "i")]:
            aut = read_hoa(tgba.to_str("hoa", opt))
            for _ in range(10):
                u, v = random_word(rng, atoms, int(rng.integers(0, 3)), int(rng.integers(1, 3)))
                assert aut.accepts(u, v) == holds(f, u, v), (str(f), opt)
