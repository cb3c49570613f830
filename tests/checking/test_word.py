"""Word: a named lasso word that prints in the syntax ``ltlcomm check`` reads."""

from __future__ import annotations

import pytest

from ltlcomm.checking import Word
from ltlcomm.errors import ParameterError
from ltlcomm.logic import parse_word


def test_word_round_trip():
    w = Word.parse('a & !b; "R 1"; cycle{b; true}')
    assert w.prefix == (frozenset({"a"}), frozenset({"R 1"}))
    assert w.cycle == (frozenset({"b"}), frozenset())
    assert Word.parse(str(w)) == w and parse_word(str(w)) == tuple(w)
    prefix, cycle = w
    assert (prefix, cycle) == (w.prefix, w.cycle)
    assert w.satisfies("a & G F b") and not w.satisfies("G b")


def test_word_of():
    assert Word.of([["a"]], [set()]) == Word((frozenset({"a"}),), (frozenset(),))
    with pytest.raises(ParameterError, match="at least one letter"):
        Word.of([["a"]], [])
