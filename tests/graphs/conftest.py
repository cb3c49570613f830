"""Shared helpers for the graph tests: small hand-made Büchi automata and random systems."""

from __future__ import annotations

import numpy as np
import pytest

from ltlcomm.graphs import TransitionSystem
from ltlcomm.omega import BuchiAutomaton, Edge, Guard


def _aut(atoms, edges, initial, accepting, **metadata):
    atoms = tuple(atoms)
    return BuchiAutomaton(
        num_states=1 + max(max(s, d) for s, _, d in edges),
        initial=set(initial),
        accepting=set(accepting),
        atoms=atoms,
        edges=[Edge(s, Guard.parse(g, atoms), d) for s, g, d in edges],
        metadata=metadata,
    )


@pytest.fixture
def make_automaton():
    """Build a BuchiAutomaton from (src, guard text, dst) triples."""
    return _aut


@pytest.fixture
def random_ts():
    """random_ts(rng, n, atoms, p) -> an exclusive TransitionSystem without self-loops."""

    def build(
        rng: np.random.Generator, n: int, atoms, p: float = 0.4, w1_max: int = 4, w2_max: int = 6
    ) -> TransitionSystem:
        states = [f"s{i}" for i in range(n)]
        labels = {s: {atoms[int(rng.integers(len(atoms)))]} for s in states}
        edges = []
        for a in states:
            for b in states:
                if a != b and rng.random() < p:
                    w1, w2 = int(rng.integers(0, w1_max + 1)), int(rng.integers(1, w2_max + 1))
                    edges.append((a, b, min(w1, w2), w2))  # a T has w1 <= w2
        return TransitionSystem(states, states[0], labels, edges)

    return build
