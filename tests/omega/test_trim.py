from __future__ import annotations

from hypothesis import given, settings
from hypothesis import strategies as st

from ltlcomm.omega import BuchiAutomaton, Edge, Guard, trim
from ltlcomm.omega.trim import useful_states


def test_hand_checked_trim():
    t = Guard.true(("p",))
    aut = BuchiAutomaton(
        num_states=5,
        initial={0},
        accepting={1, 4},
        atoms=("p",),
        edges=[
            Edge(0, t, 1),
            Edge(1, t, 1),
            Edge(0, t, 2),
            Edge(2, t, 3),
            Edge(3, t, 2),
            Edge(4, t, 4),
        ],
    )
    # 2, 3 cycle without acceptance (dead), 4 unreachable
    assert useful_states(aut) == {0, 1}
    small = trim(aut)
    assert small.num_states == 2 and small.accepting == {1} and small.initial == {0}


@settings(max_examples=100)
@given(data=st.data())
def test_trim_keeps_the_language(data, automaton_strategy, word_strategy):
    aut = data.draw(automaton_strategy(max_states=5, atoms=("a",)))
    small = trim(aut)
    for _ in range(5):
        u, v = data.draw(word_strategy(("a",)))
        assert small.accepts(u, v) == aut.accepts(u, v)
    assert small.is_empty() == aut.is_empty() == (small.num_states == 0)
