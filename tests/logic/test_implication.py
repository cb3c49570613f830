"""Syntactic implication: hand cases, soundness on random lasso words and by Spot."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from ltlcomm.logic import Finally, Formula, Globally, holds, nnf, parse, random_formula, random_word
from ltlcomm.logic.implication import DEPTH, Implication, syntactic_implies
from ltlcomm.logic.normal import is_eventual, is_universal

ATOMS = ("a", "b", "c")

# (f, g) with f => g, each proved by one or two rules
PROVED = [
    ("a", "a"),
    ("false", "a"),
    ("a", "true"),
    ("a & b", "a"),
    ("a", "a | b"),
    ("a | b", "b | a"),
    ("a & b", "b & a"),
    ("a", "F a"),
    ("G a", "a"),
    ("G a", "F a"),
    ("G a", "G F a"),  # G a is universal and G a => F a
    ("F G a", "G F a"),  # F(G a) => G F a, an eventuality
    ("b", "a U b"),
    ("a U b", "F b"),
    ("a U b", "a | b"),
    ("a U b", "a W b"),
    ("a W b", "a | b"),
    ("b", "a W b"),
    ("G a", "a W b"),
    ("a & b", "a R b"),
    ("G b", "a R b"),
    ("a R b", "b"),
    ("a M b", "a R b"),
    ("a M b", "b"),
    ("a M b", "F a"),
    ("a & b", "a M b"),
    ("(a & c) U b", "a U (b | c)"),  # U is monotone in both operands
    ("a M (b & c)", "(a | c) M b"),
    ("G(a & b)", "G a"),
    ("F a", "F(a | b)"),
    ("c", "F c"),
    ("c W F c", "F c"),
]

# pairs the rules do not prove (the last is an implication: the check is incomplete)
NOT_PROVED = [
    ("a", "b"),
    ("F a", "a"),
    ("a", "G a"),
    ("a U b", "b"),
    ("a R b", "a"),
    ("a W b", "a U b"),
    ("a | b", "a"),
    ("F a & F b", "F(a & b)"),
    ("G F a", "F G a"),
    ("G a & F b", "a U b"),
]


@pytest.mark.parametrize(("f", "g"), PROVED)
def test_proved_by_hand(f, g):
    assert syntactic_implies(nnf(parse(f)), nnf(parse(g)))


@pytest.mark.parametrize(("f", "g"), NOT_PROVED)
def test_not_proved_by_hand(f, g):
    assert not syntactic_implies(nnf(parse(f)), nnf(parse(g)))


def test_the_classes_are_needed_for_some_rules():
    # without the eventuality / universality predicates these need a rule they lack
    bare = Implication()
    assert not bare(parse("F G a"), parse("G F a"))
    assert not bare(parse("G a"), parse("G F a"))
    assert bare(parse("a & b"), parse("a | c"))


def test_deep_formulas_give_up_instead_of_recursing():
    f = g = parse("a")
    for _ in range(DEPTH + 10):
        f, g = Globally(f), Finally(g)
    # G^n a => F^n a holds but needs 2n nested steps: beyond DEPTH the check gives up
    assert not syntactic_implies(f, g)
    deep = parse("a")
    for _ in range(3000):
        deep = Globally(deep)
    assert syntactic_implies(deep, Finally(deep))  # one step
    assert not syntactic_implies(deep, parse("a"))  # gives up, no RecursionError


def _pairs(rng: np.random.Generator) -> tuple[Formula, Formula]:
    """A random pair that is often an implication: ``g`` built around ``f``'s parts."""
    f = nnf(random_formula(rng, int(rng.integers(1, 10)), ATOMS))
    h = nnf(random_formula(rng, int(rng.integers(1, 6)), ATOMS))
    shape = int(rng.integers(0, 8))
    if shape == 0:
        g = nnf(parse(f"F({f}) | {h}"))
    elif shape == 1:
        g = nnf(parse(f"({h}) W ({f})"))
    elif shape == 2:
        f, g = nnf(parse(f"G({f}) & {h}")), nnf(parse(f"({h}) R ({f})"))
    elif shape == 3:
        f, g = nnf(parse(f"({h}) U ({f})")), nnf(parse(f"F({f}) | ({h})"))
    elif shape == 4:
        f, g = f, nnf(random_formula(rng, int(rng.integers(1, 10)), ATOMS))
    else:
        parts = list(f.children) or [f]
        g = parts[int(rng.integers(0, len(parts)))]
    return f, g


def test_proved_implications_hold_on_random_words():
    # the oracle: every word of random lassos that satisfies f satisfies g
    rng = np.random.default_rng(411)
    proved = 0
    for _ in range(1500):
        f, g = _pairs(rng)
        if not syntactic_implies(f, g):
            continue
        proved += 1
        for _ in range(12):
            prefix, cycle = random_word(
                rng, ATOMS, int(rng.integers(0, 4)), int(rng.integers(1, 5)), density=0.5
            )
            if holds(f, prefix, cycle):
                assert holds(g, prefix, cycle), (str(f), str(g), prefix, cycle)
    assert proved >= 300, proved


@pytest.mark.spot
@settings(max_examples=150, deadline=None)
@given(st.integers(0, 2**32 - 1))
def test_proved_implications_are_valid_by_spot(spot_module, seed):
    f, g = _pairs(np.random.default_rng(seed))
    if syntactic_implies(f, g):
        assert spot_module.contains(spot_module.formula(str(g)), spot_module.formula(str(f)))


def test_classes_used_are_the_normal_forms():
    # the public function recognises classes as is_eventual / is_universal do
    f, g = parse("a R F b"), parse("F(a R F b)")
    assert is_eventual(f) and not is_universal(f)
    assert syntactic_implies(g, f) and syntactic_implies(f, g)
