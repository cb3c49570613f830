"""The product of a Kripke structure with a Büchi automaton, explored on the fly.

A product state ``(i, q)``, system state ``i`` and automaton state ``q``, is the integer
``i * nq + q``. As in :mod:`ltlcomm.graphs.product` it means that the system is in ``i``
and the automaton, having read the labels up to and including that of ``i``, is in ``q``:
the initial product states are ``(i0, q1)`` with ``q1`` in ``delta(q0, g(i0))``, and
``(i, q) -> (j, q')`` when ``i -> j`` and ``q'`` in ``delta(q, g(j))``.

The automaton's successors depend only on the letter, and many system states share a
letter: the labels are grouped into letter classes once, and ``delta(q, class)`` is a table
lookup. :meth:`Product.find_accepting_component` is Couvreur's on-the-fly SCC-based
emptiness check (iterative, no recursion): it stops as soon as a back edge closes a cycle
in a component that holds an accepting state. :meth:`Product.shortest_lasso` then builds a
short counterexample by two breadth-first searches.

Examples
--------
A two-state system ``a <-> b`` and an automaton that accepts when ``p`` is seen infinitely
often; the only state labelled ``p`` is ``b``:

>>> import networkx as nx
>>> from ltlcomm.checking.system import kripke
>>> from ltlcomm.omega import translate
>>> G = nx.DiGraph([("a", "b"), ("b", "a")])
>>> G.nodes["b"]["labels"] = {"p"}
>>> P = Product(kripke(G, "a"), translate("G F p", "tableau"))
>>> component = P.find_accepting_component()
>>> prefix, cycle = P.shortest_lasso(component)
>>> [P.system_state(v) for v in prefix], [P.system_state(v) for v in cycle]
([0], [1, 0])
"""

from __future__ import annotations

from collections import deque
from collections.abc import Sequence

from ltlcomm.checking.system import Kripke
from ltlcomm.omega.automaton import BuchiAutomaton

__all__ = ["Product"]


