"""Backward (reverse) direct simulation and the iterated forward/backward reduction.

State ``r`` *backward-simulates* ``q`` when ``r`` is initial if ``q`` is, accepting if
``q`` is (for a Büchi automaton), and every edge ``p -> q`` is answered by an edge
``p' -> r`` on the same letter, carrying at least the same marks, from a state ``p'``
that again backward-simulates ``p``. It is the direct simulation of the reversed
automaton restricted to pairs that respect the initial states (Somenzi and Bloem's
reverse simulation).

Merging states that backward-simulate each other keeps the language: every finite run of
the quotient is matched by a run of the automaton ending in any state that
backward-simulates the quotient's current class, with at least the same marks at every
step, and König's lemma turns these finite runs into an infinite one. Backward merging
finds states that forward simulation cannot: states with the same past but different
futures, such as the waiting states ``F G a1 & G F b1`` and ``F G a2 & G F b2`` of the
tableau of ``(F G a1 & G F b1) | (F G a2 & G F b2)``, which both loop on ``true`` behind
the initial state. After such a merge, forward simulation often finds new pairs, hence
:func:`reduce_iterated`.

Examples
--------
>>> from ltlcomm.omega import BuchiAutomaton, Edge, Guard
>>> atoms = ("a", "b")
>>> t, a, b = (Guard.parse(x, atoms) for x in ("true", "a", "b"))
>>> aut = BuchiAutomaton(                      # F G a | F G b with two waiting states
...     num_states=5, initial={0}, accepting={3, 4}, atoms=atoms,
...     edges=[Edge(0, t, 1), Edge(0, t, 2), Edge(1, t, 1), Edge(2, t, 2),
...            Edge(1, a, 3), Edge(2, b, 4), Edge(3, a, 3), Edge(4, b, 4)])
>>> bw = backward_simulation(aut)
>>> bool(bw[1] >> 2 & 1 and bw[2] >> 1 & 1)     # 1 and 2 have the same past
True
>>> small = reduce_iterated(aut)              # 1 and 2 merged
>>> small.num_states, small.accepts([{"b"}], [{"a"}]), small.accepts([], [{"a"}, {"b"}])
(4, True, False)
"""

from __future__ import annotations

from typing import Any, TypeVar

from ltlcomm.omega.automaton import BuchiAutomaton, Edge, GeneralizedBuchiAutomaton
from ltlcomm.omega.determinism import is_deterministic
from ltlcomm.omega.exclusive import restrict_exclusive
from ltlcomm.omega.guard import Guard
from ltlcomm.omega.simulation import (
    _Start,
    minimized,
    mutual_classes,
    quotient_automaton,
    reduce_simulation,
)
from ltlcomm.omega.tableau import Budget
from ltlcomm.omega.trim import trim

__all__ = ["backward_simulation", "reduce_cosimulation", "reduce_iterated"]

A = TypeVar("A", BuchiAutomaton, GeneralizedBuchiAutomaton)


def _reversed(aut: BuchiAutomaton | GeneralizedBuchiAutomaton) -> Any:
    """The automaton with every edge turned around (same marks, same accepting states)."""
    edges = [Edge(e.dst, e.guard, e.src) for e in aut.edges]
    if isinstance(aut, GeneralizedBuchiAutomaton):
        return GeneralizedBuchiAutomaton(
            num_states=aut.num_states,
            initial=aut.initial,
            edges=edges,
            marks=aut.marks,
            num_sets=aut.num_sets,
            atoms=aut.atoms,
        )
    # A Büchi automaton's edge "carries" the acceptance of its source: reversed, of its
    # target, which the state condition (accepting only by accepting) already implies.
    return BuchiAutomaton(
        num_states=aut.num_states,
        initial=aut.initial,
        edges=edges,
        accepting=aut.accepting,
        atoms=aut.atoms,
    )


