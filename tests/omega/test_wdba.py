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


def test_lasso_runs_by_hand():
    # states: 0 --a--> 1, 1 --true--> 1 (accepting), 0 --!a--> 0; and a nondeterministic
    # variant where 0 also guesses on any letter into 2, a rejecting state looping on b
    from ltlcomm.omega import BuchiAutomaton, Edge, Guard
    from ltlcomm.omega.wdba import _LassoRuns

    atoms = ("a", "b")
    a, na, t, b = (Guard.parse(x, atoms) for x in ("a", "!a", "true", "b"))
    det = BuchiAutomaton(
        num_states=2,
        initial={0},
        accepting={1},
        atoms=atoms,
        edges=[Edge(0, a, 1), Edge(0, na, 0), Edge(1, t, 1)],
    )
    letters = [0, 1, 2, 3]  # {}, {a}, {b}, {a, b}
    runs = _LassoRuns(det, letters)
    assert runs.deterministic
    assert runs.accepts([], [1]) and runs.accepts([0, 2], [1]) and runs.accepts([], [0, 3])
    assert runs.accepts([1], [0])  # the a leads into 1 for good
    assert not runs.accepts([], [0]) and not runs.accepts([2], [2, 0])
    nondet = BuchiAutomaton(
        num_states=3,
        initial={0},
        accepting={1},
        atoms=atoms,
        edges=[Edge(0, a, 1), Edge(0, na, 0), Edge(1, t, 1), Edge(0, t, 2), Edge(2, b, 2)],
    )
    runs = _LassoRuns(nondet, letters)
    assert not runs.deterministic
    assert runs.accepts([], [0, 1])  # the a of the cycle leads into 1
    assert not runs.accepts([0], [2])  # 2 reads b forever but rejects
    assert not runs.accepts([], [2, 2, 0])  # never an a: stuck in 0 or 2, both rejecting
    assert runs.accepts([3], [2])  # the first a goes to 1


@settings(max_examples=60, deadline=None)
@given(st.integers(0, 10**6), st.integers(1, 7), st.floats(0.1, 0.7), st.integers(1, 3))
def test_lasso_runs_agree_with_accepts(seed, states, density, initial):
    # the tables' verdicts against emptiness.accepts (the product of the automaton with
    # the word's positions), on random automata (and their powerset WDBAs, deterministic)
    from ltlcomm.omega.generate import random_automaton
    from ltlcomm.omega.guard import mask_letter
    from ltlcomm.omega.letters import letter_classes
    from ltlcomm.omega.wdba import _LassoRuns

    rng = np.random.default_rng(seed)
    aut = random_automaton(states, 2, density=density, initial=min(initial, states), seed=rng)
    candidates = [aut]
    wdba = powerset_wdba(aut)
    if wdba is not None:
        candidates.append(wdba)
    for x in candidates:
        letters = letter_classes([e.guard for e in x.edges], x.atoms)
        runs = _LassoRuns(x, letters)
        for _ in range(25):
            u = rng.integers(0, len(letters), int(rng.integers(0, 4))).tolist()
            v = rng.integers(0, len(letters), int(rng.integers(1, 4))).tolist()
            expected = x.accepts(
                [mask_letter(letters[i], x.atoms) for i in u],
                [mask_letter(letters[i], x.atoms) for i in v],
            )
            assert runs.accepts(u, v) == expected, (seed, u, v)


def _refuted_slowly(w, aut, *, exclusive=False, samples=60, seed=0):
    # refuted_on_words's words, checked by emptiness.accepts
    from ltlcomm.omega.guard import mask_letter
    from ltlcomm.omega.letters import letter_classes

    guards = [e.guard for e in (*w.edges, *aut.edges)]
    masks = letter_classes(guards, aut.atoms, exclusive=exclusive)
    rng = np.random.default_rng(seed)
    starts = rng.integers(0, 4, samples).tolist()
    turns = rng.integers(1, 4, samples).tolist()
    picks = rng.integers(0, len(masks), (samples, 6)).tolist()
    for i, j, word in zip(starts, turns, picks, strict=True):
        u = [mask_letter(masks[k], aut.atoms) for k in word[:i]]
        v = [mask_letter(masks[k], aut.atoms) for k in word[i : i + j]]
        if w.accepts(u, v) and not aut.accepts(u, v):
            return True
    return False


