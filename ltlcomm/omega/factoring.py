"""Independent conjuncts: translate the parts of a conjunction that share no atom apart.

A formula ``f1 & f2`` whose conjuncts share no atom is the synchronous product of an
automaton for ``f1`` and one for ``f2``: a letter is a pair of independent letters, and
a run of the product is a pair of runs. The tableau builds that product too, but term by
term: for ``G(a1 -> F b1) & ... & G(ak -> F bk)`` each of its ``2^k`` states multiplies
``k`` lists of three terms, prunes the ``3^k`` products and minimises the guards of
``2^k`` edges. Translating each part (a small automaton, reduced) and taking the product
of the reduced parts gives the same automaton in a fraction of the time.

:func:`independent_conjuncts` finds the parts: the conjuncts of ``f`` (through ``&`` and
through ``G``, since ``G(x & y) == G x & G y``) grouped by shared atoms, so that two
groups never share one; :func:`translation_parts` keeps those worth a translation of
their own. :func:`product_of_parts` multiplies their automata.

Examples
--------
>>> from ltlcomm.logic import parse
>>> [str(g) for g in independent_conjuncts(parse("G(a -> F b) & G(c -> F d) & F(a & e)"))]
['G(a -> F b) & F(a & e)', 'G(c -> F d)']
>>> [str(g) for g in independent_conjuncts(parse("G((a | b) & c)"))]
['G(a | b)', 'G c']
>>> len(independent_conjuncts(parse("F a | F b")))      # not a conjunction: one part
1
"""

from __future__ import annotations

from collections.abc import Sequence
from functools import reduce

from ltlcomm.logic import (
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
    Xor,
)
from ltlcomm.omega.automaton import GeneralizedBuchiAutomaton
from ltlcomm.omega.product import product

__all__ = ["independent_conjuncts", "product_of_parts", "translation_parts"]


def _conjuncts(f: Formula) -> list[Formula]:
    """The conjuncts of ``f`` through ``&`` and ``G`` (``G(x & y)`` gives ``G x`` and
    ``G y``), left to right."""
    out: list[Formula] = []
    stack = [f]
    while stack:
        g = stack.pop()
        if isinstance(g, And):
            stack += [g.right, g.left]
        elif isinstance(g, Globally) and isinstance(g.operand, And):
            stack += [Globally(g.operand.right), Globally(g.operand.left)]
        else:
            out.append(g)
    return out


def independent_conjuncts(f: Formula) -> list[Formula]:
    """``f`` as a conjunction of parts that pairwise share no atom, as many as possible
    by this syntactic splitting (one part, ``f`` itself, when there is nothing to split).

    The parts keep the order of their first conjunct in ``f``; within a part the
    conjuncts keep their order. The conjunction of the parts is equivalent to ``f``.
    """
    parts = _conjuncts(f)
    if len(parts) < 2:
        return [f]
    groups: list[tuple[set[str], list[Formula]]] = []
    for p in parts:
        atoms = set(p.atoms)
        touching = [g for g in groups if g[0] & atoms] if atoms else []
        if not touching:
            groups.append((atoms, [p]))
            continue
        first = touching[0]
        for g in touching[1:]:  # p joins groups that were apart so far
            first[0].update(g[0])
            first[1].extend(g[1])
            groups.remove(g)
        first[0].update(atoms)
        first[1].append(p)
    if len(groups) < 2:
        return [f]
    order = {id(p): k for k, p in enumerate(parts)}
    return [reduce(And, sorted(ps, key=lambda p: order[id(p)])) for _, ps in groups]


_BOOLEAN = (Constant, Atom, Not, And, Or, Implies, Equiv, Xor)


def _propositional(f: Formula) -> bool:
    stack = [f]
    while stack:
        g = stack.pop()
        if not isinstance(g, _BOOLEAN):
            return False
        stack.extend(g.children)
    return True


def _one_state(f: Formula) -> bool:
    """``f`` is propositional, ``G p`` or ``G F p`` with ``p`` propositional: a part
    whose tableau has one state (``G F p`` promises ``F p`` on its loop), or two for a
    propositional one (the initial state, then ``true``)."""
    if _propositional(f):
        return True
    if isinstance(f, Globally):
        x = f.operand
        return _propositional(x) or (isinstance(x, Finally) and _propositional(x.operand))
    return False


def translation_parts(f: Formula) -> list[Formula]:
    """The parts of ``f`` worth translating apart: :func:`independent_conjuncts`, with the
    parts of one state (:func:`_one_state`) gathered into one part, last; ``[f]`` when
    fewer than two parts have more states.

    Each part costs a translation of its own, and a part of one state multiplies no
    states: the tableau of ``G p1 & G p2 & G p3`` or ``G F p1 & ... & G F pk`` is as
    cheap as one part's (measured: C2(1..5) 8 % more instructions when split).

    Examples
    --------
    >>> from ltlcomm.logic import parse
    >>> [str(g) for g in translation_parts(parse("F a & G b & F c & G F d"))]
    ['F a', 'F c', 'G b & G F d']
    >>> [str(g) for g in translation_parts(parse("G(a & b & F c & F d)"))]
    ['G(a & b & F c & F d)']
    """
    parts = independent_conjuncts(f)
    one = [_one_state(p) for p in parts]
    simple = [p for p, o in zip(parts, one, strict=True) if o]
    out = [p for p, o in zip(parts, one, strict=True) if not o]
    if len(out) < 2:
        return [f]
    if simple:
        out.append(reduce(And, simple))
    return out


def product_of_parts(
    parts: Sequence[GeneralizedBuchiAutomaton], budget: object = None
) -> GeneralizedBuchiAutomaton:
    """The synchronous product of the parts' automata (the acceptance sets of all parts,
    side by side), left to right; ``budget`` (a :class:`~ltlcomm.omega.tableau.Budget`)
    is checked between two products and inside each."""
    return reduce(lambda a, b: product(a, b, budget=budget, names=False), parts)
