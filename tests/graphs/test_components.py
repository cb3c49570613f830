"""Accepting components and reachability against their definitions (networkx)."""

from __future__ import annotations

import networkx as nx
import numpy as np

from ltlcomm.graphs import accepting_components, cyclic_components, reachable


def test_hand_checked() -> None:
    # {0, 1} is a cycle, 2 has a self-loop, 3 is a dead end
    G = nx.DiGraph([(0, 1), (1, 0), (1, 2), (2, 2), (2, 3)])
    assert sorted(map(sorted, cyclic_components(G))) == [[0, 1], [2]]
    assert accepting_components(G, {2, 3}) == [frozenset({2})]
    assert accepting_components(G, {3}) == []
    assert reachable(G, [2]) == {2, 3}
    assert reachable(G, [9]) == set()


def test_against_definitions_on_random_graphs() -> None:
    rng = np.random.default_rng(4)
    for _ in range(300):
        n = int(rng.integers(1, 8))
        G = nx.DiGraph()
        G.add_nodes_from(range(n))
        G.add_edges_from((u, v) for u in range(n) for v in range(n) if rng.random() < 0.25)
        acc = {v for v in G if rng.random() < 0.3}
        # a node is in an accepting component iff it lies on a cycle through ... its own
        # component, which holds an accepting node: check via simple cycles
        on_cycle = {v for c in nx.simple_cycles(G) for v in c}
        got = accepting_components(G, acc)
        union = set().union(*got) if got else set()
        for v in G:
            comp = nx.node_connected_component(G.to_undirected(), v)  # superset, for speed
            same = {u for u in comp if nx.has_path(G, u, v) and nx.has_path(G, v, u)}
            expected = v in on_cycle and bool(same & acc)
            assert (v in union) == expected
        src = {v for v in G if rng.random() < 0.3}
        want = set(src) | {u for s in src for u in nx.descendants(G, s)}
        assert reachable(G, src) == want
