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

import itertools
from collections import deque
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
    fold,
)
from ltlcomm.omega.automaton import Edge, GeneralizedBuchiAutomaton
from ltlcomm.omega.guard import Guard
from ltlcomm.omega.tableau import Budget

__all__ = ["independent_conjuncts", "product_of_parts", "shape", "translation_parts"]


# a conjunct: (g, under), the formula ``G g`` when ``under``, else ``g`` (the ``G`` is built
# only for the parts returned: most formulas have nothing to split)
_Conjunct = tuple[Formula, bool]


def _conjuncts(f: Formula) -> list[_Conjunct]:
    """The conjuncts of ``f`` through ``&`` and ``G`` (``G(x & y)`` gives ``G x`` and
    ``G y``), left to right."""
    out: list[_Conjunct] = []
    stack: list[_Conjunct] = [(f, False)]
    while stack:
        g, under = stack.pop()
        if isinstance(g, And):
            stack += [(g.right, under), (g.left, under)]
        elif not under and isinstance(g, Globally) and isinstance(g.operand, And):
            stack += [(g.operand.right, True), (g.operand.left, True)]
        else:
            out.append((g, under))
    return out


def _formula(c: _Conjunct) -> Formula:
    g, under = c
    return Globally(g) if under else g


def _groups(f: Formula) -> list[list[_Conjunct]]:
    """The conjuncts of ``f`` grouped by shared atoms (groups in the order of their
    first conjunct, conjuncts in their order); one group when nothing splits."""
    parts = _conjuncts(f)
    if len(parts) < 2:
        return [parts]
    groups: list[tuple[set[str], list[_Conjunct]]] = []
    for p in parts:
        atoms = set(p[0].atoms)  # the atoms of G g are g's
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
        return [parts]
    order = {id(p): k for k, p in enumerate(parts)}
    return [sorted(ps, key=lambda p: order[id(p)]) for _, ps in groups]


def _conjunction(group: list[_Conjunct]) -> Formula:
    return reduce(And, [_formula(c) for c in group])


def independent_conjuncts(f: Formula) -> list[Formula]:
    """``f`` as a conjunction of parts that pairwise share no atom, as many as possible
    by this syntactic splitting (one part, ``f`` itself, when there is nothing to split).

    The parts keep the order of their first conjunct in ``f``; within a part the
    conjuncts keep their order. The conjunction of the parts is equivalent to ``f``.
    """
    groups = _groups(f)
    if len(groups) < 2:
        return [f]
    return [_conjunction(g) for g in groups]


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
    if _one_state_parts(f):
        return [f]  # S(k): 16 -> 4 us
    return _split(f)


def _one_state_parts(f: Formula) -> bool:
    """True when every group of :func:`_groups` is of one state (:func:`_one_state_group`),
    decided without grouping, for a propositional ``f`` (its conjuncts are), ``G F p`` (one
    conjunct) and ``G p`` with the conjuncts of ``p`` over pairwise disjoint atoms (groups
    of one conjunct each, propositional under ``G``); False says nothing."""
    if _propositional(f):
        return True
    if not isinstance(f, Globally):
        return False
    x = f.operand
    if isinstance(x, Finally):
        return _propositional(x.operand)
    if not _propositional(x):
        return False
    seen: set[str] = set()
    stack = [x]
    while stack:
        g = stack.pop()
        if isinstance(g, And):
            stack += [g.right, g.left]
            continue
        atoms = g.atoms
        if not seen.isdisjoint(atoms):
            return False
        seen |= atoms
    return True


def _split(f: Formula) -> list[Formula]:
    """:func:`translation_parts` from the groups of conjuncts."""
    groups = _groups(f)
    if len(groups) < 2:
        return [f]
    one = [_one_state_group(g) for g in groups]
    if sum(not o for o in one) < 2:
        return [f]
    out = [_conjunction(g) for g, o in zip(groups, one, strict=True) if not o]
    simple = [_conjunction(g) for g, o in zip(groups, one, strict=True) if o]
    if simple:
        out.append(reduce(And, simple))
    return out


def _one_state_group(group: list[_Conjunct]) -> bool:
    """:func:`_one_state` of the group's conjunction, without building it."""
    if len(group) == 1:
        g, under = group[0]
        if not under:
            return _one_state(g)
        return _propositional(g) or (isinstance(g, Finally) and _propositional(g.operand))
    # a conjunction is of one state when it is propositional: no G in it
    return all(not under and _propositional(g) for g, under in group)


