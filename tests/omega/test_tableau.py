from __future__ import annotations

import numpy as np

from ltlcomm.logic import holds, random_word
from ltlcomm.omega import tableau


def test_hand_checked_until():
    gba = tableau("a U b")
    # {a U b} --b--> {} (true, a U b fulfilled), {a U b} --a--> {a U b} promising a U b
    assert gba.names == ("a U b", "true")
    assert gba.num_sets == 1
    edges = {(e.src, str(e.guard), e.dst, m) for e, m in zip(gba.edges, gba.marks, strict=True)}
    assert edges == {
        (0, "b", 1, frozenset({0})),
        (0, "a", 0, frozenset()),
        (1, "true", 1, frozenset({0})),
    }


def test_g_f_conjunctions_stay_one_state():
    for k in range(1, 7):
        gba = tableau(" & ".join(f"G F p{i}" for i in range(k)))
        assert gba.num_states == 1


def test_unreduced_tableau_against_holds(corpus):
    # the generalized automaton straight from the construction (no reduction), read with
    # its own marks, against the semantics
    rng = np.random.default_rng(8)
    for f, atoms in corpus[:300]:
        gba = tableau(f)
        for _ in range(20):
            u, v = random_word(rng, atoms, int(rng.integers(0, 4)), int(rng.integers(1, 4)))
            assert gba.accepts(u, v) == holds(f, u, v), str(f)
