"""The semantics of next-free LTL on ultimately periodic words (lassos).

A lasso word ``prefix . cycle^omega`` has ``n = len(prefix) + len(cycle)`` distinct
positions: position ``i`` is followed by ``i + 1``, except the last one, which is followed
by ``len(prefix)``, the start of the cycle. The suffix of the infinite word that starts at
an unrolled position depends only on the position it folds to, so the value of every
subformula is a labelling of these ``n`` positions. :func:`holds` computes the labels
bottom-up: the boolean operators position by position, and each temporal operator as a
fixpoint of its one-step unfolding, ``U`` and ``M`` as least fixpoints and ``R`` and ``W``
as greatest ones, solved by backward sweeps (two over the cycle, one over the prefix).
The cost is linear in ``|f| * n``.

Examples
--------
>>> holds("G F a", prefix=[], cycle=[{"a"}, set()])
True
>>> holds("F G a", prefix=[], cycle=[{"a"}, set()])
False
>>> holds("a U b", prefix=[{"a"}, {"a"}], cycle=[{"b"}])
True
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence

from ltlcomm.errors import ParameterError, ParameterTypeError
from ltlcomm.logic.ast import (
    And,
    Atom,
    Constant,
    Equiv,
    Finally,
    Formula,
    Globally,
    Implies,
    Not,
    Or,
    Release,
    StrongRelease,
    Until,
    WeakUntil,
    Xor,
    fold,
)
from ltlcomm.logic.parser import as_formula

__all__ = ["holds", "labelling", "letters"]

Letter = Iterable[str]


def letters(word: Iterable[Letter], what: str) -> list[frozenset[str]]:
    """Coerce a sequence of letters to a list of frozensets of atom names.

    Parameters
    ----------
    word
        The letters; each an iterable of atom names.
    what
        How to call the sequence in error messages (``"prefix"``, ``"cycle"``).

    Returns
    -------
    list of frozenset

    Raises
    ------
    TypeError
        When the sequence or a letter is a string (``"p1"`` instead of ``{"p1"}``), or a
        letter is not iterable.

    Examples
    --------
    >>> [sorted(x) for x in letters([{"a"}, ("a", "b"), []], "prefix")]
    [['a'], ['a', 'b'], []]
    """
    if isinstance(word, str):
        raise ParameterTypeError(f"{what} must be a sequence of letters, got the string {word!r}")
    out = []
    for i, letter in enumerate(word):
        if isinstance(letter, str):
            raise ParameterTypeError(
                f"{what}[{i}] is the string {letter!r}; a letter is a set of atom names, "
                f"e.g. {{{letter!r}}} (or set() for the letter where every atom is false)"
            )
        try:
            out.append(frozenset(letter))
        except TypeError:
            raise ParameterTypeError(
                f"{what}[{i}] = {letter!r} is not an iterable of atom names"
            ) from None
    return out


def _sweep(
    left: list[bool], right: list[bool], loop: int, until_like: bool, least: bool
) -> list[bool]:
    """Solve ``v[i] = r[i] or (l[i] and v[next])`` (until-like) or
    ``v[i] = r[i] and (l[i] or v[next])`` (release-like) on the lasso's positions."""
    n = len(left)
    # Start from the bottom (least) or top (greatest) labelling. The first sweep over the
    # cycle makes value[loop] exact (from loop, one pass sees every cycle position); the
    # second sweep then propagates it around the cycle, and one sweep does the prefix.
    value = [not least] * n
    restart = n - loop  # where the second round starts, from the now exact value at loop
    order = [*range(n - 1, loop - 1, -1), *range(n - 1, -1, -1)]
    nxt = value[loop]
    if until_like:
        for k, i in enumerate(order):
            if k == restart:
                nxt = value[loop]
            nxt = right[i] or (left[i] and nxt)
            value[i] = nxt
    else:
        for k, i in enumerate(order):
            if k == restart:
                nxt = value[loop]
            nxt = right[i] and (left[i] or nxt)
            value[i] = nxt
    return value