class Product:
    """The product ``K x B``, generated state by state.

    Parameters
    ----------
    K
        The system, numbered (:func:`ltlcomm.checking.system.kripke`).
    automaton
        A state-based Büchi automaton; atoms outside its alphabet are ignored, atoms it
        knows but a state does not carry are false there.
    """

    def __init__(self, K: Kripke, automaton: BuchiAutomaton) -> None:
        self.K = K
        self.automaton = automaton
        nq = self.nq = automaton.num_states
        class_of: dict[int, int] = {}
        cls: list[int] = []
        for label in K.labels:
            m = automaton.letter_mask(label)
            c = class_of.get(m)
            if c is None:
                c = class_of[m] = len(class_of)
            cls.append(c)
        masks = list(class_of)  # class id -> letter mask
        self.cls = cls
        self.delta: list[list[tuple[int, ...]]] = [
            [tuple(sorted(automaton.successors_mask(q, m))) for m in masks] for q in range(nq)
        ]
        self.accepting = [q in automaton.accepting for q in range(nq)]
        self.initial: list[int] = sorted(
            {
                i * nq + q1
                for i in K.initial
                for q0 in automaton.initial
                for q1 in self.delta[q0][cls[i]]
            }
        )
        self.explored_states = 0
        self.explored_edges = 0
        self.lasso_states = 0

    def system_state(self, v: int) -> int:
        """The system state's number of product state ``v``."""
        return v // self.nq

    def is_accepting(self, v: int) -> bool:
        """Whether product state ``v`` is accepting."""
        return self.accepting[v % self.nq]

    def successors(self, v: int) -> list[int]:
        """The successors of product state ``v``."""
        nq = self.nq
        i, q = divmod(v, nq)
        row = self.delta[q]
        cls = self.cls
        return [t * nq + q2 for t in self.K.succ[i] for q2 in row[cls[t]]]

    def find_accepting_component(self) -> list[int] | None:
        """Search for a reachable cycle through an accepting state (Couvreur, 1999).

        A depth-first search keeps Tarjan's stack of the states of unfinished components
        and a stack of component roots, each with a flag "holds an accepting state". An edge
        back into an unfinished component merges every root above it into one component; if
        the merged component holds an accepting state, it has an accepting cycle and the
        search stops. Finished components are marked dead and never entered again.

        Returns
        -------
        list of int or None
            The accepting product states of the first accepting component found (each lies
            on a cycle inside it), or None when the product has no accepting cycle. The
            counts :attr:`explored_states` and :attr:`explored_edges` are updated.
        """
        nq = self.nq
        delta = self.delta
        cls = self.cls
        succ = self.K.succ
        acc = self.accepting
        num: dict[int, int] = {}  # dfs number; 0 once its component is finished
        arrival: list[int] = []  # states of unfinished components, in dfs order
        roots_num: list[int] = []
        roots_pos: list[int] = []  # position of the root in `arrival`
        roots_acc: list[bool] = []
        count = 0
        edges = 0
        found: list[int] | None = None
        for v0 in self.initial:
            if v0 in num:
                continue
            count += 1
            num[v0] = count
            arrival.append(v0)
            roots_num.append(count)
            roots_pos.append(len(arrival) - 1)
            roots_acc.append(acc[v0 % nq])
            i, q = divmod(v0, nq)
            row = delta[q]
            vstack = [v0]
            itstack = [iter([t * nq + q2 for t in succ[i] for q2 in row[cls[t]]])]
            while itstack:
                w = next(itstack[-1], -1)
                if w < 0:
                    itstack.pop()
                    v = vstack.pop()
                    if roots_num[-1] == num[v]:
                        roots_num.pop()
                        roots_acc.pop()
                        pos = roots_pos.pop()
                        for x in arrival[pos:]:
                            num[x] = 0
                        del arrival[pos:]
                    continue
                edges += 1
                n = num.get(w)
                if n is None:
                    count += 1
                    num[w] = count
                    arrival.append(w)
                    roots_num.append(count)
                    roots_pos.append(len(arrival) - 1)
                    roots_acc.append(acc[w % nq])
                    i, q = divmod(w, nq)
                    row = delta[q]
                    vstack.append(w)
                    itstack.append(iter([t * nq + q2 for t in succ[i] for q2 in row[cls[t]]]))
                elif n:
                    merged = False
                    while roots_num[-1] > n:
                        roots_num.pop()
                        roots_pos.pop()
                        merged |= roots_acc.pop()
                    if merged or roots_acc[-1]:
                        found = [x for x in arrival[roots_pos[-1] :] if acc[x % nq]]
                        break
            if found is not None:
                break
        self.explored_states += len(num)
        self.explored_edges += edges
        return found

    def shortest_lasso(self, targets: Sequence[int]) -> tuple[list[int], list[int]]:
        """A short lasso of the product through one of ``targets``.

        ``targets`` are accepting states that lie on cycles (those of
        :meth:`find_accepting_component`). A breadth-first search from the initial states
        finds a shortest path to the nearest target ``a``; a second one from ``a`` finds a
        shortest cycle through ``a``.

        Returns
        -------
        (prefix, cycle)
            Product states: ``prefix`` leads from an initial state to (not including) ``a``,
            ``cycle`` starts at ``a`` and its last state has an edge back to ``a``.
        """
        goal = set(targets)
        parent: dict[int, int] = {}
        queue: deque[int] = deque()
        hit = -1
        for v in self.initial:
            parent[v] = -1
            if v in goal and hit < 0:
                hit = v
            queue.append(v)
        while hit < 0 and queue:
            v = queue.popleft()
            for w in self.successors(v):
                if w not in parent:
                    parent[w] = v
                    if w in goal:
                        hit = w
                        break
                    queue.append(w)
        if hit < 0:  # pragma: no cover - the targets were found reachable
            raise AssertionError("no path to the accepting component")
        prefix = []
        v = parent[hit]
        while v >= 0:
            prefix.append(v)
            v = parent[v]
        prefix.reverse()
        # shortest cycle through `hit`
        back: dict[int, int] = {hit: -1}
        queue = deque([hit])
        last = -1
        while last < 0 and queue:
            v = queue.popleft()
            for w in self.successors(v):
                if w == hit:
                    last = v
                    break
                if w not in back:
                    back[w] = v
                    queue.append(w)
        if last < 0:  # pragma: no cover - the target lies on a cycle
            raise AssertionError("the accepting state lies on no cycle")
        cycle = []
        v = last
        while v >= 0:
            cycle.append(v)
            v = back[v]
        cycle.reverse()
        self.lasso_states += len(parent) + len(back)
        return prefix, cycle
