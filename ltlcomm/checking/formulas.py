"""Checks on formulas alone: satisfiability, validity, implication, equivalence, witnesses.

Each check translates one formula into a Büchi automaton (the built-in tableau unless
``backend="spot"``) and looks for an accepting lasso. Where a check fails it can say why
with a word: :func:`example_word` satisfies ``f``, :func:`difference_word` satisfies ``f``
and not ``g``. A witness is a shortest accepted lasso of the automaton (fewest letters in
prefix plus cycle; a shortest lasso of the automaton, which can be longer than the shortest
word of the formula), each letter with the fewest true atoms its edge allows; atoms a
letter leaves out are false.

Examples
--------
>>> is_satisfiable("F a & G !a"), is_valid("G a -> F a")
(False, True)
>>> str(example_word("a U b"))
'b; cycle{true}'
>>> implies("G a", "F a"), implies("F a", "G a")
(True, False)
>>> str(difference_word("F a", "G a"))
'true; a; cycle{true}'
>>> equivalent("!(a U b)", "!b W (!a & !b)")
True
"""

from __future__ import annotations

import functools

from ltlcomm.checking.model import check_backend
from ltlcomm.checking.word import Word
from ltlcomm.logic import And, Formula, Not, as_formula
from ltlcomm.omega.automaton import BuchiAutomaton
from ltlcomm.omega.translate import translate

__all__ = [
    "difference_word",
    "equivalent",
    "example_word",
    "implies",
    "is_satisfiable",
    "is_valid",
]


@functools.lru_cache(maxsize=512)
def _automaton(f: Formula, backend: str) -> BuchiAutomaton:
    # automata are immutable; equivalent() and the CLI translate the same formulas again
    return translate(f, check_backend(backend))


def example_word(formula: Formula | str, *, backend: str = "tableau") -> Word | None:
    """A lasso word that satisfies ``formula``, or None when it is unsatisfiable.

    Parameters
    ----------
    formula
        A next-free LTL formula or its text.
    backend
        ``"tableau"`` (built in) or ``"spot"`` (or any backend of
        :func:`~ltlcomm.omega.translate`).

    Returns
    -------
    Word or None
        A shortest accepted lasso of the formula's automaton: ``holds(formula,
        *word)`` is True.

    Raises
    ------
    ModelCheckError
        An unknown backend.
    LtlSyntaxError
        Text that does not parse.

    Examples
    --------
    >>> w = example_word("G F a & G F !a")
    >>> str(w), w.satisfies("G F a & G F !a")
    ('cycle{a; true}', True)
    >>> example_word("a & !a") is None
    True
    """
    lasso = _automaton(as_formula(formula), check_backend(backend)).accepting_lasso()
    return None if lasso is None else Word(*lasso)


def is_satisfiable(formula: Formula | str, *, backend: str = "tableau") -> bool:
    """Whether some word satisfies ``formula``.

    Examples
    --------
    >>> is_satisfiable("G F a & F G !a")
    False
    """
    return not _automaton(as_formula(formula), check_backend(backend)).is_empty()


def is_valid(formula: Formula | str, *, backend: str = "tableau") -> bool:
    """Whether every word satisfies ``formula`` (its negation is unsatisfiable).

    A counterexample, when there is one, is ``example_word(Not(formula))``.

    Examples
    --------
    >>> is_valid("F a | G !a"), is_valid("F a")
    (True, False)
    """
    return not is_satisfiable(Not(as_formula(formula)), backend=backend)


def difference_word(f: Formula | str, g: Formula | str, *, backend: str = "tableau") -> Word | None:
    """A word that satisfies ``f`` and not ``g``, or None when ``f`` implies ``g``.

    Examples
    --------
    >>> w = difference_word("G F a", "F G a")
    >>> w.satisfies("G F a"), w.satisfies("F G a")
    (True, False)
    >>> difference_word("G a", "a") is None
    True
    """
    return example_word(And(as_formula(f), Not(as_formula(g))), backend=backend)


def implies(f: Formula | str, g: Formula | str, *, backend: str = "tableau") -> bool:
    """Whether every word that satisfies ``f`` satisfies ``g``.

    Examples
    --------
    >>> implies("a U b", "F b"), implies("F b", "a U b")
    (True, False)
    """
    return not is_satisfiable(And(as_formula(f), Not(as_formula(g))), backend=backend)


def equivalent(f: Formula | str, g: Formula | str, *, backend: str = "tableau") -> bool:
    """Whether ``f`` and ``g`` have the same words.

    When they differ, :func:`difference_word` in one direction or the other gives a word
    that tells them apart.

    Examples
    --------
    >>> equivalent("G F a", "G F F a"), equivalent("G F a", "F G a")
    (True, False)
    """
    return implies(f, g, backend=backend) and implies(g, f, backend=backend)
