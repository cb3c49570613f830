"""The product of a Kripke structure with a Büchi automaton, explored on the fly.

A product state ``(i, q)``, system state ``i`` and automaton state ``q``, is the integer
``i * nq + q``. As in :mod:`ltlcomm.graphs.product` it means that the system is in ``i``
and the automaton, having read the labels up to and including that of ``i``, is in ``q``:
the initial product states are ``(i0, q1)`` with ``q1`` in ``delta(q0, g(i0))``, and
``(i, q) -> (j, q')`` when ``i -> j`` and ``q'`` in ``delta(q, g(j))``.

The automaton's successors depend only on the letter, and many system states share a
letter: the labels are grouped into letter classes once, and ``delta(q, class)`` is a table
lookup. :meth:`OnTheFlyProduct.find_accepting_component` is Couvreur's on-the-fly
SCC-based emptiness check (iterative, no recursion): it stops as soon as a back edge closes
a cycle in a component that holds an accepting state.
:meth:`OnTheFlyProduct.shortest_lasso` then builds a short counterexample by two
breadth-first searches.

Examples
--------
A two-state system ``a <-> b`` and an automaton that accepts when ``p`` is seen infinitely
often; the only state labelled ``p`` is ``b``:

>>> import networkx as nx
>>> from ltlcomm.checking.system import kripke
>>> from ltlcomm.omega import translate
>>> G = nx.DiGraph([("a", "b"), ("b", "a")])
>>> G.nodes["b"]["labels"] = {"p"}
>>> P = OnTheFlyProduct(kripke(G, "a"), translate("G F p", "tableau"))
>>> component = P.find_accepting_component()
>>> prefix, cycle = P.shortest_lasso(component)
>>> [P.system_state(v) for v in prefix], [P.system_state(v) for v in cycle]
([0], [1, 0])
"""

from __future__ import annotations

from collections import deque
from collections.abc import Iterator, Sequence

from ltlcomm.checking.system import Kripke
from ltlcomm.omega.automaton import BuchiAutomaton

__all__ = ["OnTheFlyProduct"]


class OnTheFlyProduct:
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
        self._class_of: dict[int, int] = {}  # letter mask -> class id
        self._masks: list[int] = []  # class id -> letter mask
        self._class_of_label: dict[frozenset[str], int] = {}
        self.cls: list[int] = []
        """``cls[i]``: the letter class of system state ``i``."""
        self.delta: list[list[tuple[int, ...]]] = [[] for _ in range(nq)]
        """``delta[q][c]``: the automaton's successors of ``q`` on letter class ``c``."""
        self.accepting = [q in automaton.accepting for q in range(nq)]
        self._classify()
        cls = self.cls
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

    def _classify(self) -> None:
        # give the newly discovered system states their letter class
        cls = self.cls
        labels = self.K.labels
        aut = self.automaton
        of_label = self._class_of_label
        for k in range(len(cls), len(labels)):
            label = labels[k]
            c = of_label.get(label)
            if c is None:
                m = aut.letter_mask(label)
                c = self._class_of.get(m)
                if c is None:
                    c = self._class_of[m] = len(self._masks)
                    self._masks.append(m)
                    for q, row in enumerate(self.delta):
                        row.append(tuple(sorted(aut.successors_mask(q, m))))
                of_label[label] = c
            cls.append(c)

    def _expand(self, i: int) -> tuple[int, ...]:
        out = self.K.expand(i)
        if len(self.cls) < len(self.K.labels):
            self._classify()
        return out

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
        out = self.K.succ[i]
        if out is None:
            out = self._expand(i)
        row = self.delta[q]
        cls = self.cls
        return [t * nq + q2 for t in out for q2 in row[cls[t]]]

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
        succ = self.K.succ  # grows as states are discovered: same list object
        expand = self._expand
        acc = self.accepting
        num: dict[int, int] = {}  # dfs number; 0 once its component is finished
        num_get = num.get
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
            # the dfs stack: the states and the iterators over their successor lists
            vstack: list[int] = []
            itstack: list[Iterator[int]] = []
            w = v0
            while True:
                # enter w: number it, make it a root, push its successors
                count += 1
                num[w] = count
                arrival.append(w)
                roots_num.append(count)
                roots_pos.append(len(arrival) - 1)
                i = w // nq
                roots_acc.append(acc[w - i * nq])
                out = succ[i]
                if out is None:
                    out = expand(i)
                row = delta[w - i * nq]
                nxt = [t * nq + q2 for t in out for q2 in row[cls[t]]]
                edges += len(nxt)
                vstack.append(w)
                it = iter(nxt)
                itstack.append(it)
                descend = False
                while True:
                    for w in it:
                        n = num_get(w)
                        if n is None:
                            descend = True
                            break
                        if n:  # an edge back into an unfinished component: merge
                            merged = False
                            while roots_num[-1] > n:
                                roots_num.pop()
                                roots_pos.pop()
                                merged |= roots_acc.pop()
                            if merged or roots_acc[-1]:
                                found = [x for x in arrival[roots_pos[-1] :] if acc[x % nq]]
                                break
                    if descend or found is not None:
                        break
                    # the successors of the top state are done: leave it
                    itstack.pop()
                    v = vstack.pop()
                    if roots_num[-1] == num[v]:  # v is a root: its component is finished
                        roots_num.pop()
                        roots_acc.pop()
                        pos = roots_pos.pop()
                        for x in arrival[pos:]:
                            num[x] = 0
                        del arrival[pos:]
                    if not itstack:
                        break
                    it = itstack[-1]
                if not descend:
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
