"""Simple lassos against an independent enumeration from networkx's simple cycles and paths."""

from __future__ import annotations

from fractions import Fraction

import networkx as nx
import numpy as np

from ltlcomm.graphs import Lasso, simple_lassos


def _by_networkx(G, start, accepting):
    out = set()
    for cyc in nx.simple_cycles(G):
        if not set(cyc) & accepting:
            continue
        for i in range(len(cyc)):
            rot = tuple(cyc[i:] + cyc[:i])
            entry = rot[0]
            if entry == start:
                out.add(((), rot))
                continue
            if start in rot:
                continue
            H = G.subgraph(set(G) - set(rot[1:]))
            for path in nx.all_simple_paths(H, start, entry):
                out.add((tuple(path[:-1]), rot))
    return out


def test_hand_checked() -> None:
    G = nx.DiGraph([(0, 1), (1, 2), (2, 1), (2, 0), (1, 1)])
    got = {(l.prefix, l.cycle) for l in simple_lassos(G, [0], {2})}
    assert got == {((0,), (1, 2)), ((), (0, 1, 2))}
    every = {(l.prefix, l.cycle) for l in simple_lassos(G, [0])}
    assert every == {((0,), (1, 2)), ((), (0, 1, 2)), ((0,), (1,))}


def test_limit_and_ratio() -> None:
    G = nx.DiGraph()
    G.add_edge("a", "b", w1=1, w2=3)
    G.add_edge("b", "a", w1=2, w2=3)
    G.add_edge("b", "c", w1=0, w2=1)
    G.add_edge("c", "b", w1=0, w2=1)
    assert len(list(simple_lassos(G, ["a"], limit=1))) == 1
    lasso = Lasso((), ("a", "b"))
    assert lasso.ratio(G) == Fraction(1, 2)  # (1 + 2) / (3 + 3)


def test_against_networkx_on_random_graphs() -> None:
    rng = np.random.default_rng(11)
    for _ in range(300):
        n = int(rng.integers(1, 7))
        G = nx.DiGraph()
        G.add_nodes_from(range(n))
        G.add_edges_from((u, v) for u in range(n) for v in range(n) if rng.random() < 0.35)
        accepting = {v for v in range(n) if rng.random() < 0.4}
        mine = [(l.prefix, l.cycle) for l in simple_lassos(G, [0], accepting)]
        assert len(mine) == len(set(mine))  # each lasso once
        assert set(mine) == _by_networkx(G, 0, accepting)
