"""Synchronous products of automata: the generalized product and Büchi intersection.

The product of ``A`` and ``B`` reads a letter over the union of their atoms and moves both
automata on it; its runs are the pairs of runs. As a generalized Büchi automaton the
acceptance is the union of both conditions, so it accepts exactly the intersection of the
languages; :func:`intersection` degeneralizes it to a state-based Büchi automaton. Only the
reachable pairs are built.

Examples
--------
>>> from ltlcomm.omega.translate import translate
>>> both = intersection(translate("G F a", "tableau"), translate("G !a", "tableau"))
>>> both.is_empty()
True
"""

from __future__ import annotations

from collections import deque
from typing import Any

from ltlcomm.omega.automaton import BuchiAutomaton, Edge, GeneralizedBuchiAutomaton
from ltlcomm.omega.degeneralize import degeneralize

__all__ = ["complete", "intersection", "product"]

Automaton = BuchiAutomaton | GeneralizedBuchiAutomaton


def _as_gba(aut: Automaton) -> GeneralizedBuchiAutomaton:
    return aut if isinstance(aut, GeneralizedBuchiAutomaton) else aut.to_generalized()


def product(
    a: Automaton, b: Automaton, *, budget: Any = None, names: bool = True
) -> GeneralizedBuchiAutomaton:
    """The synchronous product; marks of ``a`` keep their numbers, marks of ``b`` are
    shifted by ``a``'s number of sets. State names are ``"qa,qb"`` (none with
    ``names=False``). ``budget``: a :class:`~ltlcomm.omega.tableau.Budget` checked every
    64 states (:class:`~ltlcomm.errors.BackendTimeout` when it is spent)."""
    ga, gb = _as_gba(a), _as_gba(b)
    atoms = ga.atoms + tuple(x for x in gb.atoms if x not in ga.atoms)
    ea = [
        (e.src, e.guard.with_atoms(atoms), e.dst, m)
        for e, m in zip(ga.edges, ga.marks, strict=True)
    ]
    eb = [
        (e.src, e.guard.with_atoms(atoms), e.dst, m)
        for e, m in zip(gb.edges, gb.marks, strict=True)
    ]
    out_a: dict[int, list] = {}
    out_b: dict[int, list] = {}
    for x in ea:
        out_a.setdefault(x[0], []).append(x)
    for x in eb:
        out_b.setdefault(x[0], []).append(x)
    shift = ga.num_sets
    ids: dict[tuple[int, int], int] = {}
    state_names: list[str] = []
    queue: deque[tuple[int, int]] = deque()

    def state(p: int, q: int) -> int:
        v = ids.get((p, q))
        if v is None:
            v = ids[(p, q)] = len(ids)
            if names:
                state_names.append(f"{ga.state_name(p)},{gb.state_name(q)}")
            queue.append((p, q))
        return v

    initial = [state(p, q) for p in sorted(ga.initial) for q in sorted(gb.initial)]
    edges, marks = [], []
    shifted: dict[frozenset[int], frozenset[int]] = {}
    done = 0
    while queue:
        p, q = queue.popleft()
        src = ids[(p, q)]
        done += 1
        if budget is not None and done & 63 == 0:
            budget.check("the product")
        for _, g1, d1, m1 in out_a.get(p, ()):
            for _, g2, d2, m2 in out_b.get(q, ()):
                g = g1 & g2
                if g.is_false:
                    continue
                edges.append(Edge(src, g, state(d1, d2)))
                m = shifted.get(m2)
                if m is None:
                    m = shifted[m2] = frozenset(x + shift for x in m2)
                marks.append(m1 | m)
    return GeneralizedBuchiAutomaton(
        num_states=len(ids),
        initial=initial,
        edges=edges,
        marks=marks,
        num_sets=ga.num_sets + gb.num_sets,
        atoms=atoms,
        names=state_names if names else None,
        metadata={"backend": "product", "formula": ""},
    )


def intersection(a: Automaton, b: Automaton) -> BuchiAutomaton:
    """A state-based Büchi automaton for the intersection of the languages."""
    return degeneralize(product(a, b))


def complete(aut: BuchiAutomaton) -> BuchiAutomaton:
    """``aut`` with a non-accepting sink: every state gets an edge to the sink on the
    letters it has no edge for, so every word has a run (the language is unchanged).
    An automaton without initial state gets the sink as initial state.

    Examples
    --------
    >>> from ltlcomm.omega import BuchiAutomaton, Edge, Guard
    >>> aut = BuchiAutomaton(num_states=1, initial={0}, accepting={0}, atoms=("p",),
    ...                      edges=[Edge(0, Guard.parse("p", ("p",)), 0)])
    >>> [(e.src, str(e.guard), e.dst) for e in complete(aut).edges]
    [(0, 'p', 0), (0, '!p', 1), (1, 'true', 1)]
    """
    from ltlcomm.omega.guard import Guard

    sink = aut.num_states
    edges = list(aut.edges)
    needs_sink = not aut.initial
    for q in range(aut.num_states):
        covered = Guard.false(aut.atoms)
        for e in aut.edges:
            if e.src == q:
                covered = covered | e.guard
        rest = ~covered
        if not rest.is_false:
            edges.append(Edge(q, rest, sink))
            needs_sink = True
    if not needs_sink:
        return aut
    edges.append(Edge(sink, Guard.true(aut.atoms), sink))
    names = None if aut.names is None else [*aut.names, "sink"]
    return BuchiAutomaton(
        num_states=sink + 1,
        initial=aut.initial or {sink},
        edges=edges,
        accepting=aut.accepting,
        atoms=aut.atoms,
        names=names,
        metadata=aut.metadata,
    )
