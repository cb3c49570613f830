"""holds: hand-checked classics, and a property test against a definitional evaluator."""

from __future__ import annotations

import functools

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from ltlcomm.logic import (
    And,
    Atom,
    Constant,
    Equiv,
    Finally,
    Formula,
    Globally,
    Implies,
    Not,
    Or,
    Release,
    StrongRelease,
    Until,
    WeakUntil,
    Xor,
    holds,
    parse,
    random_formula,
    random_word,
)
from ltlcomm.logic.semantics import labelling

ATOMS = ("a", "b", "c")


def definitional(f: Formula, prefix, cycle) -> bool:
    """The textbook semantics, by bounded unrolling: a suffix of a lasso starting at an
    unrolled position equals the one starting at the position it folds to, so every
    existential over the future only needs positions i .. i + n, where n is the number of
    distinct positions. Recursive and memoised; independent of holds' fixpoint sweeps."""
    word = [frozenset(x) for x in (*prefix, *cycle)]
    p, n = len(prefix), len(word)

    def fold(i: int) -> int:
        return i if i < n else p + (i - p) % (n - p)

    @functools.cache
    def sat(g: Formula, i: int) -> bool:
        i = fold(i)
        future = range(i, i + n + 1)
        if isinstance(g, Constant):
            return g.value
        if isinstance(g, Atom):
            return g.name in word[i]
        if isinstance(g, Not):
            return not sat(g.operand, i)
        if isinstance(g, And):
            return sat(g.left, i) and sat(g.right, i)
        if isinstance(g, Or):
            return sat(g.left, i) or sat(g.right, i)
        if isinstance(g, Implies):
            return (not sat(g.left, i)) or sat(g.right, i)
        if isinstance(g, Equiv):
            return sat(g.left, i) == sat(g.right, i)
        if isinstance(g, Xor):
            return sat(g.left, i) != sat(g.right, i)
        if isinstance(g, Finally):
            return any(sat(g.operand, j) for j in future)
        if isinstance(g, Globally):
            return all(sat(g.operand, j) for j in future)
        if isinstance(g, Until):  # exists j: right at j, left on [i, j)
            return any(sat(g.right, j) and all(sat(g.left, k) for k in range(i, j)) for j in future)
        if isinstance(g, Release):  # for all j: right at j, or left somewhere in [i, j)
            return all(sat(g.right, j) or any(sat(g.left, k) for k in range(i, j)) for j in future)
        if isinstance(g, WeakUntil):  # a U b, or G a
            return sat(Until(g.left, g.right), i) or sat(Globally(g.left), i)
        if isinstance(g, StrongRelease):  # a R b, and F a
            return sat(Release(g.left, g.right), i) and sat(Finally(g.left), i)
        raise AssertionError(type(g))

    return sat(f, 0)


def word(*letters: str) -> list[frozenset[str]]:
    return [frozenset(x.split()) for x in letters]


# (formula, prefix, cycle, expected): checked by hand
CLASSICS = [
    ("G F a", [], word("a", ""), True),
    ("G F a", word("a", "a"), word(""), False),
    ("F G a", word("", ""), word("a"), True),
    ("F G a", [], word("a", ""), False),
    ("G a", word("a"), word("a"), True),
    ("G a", word("a", ""), word("a"), False),
    ("F a", word("", ""), word("", "a"), True),
    ("F a", word("a"), word(""), True),
    ("F a", word(""), word("b"), False),
    ("a U b", word("a", "a"), word("b"), True),
    ("a U b", word("a", ""), word("b"), False),  # a fails before b comes
    ("a U b", [], word("a"), False),  # b never comes
    ("a U b", word("b"), word(""), True),  # b now
    ("a R b", [], word("b"), True),  # b forever
    ("a R b", word("b", "a b"), word(""), True),  # released at 1
    ("a R b", word("b", "a"), word(""), False),  # b fails before a releases it
    ("a W b", [], word("a"), True),  # a forever
    ("a W b", word("a", "b"), word(""), True),
    ("a W b", word("a", ""), word("a"), False),
    ("a M b", [], word("b"), False),  # a never comes
    ("a M b", word("b", "a b"), word(""), True),
    ("a M b", word("b"), word("a"), False),  # b must hold when a comes
    ("G (a -> F b)", [], word("a", "", "b"), True),
    ("G (a -> F b)", word("b"), word("a", ""), False),
    ("a U b U c", word("a", "b"), word("c"), True),
    ("(a U b) U c", word("a", "b"), word("c"), True),
    ("F (a & F b)", [], word("a", "b"), True),
    ("a xor b", word("a b"), word(""), False),
    ("a <-> b", word(""), word("a"), True),
    ("G F a & G F b", [], word("a", "b"), True),
    ("G F a & G F b", [], word("a", "a"), False),
    ("true", [], word(""), True),
    ("false", [], word(""), False),
]


@pytest.mark.parametrize(("text", "prefix", "cycle", "expected"), CLASSICS)
def test_classic_cases(text, prefix, cycle, expected):
    assert holds(text, prefix, cycle) is expected
    assert definitional(parse(text), prefix, cycle) is expected


