"""Language inclusion and equivalence of Büchi automata, with a witness word.

``L(b) ⊆ L(a)`` holds iff the intersection of ``b`` with the complement of ``a`` is
empty; a word of that intersection is a witness against inclusion. The functions here
build exactly that (:func:`~ltlcomm.omega.complement.complement`, then
:func:`~ltlcomm.omega.product.intersection` and
:func:`~ltlcomm.omega.emptiness.accepting_lasso`), after the cheap answers: an empty
side needs no complement, and neither do structurally equal automata or a pair where
``b`` directly simulates ``a`` (every initial state of ``a`` is simulated by one of
``b``, which implies ``L(a) ⊆ L(b)``). The argument order
of :func:`contains` is Spot's: ``contains(a, b)`` asks whether ``a`` contains ``b``.

Words range over the letters of the union of both automata's atoms; an atom that an
automaton does not mention does not matter to it.

Examples
--------
>>> from ltlcomm.omega import translate
>>> gf_a, gf_ab = translate("G F a", "tableau"), translate("G F (a & b)", "tableau")
>>> contains(gf_a, gf_ab), contains(gf_ab, gf_a)
(True, False)
>>> prefix, cycle = difference_word(gf_a, gf_ab)
>>> gf_a.accepts(prefix, cycle), gf_ab.accepts(prefix, cycle)
(True, False)
"""

from __future__ import annotations

from ltlcomm.omega.automaton import BuchiAutomaton, Edge, GeneralizedBuchiAutomaton, Lasso
from ltlcomm.omega.complement import complement

__all__ = ["are_equivalent", "contains", "difference_word"]

Automaton = BuchiAutomaton | GeneralizedBuchiAutomaton


_SIMULATION_LIMIT = 400  # states of a and b together, for the simulation shortcut


def _simulated(a: Automaton, b: Automaton) -> bool:
    """Whether every initial state of ``a`` is directly simulated by an initial state of
    ``b`` (in their disjoint union): a sufficient condition for ``L(a) ⊆ L(b)``."""
    from ltlcomm.omega.degeneralize import degeneralize
    from ltlcomm.omega.simulation import direct_simulation

    ba = degeneralize(a) if isinstance(a, GeneralizedBuchiAutomaton) else a
    bb = degeneralize(b) if isinstance(b, GeneralizedBuchiAutomaton) else b
    na = ba.num_states
    if na + bb.num_states > _SIMULATION_LIMIT:
        return False
    atoms = ba.atoms + tuple(x for x in bb.atoms if x not in ba.atoms)
    edges = [Edge(e.src, e.guard.with_atoms(atoms), e.dst) for e in ba.edges]
    edges += [Edge(na + e.src, e.guard.with_atoms(atoms), na + e.dst) for e in bb.edges]
    union = BuchiAutomaton(
        num_states=na + bb.num_states,
        initial=set(ba.initial) | {na + q for q in bb.initial},
        edges=edges,
        accepting=set(ba.accepting) | {na + q for q in bb.accepting},
        atoms=atoms,
    )
    sim = direct_simulation(union)
    from_b = sum(1 << (na + q) for q in bb.initial)
    return all(sim[q] & from_b for q in ba.initial)


def difference_word(
    a: Automaton, b: Automaton, *, backend: str = "builtin", max_states: int = 20_000
) -> Lasso | None:
    """A lasso word accepted by ``a`` and rejected by ``b``, or None when there is none.

    Parameters
    ----------
    a, b
        Büchi or generalized Büchi automata (their atoms may differ).
    backend, max_states
        How ``b`` is complemented, see :func:`~ltlcomm.omega.complement.complement`.

    Returns
    -------
    tuple or None
        ``(prefix, cycle)``, tuples of letters (frozensets of atom names); the word is
        a shortest accepted lasso of ``a ∩ complement(b)`` (see
        :func:`~ltlcomm.omega.emptiness.accepting_lasso`). None iff ``L(a) ⊆ L(b)``.

    Raises
    ------
    NotSupportedError
        The complement of ``b`` would be too large (see ``max_states``).

    Examples
    --------
    >>> from ltlcomm.omega import translate
    >>> difference_word(translate("G a", "tableau"), translate("G F a", "tableau")) is None
    True
    >>> gf_a, fg_a = translate("G F a", "tableau"), translate("F G a", "tableau")
    >>> prefix, cycle = difference_word(gf_a, fg_a)
    >>> frozenset() in cycle, gf_a.accepts(prefix, cycle), fg_a.accepts(prefix, cycle)
    (True, True, False)
    """
    from ltlcomm.omega.emptiness import accepting_lasso
    from ltlcomm.omega.product import intersection

    if a.is_empty() or a == b:
        return None
    if b.is_empty():
        return accepting_lasso(a)
    if _simulated(a, b):
        return None
    return accepting_lasso(intersection(a, complement(b, backend=backend, max_states=max_states)))


def contains(
    a: Automaton, b: Automaton, *, backend: str = "builtin", max_states: int = 20_000
) -> bool:
    """Whether every word of ``b`` is a word of ``a`` (``L(b) ⊆ L(a)``; Spot's order).

    Parameters
    ----------
    a, b
        Büchi or generalized Büchi automata.
    backend, max_states
        How ``a`` is complemented, see :func:`~ltlcomm.omega.complement.complement`.

    Raises
    ------
    NotSupportedError
        The complement of ``a`` would be too large.

    Examples
    --------
    >>> from ltlcomm.omega import translate
    >>> contains(translate("F b", "tableau"), translate("a U b", "tableau"))
    True
    """
    return difference_word(b, a, backend=backend, max_states=max_states) is None


def are_equivalent(
    a: Automaton, b: Automaton, *, backend: str = "builtin", max_states: int = 20_000
) -> bool:
    """Whether ``a`` and ``b`` accept the same words.

    Parameters
    ----------
    a, b
        Büchi or generalized Büchi automata.
    backend, max_states
        How each side is complemented, see :func:`~ltlcomm.omega.complement.complement`.

    Raises
    ------
    NotSupportedError
        A complement would be too large.

    Examples
    --------
    >>> from ltlcomm.omega import translate
    >>> are_equivalent(translate("G F a & G F b", "tableau"),
    ...                translate("G F (a & F b)", "tableau"))
    True
    """
    return contains(a, b, backend=backend, max_states=max_states) and contains(
        b, a, backend=backend, max_states=max_states
    )