def labelling(
    formula: Formula, word: Sequence[frozenset[str]], loop: int
) -> dict[Formula, list[bool]]:
    """Truth values of every subformula at each position of a lasso.

    Parameters
    ----------
    formula
        The formula.
    word
        The ``n`` distinct letters, prefix then cycle.
    loop
        The index of the first cycle letter (``len(prefix)``), ``0 <= loop < n``.

    Returns
    -------
    dict
        Subformula -> list of ``n`` booleans.
    """
    n = len(word)
    positions = range(n)
    table: dict[Formula, list[bool]] = {}

    def combine(node: Formula, kids: tuple[list[bool], ...]) -> list[bool]:
        if node in table:
            return table[node]
        if isinstance(node, Atom):
            value = [node.name in letter for letter in word]
        elif isinstance(node, Constant):
            value = [node.value] * n
        elif isinstance(node, Not):
            value = [not v for v in kids[0]]
        elif isinstance(node, And):
            a, b = kids
            value = [a[i] and b[i] for i in positions]
        elif isinstance(node, Or):
            a, b = kids
            value = [a[i] or b[i] for i in positions]
        elif isinstance(node, Implies):
            a, b = kids
            value = [(not a[i]) or b[i] for i in positions]
        elif isinstance(node, Equiv):
            a, b = kids
            value = [a[i] == b[i] for i in positions]
        elif isinstance(node, Xor):
            a, b = kids
            value = [a[i] != b[i] for i in positions]
        elif isinstance(node, Finally):  # true U a
            value = _sweep([True] * n, kids[0], loop, until_like=True, least=True)
        elif isinstance(node, Globally):  # false R a
            value = _sweep([False] * n, kids[0], loop, until_like=False, least=False)
        elif isinstance(node, Until):
            value = _sweep(kids[0], kids[1], loop, until_like=True, least=True)
        elif isinstance(node, WeakUntil):
            value = _sweep(kids[0], kids[1], loop, until_like=True, least=False)
        elif isinstance(node, Release):
            value = _sweep(kids[0], kids[1], loop, until_like=False, least=False)
        elif isinstance(node, StrongRelease):
            value = _sweep(kids[0], kids[1], loop, until_like=False, least=True)
        else:  # pragma: no cover - every node class is handled above
            raise ParameterTypeError(f"unknown formula node {type(node).__name__}")
        table[node] = value
        return value

    fold(formula, combine)
    return table


def holds(formula: Formula | str, prefix: Iterable[Letter], cycle: Iterable[Letter]) -> bool:
    """Whether the word ``prefix . cycle^omega`` satisfies ``formula`` (at position 0).

    Parameters
    ----------
    formula
        A next-free LTL formula, or its text.
    prefix
        The finite prefix: a sequence of letters. A letter is an iterable of the names of
        the atoms that are true in it; every other atom is false.
    cycle
        The repeated part, a non-empty sequence of letters.

    Returns
    -------
    bool

    Raises
    ------
    ValueError
        When ``cycle`` is empty.
    TypeError
        When a letter is a string rather than a collection of atom names.
    LtlSyntaxError
        When ``formula`` is text that does not parse.

    Examples
    --------
    >>> holds("a W b", prefix=[], cycle=[{"a"}])      # a forever: W holds, U does not
    True
    >>> holds("a U b", prefix=[], cycle=[{"a"}])
    False
    >>> holds("b R a", prefix=[{"a"}, {"a", "b"}], cycle=[set()])
    True
    """
    f = as_formula(formula)
    word = letters(prefix, "prefix")
    loop = len(word)
    rest = letters(cycle, "cycle")
    if not rest:
        raise ParameterError(
            "the cycle of a lasso word must have at least one letter; "
            "for a finite behaviour, repeat its last letter: cycle=[last]"
        )
    word.extend(rest)
    return labelling(f, word, loop)[f][0]
