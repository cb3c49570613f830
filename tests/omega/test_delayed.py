from __future__ import annotations

import random

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from ltlcomm.omega import BuchiAutomaton, Edge, Guard, read_hoa_all
from ltlcomm.omega.backends import spot_available
from ltlcomm.omega.delayed import delayed_simulation, reduce_delayed
from ltlcomm.omega.guard import exclusive_letters, mask_letter
from ltlcomm.omega.simulation import direct_simulation

needs_spot = pytest.mark.skipif(not spot_available(), reason="Spot's Python bindings absent")

P = ("p",)


def test_hand_checked_late_acceptance():
    t, p = Guard.true(P), Guard.parse("p", P)
    # 0 (accepting) <-> 1 on true: 1 accepts one step late, 0 at once
    aut = BuchiAutomaton(
        num_states=2,
        initial={0},
        accepting={0},
        atoms=P,
        edges=[Edge(0, t, 1), Edge(1, t, 0)],
    )
    rel = delayed_simulation(aut)
    assert rel.all()
    # direct simulation does not let 1 simulate the accepting 0
    assert not direct_simulation(aut)[0] >> 1 & 1
    small = reduce_delayed(aut)
    assert small.num_states == 1 and small.accepting == {0} and small.accepts([], [set()])
    # a pending obligation that is never met: 1 loops without acceptance on p
    aut2 = BuchiAutomaton(
        num_states=2,
        initial={0},
        accepting={0},
        atoms=P,
        edges=[Edge(0, t, 0), Edge(1, t, 1), Edge(1, ~p, 0)],
    )
    rel2 = delayed_simulation(aut2)
    assert rel2[1, 0] and not rel2[0, 1]
    assert reduce_delayed(aut2) is aut2


@settings(max_examples=120)
@given(data=st.data())
def test_quotient_keeps_the_language_on_lasso_words(data, automaton_strategy, word_strategy):
    atoms = ("a", "b")
    aut = data.draw(automaton_strategy(max_states=5, atoms=atoms))
    small = reduce_delayed(aut)
    assert small.num_states <= aut.num_states
    for _ in range(8):
        u, v = data.draw(word_strategy(atoms))
        assert small.accepts(u, v) == aut.accepts(u, v)
    exc = reduce_delayed(aut, exclusive=True)
    letters = [mask_letter(m, atoms) for m in exclusive_letters(atoms)]
    for _ in range(6):
        u = data.draw(st.lists(st.sampled_from(letters), max_size=3))
        v = data.draw(st.lists(st.sampled_from(letters), min_size=1, max_size=3))
        assert exc.accepts(u, v) == aut.accepts(u, v)


@settings(max_examples=60)
@given(data=st.data())
def test_delayed_contains_direct_simulation(data, automaton_strategy):
    # every direct simulation pair is a delayed one (Duplicator is never late)
    aut = data.draw(automaton_strategy(max_states=5, atoms=("a", "b")))
    rel = delayed_simulation(aut)
    sim = direct_simulation(aut)
    for q in range(aut.num_states):
        assert rel[q, q]
        for r in range(aut.num_states):
            if sim[q] >> r & 1:
                assert rel[q, r], (q, r)


@needs_spot
def test_against_spot_on_random_automata(random_hoa):
    import spot

    from ltlcomm.omega.cosimulation import reduce_iterated

    rng = random.Random(7)
    merged = beyond = 0
    for _ in range(300):
        text = random_hoa(rng, rng.randint(1, 8), rng.randint(1, 2))
        aut = read_hoa_all(text)[0]
        theirs = spot.automaton(text)
        small = reduce_delayed(aut)
        assert spot.are_equivalent(spot.automaton(small.to_hoa()), theirs), text
        merged += small.num_states < aut.num_states
        # after the direct forward/backward reductions: the merges only delay finds
        it = reduce_iterated(aut)
        more = reduce_delayed(it)
        assert spot.are_equivalent(spot.automaton(more.to_hoa()), theirs), text
        beyond += more.num_states < it.num_states
    assert merged >= 80 and beyond >= 15, (merged, beyond)