def backward_simulation(
    aut: BuchiAutomaton | GeneralizedBuchiAutomaton,
    *,
    exclusive: bool = False,
    budget: Budget | None = None,
) -> list[int]:
    """The backward direct simulation: ``bw[q]`` is the bitset of the states that
    backward-simulate ``q`` (``q`` itself included); see the module docstring. With
    ``exclusive`` only the exclusive letters are read.

    Examples
    --------
    >>> from ltlcomm.omega import BuchiAutomaton, Edge, Guard
    >>> t = Guard.true(("p",))
    >>> aut = BuchiAutomaton(num_states=2, initial={0}, accepting={0, 1}, atoms=("p",),
    ...     edges=[Edge(0, t, 0), Edge(0, t, 1), Edge(1, t, 1)])
    >>> [bin(x) for x in backward_simulation(aut)]    # 0 is initial, 1 is not
    ['0b1', '0b11']
    """
    n = aut.num_states
    if n == 0:
        return []
    if budget is not None:
        budget.check("direct simulation")
    return _backward_start(aut, exclusive).relation(budget)


def _backward_start(aut: BuchiAutomaton | GeneralizedBuchiAutomaton, exclusive: bool) -> _Start:
    """The start of the backward simulation's refinement: the reversed automaton, within
    the pairs that respect the initial states."""
    n = aut.num_states
    init = sum(1 << q for q in aut.initial)
    everything = (1 << n) - 1
    within = [init if q in aut.initial else everything for q in range(n)]
    return _Start(_reversed(aut), exclusive, within)


def _mutual_pair(rel: list[int]) -> bool:
    """Whether two distinct states are related both ways by ``rel`` (row bitsets)."""
    for q, row in enumerate(rel):
        later = row >> (q + 1)  # the states r > q that rel[q] holds
        while later:
            low = later & -later
            later ^= low
            if rel[q + low.bit_length()] >> q & 1:
                return True
    return False


def _marks_of(aut: BuchiAutomaton | GeneralizedBuchiAutomaton) -> list[int]:
    if isinstance(aut, GeneralizedBuchiAutomaton):
        return [sum(1 << x for x in m) for m in aut.marks]
    return [0] * len(aut.edges)


def reduce_cosimulation(aut: A, *, exclusive: bool = False, budget: Budget | None = None) -> A:
    """The quotient of ``aut`` by backward-simulation equivalence (the same language; on
    exclusive words only, with ``exclusive``, and then the guards are restricted to
    exclusive letters). Returns ``aut`` itself when no two states are equivalent (and,
    with ``exclusive``, every guard already reads exclusive letters only).

    Examples
    --------
    >>> from ltlcomm.omega import BuchiAutomaton, Edge, Guard
    >>> t, p = Guard.true(("p",)), Guard.parse("p", ("p",))
    >>> aut = BuchiAutomaton(num_states=3, initial={0}, accepting={1, 2}, atoms=("p",),
    ...     edges=[Edge(0, p, 1), Edge(0, p, 2), Edge(1, p, 1), Edge(2, p, 2),
    ...            Edge(1, ~p, 0), Edge(2, ~p, 0)])
    >>> small = reduce_cosimulation(aut)    # 1 and 2 have the same past
    >>> small.num_states, small.accepts([], [{"p"}, set()]), small.accepts([], [set()])
    (2, True, False)
    """
    n = aut.num_states
    if n == 0 or _one_state(aut, exclusive):
        # one state: no two states to merge (the exits below would say so after a
        # determinism check or a refinement step: 6 µs of G p1 & ... & G p4); with
        # ``exclusive`` the guards may still need restricting (the quotient does it)
        return aut
    if _deterministic_and_reachable(aut, exclusive) and (
        not exclusive or all(e.guard == e.guard.restrict_exclusive() for e in aut.edges)
    ):
        return aut  # every state has its own past: nothing to merge
    if budget is not None:
        budget.check("direct simulation")
    start = _backward_start(aut, exclusive)
    if not _mutual_pair(start.first()) and (
        not exclusive or all(e.guard == e.guard.restrict_exclusive() for e in aut.edges)
    ):
        # the first refinement step (states entered on the same letters with the same
        # marks) already separates every two states: nothing to merge. So on the
        # automata of Q(k), where the refinement was 3 ms of Q(4)'s 25 ms
        return aut
    bw = start.relation(budget)
    cls, reps = mutual_classes(bw)
    if len(reps) == n and (
        not exclusive or all(e.guard == e.guard.restrict_exclusive() for e in aut.edges)
    ):
        return aut
    return _quotient(aut, cls, reps, exclusive=exclusive, budget=budget)