def shape(f: Formula) -> tuple[object, tuple[str, ...]]:
    """The formula up to the names of its atoms, and its atoms in order of first
    occurrence (left to right): two formulas of the same shape are renamings of each
    other, by the atoms matched in that order.

    Examples
    --------
    >>> from ltlcomm.logic import parse
    >>> a, b = shape(parse("G(a -> F b)")), shape(parse("G(c -> F d)"))
    >>> a[0] == b[0], a[1], b[1]
    (True, ('a', 'b'), ('c', 'd'))
    >>> shape(parse("F a & F b"))[0] == shape(parse("F a & F a"))[0]
    False
    """
    order: dict[str, int] = {}
    stack = [f]
    while stack:  # preorder, left to right
        g = stack.pop()
        if isinstance(g, Atom):
            order.setdefault(g.name, len(order))
        else:
            stack.extend(reversed(g.children))

    def combine(node: Formula, kids: tuple[object, ...]) -> object:
        if isinstance(node, Atom):
            return order[node.name]
        if isinstance(node, Constant):
            return ("constant", node.value)
        return (type(node).__name__, *kids)

    return fold(f, combine), tuple(order)


def product_of_parts(
    parts: Sequence[GeneralizedBuchiAutomaton], budget: Budget | None = None
) -> GeneralizedBuchiAutomaton:
    """The synchronous product of the parts' automata, all at once: a state is a tuple of
    the parts' states, the acceptance sets of the parts lie side by side (the sets of
    part ``i`` shifted by the numbers of sets before it). ``budget`` (a
    :class:`~ltlcomm.omega.tableau.Budget`) is checked every 64 states.

    The same automaton as the products two at a time, left to right
    (``product(product(a, b), c)``: same numbering of the states, same edges in the same
    order), without their intermediate automata (response(5) built four of them, of
    2 to 16 states, for a product of 32).
    """
    if len(parts) == 1:
        return parts[0]
    atoms = parts[0].atoms
    for p in parts[1:]:
        atoms = atoms + tuple(x for x in p.atoms if x not in atoms)
    # per part, per state: its edges (guard over all atoms, target, shifted marks)
    outs: list[dict[int, list[tuple[Guard, int, frozenset[int]]]]] = []
    shift = 0
    for p in parts:
        out: dict[int, list[tuple[Guard, int, frozenset[int]]]] = {}
        for e, m in zip(p.edges, p.marks, strict=True):
            moved = frozenset(x + shift for x in m) if shift and m else m
            out.setdefault(e.src, []).append((e.guard.with_atoms(atoms), e.dst, moved))
        outs.append(out)
        shift += p.num_sets
    ids: dict[tuple[int, ...], int] = {}
    queue: deque[tuple[int, ...]] = deque()

    def state(t: tuple[int, ...]) -> int:
        v = ids.get(t)
        if v is None:
            v = ids[t] = len(ids)
            queue.append(t)
        return v

    initial = [state(t) for t in itertools.product(*(sorted(p.initial) for p in parts))]
    edges: list[Edge] = []
    marks: list[frozenset[int]] = []
    none: frozenset[int] = frozenset()
    # the conjunctions of guards, by the guards' ids: the guards of the parts and these
    # conjunctions stay alive until the end, so an id is not reused (E(5): 585 of them
    # for 32 states, 75 distinct)
    conjunction: dict[tuple[int, int], Guard] = {}
    done = 0
    while queue:
        t = queue.popleft()
        src = ids[t]
        done += 1
        if budget is not None and done & 63 == 0:
            budget.check("the product")
        # the moves of the first parts, extended part by part (a false guard drops the
        # move as soon as it appears): the order of the products two at a time
        moves: list[tuple[Guard | None, tuple[int, ...], frozenset[int]]] = [(None, (), none)]
        for out, q in zip(outs, t, strict=True):
            here = out.get(q, ())
            longer: list[tuple[Guard | None, tuple[int, ...], frozenset[int]]] = []
            for g, dsts, m in moves:
                for g2, d2, m2 in here:
                    if g is None:
                        both = g2
                    else:
                        key = (id(g), id(g2))
                        got = conjunction.get(key)
                        if got is None:
                            got = conjunction[key] = g & g2
                        both = got
                    if not both.is_false:
                        longer.append((both, (*dsts, d2), m | m2))
            moves = longer
        for g, dsts, m in moves:
            assert g is not None
            edges.append(Edge(src, g, state(dsts)))
            marks.append(m)
    return GeneralizedBuchiAutomaton(
        num_states=len(ids),
        initial=initial,
        edges=edges,
        marks=marks,
        num_sets=shift,
        atoms=atoms,
        metadata={"backend": "product", "formula": ""},
    )
