"""Tests of the random automaton generator: sizes, one automaton per seed, the corner cases
the distribution must cover, and its HOA text read back by ltlcomm and Spot."""

from __future__ import annotations

import math
from collections import Counter

import numpy as np
import pytest

from ltlcomm.errors import ParameterError
from ltlcomm.omega import BuchiAutomaton, GeneralizedBuchiAutomaton, read_hoa, spot_available
from ltlcomm.omega.generate import random_automaton

needs_spot = pytest.mark.skipif(not spot_available(), reason="Spot's Python bindings absent")


def out_degrees(aut) -> list[int]:
    deg = [0] * aut.num_states
    for e in aut.edges:
        deg[e.src] += 1
    return deg


@pytest.mark.parametrize("states", [1, 2, 5, 17])
@pytest.mark.parametrize("atoms", [0, 1, 3, ("p", "q")])
def test_sizes_and_atoms(states, atoms):
    aut = random_automaton(states, atoms, seed=states)
    assert aut.num_states == states
    names = tuple("abc"[:atoms]) if isinstance(atoms, int) else atoms
    assert aut.atoms == names
    assert len(aut.initial) == 1
    assert all(e.guard.atoms == names for e in aut.edges)


def test_the_type_follows_the_acceptance_kind_and_the_sets():
    assert isinstance(random_automaton(3, seed=1), BuchiAutomaton)
    for acceptance, sets in (("states", 2), ("states", 0), ("edges", 1), ("edges", 3)):
        aut = random_automaton(3, acceptance=acceptance, sets=sets, seed=1)
        assert isinstance(aut, GeneralizedBuchiAutomaton)
        assert aut.num_sets == sets
        assert all(m <= set(range(sets)) for m in aut.marks)


def test_initial_states_are_distinct_and_counted():
    for seed in range(30):
        aut = random_automaton(4, initial=3, seed=seed)
        assert len(aut.initial) == 3
    assert random_automaton(2, initial=2, seed=0).initial == {0, 1}


def test_one_automaton_per_int_seed():
    for seed in range(20):
        a = random_automaton(4, 2, acceptance="edges", sets=2, seed=seed)
        b = random_automaton(4, 2, acceptance="edges", sets=2, seed=seed)
        assert a == b and a.to_hoa() == b.to_hoa()
    texts = {random_automaton(4, 2, seed=seed).to_hoa() for seed in range(20)}
    assert len(texts) == 20


def test_a_generator_is_drawn_from_and_its_state_decides():
    rng = np.random.default_rng(5)
    first, second = random_automaton(4, seed=rng), random_automaton(4, seed=rng)
    assert first != second
    again = np.random.default_rng(5)
    assert random_automaton(4, seed=again) == first
    assert random_automaton(4, seed=again) == second


def test_the_distribution_covers_the_corner_cases():
    seen = dict.fromkeys(
        (
            "no accepting state",
            "accepting state",
            "marked edge",
            "unmarked edge",
            "state without edges",
            "true guard",
            "false guard",
            "parallel edges",
            "unreachable state",
        ),
        False,
    )
    for seed in range(300):
        acceptance = "states" if seed % 2 else "edges"
        aut = random_automaton(4, 2, acceptance=acceptance, seed=seed)
        if isinstance(aut, BuchiAutomaton):
            seen["accepting state"] |= bool(aut.accepting)
            seen["no accepting state"] |= not aut.accepting
        else:
            seen["marked edge"] |= any(aut.marks)
            seen["unmarked edge"] |= not all(aut.marks)
        seen["state without edges"] |= 0 in out_degrees(aut)
        seen["true guard"] |= any(e.guard.is_true for e in aut.edges)
        seen["false guard"] |= any(e.guard.is_false for e in aut.edges)
        pairs = [(e.src, e.dst) for e in aut.edges]
        seen["parallel edges"] |= len(set(pairs)) < len(pairs)
        reach, todo = set(aut.initial), list(aut.initial)
        while todo:
            q = todo.pop()
            for e in aut.edges:
                if e.src == q and e.dst not in reach:
                    reach.add(e.dst)
                    todo.append(e.dst)
        seen["unreachable state"] |= len(reach) < aut.num_states
    assert all(seen.values()), [k for k, v in seen.items() if not v]


