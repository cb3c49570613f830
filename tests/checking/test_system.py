"""kripke: numbering on demand, labels, deadlock modes, validation."""

from __future__ import annotations

import networkx as nx
import pytest

from ltlcomm.checking import kripke
from ltlcomm.errors import DeadlockError, ModelCheckError
from ltlcomm.graphs import TransitionSystem


def test_states_are_read_on_demand():
    G = nx.DiGraph([(0, 1), (1, 2), (2, 3), (3, 3)])
    K = kripke(G, 0)
    assert K.states == [0] and K.succ == [None]
    assert K.expand(0) == (1,) and K.states == [0, 1] and K.num_expanded == 1
    K.explore()
    assert K.states == [0, 1, 2, 3] and K.succ == [(1,), (2,), (3,), (3,)]
    assert K.deadlocks == () and K.num_edges == 4


def test_transition_system_and_multigraph():
    ts = TransitionSystem(["a", "b"], "a", {"a": {"p"}, "b": set()}, [("a", "b", 1, 1)])
    K = kripke(ts).explore()
    assert K.states == ["a", "b"] and K.labels == [frozenset({"p"}), frozenset()]
    assert K.deadlocks == ("b",)
    M = nx.MultiDiGraph([(0, 1), (0, 1), (1, 0)])
    assert kripke(M, 0).explore().succ == [(1,), (0,)]


def test_shared_labels_and_initial_order():
    G = nx.DiGraph([(0, 1), (1, 0), (2, 0)])
    same = ("p",)
    for s in G:
        G.nodes[s]["labels"] = same
    K = kripke(G, [2, 0, 2])
    assert K.initial == (0, 1) and K.states == [2, 0]
    assert K.labels[0] is K.labels[1] == frozenset({"p"})


def test_deadlocks():
    G = nx.DiGraph([(0, k) for k in range(1, 13)])
    assert kripke(G, 0, deadlocks="stutter").explore().succ[1:] == [(k,) for k in range(1, 13)]
    with pytest.raises(DeadlockError, match=r"12 reachable states without successors: 1, 2") as e:
        kripke(G, 0, deadlocks="error")
    assert e.value.states == tuple(range(1, 13)) and ", ..." in str(e.value)
    with pytest.raises(ModelCheckError, match="deadlock mode"):
        kripke(G, 0, deadlocks="loop")
