"""Determinism: at most one initial state and at most one successor per letter.

Decided on letter bitsets: the guards' letter classes (:func:`~ltlcomm.omega.letters.
letter_classes`) are such that two guards share a letter exactly when their sets of
classes meet, so a state is deterministic when the sets of its edges are pairwise disjoint.

Examples
--------
>>> from ltlcomm.omega import BuchiAutomaton, Edge, Guard
>>> t, p = Guard.true(("p",)), Guard.parse("p", ("p",))
>>> is_deterministic(BuchiAutomaton(num_states=2, initial={0}, accepting={1},
...     atoms=("p",), edges=[Edge(0, t, 0), Edge(0, p, 1)]))
False
>>> is_deterministic(BuchiAutomaton(num_states=2, initial={0}, accepting={1},
...     atoms=("p",), edges=[Edge(0, ~p, 0), Edge(0, p, 1)]))
True
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any, TypeVar

from ltlcomm.omega.automaton import BuchiAutomaton, GeneralizedBuchiAutomaton
from ltlcomm.omega.guard import Guard
from ltlcomm.omega.letters import letter_bits, letter_classes

__all__ = ["deterministic_letter_sets", "is_deterministic"]


def is_deterministic(
    aut: BuchiAutomaton | GeneralizedBuchiAutomaton, *, exclusive: bool = False
) -> bool:
    """Whether ``aut`` has at most one initial state and, from every state, pairwise
    disjoint guards (at most one successor per letter; per exclusive letter, with
    ``exclusive``).

    The answers for the last few automata are remembered by identity (automata are
    immutable): the stages of a translation ask up to six times about the same few.

    With few edges the cubes decide first, without letter classes (15 µs of the
    two-state automaton of ``G F(p1 | ... | p4)``; :func:`_disjoint_cubes`): on the whole
    alphabet, so that a yes holds for the exclusive letters too, and a no is the answer
    without ``exclusive``."""
    return _remembered(_ANSWERS, aut, exclusive, _decided)


def _decided(aut: BuchiAutomaton | GeneralizedBuchiAutomaton, exclusive: bool) -> bool:
    """:func:`is_deterministic`, not remembered."""
    if len(aut.initial) > 1:
        return False
    quick = _disjoint_cubes(aut)
    if quick is not None and (quick or not exclusive):
        return quick
    return deterministic_letter_sets(aut, exclusive=exclusive) is not None


_CUBE_PAIRS = 64  # the pairs of cubes _disjoint_cubes compares at most


def _disjoint_cubes(aut: BuchiAutomaton | GeneralizedBuchiAutomaton) -> bool | None:
    """Whether the guards of every state's edges are pairwise disjoint (on the whole
    alphabet), compared cube by cube: two cubes share a letter exactly when no atom is
    positive in one and negative in the other (a guard's cubes are satisfiable, the
    contradictory ones dropped when it is built). None when that would compare more than
    ``_CUBE_PAIRS`` pairs of cubes."""
    left = _CUBE_PAIRS
    seen: dict[int, list[tuple[tuple[int, int], ...]]] = {}
    for e in aut.edges:
        cubes = e.guard.cubes
        if not cubes:
            continue
        others = seen.setdefault(e.src, [])
        for other in others:
            left -= len(cubes) * len(other)
            if left < 0:
                return None
            for p1, n1 in cubes:
                for p2, n2 in other:
                    if not (p1 & n2 or p2 & n1):
                        return False
        others.append(cubes)
    return True


def deterministic_letter_sets(
    aut: BuchiAutomaton | GeneralizedBuchiAutomaton, *, exclusive: bool = False
) -> dict[Guard, int] | None:
    """For a deterministic ``aut`` (see :func:`is_deterministic`), each guard's set of
    letter classes (:func:`~ltlcomm.omega.letters.letter_bits` over
    :func:`~ltlcomm.omega.letters.letter_classes` of the guards); None when ``aut`` is
    not deterministic. Remembered as :func:`is_deterministic`'s answers are: the
    dictionary is shared, not to be modified."""
    return _remembered(_KNOWN, aut, exclusive, _letter_sets)


_REMEMBERED = 16

R = TypeVar("R")


def _remembered(
    cache: dict[tuple[int, bool], tuple[Any, R]],
    aut: BuchiAutomaton | GeneralizedBuchiAutomaton,
    exclusive: bool,
    compute: Callable[[BuchiAutomaton | GeneralizedBuchiAutomaton, bool], R],
) -> R:
    """``compute(aut, exclusive)``, remembered in ``cache`` by the automaton's identity
    (the last :data:`_REMEMBERED` answers); the automaton is kept with its answer, so that
    its id is not reused meanwhile."""
    key = (id(aut), exclusive)
    known = cache.get(key)
    if known is not None and known[0] is aut:
        return known[1]
    answer = compute(aut, exclusive)
    if len(cache) >= _REMEMBERED:
        cache.clear()
    cache[key] = (aut, answer)
    return answer


_ANSWERS: dict[tuple[int, bool], tuple[BuchiAutomaton | GeneralizedBuchiAutomaton, bool]] = {}
_KNOWN: dict[
    tuple[int, bool],
    tuple[BuchiAutomaton | GeneralizedBuchiAutomaton, dict[Guard, int] | None],
] = {}


def _letter_sets(
    aut: BuchiAutomaton | GeneralizedBuchiAutomaton, exclusive: bool
) -> dict[Guard, int] | None:
    if len(aut.initial) > 1:
        return None
    guards = list(dict.fromkeys(e.guard for e in aut.edges))
    bits = letter_bits(guards, letter_classes(guards, aut.atoms, exclusive=exclusive))
    read: dict[int, int] = {}
    for e in aut.edges:
        b = bits[e.guard]
        seen = read.get(e.src, 0)
        if seen & b:
            return None
        read[e.src] = seen | b
    return bits
