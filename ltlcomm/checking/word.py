"""Lasso words as values: :class:`Word`, ``prefix . cycle^omega`` with named parts.

A :class:`Word` is a named tuple ``(prefix, cycle)`` of letters (frozensets of the true
atoms), so it unpacks like the pairs :func:`~ltlcomm.logic.parse_word` returns and prints
in the syntax ``ltlcomm check`` reads.

Examples
--------
>>> w = Word.parse("a; cycle{b; true}")
>>> w.prefix, w.cycle
((frozenset({'a'}),), (frozenset({'b'}), frozenset()))
>>> str(w), w.satisfies("a & G F b")
('a; cycle{b; true}', True)
>>> prefix, cycle = w
"""

from __future__ import annotations

from collections.abc import Iterable
from typing import NamedTuple

from ltlcomm.errors import ParameterError
from ltlcomm.logic import Formula, format_word, holds, parse_word

__all__ = ["Word"]


class Word(NamedTuple):
    """A lasso word: the letters of ``prefix``, then those of ``cycle`` repeated forever."""

    prefix: tuple[frozenset[str], ...]
    """The letters read once."""
    cycle: tuple[frozenset[str], ...]
    """The letters repeated forever (at least one)."""

    @classmethod
    def of(cls, prefix: Iterable[Iterable[str]], cycle: Iterable[Iterable[str]]) -> Word:
        """A word from any iterables of letters (each an iterable of atom names).

        Raises
        ------
        ParameterError
            If the cycle is empty.
        """
        pre = tuple(frozenset(x) for x in prefix)
        cyc = tuple(frozenset(x) for x in cycle)
        if not cyc:
            raise ParameterError(
                "the cycle of a lasso word must have at least one letter; to repeat the "
                "last letter forever, make it the cycle"
            )
        return cls(pre, cyc)

    @classmethod
    def parse(cls, text: str) -> Word:
        """Read a word in Spot's syntax (see :func:`~ltlcomm.logic.parse_word`)."""
        return cls(*parse_word(text))

    def satisfies(self, formula: Formula | str) -> bool:
        """Whether the word satisfies ``formula`` (:func:`~ltlcomm.logic.holds`)."""
        return holds(formula, self.prefix, self.cycle)

    def __str__(self) -> str:
        return format_word(self.prefix, self.cycle)
