"""Enumeration of simple accepting lassos: the brute-force oracle, and a tool for small
inputs.

A *simple lasso* of a graph is a path ``u0 u1 ... u_{n-1}`` of distinct nodes starting at
an initial node, closed by an edge ``u_{n-1} -> u_j``: the prefix is ``u0 .. u_{j-1}``, the
cycle ``u_j .. u_{n-1}``, and the run is ``prefix . cycle^omega``. It is *accepting* when
the cycle holds an accepting node. Every accepting run of a finite graph has the same
infinite-visit behaviour as some lasso, but the optimum over all runs need not be a simple
lasso (see :mod:`ltlcomm.synthesis`): the enumeration is an oracle for what it enumerates.

Examples
--------
>>> import networkx as nx
>>> G = nx.DiGraph([(0, 1), (1, 2), (2, 1), (2, 0)])
>>> [(l.prefix, l.cycle) for l in simple_lassos(G, initial=[0], accepting={2})]
[((0,), (1, 2)), ((), (0, 1, 2))]
"""

from __future__ import annotations

from collections.abc import Collection, Hashable, Iterable, Iterator
from dataclasses import dataclass
from fractions import Fraction
from typing import TYPE_CHECKING, Any

import networkx as nx

if TYPE_CHECKING:  # pragma: no cover
    from ltlcomm.graphs.product import Product

__all__ = ["Lasso", "accepting_lassos", "simple_lassos"]


@dataclass(frozen=True)
class Lasso:
    """A lasso ``prefix . cycle^omega`` of nodes (cycle non-empty; its last node has an
    edge back to its first)."""

    prefix: tuple[Hashable, ...]
    cycle: tuple[Hashable, ...]

    def ratio(self, G: nx.DiGraph, w1: str = "w1", w2: str = "w2") -> Fraction:
        """``sum w1 / sum w2`` over all edges of the cycle, the closing one included."""
        nodes = self.cycle
        num: Any = 0
        den: Any = 0
        for u, v in zip(nodes, (*nodes[1:], nodes[0]), strict=True):
            num += G.edges[u, v][w1]
            den += G.edges[u, v][w2]
        return Fraction(num) / Fraction(den)


def simple_lassos(
    G: nx.DiGraph,
    initial: Iterable[Hashable],
    accepting: Collection[Hashable] | None = None,
    *,
    limit: int | None = None,
) -> Iterator[Lasso]:
    """Yield the simple lassos of G from the initial nodes, each exactly once.

    Parameters
    ----------
    G : networkx.DiGraph
    initial : iterable
        Start nodes (those not in G are ignored).
    accepting : collection, optional
        When given, only lassos whose cycle holds one of these nodes.
    limit : int, optional
        Stop after this many lassos.

    Yields
    ------
    Lasso
        In depth-first order, successors in G's adjacency order.
    """
    acc = None if accepting is None else set(accepting)
    count = 0
    for start in initial:
        if start not in G:
            continue
        path = [start]
        index = {start: 0}
        # acc_prefix[i] = number of accepting nodes among path[:i]
        acc_count = [0, int(acc is None or start in acc)]
        stack = [iter(G.successors(start))]
        while stack:
            advanced = False
            for v in stack[-1]:
                j = index.get(v)
                if j is not None:
                    if acc is None or acc_count[len(path)] - acc_count[j] > 0:
                        yield Lasso(tuple(path[:j]), tuple(path[j:]))
                        count += 1
                        if limit is not None and count >= limit:
                            return
                    continue
                index[v] = len(path)
                path.append(v)
                acc_count.append(acc_count[-1] + int(acc is None or v in acc))
                stack.append(iter(G.successors(v)))
                advanced = True
                break
            if not advanced:
                stack.pop()
                gone = path.pop()
                del index[gone]
                acc_count.pop()


def accepting_lassos(P: Product, *, limit: int | None = None) -> Iterator[Lasso]:
    """The simple accepting lassos of a :class:`~ltlcomm.graphs.product.Product`."""
    return simple_lassos(P.graph, sorted(P.initial, key=repr), P.accepting, limit=limit)
