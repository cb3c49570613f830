"""Strongly connected components of a product, the accepting ones, and reachability.

An *accepting* component holds an accepting state and at least one cycle (more than one
node, or a self-loop): only there can a run visit accepting states infinitely often.

Examples
--------
>>> import networkx as nx
>>> G = nx.DiGraph([(0, 1), (1, 0), (1, 2), (2, 3)])
>>> accepting_components(G, accepting={0, 3})
[frozenset({0, 1})]
>>> sorted(reachable(G, [2]))
[2, 3]
"""

from __future__ import annotations

from collections.abc import Collection, Hashable, Iterable

import networkx as nx

__all__ = ["accepting_components", "cyclic_components", "reachable"]


def cyclic_components(G: nx.DiGraph) -> list[frozenset[Hashable]]:
    """The strongly connected components of G that contain a cycle."""
    out = []
    for comp in nx.strongly_connected_components(G):
        if len(comp) > 1 or any(G.has_edge(v, v) for v in comp):
            out.append(frozenset(comp))
    return out


def accepting_components(
    G: nx.DiGraph, accepting: Collection[Hashable]
) -> list[frozenset[Hashable]]:
    """The cyclic strongly connected components of G holding an accepting node, ordered
    by their smallest node's repr (deterministic)."""
    acc = set(accepting)
    comps = [c for c in cyclic_components(G) if c & acc]
    return sorted(comps, key=lambda c: min(repr(v) for v in c))


def reachable(G: nx.DiGraph, sources: Iterable[Hashable]) -> set[Hashable]:
    """The nodes reachable from `sources` (the sources included)."""
    seen: set[Hashable] = set()
    stack = [s for s in sources if s in G]
    seen.update(stack)
    while stack:
        u = stack.pop()
        for v in G.successors(u):
            if v not in seen:
                seen.add(v)
                stack.append(v)
    return seen
