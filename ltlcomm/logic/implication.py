"""Syntactic implication between formulas in negation normal form.

:class:`Implication` decides ``f => g`` (every word that satisfies ``f`` satisfies ``g``)
by rules on the shapes of ``f`` and ``g``, in the manner of Somenzi and Bloem's
syntactic implication (CAV 2000) as Spot's simplifier uses it. The answer is sound and
incomplete: True is a proof, False only means "not found". Each rule has its reason
beside it in the code; tests check True answers on random lasso words and by Spot.

The recursion follows both formulas at once, so it is bounded: it gives up (False) below
:data:`DEPTH` nested steps or after :data:`STEPS` steps for one question, and remembers
every answer, so that rewriting a formula asks each pair once.

Examples
--------
>>> from ltlcomm.logic import parse
>>> syntactic_implies(parse("G a & b"), parse("a W c"))
True
>>> syntactic_implies(parse("c W F c"), parse("F c"))
True
>>> syntactic_implies(parse("F a"), parse("a"))
False
"""

from __future__ import annotations

from collections.abc import Callable

from ltlcomm.logic.ast import (
    And,
    Constant,
    Finally,
    Formula,
    Globally,
    Or,
    Release,
    StrongRelease,
    Until,
    WeakUntil,
)
from ltlcomm.logic.parser import as_formula

__all__ = ["DEPTH", "STEPS", "Implication", "syntactic_implies"]

#: nested steps (the formulas' depth followed at once) before giving up
DEPTH = 24
#: steps for one top-level question before giving up
STEPS = 400

Predicate = Callable[[Formula], bool]


def _false(_: Formula) -> bool:
    return False


class Implication:
    """A remembered syntactic implication check ``f => g`` on negation normal forms.

    ``eventual`` and ``universal`` recognise pure eventualities (``e == F e``) and purely
    universal formulas (``u == G u``); they make more implications provable (``F x =>
    e`` when ``x => e``, ``u => G x`` when ``u => x``). Without them only the rules that
    need neither apply.
    """

    def __init__(self, eventual: Predicate = _false, universal: Predicate = _false) -> None:
        self.eventual = eventual
        self.universal = universal
        # keyed by the objects' ids (equal formulas that are distinct objects would cost a
        # structural comparison per look-up); the value keeps both objects alive, so an
        # id is not reused while its entry exists
        self.memo: dict[tuple[int, int], tuple[Formula, Formula, bool]] = {}
        self._left = 0

    def __call__(self, f: Formula, g: Formula) -> bool:
        """True when ``f => g`` is proved by the rules (sound, incomplete)."""
        self._left = STEPS
        return self._implies(f, g, DEPTH)

    def _implies(self, f: Formula, g: Formula, depth: int) -> bool:
        key = (id(f), id(g))
        seen = self.memo.get(key)
        if seen is not None:
            return seen[2]
        if f is g or (isinstance(g, Constant) and g.value):
            return True
        if isinstance(f, Constant) and not f.value:
            return True
        if f.atoms.isdisjoint(g.atoms):
            # every proof ends in equal subformulas or constants (done above): none
            # without a common atom (False is always a safe answer)
            return False
        if depth == 0 or self._left <= 0:
            return False  # given up: not remembered, a later question may have more room
        self._left -= 1
        got = (hash(f) == hash(g) and f == g) or self._step(f, g, depth - 1)
        if got or self._left > 0:  # a False found after giving up is not final
            self.memo[key] = (f, g, got)
        return got

    def _step(self, f: Formula, g: Formula, d: int) -> bool:
        imp = self._implies
        # Boolean structure first: these rules are complete for their connective
        if isinstance(g, And):  # f => x & y  iff  f => x and f => y
            return imp(f, g.left, d) and imp(f, g.right, d)
        if isinstance(f, Or):  # x | y => g  iff  x => g and y => g
            return imp(f.left, g, d) and imp(f.right, g, d)
        if isinstance(f, And) and (imp(f.left, g, d) or imp(f.right, g, d)):
            return True  # x & y => x
        if isinstance(g, Or) and (imp(f, g.left, d) or imp(f, g.right, d)):
            return True  # x => x | y
        return self._right(f, g, d) or self._left_side(f, g, d) or self._monotone(f, g, d)

    def _right(self, f: Formula, g: Formula, d: int) -> bool:
        """Rules on the shape of ``g``."""
        imp = self._implies
        if isinstance(g, Finally):  # x => F x
            return imp(f, g.operand, d)
        if isinstance(g, Globally):  # a universal f holds at every position
            return self.universal(f) and imp(f, g.operand, d)
        if isinstance(g, Until):  # y => x U y
            return imp(f, g.right, d)
        if isinstance(g, WeakUntil):  # y => x W y, and G x => x W y
            return imp(f, g.right, d) or (self.universal(f) and imp(f, g.left, d))
        if isinstance(g, Release):  # x & y => x R y (released at once), G y => x R y
            if self.universal(f) and imp(f, g.right, d):
                return True
            return imp(f, g.left, d) and imp(f, g.right, d)
        if isinstance(g, StrongRelease):  # x & y => x M y
            return imp(f, g.left, d) and imp(f, g.right, d)
        return False

    def _left_side(self, f: Formula, g: Formula, d: int) -> bool:
        """Rules on the shape of ``f``."""
        imp = self._implies
        if isinstance(f, Globally):  # G x => x
            return imp(f.operand, g, d)
        if isinstance(f, Finally):  # F x => F g == g for a pure eventuality g
            return self.eventual(g) and imp(f.operand, g, d)
        if isinstance(f, Until | WeakUntil):
            # x U y and x W y hold with x or y at the first position
            if imp(f.left, g, d) and imp(f.right, g, d):
                return True
            # x U y => F y, and F y => g when y => g for a pure eventuality g
            return isinstance(f, Until) and self.eventual(g) and imp(f.right, g, d)
        if isinstance(f, Release | StrongRelease):
            if imp(f.right, g, d):  # y holds at the first position
                return True
            # x M y => F x, and F x => g when x => g for a pure eventuality g
            return isinstance(f, StrongRelease) and self.eventual(g) and imp(f.left, g, d)
        return False

    def _monotone(self, f: Formula, g: Formula, d: int) -> bool:
        """``U W R M`` are monotone in both operands; ``U => W`` and ``M => R``."""
        imp = self._implies
        if isinstance(g, Until | StrongRelease):
            same = type(f) is type(g)
        elif isinstance(g, WeakUntil):
            same = isinstance(f, Until | WeakUntil)
        else:
            same = isinstance(g, Release) and isinstance(f, Release | StrongRelease)
        if not same:
            return False
        return imp(f.children[0], g.children[0], d) and imp(f.children[1], g.children[1], d)


def syntactic_implies(f: Formula | str, g: Formula | str) -> bool:
    """True when ``f => g`` follows from syntactic rules (sound, incomplete).

    Both formulas are best in negation normal form (:func:`~ltlcomm.logic.nnf`); pure
    eventualities and purely universal subformulas are recognised as by
    :func:`~ltlcomm.logic.normal.is_eventual` and
    :func:`~ltlcomm.logic.normal.is_universal`.

    Examples
    --------
    >>> syntactic_implies("a U (b & c)", "F c"), syntactic_implies("G a", "a R b")
    (True, False)
    >>> syntactic_implies("G a & G b", "a R b")
    True
    """
    from ltlcomm.logic.normal import is_eventual, is_universal

    return Implication(is_eventual, is_universal)(as_formula(f), as_formula(g))
