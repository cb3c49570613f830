"""Formula checks: hand cases, random formulas against Spot, every witness against holds."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from ltlcomm.checking import (
    Word,
    difference_word,
    equivalent,
    example_word,
    implies,
    is_satisfiable,
    is_valid,
)
from ltlcomm.errors import LtlSyntaxError, ModelCheckError
from ltlcomm.logic import holds, parse, random_formula, random_word

from .conftest import PAPER, needs_spot


def test_by_eye():
    assert is_satisfiable("a U b") and not is_satisfiable("G a & F !a")
    assert is_valid("G a -> F a") and is_valid("true") and not is_valid("a")
    assert implies("G a", "G F a") and not implies("G F a", "G a")
    assert equivalent("a W b", "(a U b) | G a") and not equivalent("a W b", "a U b")
    assert equivalent("false", "a & !a") and equivalent("G F a", "G F F a")
    w = example_word("a & F b & G F !a")
    assert isinstance(w, Word) and holds("a & F b & G F !a", w.prefix, w.cycle)
    assert example_word("F a & G !a") is None
    d = difference_word("a W b", "a U b")
    assert d is not None and d.satisfies("G a & G !b") is True  # a forever, b never
    assert difference_word("a U b", "a W b") is None


def test_atoms_of_the_witness():
    # the witness mentions only the formula's atoms; every other atom is false
    w = example_word("G (a -> F b)")
    assert set().union(*w.prefix, *w.cycle) <= {"a", "b"}
    assert example_word("true") == Word((), (frozenset(),))


def test_the_paper_formula():
    w = example_word(PAPER)
    assert w is not None and w.satisfies(PAPER)
    assert implies(PAPER, "G F p1 & G F p2")
    assert equivalent(PAPER, "F p3 & F p4 & G F p1 & G F p2")
    assert not implies(PAPER, "G F p3")
    assert not difference_word(PAPER, "G F p3").satisfies("G F p3")


def test_errors():
    with pytest.raises(ModelCheckError, match="unknown backend"):
        is_satisfiable("a", backend="z3")
    for check in (implies, equivalent, difference_word):
        with pytest.raises(ModelCheckError, match="unknown backend"):
            check("a", "b", backend="z3")
    with pytest.raises(LtlSyntaxError):
        example_word("a U")


def _formulas(seed: int, count: int):
    rng = np.random.default_rng(seed)
    atoms = ["a", "b", "c"]
    return [random_formula(rng, 1 + k % 10, atoms[: 2 + k % 2]) for k in range(count)]


@needs_spot
@pytest.mark.parametrize("backend", ["tableau", "spot"])
def test_random_formulas_against_spot(backend):
    import spot

    fs = _formulas(11, 160)
    counts = {"sat": 0, "unsat": 0, "implies": 0, "differ": 0, "equivalent": 0}
    for f, g in zip(fs, fs[1:] + fs[:1], strict=True):
        sat = is_satisfiable(f, backend=backend)
        assert sat == (not spot.translate(str(f)).is_empty()), str(f)
        w = example_word(f, backend=backend)
        assert (w is not None) == sat
        if w is not None:
            assert holds(f, w.prefix, w.cycle), (str(f), str(w))
        counts["sat" if sat else "unsat"] += 1
        assert is_valid(f, backend=backend) == spot.translate(f"!({f})").is_empty()
        imp = implies(f, g, backend=backend)
        assert imp == spot.contains(str(g), str(f)), (str(f), str(g))
        d = difference_word(f, g, backend=backend)
        assert (d is None) == imp
        if d is not None:
            assert holds(f, d.prefix, d.cycle) and not holds(g, d.prefix, d.cycle)
            counts["differ"] += 1
        else:
            counts["implies"] += 1
        # a weakened copy is implied; equivalence against Spot on f and a rewriting of f
        assert implies(f, parse(f"({f}) | ({g})"), backend=backend)
        h = parse(f"!!({f}) & (({g}) | !({g}))")
        eq = equivalent(f, h, backend=backend)
        assert eq and spot.are_equivalent(str(f), str(h))
        eq = equivalent(f, g, backend=backend)
        assert eq == spot.are_equivalent(str(f), str(g))
        counts["equivalent"] += eq
    assert min(counts["sat"], counts["unsat"], counts["implies"], counts["differ"]) > 0


@given(st.integers(0, 100_000))
def test_witness_words_by_semantics(seed):
    # independent of Spot: a claimed implication survives random words, a witness is one
    rng = np.random.default_rng(seed)
    f = random_formula(rng, 1 + seed % 9, ["a", "b"])
    g = random_formula(rng, 1 + seed % 7, ["a", "b"])
    d = difference_word(f, g)
    if d is None:
        for _ in range(20):
            word = random_word(rng, ["a", "b"], int(rng.integers(3)), 1 + int(rng.integers(3)))
            assert not holds(f, *word) or holds(g, *word)
    else:
        assert holds(f, *d) and not holds(g, *d)
    w = example_word(f)
    if w is None:
        for _ in range(20):
            word = random_word(rng, ["a", "b"], int(rng.integers(3)), 1 + int(rng.integers(3)))
            assert not holds(f, *word)
    else:
        assert w.satisfies(f)