@pytest.mark.parametrize(
    ("left", "right"),
    [
        ("!F a", "G !a"),
        ("!G a", "F !a"),
        ("!(a U b)", "!a R !b"),
        ("!(a R b)", "!a U !b"),
        ("!(a W b)", "!a M !b"),
        ("!(a M b)", "!a W !b"),
        ("a W b", "(a U b) | G a"),
        ("a M b", "b U (a & b)"),
        ("a R b", "b W (a & b)"),
        ("F a", "true U a"),
        ("G a", "false R a"),
    ],
)
def test_dualities_on_all_small_lassos(left, right):
    # every lasso over {a, b} with prefix <= 1 and cycle <= 2 letters
    letters = [frozenset(), frozenset("a"), frozenset("b"), frozenset("ab")]
    lassos = [([], [c]) for c in letters]
    lassos += [([], [c, d]) for c in letters for d in letters]
    lassos += [([p], [c, d]) for p in letters for c in letters for d in letters]
    for prefix, cycle in lassos:
        assert holds(left, prefix, cycle) == holds(right, prefix, cycle), (prefix, cycle)


@st.composite
def formula_and_word(draw, max_size=14):
    seed = draw(st.integers(0, 2**32 - 1))
    rng = np.random.default_rng(seed)
    size = draw(st.integers(1, max_size))
    f = random_formula(rng, size, ATOMS[: draw(st.integers(1, 3))])
    prefix, cycle = random_word(
        rng, ATOMS, draw(st.integers(0, 4)), draw(st.integers(1, 4)), density=0.5
    )
    return f, prefix, cycle


@settings(max_examples=400)
@given(formula_and_word())
def test_holds_matches_the_definitional_semantics(case):
    f, prefix, cycle = case
    assert holds(f, prefix, cycle) == definitional(f, prefix, cycle)


@given(formula_and_word(max_size=10))
def test_every_position_is_labelled_like_the_suffix_from_it(case):
    # the label at position i must equal holds on the word shifted to start at i
    f, prefix, cycle = case
    full = [*prefix, *cycle]
    table = labelling(f, [frozenset(x) for x in full], len(prefix))
    for i, value in enumerate(table[f]):
        if i < len(prefix):
            shifted_prefix, shifted_cycle = full[i : len(prefix)], cycle
        else:
            k = i - len(prefix)
            shifted_prefix, shifted_cycle = [], [*cycle[k:], *cycle[:k]]
        assert value == holds(f, shifted_prefix, shifted_cycle)


@given(formula_and_word(max_size=10), st.integers(1, 3))
def test_unrolling_the_word_does_not_change_the_answer(case, times):
    f, prefix, cycle = case
    expected = holds(f, prefix, cycle)
    assert holds(f, [*prefix, *cycle], cycle) == expected
    assert holds(f, prefix, list(cycle) * times) == expected


def test_letters_may_be_any_iterable_and_unknown_atoms_are_ignored():
    assert holds("a & !b", [["a", "zzz"]], [()]) is True
    assert holds("a", iter([("a",)]), ({"b"},)) is True


def test_empty_cycle_is_rejected():
    with pytest.raises(ValueError, match="at least one letter"):
        holds("a", [{"a"}], [])


def test_a_string_letter_is_rejected_with_the_fix():
    with pytest.raises(TypeError, match=r"\{'p1'\}"):
        holds("F p1", ["p1"], [set()])
    with pytest.raises(TypeError, match="sequence of letters"):
        holds("F p1", [], "p1")


def test_bad_formula_text_raises_syntax_error():
    from ltlcomm.errors import LtlSyntaxError

    with pytest.raises(LtlSyntaxError):
        holds("a &", [], [{"a"}])


def test_deep_formula_and_long_word():
    f = parse("(" * 5000 + "a" + " U b)" * 5000)
    assert f.depth > 5000
    n = 300
    assert holds(f, [{"a"}] * n, [{"b"}])
    assert not holds(f, [{"a"}] * n, [{"a"}])
    g = parse("!" * 9999 + "a")  # odd number of negations
    assert holds(g, [], [set()])


@pytest.mark.spot
@settings(max_examples=150)
@given(formula_and_word(max_size=12))
def test_holds_agrees_with_spot_automata(spot_module, case):
    # a third, independent judge: Spot translates the formula to an automaton and
    # intersects it with the lasso word (every letter written as a full valuation)
    spot = spot_module
    f, prefix, cycle = case

    def letter(x):
        return " & ".join(n if n in x else f"!{n}" for n in ATOMS)

    text = (
        "".join(letter(x) + "; " for x in prefix) + "cycle{" + "; ".join(map(letter, cycle)) + "}"
    )
    word = spot.parse_word(text).as_automaton()
    assert spot.translate(str(f)).intersects(word) == holds(f, prefix, cycle)


def test_cost_is_linear_in_the_word_length():
    # 40,000 positions: the fixpoint sweeps take well under a second; a quadratic
    # evaluation (like the definitional one) would need about 10^9 steps
    import time

    f = parse("G (a -> F b) & (a U (b R (a W !b))) & F G !c & G F a")
    n = 20_000
    prefix = [{"a"} if i % 3 else {"b"} for i in range(n)]
    cycle = [{"a"}, {"b"}] * (n // 2)
    start = time.perf_counter()
    result = holds(f, prefix, cycle)
    assert time.perf_counter() - start < 20.0
    assert result == holds(f, prefix, cycle[:2])  # the same word with a shorter cycle
