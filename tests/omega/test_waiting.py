"""The waiting initial state (omega/waiting.py) and its use in the tableau pipeline.

Oracles: the suffix closure by brute force (a lasso's suffixes are finitely many lassos),
``holds`` on random words, and Spot (products with the other translator's automaton of
the negation are empty; Spot's state counts on the R and fairness families).
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from ltlcomm.logic import Finally, Not, holds, parse, random_formula, random_word
from ltlcomm.logic.normal import is_eventual
from ltlcomm.omega import BuchiAutomaton, Edge, Guard, intersection, translate
from ltlcomm.omega.backends import spot_available
from ltlcomm.omega.generate import random_automaton
from ltlcomm.omega.tableau import rewritten
from ltlcomm.omega.waiting import waits_already, with_waiting_state

needs_spot = pytest.mark.skipif(not spot_available(), reason="Spot's Python bindings absent")

ATOMS = ("a", "b", "c")


def suffixes(prefix, cycle):
    """Every suffix of the word ``prefix cycle^ω``, as lassos."""
    for i in range(len(prefix) + 1):
        yield prefix[i:], cycle
    for j in range(1, len(cycle)):
        yield (), cycle[j:] + cycle[:j]


def test_waiting_state_by_hand():
    # G F a as two states; the waiting state w = 2 copies 0's edges and loops on true
    atoms = ("a",)
    t, a, na = Guard.true(atoms), Guard.parse("a", atoms), Guard.parse("!a", atoms)
    gf = BuchiAutomaton(
        num_states=2,
        initial={0},
        accepting={1},
        atoms=atoms,
        edges=[Edge(0, na, 0), Edge(0, a, 1), Edge(1, na, 0), Edge(1, a, 1)],
    )
    w = with_waiting_state(gf)
    assert w.num_states == 3 and w.initial == {2} and w.accepting == {1}
    assert set(w.out_edges(2)) == {Edge(2, na, 0), Edge(2, a, 1), Edge(2, t, 2)}
    assert set(w.edges) - set(w.out_edges(2)) == set(gf.edges)
    assert not waits_already(gf) and waits_already(w)
    assert w.accepts([], [{"a"}, set()]) and not w.accepts([{"a"}], [set()])


def test_exclusive_loop_counts_as_waiting():
    atoms = ("a", "b")
    exclusive_true = Guard.parse("!a | !b", atoms)  # every exclusive letter
    aut = BuchiAutomaton(
        num_states=1, initial={0}, accepting={0}, atoms=atoms, edges=[Edge(0, exclusive_true, 0)]
    )
    assert waits_already(aut, exclusive=True) and not waits_already(aut)


@settings(max_examples=150, deadline=None)
@given(st.integers(0, 2**32 - 1), st.integers(1, 5))
def test_waiting_state_accepts_the_suffix_closure(seed, states):
    # brute force: w accepts a word iff the automaton accepts one of its suffixes
    rng = np.random.default_rng(seed)
    aut = random_automaton(states, ATOMS[:2], density=0.4, initial=min(2, states), seed=rng)
    w = with_waiting_state(aut)
    for _ in range(20):
        u, v = random_word(rng, ATOMS[:2], int(rng.integers(0, 4)), int(rng.integers(1, 4)))
        assert w.accepts(u, v) == any(aut.accepts(x, y) for x, y in suffixes(u, v)), (u, v)


R = [" & ".join(f"(G F p{i} | F G p{i + 1})" for i in range(1, k + 1)) for k in range(1, 5)]
FAIR = [" & ".join(f"(G F a{i} | F G b{i})" for i in range(1, k + 1)) for k in range(1, 5)]


def test_strong_fairness_by_hand():
    # G F p1 | F G p2: the waiting state (loops on true, enters the F G part on p2) is
    # initial; before it, the initial state sat beside it: 5 states, 10 edges
    aut = translate("G F p1 | F G p2", "tableau")
    assert (aut.num_states, len(aut.edges)) == (4, 8)
    assert waits_already(aut)
    assert aut.accepts([{"p1"}], [set(), {"p1"}]) and aut.accepts([set()], [{"p2"}])
    assert not aut.accepts([{"p2"}], [set(), {"p2"}])


@needs_spot
@pytest.mark.parametrize("text", R + FAIR)
def test_families_at_spots_counts_and_language(text):
    import spot

    ours = translate(text, "tableau")
    theirs = spot.translate(text, "Buchi", "state-based", "small", "high")
    assert (ours.num_states, len(ours.edges)) <= (theirs.num_states(), theirs.num_edges())
    if text.count("&") >= 3:  # k = 4: the negation's automata make the products slow
        return
    negation = Not(parse(text))
    assert intersection(ours, translate(negation, "spot")).is_empty()
    assert intersection(translate(text, "spot"), translate(negation, "tableau")).is_empty()


def _eventual_formulas(seed, count):
    """Random pure eventualities: ``F`` of random formulas, and random formulas that are
    recognised as eventual after rewriting."""
    rng = np.random.default_rng(seed)
    out = []
    while len(out) < count:
        f = random_formula(rng, int(rng.integers(2, 14)), ATOMS)
        if len(out) % 2 == 0:
            out.append(Finally(f))
        elif is_eventual(rewritten(f)):
            out.append(f)
    return out


@settings(max_examples=60, deadline=None)
@given(st.integers(0, 2**32 - 1))
def test_eventual_formulas_against_holds(seed):
    rng = np.random.default_rng(seed)
    for f in _eventual_formulas(seed, 4):
        for exclusive in (False, True):
            aut = translate(f, "tableau", exclusive=exclusive)
            for _ in range(25):
                u, v = random_word(rng, ATOMS, int(rng.integers(0, 4)), int(rng.integers(1, 4)))
                if exclusive:
                    u = tuple(frozenset(sorted(x)[:1]) for x in u)
                    v = tuple(frozenset(sorted(x)[:1]) for x in v)
                assert aut.accepts(u, v) == holds(f, u, v), (str(f), exclusive, u, v)


@needs_spot
def test_eventual_formulas_against_spot():
    for f in _eventual_formulas(77, 60):
        ours = translate(f, "tableau")
        assert intersection(ours, translate(Not(f), "spot")).is_empty(), str(f)
        assert intersection(translate(f, "spot"), translate(Not(f), "tableau")).is_empty(), str(f)


@settings(max_examples=200, deadline=None)
@given(st.data())
def test_loops_everywhere_against_every_letter(data):
    # brute force: the states with a self-loop that every letter (every exclusive
    # letter) satisfies; the guards are unions of up to four random cubes over two or
    # three atoms, so that tautologies, and guards missing only a middle letter, occur
    from ltlcomm.omega.guard import exclusive_letters
    from ltlcomm.omega.waiting import loops_everywhere

    atoms = ATOMS[: data.draw(st.integers(2, 3))]
    full = (1 << len(atoms)) - 1
    n = data.draw(st.integers(1, 3))
    cube = st.tuples(st.integers(0, full), st.integers(0, full))
    guard = st.lists(cube, min_size=1, max_size=4).map(lambda cs: Guard(tuple(cs), atoms))
    edges = data.draw(
        st.lists(st.builds(Edge, st.integers(0, n - 1), guard, st.integers(0, n - 1)), max_size=6)
    )
    aut = BuchiAutomaton(num_states=n, initial={0}, accepting={0}, atoms=atoms, edges=edges)
    for exclusive in (False, True):
        letters = exclusive_letters(atoms) if exclusive else range(full + 1)
        expected = {
            e.src
            for e in edges
            if e.src == e.dst and all(e.guard.evaluate_mask(m) for m in letters)
        }
        assert loops_everywhere(aut, exclusive=exclusive) == expected, exclusive


def _with_waiting_in_the_old_order(ba, f, *, exclusive, budget):
    # translate._with_waiting as it was: is_eventual first, then the loops
    from ltlcomm.omega.cosimulation import reduce_iterated
    from ltlcomm.omega.waiting import loops_everywhere

    if not ba.num_states or not is_eventual(f):
        return ba
    loops = loops_everywhere(ba, exclusive=exclusive)
    if loops & ba.initial:
        return ba
    if not loops - ba.initial - ba.accepting:
        return ba
    variant = reduce_iterated(with_waiting_state(ba), exclusive=exclusive, budget=budget)
    return (
        variant
        if (variant.num_states, len(variant.edges))
        < (
            ba.num_states,
            len(ba.edges),
        )
        else ba
    )


@pytest.mark.parametrize("exclusive", [False, True])
def test_with_waiting_checks_in_any_order(exclusive):
    # the loops are looked at before is_eventual: the very same automaton as in the old
    # order, on formulas where every one of the conditions decides (the waiting
    # automaton smaller; a loop but not an eventuality, which the check of is_eventual
    # alone rejects)
    import importlib

    from ltlcomm.omega.hoa import to_hoa
    from ltlcomm.omega.tableau import Budget
    from ltlcomm.omega.waiting import loops_everywhere

    tr = importlib.import_module("ltlcomm.omega.translate")
    rng = np.random.default_rng(31)
    formulas = [random_formula(rng, int(rng.integers(2, 12)), ATOMS) for _ in range(300)]
    formulas += [*_eventual_formulas(5, 80), *R[:3], *FAIR[:3]]
    gained = only_eventual = 0
    for f in formulas:
        g = rewritten(parse(str(f)))
        budget = Budget(None)
        # before the waiting state: the reduced automaton (_translate without it)
        with pytest.MonkeyPatch.context() as mp:
            mp.setattr(tr, "_with_waiting", lambda ba, f, **kw: ba)
            ba = tr._translate(g, exclusive=exclusive, budget=budget, wdba=False)
        new = tr._with_waiting(ba, g, exclusive=exclusive, budget=budget)
        old = _with_waiting_in_the_old_order(ba, g, exclusive=exclusive, budget=budget)
        assert (new is ba) == (old is ba), str(f)
        assert to_hoa(new) == to_hoa(old), str(f)
        gained += new is not ba
        loops = loops_everywhere(ba, exclusive=exclusive) if ba.num_states else frozenset()
        waiting = loops - ba.initial - ba.accepting
        only_eventual += bool(waiting and not loops & ba.initial and not is_eventual(g))
    assert gained >= 3 and only_eventual >= 5, (gained, only_eventual)
