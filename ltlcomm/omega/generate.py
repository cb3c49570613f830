"""Random Büchi automata, for tests and benchmarks (in the spirit of Spot's ``randaut``).

:func:`random_automaton` draws an automaton with a given number of states and atoms: each
state gets a Poisson number of edges (mean ``density * states``) to uniformly drawn
targets, each edge a random guard, and acceptance marks on states or on edges. The
distribution deliberately includes the corner cases readers and algorithms trip on: states
without edges, unreachable states, several initial states, parallel edges, ``true`` and
``false`` guards, and no accepting state at all.

Examples
--------
>>> aut = random_automaton(3, 2, seed=7)
>>> aut.num_states, aut.atoms
(3, ('a', 'b'))
>>> aut == random_automaton(3, 2, seed=7)  # one automaton per seed
True
"""

from __future__ import annotations

import string
from collections.abc import Sequence
from typing import Literal

import numpy as np

from ltlcomm.errors import ParameterError
from ltlcomm.omega.automaton import BuchiAutomaton, Edge, GeneralizedBuchiAutomaton
from ltlcomm.omega.guard import Cube, Guard

__all__ = ["ACCEPTANCE_KINDS", "random_automaton"]

ACCEPTANCE_KINDS = ("states", "edges")
"""Where :func:`random_automaton` puts acceptance marks."""

TRUE_GUARD = 0.10
"""Probability that a guard is ``true``."""
FALSE_GUARD = 0.03
"""Probability that a guard is ``false`` (an edge no letter takes)."""
LITERAL = 0.35
"""In a cube, the probability that an atom occurs positively (and, again, negated)."""


def _atom_names(atoms: int | Sequence[str]) -> tuple[str, ...]:
    if isinstance(atoms, bool):
        raise ParameterError(f"random_automaton: atoms must be an int or names, got {atoms!r}")
    if isinstance(atoms, int):
        if not 0 <= atoms <= len(string.ascii_lowercase):
            raise ParameterError(
                f"random_automaton: atoms = {atoms}; give 0 to 26 (named a, b, ...) or a "
                "sequence of names"
            )
        return tuple(string.ascii_lowercase[:atoms])
    if isinstance(atoms, str):
        raise ParameterError(
            f"random_automaton: atoms is the string {atoms!r}; give a sequence of names, "
            f"e.g. {tuple(atoms)!r}"
        )
    return tuple(atoms)


def _check(states: int, density: float, acceptance: str, sets: int, marks: float) -> None:
    def whole(value: object) -> bool:
        return isinstance(value, int) and not isinstance(value, bool)

    if not whole(states) or states < 1:
        raise ParameterError(f"random_automaton: states must be an int >= 1, got {states!r}")
    if not whole(sets) or sets < 0:
        raise ParameterError(f"random_automaton: sets must be an int >= 0, got {sets!r}")
    if acceptance not in ACCEPTANCE_KINDS:
        raise ParameterError(
            f"random_automaton: acceptance must be one of {', '.join(ACCEPTANCE_KINDS)}, got "
            f"{acceptance!r}"
        )
    if not density >= 0:  # also refuses NaN
        raise ParameterError(f"random_automaton: density must be >= 0, got {density!r}")
    if not 0 <= marks <= 1:
        raise ParameterError(f"random_automaton: marks must be in [0, 1], got {marks!r}")


def _guard(rng: np.random.Generator, atoms: tuple[str, ...]) -> Guard:
    x = rng.random()
    if x < TRUE_GUARD:
        return Guard.true(atoms)
    if x < TRUE_GUARD + FALSE_GUARD:
        return Guard.false(atoms)
    cubes: list[Cube] = []
    for _ in range(int(rng.integers(1, 3))):  # one or two cubes
        pos = neg = 0
        for i in range(len(atoms)):
            y = rng.random()
            if y < LITERAL:
                pos |= 1 << i
            elif y < 2 * LITERAL:
                neg |= 1 << i
        cubes.append((pos, neg))
    return Guard(tuple(cubes), atoms)


def _mark_set(rng: np.random.Generator, sets: int, marks: float) -> frozenset[int]:
    return frozenset(int(i) for i in np.flatnonzero(rng.random(sets) < marks))


