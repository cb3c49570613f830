"""The on-the-fly product and its emptiness check, against the full product built with
networkx (an accepting cycle exists iff a reachable non-trivial SCC holds an accepting
state)."""

from __future__ import annotations

from itertools import pairwise

import networkx as nx
import numpy as np
import pytest

from ltlcomm.checking.product import OnTheFlyProduct
from ltlcomm.checking.system import kripke
from ltlcomm.logic import random_formula
from ltlcomm.omega import translate

from .conftest import random_system


def full_product(P: OnTheFlyProduct) -> nx.DiGraph:
    H = nx.DiGraph()
    queue = list(P.initial)
    H.add_nodes_from(queue)
    while queue:
        v = queue.pop()
        for w in P.successors(v):
            if w not in H:
                queue.append(w)
            H.add_edge(v, w)
    return H


def has_accepting_cycle(P: OnTheFlyProduct, H: nx.DiGraph) -> bool:
    for comp in nx.strongly_connected_components(H):
        v = next(iter(comp))
        if (len(comp) > 1 or H.has_edge(v, v)) and any(P.is_accepting(x) for x in comp):
            return True
    return False


def test_by_eye():
    G = nx.DiGraph([("a", "b"), ("b", "a"), ("b", "c"), ("c", "c")])
    G.nodes["c"]["labels"] = ["p"]
    P = OnTheFlyProduct(kripke(G, "a"), translate("F G p", "tableau"))
    targets = P.find_accepting_component()
    assert targets is not None
    prefix, cycle = P.shortest_lasso(targets)
    assert [P.system_state(v) for v in prefix] == [0, 1]  # a, b
    assert [P.system_state(v) for v in cycle] == [2]  # c forever
    P = OnTheFlyProduct(kripke(G, "a"), translate("G p", "tableau"))
    assert P.find_accepting_component() is None


@pytest.mark.parametrize("seed", range(4))
def test_against_the_full_product(seed):
    rng = np.random.default_rng(seed)
    for k in range(40):
        G = random_system(rng, 1 + k % 6, ["a", "b"], density=0.3, deadlock_free=k % 3 > 0)
        aut = translate(random_formula(rng, 1 + k % 10, ["a", "b"]), "tableau")
        K = kripke(G, [0])
        P = OnTheFlyProduct(K, aut)
        targets = P.find_accepting_component()
        Q = OnTheFlyProduct(K, aut)  # the same numbering of the system states
        H = full_product(Q)
        assert (targets is not None) == has_accepting_cycle(Q, H)
        if targets is None:
            assert P.explored_states == H.number_of_nodes()
            continue
        assert P.explored_states <= H.number_of_nodes()
        prefix, cycle = P.shortest_lasso(targets)
        path = [*prefix, *cycle]
        assert path[0] in Q.initial and P.is_accepting(cycle[0])
        assert all(H.has_edge(u, v) for u, v in pairwise(path))
        assert H.has_edge(cycle[-1], cycle[0])
        # shortest: no accepting target is closer, no shorter cycle through cycle[0]
        dist = {}
        for s in Q.initial:
            for v, d in nx.single_source_shortest_path_length(H, s).items():
                dist[v] = min(d, dist.get(v, d))
        assert len(prefix) == min(dist[t] for t in targets)
        back = min(
            (nx.shortest_path_length(H, w, cycle[0]) + 1 for w in H.successors(cycle[0])
             if nx.has_path(H, w, cycle[0])),
        )  # fmt: skip
        assert len(cycle) == back
