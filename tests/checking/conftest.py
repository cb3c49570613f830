"""Shared helpers of the checking tests: random systems and the two independent oracles.

* :func:`spot_violated`: Spot's answer. The system becomes a Büchi automaton whose every
  run is accepting (a fresh initial state, each edge labelled by the full minterm of its
  target's label), intersected with Spot's own translation of ``!f``.
* :func:`lasso_violation`: brute force without any automaton. Every lasso of the system up
  to a length bound is evaluated with the formula semantics (:func:`ltlcomm.logic.holds`).
  If the product of the system with an automaton of ``!f`` with ``m`` states is non-empty,
  it has an accepting lasso of at most ``|S| * m`` states, whose projection is a violating
  lasso of the system of the same length; so with the bound ``|S| * m`` the search is exact.
"""

from __future__ import annotations

from collections.abc import Hashable, Iterable, Sequence
from itertools import pairwise

import networkx as nx
import numpy as np
import pytest

from ltlcomm.logic import Formula, as_formula, holds
from ltlcomm.omega import spot_available

needs_spot = pytest.mark.skipif(not spot_available(), reason="Spot's Python bindings absent")

PAPER = "(F p1 & F p2 & F p3 & F p4) & ((G F p1 & G F p2) | (G F p1 & G F p2 & G F p3))"


def random_system(
    rng: np.random.Generator,
    n: int,
    atoms: Sequence[str],
    *,
    density: float = 0.4,
    deadlock_free: bool = True,
) -> nx.DiGraph:
    """A random DiGraph on ``0 .. n-1`` with random ``labels`` (subsets of ``atoms``)."""
    G = nx.DiGraph()
    for i in range(n):
        G.add_node(i, labels=[a for a in atoms if rng.random() < 0.4])
    for i in range(n):
        for j in range(n):
            if rng.random() < density:
                G.add_edge(i, j)
        if deadlock_free and G.out_degree(i) == 0:
            G.add_edge(i, int(rng.integers(n)))
    return G


def labels_of(G: nx.DiGraph, s: Hashable) -> frozenset[str]:
    return frozenset(G.nodes[s].get("labels", ()))


def check_counterexample(
    G: nx.DiGraph,
    initial: Iterable[Hashable],
    formula: Formula | str | None,
    cex: object,
    *,
    stutter: bool = False,
) -> None:
    """The counterexample is a real lasso of G from an initial state and violates f."""
    prefix, cycle = cex.prefix, cex.cycle  # type: ignore[attr-defined]
    assert cycle, "a lasso needs a cycle"
    path = [*prefix, *cycle]
    assert path[0] in set(initial)
    for a, b in [*pairwise(path), (cycle[-1], cycle[0])]:
        ok = G.has_edge(a, b) or (stutter and a == b and G.out_degree(a) == 0)
        assert ok, f"{a!r} -> {b!r} is not an edge"
    trace = cex.trace()  # type: ignore[attr-defined]
    assert trace.prefix == tuple(labels_of(G, s) for s in prefix)
    assert trace.cycle == tuple(labels_of(G, s) for s in cycle)
    if formula is not None:
        assert not holds(formula, trace.prefix, trace.cycle)


def _minterm(label: frozenset[str], aps: dict[str, object]) -> object:
    import buddy

    out = buddy.bddtrue
    for a, var in aps.items():
        out &= var if a in label else -var  # type: ignore[operator]
    return out


def spot_system(
    G: nx.DiGraph, initial: Iterable[Hashable], atoms: Iterable[str], *, stutter: bool = False
) -> object:
    """The system as a Spot automaton (every infinite run accepting)."""
    import buddy
    import spot

    aut = spot.make_twa_graph(spot._bdd_dict)
    aps = {a: buddy.bdd_ithvar(aut.register_ap(a)) for a in sorted(set(atoms))}
    aut.set_buchi()
    nodes = list(G.nodes)
    num = {s: k + 1 for k, s in enumerate(nodes)}
    aut.new_states(len(nodes) + 1)
    aut.set_init_state(0)
    for s in dict.fromkeys(initial):
        aut.new_edge(0, num[s], _minterm(labels_of(G, s), aps), [0])
    for s in nodes:
        succ = list(G.successors(s))
        if not succ and stutter:
            succ = [s]
        for t in succ:
            aut.new_edge(num[s], num[t], _minterm(labels_of(G, t), aps), [0])
    return aut


def spot_violated(
    G: nx.DiGraph, initial: Iterable[Hashable], formula: Formula | str, *, stutter: bool = False
) -> bool:
    """Spot's verdict: some infinite path of G from an initial state violates f."""
    import spot

    f = as_formula(formula)
    neg = spot.translate(f"!({f})")
    return bool(spot_system(G, initial, f.atoms, stutter=stutter).intersects(neg))


def spot_negation_size(formula: Formula | str) -> int:
    import spot

    return int(spot.translate(f"!({as_formula(formula)})", "Buchi", "state-based").num_states())


def lasso_violation(
    G: nx.DiGraph,
    initial: Iterable[Hashable],
    formula: Formula | str,
    max_length: int,
    *,
    stutter: bool = False,
) -> tuple[tuple[Hashable, ...], tuple[Hashable, ...]] | None:
    """A lasso of G (prefix, cycle) of at most ``max_length`` states violating f, or None.

    Traces already evaluated are not evaluated again; paths are enumerated depth first.
    """
    f = as_formula(formula)
    atoms = f.atoms
    lab = {s: labels_of(G, s) & atoms for s in G}

    def successors(s: Hashable) -> list[Hashable]:
        succ = list(G.successors(s))
        return [s] if not succ and stutter else succ

    seen: set[tuple[tuple[frozenset[str], ...], tuple[frozenset[str], ...]]] = set()
    stack: list[list[Hashable]] = [[s] for s in dict.fromkeys(initial)]
    while stack:
        path = stack.pop()
        last = path[-1]
        nxt = successors(last)
        for k, s in enumerate(path):
            if s in nxt:
                word = (tuple(lab[x] for x in path[:k]), tuple(lab[x] for x in path[k:]))
                if word not in seen:
                    seen.add(word)
                    if not holds(f, *word):
                        return tuple(path[:k]), tuple(path[k:])
        if len(path) < max_length:
            stack.extend([*path, t] for t in nxt)
    return None
