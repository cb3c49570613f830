from __future__ import annotations

import networkx as nx
from hypothesis import given, settings
from hypothesis import strategies as st

from ltlcomm.omega import BuchiAutomaton, Edge, Guard, strongly_connected_components, trim
from ltlcomm.omega.trim import useful_states


def test_hand_checked_trim_and_sccs():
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
    sccs = strongly_connected_components(aut)
    by_states = {c.states: c for c in sccs}
    assert by_states[frozenset({1})].accepting
    assert not by_states[frozenset({2, 3})].accepting  # a cycle without accepting state
    assert by_states[frozenset({0})].trivial
    assert useful_states(aut) == {0, 1}
    small = trim(aut)
    assert small.num_states == 2 and small.accepting == {1}


@settings(max_examples=100)
@given(data=st.data())
def test_sccs_match_networkx_and_trim_keeps_language(data, automaton_strategy, word_strategy):
    aut = data.draw(automaton_strategy(max_states=5, atoms=("a",)))
    g = nx.DiGraph()
    g.add_nodes_from(aut.states)
    g.add_edges_from((e.src, e.dst) for e in aut.edges if not e.guard.is_false)
    ours = {c.states for c in strongly_connected_components(aut)}
    assert ours == {frozenset(c) for c in nx.strongly_connected_components(g)}
    small = trim(aut)
    for _ in range(5):
        u, v = data.draw(word_strategy(("a",)))
        assert small.accepts(u, v) == aut.accepts(u, v)
    assert small.is_empty() == aut.is_empty() == (small.num_states == 0)