def _one_state(aut: BuchiAutomaton | GeneralizedBuchiAutomaton, exclusive: bool) -> bool:
    """Whether :func:`reduce_cosimulation` returns ``aut`` at once for having one state
    (with ``exclusive`` the quotient may still restrict the guards)."""
    return aut.num_states == 1 and not exclusive


def _deterministic_and_reachable(
    aut: BuchiAutomaton | GeneralizedBuchiAutomaton, exclusive: bool
) -> bool:
    """Whether ``aut`` is deterministic (one initial state; on exclusive letters, with
    ``exclusive``) and every state is reachable. Then no two states backward-simulate
    each other: a word leading to ``q`` leads nowhere else, and a backward simulation of
    ``q`` by ``r`` would match the run on it by a run from an initial state ending in
    ``r``."""
    if len(aut.initial) != 1 or not is_deterministic(aut, exclusive=exclusive):
        return False
    succ: list[list[int]] = [[] for _ in range(aut.num_states)]
    for e in aut.edges:
        if e.guard.cubes:
            succ[e.src].append(e.dst)
    reached = set(aut.initial)
    stack = list(reached)
    while stack:
        for d in succ[stack.pop()]:
            if d not in reached:
                reached.add(d)
                stack.append(d)
    return len(reached) == aut.num_states


def _quotient(
    aut: A, cls: list[int], reps: list[int], *, exclusive: bool, budget: Budget | None
) -> A:
    """The automaton on the classes ``cls`` (represented by ``reps``): one edge per
    (class, class, marks) with the union of the guards."""
    marks = _marks_of(aut)
    merged: dict[tuple[int, int, int], list[Guard]] = {}
    for k, e in enumerate(aut.edges):
        merged.setdefault((cls[e.src], cls[e.dst], marks[k]), []).append(e.guard)
    edges: list[tuple[int, Guard, int]] = []
    edge_marks: list[int] = []
    for k, ((c, d, mk), gs) in enumerate(merged.items()):
        if budget is not None and k % 64 == 0:
            budget.check("the backward-simulation quotient")
        g = gs[0]
        for h in gs[1:]:
            g = g | h
        g = minimized(g) if len(gs) > 1 else g
        if exclusive:
            g = g.restrict_exclusive()
        if g.is_false:
            continue
        edges.append((c, g, d))
        edge_marks.append(mk)
    initial = {cls[q] for q in aut.initial}
    return quotient_automaton(aut, cls, reps, initial, edges, edge_marks)


def reduce_iterated(
    aut: A,
    *,
    exclusive: bool = False,
    max_rounds: int = 6,
    budget: Budget | None = None,
    trimmed: bool = False,
) -> A:
    """Trim, then alternate forward direct-simulation reduction (quotient and little
    brothers, :func:`~ltlcomm.omega.simulation.reduce_simulation`) and the
    backward-simulation quotient, trimming after each, until neither removes a state or
    an edge (at most ``max_rounds`` rounds of both).

    The language is unchanged (on exclusive words only, with ``exclusive``). A
    ``budget`` is checked in every stage. With ``trimmed`` (and without ``exclusive``)
    the caller knows ``trim(aut)`` to be ``aut`` itself, and the first trim is skipped
    (the pipeline's degeneralization of a trimmed automaton is trimmed:
    :func:`~ltlcomm.omega.degeneralize.degeneralize`).
    """
    if exclusive:
        aut = restrict_exclusive(aut)
    elif not trimmed:
        aut = trim(aut)
    stages = (reduce_simulation, reduce_cosimulation)
    clean = 0  # how many stages in a row removed no state and no edge
    for k in range(2 * max_rounds):
        smaller = stages[k % 2](aut, exclusive=exclusive, budget=budget)
        if smaller is aut and k % 2 == 1:
            # the backward stage kept its input, the forward stage's output, trimmed (or
            # its trimmed input, kept too): the forward stage would keep it again
            # (:func:`~ltlcomm.omega.simulation.reduce_simulation` is idempotent after
            # trimming), and the loop would end there with this automaton
            break
        if smaller is not aut:
            smaller = trim(smaller)
        if (smaller.num_states, len(smaller.edges)) == (aut.num_states, len(aut.edges)):
            clean += 1
        else:
            clean = 0
        aut = smaller
        if clean == 2:  # neither stage finds more to remove
            break
    return aut
