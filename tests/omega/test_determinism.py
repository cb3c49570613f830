from __future__ import annotations

import itertools

from ltlcomm.omega import BuchiAutomaton, Edge, Guard
from ltlcomm.omega.determinism import is_deterministic
from ltlcomm.omega.generate import random_automaton
from ltlcomm.omega.guard import exclusive_letters
from ltlcomm.omega.letters import letter_bits, letter_classes


def _by_letters(aut, exclusive: bool = False) -> bool:
    # the oracle: enumerate the letters, count the successors of every state
    letters = exclusive_letters(aut.atoms) if exclusive else range(1 << len(aut.atoms))
    if len(aut.initial) > 1:
        return False
    return all(
        len([e for e in aut.edges if e.src == q and e.guard.evaluate_mask(m)]) <= 1
        for q, m in itertools.product(range(aut.num_states), letters)
    )


def test_hand_checked():
    atoms = ("a", "b")
    a, b = Guard.parse("a", atoms), Guard.parse("b", atoms)
    aut = BuchiAutomaton(
        num_states=2,
        initial={0},
        accepting={1},
        atoms=atoms,
        edges=[Edge(0, a & ~b, 0), Edge(0, b & ~a, 1), Edge(1, Guard.true(atoms), 1)],
    )
    assert is_deterministic(aut)
    # a & b is read by no edge, but the empty letter by neither: still deterministic;
    # a | b against b overlaps on b
    overlapping = aut.replace(edges=[Edge(0, a | b, 0), Edge(0, b, 1)])
    assert not is_deterministic(overlapping)
    # on exclusive letters, a and b never hold together
    both = aut.replace(edges=[Edge(0, a, 0), Edge(0, b, 1)])
    assert not is_deterministic(both) and is_deterministic(both, exclusive=True)


def test_against_letter_enumeration_on_random_automata():
    seen = {True: 0, False: 0}
    for seed in range(300):
        aut = random_automaton(
            2 + seed % 5,
            2 + seed % 2,
            density=(0.15, 0.3, 0.5)[seed % 3],
            seed=seed,
            initial=1 + (seed % 7 == 0),
        )
        for exclusive in (False, True):
            got = is_deterministic(aut, exclusive=exclusive)
            assert got == _by_letters(aut, exclusive), (seed, exclusive)
            seen[got] += 1
    assert min(seen.values()) >= 50


def test_remembered_answers_follow_the_automaton():
    # the answers are remembered by identity: automata made and dropped one after the
    # other (their ids are reused) and each asked several times, exclusive or not, get
    # the oracle's answer every time
    from ltlcomm.omega import determinism

    seen = {True: 0, False: 0}
    for seed in range(300):
        aut = random_automaton(
            2 + seed % 4, 2, density=(0.15, 0.3, 0.5)[seed % 3], seed=seed, initial=1
        )
        for exclusive in (False, True, False, True):
            got = is_deterministic(aut, exclusive=exclusive)
            assert got == _by_letters(aut, exclusive), (seed, exclusive)
            seen[got] += 1
            # and the letter sets, for a deterministic automaton: those of its guards
            sets = determinism.deterministic_letter_sets(aut, exclusive=exclusive)
            assert (sets is not None) == got
            if sets is not None:
                guards = list(dict.fromkeys(e.guard for e in aut.edges))
                letters = letter_classes(guards, aut.atoms, exclusive=exclusive)
                assert sets == letter_bits(guards, letters), (seed, exclusive)
        assert len(determinism._KNOWN) <= determinism._REMEMBERED
        assert len(determinism._ANSWERS) <= determinism._REMEMBERED
    assert min(seen.values()) >= 100


def test_the_cube_wise_answer_agrees_with_the_letters(with_and_without):
    # the cubes decide first on automata with few edges: with and without that, the
    # oracle's answer, exclusive or not; the cube-wise check says yes, no, and "too many
    # cubes" on many automata (guards of several cubes: unions of random guards)
    import numpy as np

    from ltlcomm.omega import determinism

    rng = np.random.default_rng(3)
    answers: dict[object, int] = {True: 0, False: 0, None: 0}
    for seed in range(400):
        aut = random_automaton(
            1 + seed % 5,
            2 + seed % 3,
            density=(0.15, 0.4, 1.6)[seed % 3],
            seed=seed,
            initial=1,
        )
        if seed % 4 == 3:  # complete: one edge per minterm (16 of them over 4 atoms)
            atoms = aut.atoms
            full = (1 << len(atoms)) - 1
            aut = aut.replace(
                edges=[
                    Edge(q, Guard(((m, full & ~m),), atoms), int(rng.integers(aut.num_states)))
                    for q in range(aut.num_states)
                    for m in range(full + 1)
                ]
            )
        elif seed % 2:  # unions of two guards: more cubes, overlaps inside a state
            edges = list(aut.edges)
            pick = rng.integers(0, max(1, len(edges)), size=len(edges))
            unions = [
                Edge(e.src, e.guard | edges[j].guard, e.dst)
                for e, j in zip(edges, pick, strict=True)
            ]
            aut = aut.replace(edges=unions)
        for exclusive in (False, True):
            fast, slow, calls = with_and_without(
                determinism,
                "_disjoint_cubes",
                lambda aut: None,
                lambda aut=aut, exclusive=exclusive: (
                    determinism._KNOWN.clear()
                    or determinism._ANSWERS.clear()
                    or is_deterministic(aut, exclusive=exclusive)
                ),
            )
            assert fast == slow == _by_letters(aut, exclusive), (seed, exclusive)
            for answer in calls:
                answers[answer] += 1
    assert min(answers.values()) >= 30, answers
