"""A waiting initial state for the automaton of a pure eventuality.

A formula ``f`` is a *pure eventuality* when ``f == F f`` (``F x``, ``G F x``, ``F G x``,
their conjunctions and disjunctions, ...): a word satisfies it exactly when some suffix
does, so ``L(f) = Σ* · L(f)``. For an automaton ``A`` of such a formula,
:func:`with_waiting_state` adds a fresh, non-accepting initial state ``w`` that loops on
``true`` and also has every edge of the old initial states; ``w`` is the only initial
state and has no other incoming edge. A run from ``w`` loops ``n`` times, then continues
as a run of ``A`` on the word's ``n``-th suffix (staying in ``w`` forever is rejecting,
``w`` being non-accepting), so the new automaton accepts ``Σ* · L(A) = L(f)``.

The point is what simulation does next: ``w`` simulates every state that waits on
``true`` for the initial states' futures, such as the state ``F G p2`` beside the initial
state of ``G F p1 | F G p2``; the little-brother rule removes the edges into them and
the old initial states become unreachable. The tableau gives 5 states for that formula;
with the waiting state and :func:`~ltlcomm.omega.cosimulation.reduce_iterated`, 4.

Examples
--------
>>> from ltlcomm.omega import BuchiAutomaton, Edge, Guard
>>> atoms = ("a",)
>>> t, a = Guard.true(atoms), Guard.parse("a", atoms)
>>> fa = BuchiAutomaton(                      # F a: 0 -true-> 0, 0 -a-> 1, 1 -true-> 1
...     num_states=2, initial={0}, accepting={1}, atoms=atoms,
...     edges=[Edge(0, t, 0), Edge(0, a, 1), Edge(1, t, 1)])
>>> w = with_waiting_state(fa)
>>> sorted(w.initial), sorted(w.accepting), w.num_states
([2], [1], 3)
>>> w.accepts([set()], [{"a"}]), w.accepts([], [set()])
(True, False)
"""

from __future__ import annotations

from ltlcomm.omega.automaton import BuchiAutomaton, Edge
from ltlcomm.omega.guard import Guard, exclusive_letters

__all__ = ["loops_everywhere", "waits_already", "with_waiting_state"]


def with_waiting_state(aut: BuchiAutomaton) -> BuchiAutomaton:
    """``aut`` with a fresh non-accepting initial state that loops on ``true``.

    The new state (the last one, ``aut.num_states``) is the only initial state; its
    edges are a ``true`` self-loop and a copy of every edge leaving an old initial state.
    The result accepts ``Σ* · L(aut)`` (the words with a suffix in ``L(aut)``): the same
    language when ``aut`` is the automaton of a pure eventuality (``f == F f``).

    Parameters
    ----------
    aut
        A Büchi automaton.

    Returns
    -------
    BuchiAutomaton
        ``aut.num_states + 1`` states; names and metadata are dropped.
    """
    w = aut.num_states
    copies = [Edge(w, e.guard, e.dst) for e in aut.edges if e.src in aut.initial]
    return BuchiAutomaton(
        num_states=w + 1,
        initial={w},
        edges=[*aut.edges, *copies, Edge(w, Guard.true(aut.atoms), w)],
        accepting=aut.accepting,
        atoms=aut.atoms,
    )


def loops_everywhere(aut: BuchiAutomaton, *, exclusive: bool = False) -> frozenset[int]:
    """The states with a self-loop that every letter takes (every exclusive letter, with
    ``exclusive``).

    Examples
    --------
    >>> from ltlcomm.omega import translate
    >>> sorted(loops_everywhere(translate("a U G b", "tableau")))
    []
    >>> sorted(loops_everywhere(translate("F a", "tableau")))
    [1]
    """
    letters = exclusive_letters(aut.atoms) if exclusive else None
    full = (1 << len(aut.atoms)) - 1

    def everywhere(g: Guard) -> bool:
        if letters is not None:
            return all(g.evaluate_mask(m) for m in letters)
        # a letter the guard misses shows it is not true: the empty and the full letter
        # first (is_true looks for a cube of the complement: 17 µs on p1 | p2 | p3 | p4,
        # whose loop misses the empty letter)
        return g.evaluate_mask(0) and g.evaluate_mask(full) and g.is_true

    return frozenset(e.src for e in aut.edges if e.src == e.dst and everywhere(e.guard))


def waits_already(aut: BuchiAutomaton, *, exclusive: bool = False) -> bool:
    """True when an initial state loops on every letter (every exclusive letter, with
    ``exclusive``): it then simulates the state :func:`with_waiting_state` would add,
    which can remove nothing.

    Examples
    --------
    >>> from ltlcomm.omega import translate
    >>> gf = translate("G F a", "tableau")
    >>> waits_already(gf), waits_already(with_waiting_state(gf))
    (False, True)
    """
    return bool(loops_everywhere(aut, exclusive=exclusive) & aut.initial)
