"""Language inclusion and equivalence of Büchi automata, with a witness word.

``L(b) ⊆ L(a)`` holds iff the intersection of ``b`` with the complement of ``a`` is
empty; a word of that intersection is a witness against inclusion. The functions here
build exactly that (:func:`~ltlcomm.omega.complement.complement`, then
:func:`~ltlcomm.omega.product.intersection` and
:func:`~ltlcomm.omega.emptiness.accepting_lasso`), after the cheap answers: an empty
side needs no complement, and neither do structurally equal automata. The argument order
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

from ltlcomm.omega.automaton import BuchiAutomaton, GeneralizedBuchiAutomaton, Lasso
from ltlcomm.omega.complement import complement

__all__ = ["are_equivalent", "contains", "difference_word"]

Automaton = BuchiAutomaton | GeneralizedBuchiAutomaton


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
