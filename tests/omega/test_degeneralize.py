from __future__ import annotations

from hypothesis import given, settings
from hypothesis import strategies as st

from ltlcomm.omega import Edge, GeneralizedBuchiAutomaton, Guard, degeneralize

A = ("a", "b")


def test_hand_checked_two_sets():
    gba = GeneralizedBuchiAutomaton(
        num_states=1,
        initial={0},
        atoms=A,
        num_sets=2,
        edges=[Edge(0, Guard.parse(g, A), 0) for g in ("a & b", "a & !b", "!a & b", "!a & !b")],
        marks=[{0, 1}, {0}, {1}, set()],
    )
    ba = degeneralize(gba)
    # levels 0 (waiting for a), 1 (waiting for b), 2 (accepting)
    assert ba.num_states == 3 and len(ba.accepting) == 1
    assert ba.accepts([], [{"a"}, {"b"}]) and ba.accepts([], [{"a", "b"}])
    assert not ba.accepts([], [{"a"}]) and not ba.accepts([{"a"}, {"b"}], [set()])


def test_no_sets_means_every_run_accepts():
    gba = GeneralizedBuchiAutomaton(
        num_states=1,
        initial={0},
        atoms=A,
        num_sets=0,
        edges=[Edge(0, Guard.parse("a", A), 0)],
        marks=[set()],
    )
    ba = degeneralize(gba)
    assert ba.accepting == {0} and ba.accepts([], [{"a"}]) and not ba.accepts([], [set()])


@settings(max_examples=150)
@given(data=st.data())
def test_same_language_as_the_generalized_automaton(data, automaton_strategy, word_strategy):
    # oracle: GeneralizedBuchiAutomaton.accepts reads the marks directly
    gba = data.draw(automaton_strategy(max_states=4, atoms=A, generalized=True))
    ba = degeneralize(gba)
    for _ in range(5):
        u, v = data.draw(word_strategy(A))
        assert ba.accepts(u, v) == gba.accepts(u, v)
    assert ba.is_empty() == gba.is_empty()
