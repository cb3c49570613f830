"""Direct simulation: the relation, the quotient, and pruning of little brothers.

State ``r`` *directly simulates* ``q`` when ``r`` can answer every edge of ``q`` on the same
letter with an edge that carries at least the same acceptance (for a Büchi automaton:
``r`` is accepting when ``q`` is) into a state that again simulates ``q``'s target. The
largest such relation is computed by refinement over a finite set of representative
letters (letters that every guard treats alike are one class). Then

* states that simulate each other are merged (the quotient keeps the language), and
* an edge ``q -> x`` loses the letters on which ``q`` also has an edge into a state that
  strictly simulates ``x`` with at least the same marks (Bustan and Grumberg's
  "little brothers"; language-preserving for direct simulation), and an initial state
  strictly simulated by another initial state stops being initial.

Examples
--------
>>> from ltlcomm.omega import BuchiAutomaton, Edge, Guard
>>> t = Guard.true(("p",))
>>> p = Guard.parse("p", ("p",))
>>> aut = BuchiAutomaton(num_states=3, initial={0}, accepting={1, 2}, atoms=("p",),
...     edges=[Edge(0, p, 1), Edge(0, p, 2), Edge(1, t, 1), Edge(2, t, 2)])
>>> small = reduce_simulation(aut)          # 1 and 2 simulate each other
>>> small.num_states, small.accepts([{"p"}], [set()])
(2, True)
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any, TypeVar, cast

from ltlcomm.omega.automaton import BuchiAutomaton, Edge, GeneralizedBuchiAutomaton
from ltlcomm.omega.guard import Guard, exclusive_letters

__all__ = ["direct_simulation", "letter_classes", "reduce_simulation"]

A = TypeVar("A", BuchiAutomaton, GeneralizedBuchiAutomaton)

_ENUMERATE_LIMIT = 12


def letter_classes(
    guards: Sequence[Guard], atoms: Sequence[str], *, exclusive: bool = False
) -> list[int]:
    """One representative letter (bitmask) for each class of letters that every guard in
    ``guards`` treats alike; with ``exclusive`` only exclusive letters are considered.

    Examples
    --------
    >>> atoms = ("a", "b", "c")
    >>> letter_classes([Guard.parse("a", atoms), Guard.parse("a & b", atoms)], atoms)
    [0, 1, 3]
    """
    distinct = list(dict.fromkeys(guards))
    if exclusive or len(atoms) <= _ENUMERATE_LIMIT:
        letters = exclusive_letters(atoms) if exclusive else range(1 << len(atoms))
        seen: dict[tuple[bool, ...], int] = {}
        for m in letters:
            sig = tuple(g.evaluate_mask(m) for g in distinct)
            seen.setdefault(sig, m)
        return sorted(seen.values())
    # symbolic refinement of the alphabet into regions on which every guard is constant
    regions = [Guard.true(tuple(atoms))]
    for g in distinct:
        nxt = []
        for r in regions:
            for part in (r & g, r & ~g):
                if not part.is_false:
                    nxt.append(part)
        regions = nxt
    picks = [r.pick() for r in regions]
    return sorted(m for m in picks if m is not None)


def _overlap(g: Guard, h: Guard) -> bool:
    """Whether some letter satisfies both guards (cube-wise, no complement needed)."""
    return any(not (p1 & n2 or p2 & n1) for p1, n1 in g.cubes for p2, n2 in h.cubes)


def _marked(aut: BuchiAutomaton | GeneralizedBuchiAutomaton) -> list[int]:
    if isinstance(aut, GeneralizedBuchiAutomaton):
        return [sum(1 << x for x in m) for m in aut.marks]
    return [1 if e.src in aut.accepting else 0 for e in aut.edges]


def direct_simulation(
    aut: BuchiAutomaton | GeneralizedBuchiAutomaton, *, exclusive: bool = False
) -> list[int]:
    """The direct simulation relation: ``sim[q]`` is the bitset of the states that
    simulate ``q`` (``q`` itself included). With ``exclusive`` only the exclusive letters
    are read."""
    n = aut.num_states
    marks = _marked(aut)
    letters = letter_classes([e.guard for e in aut.edges], aut.atoms, exclusive=exclusive)
    succ: list[list[list[tuple[int, int]]]] = [[[] for _ in letters] for _ in range(n)]
    for k, e in enumerate(aut.edges):
        for i, m in enumerate(letters):
            if e.guard.evaluate_mask(m):
                succ[e.src][i].append((e.dst, marks[k]))
    everyone = (1 << n) - 1
    sim = [everyone] * n
    if isinstance(aut, BuchiAutomaton):
        acc_bits = sum(1 << q for q in aut.accepting)
        for q in aut.accepting:
            sim[q] = acc_bits
    changed = True
    while changed:
        changed = False
        for q in range(n):
            s = sim[q]
            rest = s & ~(1 << q)
            while rest:
                low = rest & -rest
                rest ^= low
                r = low.bit_length() - 1
                ok = True
                for i in range(len(letters)):
                    answers = succ[r][i]
                    for q2, m in succ[q][i]:
                        need = sim[q2]
                        if not any(m & ~m2 == 0 and need >> r2 & 1 for r2, m2 in answers):
                            ok = False
                            break
                    if not ok:
                        break
                if not ok:
                    s &= ~low
                    changed = True
            sim[q] = s
    return sim


def reduce_simulation(aut: A, *, exclusive: bool = False) -> A:
    """Quotient by direct-simulation equivalence, then prune little brothers (see the
    module docstring). With ``exclusive`` only the exclusive letters matter, and the
    guards of the result are restricted to them."""
    n = aut.num_states
    if n == 0:
        return aut
    sim = direct_simulation(aut, exclusive=exclusive)
    cls = [-1] * n
    reps: list[int] = []
    for q in range(n):
        if cls[q] >= 0:
            continue
        c = len(reps)
        reps.append(q)
        for r in range(q, n):
            if cls[r] < 0 and sim[q] >> r & 1 and sim[r] >> q & 1:
                cls[r] = c
    m = len(reps)

    def above(c: int, d: int) -> bool:  # d simulates c (on the quotient)
        return bool(sim[reps[c]] >> reps[d] & 1)

    marks = _marked(aut)
    merged: dict[tuple[int, int, int], Guard] = {}
    for k, e in enumerate(aut.edges):
        key = (cls[e.src], cls[e.dst], marks[k])
        merged[key] = merged[key] | e.guard if key in merged else e.guard
    by_src: dict[int, list[tuple[int, int, Guard]]] = {}
    for (c, d, mk), g in merged.items():
        by_src.setdefault(c, []).append((d, mk, g))
    edges: list[tuple[int, Guard, int, int]] = []
    for c, outs in by_src.items():
        for d1, m1, g1 in outs:
            g = g1
            for d2, m2, g2 in outs:
                if (
                    (d2, m2) != (d1, m1)
                    and m1 & ~m2 == 0
                    and above(d1, d2)
                    and (not above(d2, d1) or m1 != m2)
                    and _overlap(g, g2)
                ):
                    g = g & ~g2
            g = g.restrict_exclusive() if exclusive else g.minimize()
            if not g.is_false:
                edges.append((c, g, d1, m1))
    init = sorted({cls[q] for q in aut.initial})
    initial = [c for c in init if not any(d != c and above(c, d) and not above(d, c) for d in init)]
    names = None if aut.names is None else [aut.names[q] for q in reps]
    if isinstance(aut, GeneralizedBuchiAutomaton):
        return cast(
            Any,
            GeneralizedBuchiAutomaton(
                num_states=m,
                initial=initial,
                edges=[Edge(c, g, d) for c, g, d, _ in edges],
                marks=[
                    frozenset(i for i in range(aut.num_sets) if mk >> i & 1) for *_, mk in edges
                ],
                num_sets=aut.num_sets,
                atoms=aut.atoms,
                names=names,
                metadata=aut.metadata,
            ),
        )
    return cast(
        Any,
        BuchiAutomaton(
            num_states=m,
            initial=initial,
            edges=[Edge(c, g, d) for c, g, d, _ in edges],
            accepting={cls[q] for q in aut.accepting},
            atoms=aut.atoms,
            names=names,
            metadata=aut.metadata,
        ),
    )
