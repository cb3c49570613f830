"""WDBA minimization (omega/wdba.py) and the syntactic obligation class.

Oracles: ``holds`` on random lasso words; Spot: its minimal WDBA has the same number of
states (the minimal weak deterministic automaton is unique), its automata are
equivalent, and its Manna-Pnueli class of every syntactic obligation is an obligation
class.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from ltlcomm.logic import Not, holds, random_formula, random_word
from ltlcomm.logic.normal import is_syntactic_obligation
from ltlcomm.omega import translate
from ltlcomm.omega.backends import spot_available
from ltlcomm.omega.complement import is_deterministic
from ltlcomm.omega.guard import exclusive_letters
from ltlcomm.omega.scc import strongly_connected_components
from ltlcomm.omega.wdba import minimize_wdba, powerset_wdba

needs_spot = pytest.mark.skipif(not spot_available(), reason="Spot's Python bindings absent")

ATOMS = ("a", "b", "c")


def is_weak(aut) -> bool:
    return all(
        len({q in aut.accepting for q in scc.states}) == 1
        for scc in strongly_connected_components(aut)
    )


def deterministic_on_exclusive_letters(aut) -> bool:
    letters = exclusive_letters(aut.atoms)
    return len(aut.initial) <= 1 and all(
        len(aut.successors_mask(q, m)) <= 1 for q in aut.states for m in letters
    )


def words(rng, count=30, atoms=ATOMS):
    for _ in range(count):
        yield random_word(rng, atoms, int(rng.integers(0, 4)), int(rng.integers(1, 4)))


def test_obligation_by_hand():
    # F a -> (b U a) == G !a | (b U a): states "b until a", "a seen", "never a" (!a, !b)
    aut = translate("F a -> (b U a)", "tableau")
    w = minimize_wdba(aut, obligation=True)
    assert w is not None and is_deterministic(w) and is_weak(w)
    assert w.num_states == 3
    assert w.accepts([{"b"}], [{"a"}]) and w.accepts([set()], [set()])
    assert not w.accepts([{"b"}, set()], [{"a"}])


def test_not_an_obligation_is_refused():
    # F G a: the powerset automaton accepts (a !a)^ω; the complement's product shows it
    aut = translate("F G a", "tableau")
    w = powerset_wdba(aut)
    assert w is not None and w.accepts([], [{"a"}, set()])
    assert minimize_wdba(aut, complement=translate("!F G a", "tableau")) is None
    assert minimize_wdba(aut) is None  # nothing shows the languages equal


def test_too_many_subsets_gives_up():
    aut = translate("F(a & F(b & F c))", "tableau")
    assert powerset_wdba(aut, max_subsets=1) is None


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        ("G a", True),
        ("F a", True),
        ("a U b | G c", True),
        ("G(a -> F b)", False),
        ("F G a", False),
        ("G a & F b", True),
        ("a W (b U c)", False),  # an obligation, but outside this grammar
        ("!(a U G b)", False),
        ("!(a R b)", True),
    ],
)
def test_syntactic_obligation_by_hand(text, expected):
    assert is_syntactic_obligation(text) is expected


@settings(max_examples=120, deadline=None)
@given(st.integers(0, 2**32 - 1), st.integers(2, 14), st.booleans())
def test_powerset_wdba_on_random_formulas(seed, size, exclusive):
    # always deterministic, weak and a superset of L(A); equal to L(f) on obligations
    rng = np.random.default_rng(seed)
    f = random_formula(rng, size, ATOMS)
    aut = translate(f, "tableau", exclusive=exclusive)
    w = powerset_wdba(aut, exclusive=exclusive)
    assert w is not None
    if exclusive:  # guards overlap outside the exclusive letters
        assert deterministic_on_exclusive_letters(w) and is_weak(w)
    else:
        assert is_deterministic(w) and is_weak(w)
    obligation = is_syntactic_obligation(f)
    for u, v in words(rng):
        if exclusive:
            u, v = exclusive_word(u, v)
        if aut.accepts(u, v):
            assert w.accepts(u, v), (str(f), u, v)
        if obligation:
            assert w.accepts(u, v) == holds(f, u, v), (str(f), u, v)


def exclusive_word(u, v):
    return tuple(frozenset(sorted(x)[:1]) for x in u), tuple(frozenset(sorted(x)[:1]) for x in v)


@settings(max_examples=60, deadline=None)
@given(st.integers(0, 2**32 - 1), st.integers(2, 12), st.booleans())
def test_minimize_wdba_with_the_complement(seed, size, exclusive):
    # the complement check: a result is always right, and every obligation gets one
    rng = np.random.default_rng(seed)
    f = random_formula(rng, size, ATOMS)
    aut = translate(f, "tableau", exclusive=exclusive)
    negation = translate(Not(f), "tableau", exclusive=exclusive)
    w = minimize_wdba(aut, complement=negation, exclusive=exclusive)
    if is_syntactic_obligation(f):
        assert w is not None
    if w is not None:
        for u, v in words(rng):
            if exclusive:
                u, v = exclusive_word(u, v)
            assert w.accepts(u, v) == holds(f, u, v), (str(f), exclusive, u, v)


@needs_spot
def test_against_spots_minimal_wdba():
    import spot

    rng = np.random.default_rng(5)
    checked = 0
    while checked < 60:
        f = random_formula(rng, int(rng.integers(3, 14)), ATOMS)
        if not is_syntactic_obligation(f):
            continue
        text = str(f)
        assert spot.mp_class(spot.formula(text)) in "BSGO", text
        w = powerset_wdba(translate(f, "tableau"))
        assert w is not None
        theirs = spot.minimize_wdba(spot.translate(text, "Buchi", "state-based"))
        assert spot.are_equivalent(spot.automaton(w.to_hoa()), theirs), text
        if w.num_states:  # Spot keeps one state for the empty language
            assert w.num_states == theirs.num_states(), text
        checked += 1


@needs_spot
@pytest.mark.parametrize(
    "text",
    [
        "!(G p0 | G p2 | (G(p0 | F G p1) & G(p2 | F G !p1)))",  # 8 -> 4 states, as Spot
        "F p0 -> ((p1 -> (!p0 U (!p0 & p2))) U p0)",  # 5 -> 3
        "F F F((G F true M (e & G d) -> F G(a & b) W e W b) | c)",  # 3 -> 1
    ],
)
def test_pipeline_reaches_spots_size(text):
    import spot

    ours = translate(text, "tableau")
    theirs = spot.translate(text, "Buchi", "state-based", "small", "high")
    assert ours.num_states <= theirs.num_states()
    assert spot.are_equivalent(spot.automaton(ours.to_hoa()), theirs)
    assert translate(text, "tableau", exclusive=True).num_states <= ours.num_states


def test_pipeline_never_larger_than_without_it():
    # the WDBA replaces the reduced automaton only when smaller (states, then edges)
    import importlib

    from ltlcomm.omega.tableau import Budget

    translate_module = importlib.import_module("ltlcomm.omega.translate")
    rng = np.random.default_rng(17)
    replaced = 0
    for _ in range(80):
        f = random_formula(rng, int(rng.integers(3, 16)), ATOMS)
        for exclusive in (False, True):
            without = translate_module._translate(
                f, exclusive=exclusive, budget=Budget(None), wdba=False
            )
            with_it = translate(f, "tableau", exclusive=exclusive)
            size = (with_it.num_states, len(with_it.edges))
            assert size <= (max(1, without.num_states), len(without.edges)), str(f)
            replaced += size < (without.num_states, len(without.edges))
    assert replaced >= 5


@pytest.mark.parametrize("exclusive", [False, True])
def test_the_alphabet_pairs_each_letter_with_its_class(exclusive):
    # _alphabet's letters (from the simulations' letter classes up to 8 atoms, from the
    # classes' guards above) and its guards, built later: the guards partition the
    # letters (exclusive letters with ``exclusive``), the i-th holds the i-th letter,
    # and every edge's guard treats all the letters of one class alike (brute force)
    from ltlcomm.omega import wdba
    from ltlcomm.omega.tableau import Budget

    rng = np.random.default_rng(3)
    for k in range(60):
        atoms = ("a", "b", "c", "d", "e", "f", "g", "h", "i")[: (2, 3, 5, 9)[k % 4]]
        aut = translate(random_formula(rng, int(rng.integers(2, 12)), atoms), "tableau")
        try:
            letters, class_guards = wdba._alphabet(aut, exclusive, Budget(None))
        except wdba.NotSupportedError:
            continue
        classes = class_guards()
        assert len(classes) == len(letters)
        everything = exclusive_letters(aut.atoms) if exclusive else range(1 << len(aut.atoms))
        for x in everything:
            holding = [i for i, g in enumerate(classes) if g.evaluate_mask(x)]
            assert len(holding) == 1, (k, x)
            rep = letters[holding[0]]
            assert all(e.guard.evaluate_mask(x) == e.guard.evaluate_mask(rep) for e in aut.edges)
        assert all(g.evaluate_mask(m) for g, m in zip(classes, letters, strict=True)), k
