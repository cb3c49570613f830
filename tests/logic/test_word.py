"""parse_word and format_word."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from ltlcomm.errors import LtlSyntaxError, WordSyntaxError
from ltlcomm.logic import format_word, holds, parse_word, random_word

E = frozenset()


def fs(*names):
    return frozenset(names)


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        ("a & !b; b; cycle{a; !a}", ((fs("a"), fs("b")), (fs("a"), E))),
        ("cycle{a}", ((), (fs("a"),))),
        ("cycle{true}", ((), (E,))),
        ("1; cycle{1}", ((E,), (E,))),
        ("a && b; cycle{!a & !b;}", ((fs("a", "b"),), (E,))),
        ('"my region" & R1; cycle{ "a;b" }', ((fs("my region", "R1"),), (fs("a;b"),))),
        ("  p1 ;\n p2 ;\n cycle { p3 ; p1 } ", ((fs("p1"), fs("p2")), (fs("p3"), fs("p1")))),
        ("a /* first */; cycle{b}", ((fs("a"),), (fs("b"),))),
        ("cyclist; cycle{trueish}", ((fs("cyclist"),), (fs("trueish"),))),
        ("cycle.x; true_1; cycle{1}", ((fs("cycle.x"), fs("true_1")), (E,))),
    ],
)
def test_parse_word_by_hand(text, expected):
    assert parse_word(text) == expected


BAD = [
    ("a; b", "has no cycle"),
    ("", "has no cycle"),
    ("cycle{}", "unexpected '}'"),
    ("a; cycle{b", "unexpected end of the word"),
    ("a b; cycle{c}", "unexpected 'b'"),
    ("a | b; cycle{c}", "unexpected character '|'"),
    ("a & !a; cycle{b}", "both a and !a"),
    ("cycle{!b & b}", "both b and !b"),
    ("a; cycle{b}; c", "unexpected ';'"),
    ("cycle{a} cycle{b}", "unexpected 'cycle'"),
    ("a;; cycle{b}", "unexpected ';'"),
    ("!; cycle{a}", "unexpected ';'"),
    ("a & ; cycle{b}", "unexpected ';'"),
]


@pytest.mark.parametrize(("text", "fragment"), BAD)
def test_bad_words_raise_located_errors(text, fragment):
    with pytest.raises(WordSyntaxError) as info:
        parse_word(text)
    err = info.value
    assert fragment in str(err)
    assert isinstance(err, LtlSyntaxError) and isinstance(err, ValueError)
    assert f"line {err.line}, column {err.column}" in str(err) and "^" in str(err)


def test_atoms_restrict_the_names():
    assert parse_word("a; cycle{!b}", atoms=["a", "b"]) == ((fs("a"),), (E,))
    with pytest.raises(WordSyntaxError, match="unknown atom 'c'") as info:
        parse_word("a; cycle{c}", atoms={"a", "b"})
    assert info.value.column == 10
    assert "only the atoms a, b" in str(info.value)


def test_words_feed_holds():
    prefix, cycle = parse_word("a & !b; b; cycle{a; !a}")
    assert holds("a U b & G F a & F G (a | !a)", prefix, cycle)
    assert not holds("F G a", prefix, cycle)


@given(st.integers(0, 2**32 - 1), st.integers(0, 4), st.integers(1, 4))
def test_format_word_round_trips(seed, p, c):
    rng = np.random.default_rng(seed)
    prefix, cycle = random_word(rng, ["a", "b", "R 1", "cycle", "true", "GFa"], p, c)
    text = format_word(prefix, cycle)
    assert parse_word(text) == (prefix, cycle)


def test_format_word_needs_a_cycle():
    with pytest.raises(ValueError, match="at least one letter"):
        format_word([{"a"}], [])


@given(
    st.lists(
        st.sampled_from(
            [
                "a",
                "b",
                "R1",
                "cycle",
                "{",
                "}",
                ";",
                "!",
                "&",
                "true",
                "1",
                "0",
                " ",
                "\n",
                '"q"',
                '"',
                "/*",
                "*/",
                "|",
                "cycle{",
                "~",
                "&&",
            ]
        ),
        max_size=16,
    )
)
def test_any_word_parses_or_raises_a_located_error(pieces):
    text = "".join(pieces)
    try:
        prefix, cycle = parse_word(text)
    except WordSyntaxError as err:
        assert err.line is not None and err.column is not None and "^" in str(err)
    else:
        assert cycle and parse_word(format_word(prefix, cycle)) == (prefix, cycle)
