"""The simple cycles of T that can be the suffix of a satisfying run, with their rates (the
paper's Fig. 5), listed on top of the graph layer's lasso enumeration
(:func:`ltlcomm.graphs.simple_lassos`).

Each simple cycle of T is taken with every rotation; for each, the prefix is the simple path
from T's initial state to the rotation's first state with the fewest time steps such that
``prefix . cycle^omega`` satisfies the formula (checked with :func:`ltlcomm.logic.holds`).
The listing is exponential in the size of T: it is meant for the small systems of a report,
and :func:`cycle_options` returns nothing above :data:`CYCLE_ENUMERATION_LIMIT` states.

Examples
--------
>>> from ltlcomm.graphs import TransitionSystem
>>> ts = TransitionSystem(["a", "b", "c"], "a", {s: {s} for s in "abc"},
...                       [("a", "b", 1, 10), ("b", "a", 1, 10), ("b", "c", 1, 20),
...                        ("c", "b", 1, 20)])
>>> [(o.prefix, o.cycle, str(o.rate)) for o in cycle_options(ts, "G F b")]
[(('a',), ('b', 'c'), '1/20'), ((), ('a', 'b'), '1/10')]
"""

from __future__ import annotations

import itertools
from collections.abc import Hashable, Iterator, Sequence
from dataclasses import dataclass
from fractions import Fraction
from typing import Any

import networkx as nx

from ltlcomm.graphs import TransitionSystem, simple_lassos
from ltlcomm.logic import Formula
from ltlcomm.synthesis.plan import NoPlan, Plan

__all__ = ["CYCLE_ENUMERATION_LIMIT", "CycleOption", "cycle_options", "simple_cycles"]

#: Above this many states of T, :func:`cycle_options` lists nothing.
CYCLE_ENUMERATION_LIMIT = 8


@dataclass(frozen=True)
class CycleOption:
    """A simple cycle of T as the suffix of a run that satisfies the formula (Fig. 5).

    ``prefix`` is the cheapest (fewest time steps) simple path from the initial state that
    makes ``prefix . cycle^omega`` satisfy the formula; ``rate`` is M_suf / K_suf over all
    the cycle's edges.
    """

    prefix: tuple[Hashable, ...]
    cycle: tuple[Hashable, ...]
    rate: Fraction
    cycle_steps: int
    cycle_communications: int
    chosen: bool = False

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready form; the rate as an exact ``"p/q"`` string."""
        return {
            "prefix": list(self.prefix),
            "cycle": list(self.cycle),
            "rate": f"{self.rate.numerator}/{self.rate.denominator}",
            "cycle_steps": self.cycle_steps,
            "cycle_communications": self.cycle_communications,
            "chosen": self.chosen,
        }


def simple_cycles(G: nx.DiGraph) -> Iterator[tuple[Hashable, ...]]:
    """Every simple cycle of G in every rotation, from the lassos with an empty prefix.

    A lasso from ``v`` whose prefix is empty is a simple cycle starting at ``v``; over all
    nodes ``v`` that is each rotation of each simple cycle exactly once.

    Examples
    --------
    >>> G = nx.DiGraph([(0, 1), (1, 0), (1, 1)])
    >>> sorted(simple_cycles(G))
    [(0, 1), (1,), (1, 0)]
    """
    for v in G.nodes:
        for lasso in simple_lassos(G, [v]):
            if not lasso.prefix:
                yield lasso.cycle


def _canonical(cycle: Sequence[Hashable]) -> tuple[Hashable, ...]:
    i = min(range(len(cycle)), key=lambda j: repr(cycle[j]))
    return tuple(cycle[i:]) + tuple(cycle[:i])


def cycle_options(
    ts: TransitionSystem,
    formula: str | Formula,
    plan: Plan | NoPlan | None = None,
    *,
    limit: int = CYCLE_ENUMERATION_LIMIT,
) -> tuple[CycleOption, ...]:
    """Every simple cycle of T that is the suffix of some run satisfying ``formula``.

    Parameters
    ----------
    ts
        The transition system T.
    formula
        A next-free LTL formula over T's labels.
    plan
        The plan synthesis chose: its cycle (up to rotation) is marked ``chosen``.
    limit
        Return nothing when T has more states than this (the listing is exponential).

    Returns
    -------
    tuple of CycleOption
        One per simple cycle (in its rotation of cheapest satisfying prefix), sorted by
        rate, then length, then states.
    """
    from ltlcomm.logic import as_formula, holds

    G = ts.graph
    if G.number_of_nodes() > limit:
        return ()
    f = as_formula(formula)
    init = ts.initial

    def letters(nodes: Sequence[Hashable]) -> list[frozenset[str]]:
        return [ts.label(s) for s in nodes]

    def steps(path: Sequence[Hashable]) -> int:
        return sum(int(G.edges[a, b]["w2"]) for a, b in itertools.pairwise(path))

    chosen = _canonical(plan.cycle) if isinstance(plan, Plan) else None
    best: dict[tuple[Hashable, ...], tuple[int, tuple[Hashable, ...], tuple[Hashable, ...]]] = {}
    order: dict[tuple[Hashable, ...], None] = {}  # canonical cycles in order of discovery
    for rot in simple_cycles(G):
        key = _canonical(rot)
        order.setdefault(key, None)
        paths = [[init]] if init == rot[0] else list(nx.all_simple_paths(G, init, rot[0]))
        for path in paths:
            prefix = tuple(path[:-1])
            if holds(f, letters(prefix), letters(rot)):
                cost = steps(path)
                old = best.get(key)
                if old is None or cost < old[0]:
                    best[key] = (cost, prefix, rot)
    out = []
    for key in order:
        if key not in best:
            continue
        _, prefix, rot = best[key]
        walk = [*rot, rot[0]]
        M = sum(int(G.edges[a, b]["w1"]) for a, b in itertools.pairwise(walk))
        K = steps(walk)
        out.append(CycleOption(prefix, rot, Fraction(M, K), K, M, key == chosen))
    return tuple(sorted(out, key=lambda o: (o.rate, len(o.cycle), o.cycle)))
