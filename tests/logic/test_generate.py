"""random_formula and random_word."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from ltlcomm.logic import (
    And,
    Atom,
    Constant,
    Finally,
    Formula,
    Not,
    Until,
    random_formula,
    random_word,
    subformulas,
)
from ltlcomm.logic.generate import BINARY_OPERATORS, UNARY_OPERATORS


@given(st.integers(0, 2**32 - 1), st.integers(1, 60))
def test_exact_size_and_atoms(seed, size):
    f = random_formula(np.random.default_rng(seed), size, ["a", "b"])
    assert f.size == size
    assert sum(1 for _ in subformulas(f)) <= size
    assert f.atoms <= {"a", "b"}
    allowed = (Atom, Constant, *UNARY_OPERATORS, *BINARY_OPERATORS)
    assert all(isinstance(g, allowed) for g in subformulas(f))


def test_seeded_generation_is_reproducible():
    a = random_formula(np.random.default_rng(3), 25, ["p1", "p2"])
    b = random_formula(np.random.default_rng(3), 25, ["p1", "p2"])
    c = random_formula(np.random.default_rng(4), 25, ["p1", "p2"])
    assert a == b and a != c


def test_all_operators_occur():
    rng = np.random.default_rng(0)
    seen: set[type[Formula]] = set()
    for _ in range(50):
        seen |= {type(g) for g in subformulas(random_formula(rng, 20, ["a"]))}
    assert seen >= {Atom, Constant, *UNARY_OPERATORS, *BINARY_OPERATORS}


def test_operator_choice_and_large_sizes():
    rng = np.random.default_rng(1)
    f = random_formula(rng, 9, ["a"], unary=(Finally,), binary=(Until,), constant_probability=0)
    assert {type(g) for g in subformulas(f)} <= {Atom, Finally, Until}
    g = random_formula(rng, 100_001, ["a", "b"], unary=(Not,), binary=(And,))
    assert g.size == 100_001
    only_unary = random_formula(rng, 5, ["a"], binary=())
    assert only_unary.depth == 5


def test_bad_arguments():
    rng = np.random.default_rng(0)
    with pytest.raises(ValueError, match="positive integer"):
        random_formula(rng, 0, ["a"])
    with pytest.raises(ValueError, match="at least one atom"):
        random_formula(rng, 3, [])
    with pytest.raises(ValueError, match="unary"):
        random_formula(rng, 2, ["a"], unary=())
    with pytest.raises(ValueError, match="cycle_length"):
        random_word(rng, ["a"], 1, 0)


def test_random_word_shape_and_density():
    rng = np.random.default_rng(5)
    prefix, cycle = random_word(rng, ["a", "b"], 300, 300, density=0.25)
    assert len(prefix) == len(cycle) == 300
    share = sum(len(x) for x in (*prefix, *cycle)) / (600 * 2)
    assert 0.2 < share < 0.3
    assert random_word(rng, ["a"], 2, 1, density=0.0) == (
        (frozenset(), frozenset()),
        (frozenset(),),
    )
