"""The time objective (Remark 4, (37)): the accepting run of least prefix-plus-cycle time
whose cycle rate is below rho_bar.

This is a resource-constrained cycle problem. With ``rho_bar = p/q`` the constraint
``sum w1 / sum w2 < p/q`` on a closed walk is ``sum (q w1 - p w2) < 0``, an integer cost.
For an entry node e (reached by a least-time prefix of time ``d(e)``), a dynamic program
over the integer time t gives, for every node v and flag "an accepting node was passed",
the least cost of a walk from e of time exactly t; the least t at which e itself is
reached with the flag set and negative cost is the shortest admissible cycle through e.
The time is bounded by U, the total time of the rate-optimal plan (which is admissible),
so the program runs over ``t <= U - d(e)`` and is exact.

Examples
--------
Two cycles through the accepting node 0: ``0 -> 1 -> 0`` (2 communications in 4 steps, rate
1/2) and ``0 -> 2 -> 0`` (1 communication in 10 steps). With rho_bar = 1/3 only the long
one qualifies:

>>> import networkx as nx
>>> from fractions import Fraction
>>> G = nx.DiGraph()
>>> G.add_edge(0, 1, w1=1, w2=2); G.add_edge(1, 0, w1=1, w2=2)
>>> G.add_edge(0, 2, w1=1, w2=5); G.add_edge(2, 0, w1=0, w2=5)
>>> least_time_cycle(G, 0, frozenset({0}), Fraction(1, 3), budget=50)
(10, [0, 2])
"""

from __future__ import annotations

from collections.abc import Hashable
from fractions import Fraction

import networkx as nx

__all__ = ["least_time_cycle"]

Node = Hashable


def least_time_cycle(
    G: nx.DiGraph,
    entry: Node,
    accepting: frozenset[Node],
    rho_bar: Fraction,
    budget: int,
) -> tuple[int, list[Node]] | None:
    """The least-time closed walk from `entry` through an accepting node with rate below
    `rho_bar`, of time at most `budget`.

    Parameters
    ----------
    G : networkx.DiGraph
        Edge attributes ``w1`` (int >= 0) and ``w2`` (int >= 1).
    entry : node
    accepting : frozenset
    rho_bar : Fraction
    budget : int
        Largest cycle time considered.

    Returns
    -------
    (time, walk) or None
        `walk` lists the nodes from `entry` (the closing edge back to `entry` implied);
        among walks of the least time, one of least cost ``sum (q w1 - p w2)`` (lowest
        rate). None when no admissible walk fits the budget.
    """
    p, q = rho_bar.numerator, rho_bar.denominator
    out = [(u, v, q * d["w1"] - p * d["w2"], int(d["w2"])) for u, v, d in G.edges(data=True)]
    by_src: dict[Node, list[tuple[Node, int, int]]] = {}
    for u, v, c, t in out:
        by_src.setdefault(u, []).append((v, c, t))
    start_flag = entry in accepting
    # layer[t] : (node, flag) -> (cost, parent key (t', node', flag'))
    Layer = dict[tuple[Node, bool], tuple[int, tuple[int, Node, bool] | None]]
    layers: list[Layer] = [{} for _ in range(budget + 1)]
    layers[0][(entry, start_flag)] = (0, None)
    for t in range(budget + 1):
        layer = layers[t]
        if t > 0:
            hit = layer.get((entry, True))
            if hit is not None and hit[0] < 0:
                return t, _walk(layers, t, entry)
        # a walk back at the entry is extended too: a closed walk may pass it twice
        for (u, flag), (cost, _) in list(layer.items()):
            for v, c, dt in by_src.get(u, ()):
                t2 = t + dt
                if t2 > budget:
                    continue
                f2 = flag or v in accepting
                key = (v, f2)
                old = layers[t2].get(key)
                nc = cost + c
                if old is None or nc < old[0]:
                    layers[t2][key] = (nc, (t, u, flag))
    return None


def _walk(layers: list[dict], t: int, entry: Node) -> list[Node]:
    nodes: list[Node] = []
    key: tuple[int, Node, bool] | None = layers[t][(entry, True)][1]
    while key is not None:
        t0, u, flag = key
        nodes.append(u)
        key = layers[t0][(u, flag)][1]
    nodes.reverse()
    return nodes