def random_automaton(
    states: int,
    atoms: int | Sequence[str] = 2,
    *,
    density: float = 0.5,
    acceptance: Literal["states", "edges"] = "states",
    sets: int = 1,
    marks: float = 0.5,
    initial: int = 1,
    seed: np.random.Generator | int | None = None,
) -> BuchiAutomaton | GeneralizedBuchiAutomaton:
    """A random automaton with ``states`` states over ``atoms``.

    Parameters
    ----------
    states
        The number of states, at least 1; all of them are kept, reachable or not.
    atoms
        The atomic propositions: a count (named ``a``, ``b``, ...) or the names.
    density
        The expected number of edges per state divided by ``states``: each state gets a
        Poisson(``density * states``) number of edges, so states without edges occur.
        Targets are uniform (parallel edges allowed); a guard is ``true`` with probability
        0.10, ``false`` with 0.03, else one or two cubes in which each atom occurs
        positively or negated with probability 0.35 each.
    acceptance
        ``"states"``: each state carries each mark with probability ``marks``
        (state-based); ``"edges"``: each edge does (transition-based).
    sets
        The number of acceptance sets (generalized Büchi when more than 1).
    marks
        The probability of each mark on each state or edge.
    initial
        The number of initial states, drawn uniformly without replacement (at most
        ``states``).
    seed
        A :class:`numpy.random.Generator` (drawn from, so successive calls differ), an
        int or None (a fresh generator).

    Returns
    -------
    BuchiAutomaton | GeneralizedBuchiAutomaton
        A :class:`BuchiAutomaton` for ``acceptance="states"`` with one set; otherwise a
        :class:`GeneralizedBuchiAutomaton` with ``sets`` sets (state marks are carried by
        the state's outgoing edges). ``metadata["backend"]`` is ``"random"``. Its
        :meth:`~BuchiAutomaton.to_hoa` text is the input for other tools.

    Raises
    ------
    ParameterError
        A count below its minimum, an unknown acceptance kind, a negative density, or a
        mark probability outside [0, 1].

    Examples
    --------
    >>> import numpy as np
    >>> rng = np.random.default_rng(2026)
    >>> a = random_automaton(4, ["p", "q"], acceptance="edges", sets=2, seed=rng)
    >>> type(a).__name__, a.num_states, a.num_sets, a.atoms
    ('GeneralizedBuchiAutomaton', 4, 2, ('p', 'q'))
    >>> b = random_automaton(4, ["p", "q"], acceptance="edges", sets=2, seed=rng)
    >>> a == b  # the generator moved on
    False
    >>> random_automaton(5, 1, initial=2, seed=0).initial
    frozenset({3, 4})
    """
    names = _atom_names(atoms)
    _check(states, density, acceptance, sets, marks)
    if isinstance(initial, bool) or not isinstance(initial, int) or not 1 <= initial <= states:
        raise ParameterError(
            f"random_automaton: initial must be an int in 1..states = {states}, got {initial!r}"
        )
    rng = np.random.default_rng(seed)
    starts = {int(q) for q in rng.choice(states, size=initial, replace=False)}
    state_marks = [
        _mark_set(rng, sets, marks) if acceptance == "states" else frozenset()
        for _ in range(states)
    ]
    edges: list[Edge] = []
    edge_marks: list[frozenset[int]] = []
    for q in range(states):
        for _ in range(int(rng.poisson(density * states))):
            edges.append(Edge(q, _guard(rng, names), int(rng.integers(states))))
            own = _mark_set(rng, sets, marks) if acceptance == "edges" else frozenset()
            edge_marks.append(state_marks[q] | own)
    meta = {"backend": "random"}
    if acceptance == "states" and sets == 1:
        accepting = [q for q in range(states) if state_marks[q]]
        return BuchiAutomaton(
            num_states=states,
            initial=starts,
            edges=edges,
            accepting=accepting,
            atoms=names,
            metadata=meta,
        )
    return GeneralizedBuchiAutomaton(
        num_states=states,
        initial=starts,
        edges=edges,
        marks=edge_marks,
        num_sets=sets,
        atoms=names,
        metadata=meta,
    )