def test_state_marks_are_carried_by_the_outgoing_edges_when_generalized():
    for seed in range(50):
        aut = random_automaton(5, acceptance="states", sets=2, seed=seed)
        per_state: dict[int, set[frozenset[int]]] = {}
        for e, m in zip(aut.edges, aut.marks, strict=True):
            per_state.setdefault(e.src, set()).add(m)
        assert all(len(ms) == 1 for ms in per_state.values()), per_state


def test_density_and_mark_probability_are_the_means():
    # 400 states, Poisson(0.01 * 400 = 4) edges each: the mean out-degree is within 5
    # standard deviations (sqrt(4 / 400) = 0.1) of 4
    aut = random_automaton(400, 1, density=0.01, acceptance="edges", marks=0.25, seed=3)
    mean = len(aut.edges) / aut.num_states
    assert abs(mean - 4) < 5 * 0.1, mean
    # each edge is marked with probability 0.25: binomial over the ~1600 edges
    n = len(aut.edges)
    marked = sum(bool(m) for m in aut.marks)
    assert abs(marked / n - 0.25) < 5 * math.sqrt(0.25 * 0.75 / n), marked / n
    assert random_automaton(6, density=0, seed=1).edges == ()
    assert all(random_automaton(3, marks=1, seed=s).accepting == {0, 1, 2} for s in range(5))


def test_the_hoa_text_reads_back_to_the_same_automaton():
    for seed in range(60):
        aut = random_automaton(4, 2, seed=seed)
        back = read_hoa(aut.to_hoa())
        assert back.num_states == aut.num_states
        assert back.initial == aut.initial and back.accepting == aut.accepting
        live = Counter((e.src, e.guard, e.dst) for e in aut.edges)  # false guards too
        assert Counter((e.src, e.guard, e.dst) for e in back.edges) == live


@needs_spot
def test_spot_reads_the_same_sizes_and_language():
    import spot

    for seed in range(60):
        acceptance = "states" if seed % 2 else "edges"
        aut = random_automaton(3, 2, acceptance=acceptance, sets=1 + seed % 2, seed=seed)
        theirs = spot.automaton(aut.to_hoa())
        assert theirs.num_states() == aut.num_states
        assert theirs.num_sets() == (aut.num_sets if hasattr(aut, "num_sets") else 1)
        ours_again = read_hoa(theirs.to_str("hoa"), generalized=True)
        assert spot.are_equivalent(spot.automaton(ours_again.to_hoa()), theirs)


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"states": 0}, "states must be an int >= 1"),
        ({"states": 2.5}, "states must be an int >= 1"),
        ({"states": 3, "atoms": 27}, "give 0 to 26"),
        ({"states": 3, "atoms": "ab"}, "give a sequence of names"),
        ({"states": 3, "sets": -1}, "sets must be an int >= 0"),
        ({"states": 3, "acceptance": "both"}, "acceptance must be one of states, edges"),
        ({"states": 3, "density": -0.5}, "density must be >= 0"),
        ({"states": 3, "density": float("nan")}, "density must be >= 0"),
        ({"states": 3, "marks": 1.5}, "marks must be in [0, 1]"),
        ({"states": 3, "initial": 4}, "initial must be an int in 1..states = 3"),
        ({"states": 3, "initial": 0}, "initial must be an int in 1..states = 3"),
    ],
)
def test_bad_parameters_are_named(kwargs, message):
    with pytest.raises(ParameterError, match="random_automaton: ") as info:
        random_automaton(**kwargs)
    assert message in str(info.value)
