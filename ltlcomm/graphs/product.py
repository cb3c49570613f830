"""The product T x B of a transition system and a Büchi automaton.

The construction is the standard one (Baier and Katoen, Def. 4.62), not the paper's
Definition 6, which never lets the automaton read the first letter g(s_init) (PAPER_NOTES
point 3). A product state ``(s, q)`` means: T is in ``s`` and the automaton, having read
the labels of the states up to and including ``s``, is in ``q``.

- initial states: ``{(s_init, q') : q0 in Q_init, q' in delta_B(q0, g(s_init))}``;
- edges: ``(s, q) -> (s', q')`` iff ``s -> s'`` in T and ``q' in delta_B(q, g(s'))``,
  carrying the weights ``w1``, ``w2`` of the T edge;
- accepting states: ``(s, q)`` with ``q`` accepting.

A run ``(s0, q1) (s1, q2) ...`` visits accepting states infinitely often exactly when the
automaton run ``q0 q1 q2 ...`` on ``g(s0) g(s1) ...`` is accepting, so the accepting runs
of the product are the runs of T whose trace satisfies the formula.

Examples
--------
``phi = F p2`` (an automaton waiting for ``p2``) on a T whose initial state is labelled p1:

>>> from ltlcomm.graphs import TransitionSystem, product
>>> from ltlcomm.omega import BuchiAutomaton, Edge, Guard
>>> atoms = ("p1", "p2")
>>> aut = BuchiAutomaton(num_states=2, initial={0}, accepting={1}, atoms=atoms, edges=[
...     Edge(0, Guard.parse("!p2", atoms), 0), Edge(0, Guard.parse("p2", atoms), 1),
...     Edge(1, Guard.parse("true", atoms), 1)])
>>> ts = TransitionSystem(["a", "b"], "a", {"a": {"p1"}, "b": {"p2"}},
...                       [("a", "b", 1, 5), ("b", "a", 1, 5)])
>>> P = product(ts, aut)
>>> sorted(P.initial), sorted(P.accepting)
([('a', 0)], [('a', 1), ('b', 1)])
"""

from __future__ import annotations

from collections import deque
from collections.abc import Hashable, Mapping
from dataclasses import dataclass
from typing import TYPE_CHECKING

import networkx as nx

from ltlcomm.errors import NotSupportedError
from ltlcomm.graphs.transition_system import TransitionSystem

if TYPE_CHECKING:  # pragma: no cover
    from ltlcomm.omega import BuchiAutomaton

__all__ = ["Product", "product"]

ProductState = tuple[Hashable, int]


@dataclass(frozen=True)
class Product:
    """The reachable part of T x B."""

    graph: nx.DiGraph
    """Nodes ``(s, q)`` (T state, automaton state) with attributes ``state``, ``q`` and
    ``accepting``; edges with the T edge's ``w1``, ``w2`` (the payload stays in T)."""
    initial: frozenset[ProductState]
    """The initial product states."""
    accepting: frozenset[ProductState]
    """The reachable accepting product states."""
    ts: TransitionSystem
    """The transition system T."""
    automaton: BuchiAutomaton
    """The Büchi automaton B."""

    def trace(self, states: tuple[ProductState, ...]) -> tuple[frozenset[str], ...]:
        """The labels ``g(s)`` of a sequence of product states."""
        return tuple(self.ts.label(s) for s, _ in states)


def product(ts: TransitionSystem, automaton: BuchiAutomaton) -> Product:
    """Return the reachable part of ``ts x automaton`` (the standard construction).

    Parameters
    ----------
    ts : TransitionSystem
    automaton : BuchiAutomaton
        State-based Büchi automaton; atoms it does not know are false in its letters,
        labels of T it does not mention are ignored.

    Returns
    -------
    Product

    Raises
    ------
    NotSupportedError
        If the automaton was built for exclusive letters (``metadata["exclusive"]``) but
        some state of T satisfies two or more propositions of the automaton.
    """
    atoms = set(automaton.atoms)
    if automaton.metadata.get("exclusive"):
        for s in ts.states:
            both = sorted(ts.label(s) & atoms)
            if len(both) > 1:
                raise NotSupportedError(
                    f"the automaton was built for exclusive propositions, but state {s!r} "
                    f"satisfies {both}; translate the formula with exclusive=False"
                )
    mask_of: dict[Hashable, int] = {s: automaton.letter_mask(ts.label(s)) for s in ts.states}
    cache: dict[tuple[int, int], frozenset[int]] = {}

    def step(q: int, s: Hashable) -> frozenset[int]:
        key = (q, mask_of[s])
        found = cache.get(key)
        if found is None:
            found = automaton.successors_mask(q, key[1])
            cache[key] = found
        return found

    s0 = ts.initial
    initial = frozenset((s0, q1) for q0 in automaton.initial for q1 in step(q0, s0))
    accepting_q = automaton.accepting
    G = nx.DiGraph()
    for node in initial:
        G.add_node(node, state=node[0], q=node[1], accepting=node[1] in accepting_q)
    tsg = ts.graph
    queue = deque(sorted(initial, key=repr))
    while queue:
        s, q = queue.popleft()
        for t, d in tsg.adj[s].items():
            for q2 in step(q, t):
                node = (t, q2)
                if node not in G:
                    G.add_node(node, state=t, q=q2, accepting=q2 in accepting_q)
                    queue.append(node)
                G.add_edge((s, q), node, w1=d["w1"], w2=d["w2"])
    acc = frozenset(v for v, a in G.nodes(data="accepting") if a)
    return Product(G, initial, acc, ts, automaton)


def _summary(P: Product) -> Mapping[str, int]:  # pragma: no cover - debugging aid
    return {"states": P.graph.number_of_nodes(), "edges": P.graph.number_of_edges()}
