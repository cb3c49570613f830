from __future__ import annotations

import networkx as nx
from hypothesis import given, settings
from hypothesis import strategies as st

from ltlcomm.omega import BuchiAutomaton, Edge, Guard, strongly_connected_components
from ltlcomm.omega.scc import tarjan


def test_hand_checked_sccs():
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
    by_states = {c.states: c for c in strongly_connected_components(aut)}
    assert by_states[frozenset({1})].accepting
    assert not by_states[frozenset({2, 3})].accepting  # a cycle without accepting state
    assert by_states[frozenset({0})].trivial and not by_states[frozenset({0})].accepting
    assert frozenset({4}) not in {
        c.states for c in strongly_connected_components(aut, reachable_only=True)
    }
    assert tarjan([[1], [0, 2], []]) == [[2], [1, 0]]


@settings(max_examples=100)
@given(data=st.data())
def test_sccs_match_networkx(data, automaton_strategy):
    aut = data.draw(automaton_strategy(max_states=5, atoms=("a",)))
    g = nx.DiGraph()
    g.add_nodes_from(aut.states)
    g.add_edges_from((e.src, e.dst) for e in aut.edges if not e.guard.is_false)
    sccs = strongly_connected_components(aut)
    assert {c.states for c in sccs} == {frozenset(c) for c in nx.strongly_connected_components(g)}
    for c in sccs:
        internal = g.subgraph(c.states).number_of_edges()
        assert c.trivial == (internal == 0)
        assert c.accepting == (internal > 0 and bool(c.states & aut.accepting))