@pytest.mark.parametrize("exclusive", [False, True])
def test_refuted_on_words_against_accepts_and_inclusion(exclusive):
    # the same verdict as the words checked by emptiness.accepts; a refutation is right
    # (the WDBA is not contained: inclusion.contains), and an automaton never refutes
    # itself; the WDBAs of non-obligations (F G, G F) get refuted
    from ltlcomm.omega.inclusion import contains
    from ltlcomm.omega.wdba import refuted_on_words

    rng = np.random.default_rng(23)
    refuted = kept = 0
    for k in range(60):
        text = ("F G a & ", "G F b | ", "")[k % 3] + str(
            random_formula(rng, int(rng.integers(2, 10)), ATOMS)
        )
        aut = translate(text, "tableau", exclusive=exclusive)
        w = powerset_wdba(aut, exclusive=exclusive)
        if w is None:
            continue
        for samples in (12, 60):
            got = refuted_on_words(w, aut, exclusive=exclusive, samples=samples, seed=k)
            assert got == _refuted_slowly(w, aut, exclusive=exclusive, samples=samples, seed=k)
            if got and not exclusive:
                assert not contains(aut, w), text
        assert not refuted_on_words(aut, aut, exclusive=exclusive, seed=k)
        refuted += got
        kept += not got
    assert refuted >= 5 and kept >= 5


@settings(max_examples=80, deadline=None)
@given(st.integers(0, 10**6), st.integers(1, 6))
def test_class_guards_united_at_once(seed, count):
    # powerset_wdba unites the classes' cubes of one target in one normalisation: the
    # same guard as uniting them one by one (normalisation keeps the cubes no other
    # cube absorbs, whatever the grouping)
    import functools

    from ltlcomm.omega import Guard
    from ltlcomm.omega.generate import _guard

    rng = np.random.default_rng(seed)
    guards = [_guard(rng, ATOMS) for _ in range(count)]
    at_once = Guard(tuple(c for g in guards for c in g.cubes), ATOMS)
    one_by_one = functools.reduce(lambda x, y: x | y, guards)
    assert at_once == one_by_one and at_once.cubes == one_by_one.cubes


@pytest.mark.parametrize("exclusive", [False, True])
def test_disjoint_against_the_degeneralized_intersection(exclusive):
    # disjoint decides on the generalized product: the same answer as the emptiness of
    # the state-based intersection, and when not disjoint, a word of the intersection
    # (exclusive with ``exclusive``) is accepted by both automata
    from ltlcomm.omega.exclusive import restrict_exclusive
    from ltlcomm.omega.generate import random_automaton
    from ltlcomm.omega.product import intersection
    from ltlcomm.omega.wdba import disjoint

    rng = np.random.default_rng(31)
    apart = met = 0
    for _ in range(150):
        a, b = (
            random_automaton(
                int(rng.integers(1, 5)), ("a", "b"), density=float(rng.uniform(0.3, 1.0)), seed=rng
            )
            for _ in range(2)
        )
        both = intersection(a, b)
        both = restrict_exclusive(both) if exclusive else both
        got = disjoint(a, b, exclusive=exclusive)
        assert got == both.is_empty()
        if got:
            apart += 1
        else:
            met += 1
            lasso = both.accepting_lasso()
            assert lasso is not None
            assert a.accepts(*lasso) and b.accepts(*lasso)
            if exclusive:
                assert all(len(x) <= 1 for x in (*lasso[0], *lasso[1]))
    assert apart >= 20 and met >= 20, (apart, met)


def test_refuted_on_words_over_other_atoms():
    # the first automaton over the atoms in another order (and one more): its words are
    # the same letters, by name; the verdicts match those over the same atoms
    from ltlcomm.omega.relabel import with_atoms
    from ltlcomm.omega.wdba import refuted_on_words

    fg = translate("F G a & G F b", "tableau")
    w = powerset_wdba(fg)
    assert w is not None and refuted_on_words(w, fg)
    moved = with_atoms(w, ("c", "b", "a"))
    assert moved.atoms != fg.atoms
    assert refuted_on_words(moved, fg)
    assert not refuted_on_words(with_atoms(fg, ("b", "a")), fg)
