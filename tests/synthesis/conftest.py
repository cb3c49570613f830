"""Helpers for the synthesis tests: random transition systems and brute-force oracles."""

from __future__ import annotations

import itertools
from fractions import Fraction

import networkx as nx
import numpy as np
import pytest

from ltlcomm.graphs import TransitionSystem


def _random_ts(
    rng: np.random.Generator, n: int, atoms, p: float = 0.45, w1_max: int = 4, w2_max: int = 6
) -> TransitionSystem:
    states = [f"s{i}" for i in range(n)]
    # exclusive labels, as in the paper's T; sometimes a state in no region
    labels = {
        s: ({atoms[int(rng.integers(len(atoms)))]} if rng.random() < 0.9 else set()) for s in states
    }
    edges = []
    for i, (a, b) in enumerate(itertools.permutations(states, 2)):
        if rng.random() < p:
            w1, w2 = int(rng.integers(0, w1_max + 1)), int(rng.integers(1, w2_max + 1))
            # at most one communication per time step: w1 <= w2 (a rule of T)
            edges.append((a, b, min(w1, w2), w2, {"id": i}))
    return TransitionSystem(states, states[0], labels, edges)


@pytest.fixture
def random_ts():
    """random_ts(rng, n, atoms, p=0.45) -> exclusive TransitionSystem, no self-loops."""
    return _random_ts


def _ratio(G: nx.DiGraph, walk) -> Fraction:
    pairs = list(zip(walk, [*walk[1:], walk[0]], strict=True))
    return Fraction(sum(G.edges[e]["w1"] for e in pairs), sum(G.edges[e]["w2"] for e in pairs))


@pytest.fixture
def walk_rate():
    """walk_rate(G, nodes) -> exact sum w1 / sum w2 over the closed walk (own summation)."""
    return _ratio


def _t_lassos(ts: TransitionSystem, limit: int = 20000):
    """Simple lassos of T itself (distinct states, back edge), by a plain DFS."""
    out = []
    G = ts.graph

    def dfs(path):
        if len(out) >= limit:
            return
        for v in G.successors(path[-1]):
            if v in path:
                j = path.index(v)
                out.append((tuple(path[:j]), tuple(path[j:])))
            else:
                dfs([*path, v])

    dfs([ts.initial])
    return out


@pytest.fixture
def t_lassos():
    """t_lassos(ts) -> list of (prefix, cycle) simple lassos of T from ts.initial."""
    return _t_lassos
