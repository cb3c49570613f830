"""Delayed simulation of Büchi automata and the quotient by its equivalence.

State ``r`` *delay-simulates* ``q`` (Etessami, Wilke and Schuller) when Duplicator, from
``r``, can answer every move of Spoiler from ``q`` letter by letter so that whenever
Spoiler visits an accepting state, Duplicator visits one then or later. Unlike direct
simulation, Duplicator may be late: ``r`` need not be accepting when ``q`` is. The
quotient by delayed-simulation equivalence (a class is accepting when it holds an
accepting state) has the same language, which is why it can merge states that direct
simulation keeps apart.

The game is solved on positions ``(b, q, r)``, ``b = 1`` while Duplicator owes an
accepting visit; Duplicator wins when the play is in ``b = 0`` infinitely often (a Büchi
game, the nested fixpoint ``nu Z. mu Y. (b = 0 & Cpre(Z)) | Cpre(Y)``), with the
controllable predecessor ``Cpre`` computed letter class by letter class with integer
matrix products (no BLAS).

Examples
--------
>>> from ltlcomm.omega import BuchiAutomaton, Edge, Guard
>>> t = Guard.true(("p",))
>>> aut = BuchiAutomaton(                   # 0 <-> 1 with 0 accepting, and 2 <-> 3 likewise
...     num_states=4, initial={0, 2}, accepting={0, 2}, atoms=("p",),
...     edges=[Edge(0, t, 1), Edge(1, t, 0), Edge(2, t, 3), Edge(3, t, 2), Edge(1, t, 2)])
>>> small = reduce_delayed(aut)
>>> small.num_states, small.accepts([], [set()])
(1, True)
"""

from __future__ import annotations

import numpy as np

from ltlcomm.omega.automaton import BuchiAutomaton
from ltlcomm.omega.letters import letter_classes
from ltlcomm.omega.tableau import Budget

__all__ = ["delayed_simulation", "reduce_delayed"]

_LIMIT = 4_000_000  # n^3 x letter classes above which the quotient is not tried


def _letter_matrices(aut: BuchiAutomaton, exclusive: bool) -> list[np.ndarray]:
    """One successor matrix per letter class: ``S[q, q2]`` when an edge leads there."""
    n = aut.num_states
    guards = list(dict.fromkeys(e.guard for e in aut.edges))
    letters = letter_classes(guards, aut.atoms, exclusive=exclusive)
    out = []
    for m in letters:
        s = np.zeros((n, n), dtype=np.int32)
        for e in aut.edges:
            if e.guard.evaluate_mask(m):
                s[e.src, e.dst] = 1
        out.append(s)
    return out


def _cpre(
    x: np.ndarray, succ: list[np.ndarray], nxt: np.ndarray, budget: Budget | None
) -> np.ndarray:
    """The positions ``(b, q, r)`` from which Duplicator can answer every Spoiler move
    into ``x``: ``nxt[b][q2, r2]`` is the obligation after Spoiler enters ``q2`` and
    Duplicator ``r2``."""
    n = x.shape[1]
    out = np.ones_like(x)
    q_idx = np.arange(n)[:, None]
    r_idx = np.arange(n)[None, :]
    for b in (0, 1):
        # t[q2, r2]: the position after the moves is in x
        t = x[nxt[b], q_idx, r_idx].astype(np.int32)
        for s in succ:
            if budget is not None:
                budget.check("delayed simulation")
            # answer[q2, r]: some r -> r2 on the letter with t[q2, r2]
            answer = (t @ s.T) > 0
            # bad[q, r]: some q -> q2 on the letter without an answer from r
            bad = (s @ (~answer).astype(np.int32)) > 0
            out[b] &= ~bad
    return out


def delayed_simulation(
    aut: BuchiAutomaton, *, exclusive: bool = False, budget: Budget | None = None
) -> np.ndarray:
    """The delayed simulation: ``rel[q, r]`` when ``r`` delay-simulates ``q`` (see the
    module docstring). With ``exclusive`` only exclusive letters are read.

    Examples
    --------
    >>> from ltlcomm.omega import BuchiAutomaton, Edge, Guard
    >>> t = Guard.true(("p",))
    >>> aut = BuchiAutomaton(num_states=2, initial={0}, accepting={0}, atoms=("p",),
    ...     edges=[Edge(0, t, 1), Edge(1, t, 0)])
    >>> delayed_simulation(aut).tolist()     # 1 is accepting one step late
    [[True, True], [True, True]]
    """
    n = aut.num_states
    acc = np.zeros(n, dtype=bool)
    acc[sorted(aut.accepting)] = True
    succ = _letter_matrices(aut, exclusive)
    # the obligation after the moves into (q2, r2) from obligation b
    nxt = np.zeros((2, n, n), dtype=np.int64)
    for b in (0, 1):
        owe = np.where(acc[:, None], 1, b) * np.ones((1, n), dtype=np.int64)
        nxt[b] = np.where(acc[None, :], 0, owe)
    z = np.ones((2, n, n), dtype=bool)
    zero = np.zeros((2, n, n), dtype=bool)
    zero[0] = True
    while True:  # nu Z
        target = zero & _cpre(z, succ, nxt, budget)
        y = target.copy()
        while True:  # mu Y
            y2 = target | _cpre(y, succ, nxt, budget)
            if (y2 == y).all():
                break
            y = y2
        if (y == z).all():
            break
        z = y
    # the game starts with the obligation of the first states
    start = np.where(acc[:, None] & ~acc[None, :], 1, 0)
    return np.asarray(z[start, np.arange(n)[:, None], np.arange(n)[None, :]], dtype=bool)


def reduce_delayed(
    aut: BuchiAutomaton, *, exclusive: bool = False, budget: Budget | None = None
) -> BuchiAutomaton:
    """The quotient of ``aut`` by delayed-simulation equivalence (same language; on
    exclusive words only, with ``exclusive``, and guards restricted to exclusive
    letters). A class is accepting when it holds an accepting state. Returns ``aut``
    itself when no two states are equivalent, or when the automaton is too large for
    the game (``n^3`` times the letter classes above a few million).
    """
    from ltlcomm.omega.cosimulation import _quotient

    n = aut.num_states
    if n < 2:
        return aut
    guards = list(dict.fromkeys(e.guard for e in aut.edges))
    if n**3 * len(letter_classes(guards, aut.atoms, exclusive=exclusive)) > _LIMIT:
        return aut
    rel = delayed_simulation(aut, exclusive=exclusive, budget=budget)
    eq = rel & rel.T
    cls = [-1] * n
    reps: list[int] = []
    for q in range(n):
        if cls[q] >= 0:
            continue
        for r in np.flatnonzero(eq[q]).tolist():
            if cls[r] < 0:
                cls[r] = len(reps)
        reps.append(q)
    if len(reps) == n:
        return aut
    return _quotient(aut, cls, reps, exclusive=exclusive, budget=budget)
