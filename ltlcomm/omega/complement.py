"""Complementing Büchi automata: a rank-based construction, or Spot's ``complement``.

:func:`complement` returns a state-based Büchi automaton accepting exactly the infinite
words (over the letters ``2^atoms``) that the input rejects. The built-in construction
is the rank-based one of Kupferman and Vardi with the tight rankings of Friedgut,
Kupferman and Vardi and Schewe's single-rank breakpoint, run on *transition-based*
acceptance (a Büchi automaton's accepting states become marks on the edges leaving them;
a generalized automaton with one set is used as it is, which saves the states that
degeneralizing would add):

* The input is first trimmed and reduced by direct simulation (the language is kept), so
  that ``n`` is as small as possible; the construction is exponential in ``n``.
* When the reduced input, completed with a sink, is *deterministic*, the complement is
  the classic two-copy automaton (``2 (n + 1)`` states at most): copy 1 follows the run,
  copy 2 follows it over unmarked edges only and accepts.
* Otherwise a first phase runs the subset construction. On a transition inside one of
  its SCCs the complement may guess a *tight level ranking* ``f`` of the current subset
  ``S``: ranks ``0 .. r`` with ``r`` odd, every odd rank ``1, 3, .., r`` taken by some
  state, odd ranks only on states with an infinite path of unmarked edges. From then on
  it guesses, letter by letter, a tight ranking ``f'`` of the successor subset with the
  same maximal rank ``r`` and ``f'(q') <= f(q)`` on every edge ``q -> q'`` (the ranks of
  the run DAG never grow), strictly below ``f(q)`` when ``f(q)`` is odd and the edge is
  marked. A breakpoint set ``O`` holds the states of one even rank ``i`` that have not
  yet left it; when ``O`` is empty the state is accepting and ``i`` moves to the next
  even rank. So an accepting run of the complement certifies that every run of the
  input ends at a constant odd rank, where it takes no marked edge; conversely the
  canonical ranking of a rejected word is such a certificate from some point on.

An empty subset (no run left) goes to an accepting sink. The rank-based construction was
chosen over the slice-based one because its correctness argument is short (ranks never
grow along a run, a run that stays at an even rank pins the breakpoint at that rank) and
its states are plain data; its blow-up is ``O((0.76 n)^n)`` macro-states, so a size guard
(``max_states``, and 50 edges per allowed state) refuses inputs that would explode,
naming the numbers. The result is trimmed, quotiented by bisimulation and, when it is
small enough, reduced by direct simulation.

Guards are handled by *letter classes*: letters that every guard of the input treats
alike move the complement alike, so the construction runs over one representative letter
per class and the edges of the result carry the union of the classes, minimised.

Examples
--------
>>> from ltlcomm.omega import BuchiAutomaton, Edge, Guard
>>> atoms = ("a",)
>>> gf_a = BuchiAutomaton(                      # G F a with one state: accept on a
...     num_states=2, initial={0}, accepting={1}, atoms=atoms,
...     edges=[Edge(q, Guard.parse(g, atoms), d) for q in (0, 1)
...            for g, d in (("!a", 0), ("a", 1))])
>>> fg_not_a = complement(gf_a)                 # F G !a
>>> fg_not_a.accepts([{"a"}], [set()]), fg_not_a.accepts([], [{"a"}, set()])
(True, False)
"""

from __future__ import annotations

from collections import deque
from collections.abc import Iterator, Sequence
from typing import Any, cast

from ltlcomm.errors import BackendUnavailable, NotSupportedError, ParameterError
from ltlcomm.omega.automaton import BuchiAutomaton, Edge, GeneralizedBuchiAutomaton
from ltlcomm.omega.determinism import is_deterministic
from ltlcomm.omega.guard import Guard

__all__ = ["COMPLEMENT_BACKENDS", "complement", "letter_partition"]

Automaton = BuchiAutomaton | GeneralizedBuchiAutomaton

COMPLEMENT_BACKENDS = ("builtin", "spot")

_ENUMERATE_ATOMS = 12  # up to this many atoms, letters are enumerated one by one
_SIMULATION_LIMIT = 600  # reduce the result by simulation up to this many states
_EDGES_PER_STATE = 50  # the construction gives up past max_states * this many edges


def letter_partition(
    guards: Sequence[Guard], atoms: Sequence[str], *, max_letters: int = 4096
) -> list[Guard]:
    """The classes of letters that every guard in ``guards`` treats alike, as guards.

    The classes partition ``2^atoms``; each is non-empty. When the guards use at most 12
    atoms, the letters over those atoms are enumerated (each class is then a minimised
    guard of its letters); above, the alphabet is refined symbolically, guard by guard.

    Raises
    ------
    NotSupportedError
        More than ``max_letters`` classes.

    Examples
    --------
    >>> atoms = ("a", "b", "c")
    >>> [str(g) for g in letter_partition([Guard.parse("a", atoms)], atoms)]
    ['!a', 'a']
    """
    atoms_t = tuple(atoms)
    distinct = list(dict.fromkeys(g.with_atoms(atoms_t) for g in guards))
    used = 0
    for g in distinct:
        for p, n in g.cubes:
            used |= p | n
    support = [i for i in range(len(atoms_t)) if used >> i & 1]
    if len(support) <= _ENUMERATE_ATOMS:
        # letters over the atoms the guards mention; the others do not matter
        local_atoms = tuple(atoms_t[i] for i in support)
        classes = _letter_classes_by_bits(distinct, support)
        if len(classes) > max_letters:
            raise NotSupportedError(
                f"complement: the guards split the {1 << len(support)} letters over the "
                f"{len(support)} atoms they use into {len(classes)} classes, more than "
                f"max_letters={max_letters}; raise max_letters or use backend='spot'"
            )
        return [Guard.from_masks(ms, local_atoms).with_atoms(atoms_t) for ms in classes]
    from ltlcomm.omega.letters import letter_regions

    regions = letter_regions(distinct, atoms_t, limit=max_letters)
    if regions is None:
        raise NotSupportedError(
            f"complement: the guards over {len(atoms_t)} atoms split the alphabet into "
            f"more than max_letters={max_letters} classes; raise max_letters or use "
            "backend='spot'"
        )
    return regions


def _letter_classes_by_bits(distinct: list[Guard], support: list[int]) -> list[list[int]]:
    """The letters over the atoms ``support`` (local masks: bit j is atom support[j])
    that every guard treats alike, each class in increasing order, the classes by their
    least letter: the set of all letters split by each guard's set of letters."""
    from ltlcomm.omega.letters import letter_bits

    count = 1 << len(support)
    letters = [
        sum(1 << i for j, i in enumerate(support) if local >> j & 1) for local in range(count)
    ]
    bits = letter_bits(distinct, letters)
    parts = [(1 << count) - 1]
    for g in distinct:
        b = bits[g]
        parts = [x for part in parts for x in (part & b, part & ~b) if x]
    out = []
    for part in parts:
        members = []
        while part:
            low = part & -part
            part ^= low
            members.append(low.bit_length() - 1)
        out.append(members)
    out.sort(key=lambda ms: ms[0])
    return out


def _meta(aut: Automaton, construction: str) -> dict[str, object]:
    formula = aut.metadata.get("formula")
    return {
        "backend": "complement",
        "construction": construction,
        "formula": f"!({formula})" if formula else "",
    }


def _universal(atoms: tuple[str, ...], meta: dict[str, object]) -> BuchiAutomaton:
    return BuchiAutomaton(
        num_states=1,
        initial={0},
        edges=[Edge(0, Guard.true(atoms), 0)],
        accepting={0},
        atoms=atoms,
        metadata=meta,
    )


def _bisimulation_quotient(aut: BuchiAutomaton) -> BuchiAutomaton:
    """The quotient by the coarsest bisimulation that respects acceptance: states with,
    letter class by letter class, the same blocks of successors are merged (the language
    is unchanged). Much cheaper than direct simulation, so it runs first."""
    from ltlcomm.omega.letters import letter_classes

    reps = letter_classes([e.guard for e in aut.edges], aut.atoms)
    sat: dict[Guard, list[int]] = {}
    succ: list[list[set[int]]] = [[set() for _ in reps] for _ in aut.states]
    for e in aut.edges:
        got = sat.get(e.guard)
        if got is None:
            got = sat[e.guard] = [j for j, m in enumerate(reps) if e.guard.evaluate_mask(m)]
        for j in got:
            succ[e.src][j].add(e.dst)
    block = [1 if q in aut.accepting else 0 for q in aut.states]
    count = len(set(block))
    while True:
        sigs: dict[tuple, int] = {}
        block = [
            sigs.setdefault(
                (block[q], tuple(frozenset(block[d] for d in s) for s in succ[q])), len(sigs)
            )
            for q in aut.states
        ]
        if len(sigs) == count:
            break
        count = len(sigs)
    if count == aut.num_states:
        return aut
    rep: dict[int, int] = {}
    for q in aut.states:
        rep.setdefault(block[q], q)
    merged: dict[tuple[int, int], Guard] = {}
    for e in aut.edges:
        if rep[block[e.src]] == e.src:
            key = (block[e.src], block[e.dst])
            merged[key] = merged[key] | e.guard if key in merged else e.guard
    names = None if aut.names is None else [aut.state_name(rep[b]) for b in range(count)]
    return BuchiAutomaton(
        num_states=count,
        initial={block[q] for q in aut.initial},
        edges=[Edge(b, g.minimize(), d) for (b, d), g in merged.items()],
        accepting={block[q] for q in aut.accepting},
        atoms=aut.atoms,
        names=names,
        metadata=aut.metadata,
    )


def _finish(aut: BuchiAutomaton) -> BuchiAutomaton:
    from ltlcomm.omega.translate import reduce
    from ltlcomm.omega.trim import trim

    aut = _bisimulation_quotient(trim(aut))
    if aut.num_states <= _SIMULATION_LIMIT:
        aut = reduce(aut)
    if not aut.num_states:
        # keep one (non-accepting) initial state, as the translators do
        aut = BuchiAutomaton(
            num_states=1, initial={0}, edges=(), accepting=(), atoms=aut.atoms,
            metadata=aut.metadata,
        )  # fmt: skip
    return aut


def _as_tba(aut: Automaton) -> GeneralizedBuchiAutomaton:
    """The same language with one set of accepting edges: a Büchi automaton's edges leaving
    accepting states, a generalized one's only set (all edges when it has none), or the
    degeneralized automaton's when it has several."""
    if isinstance(aut, BuchiAutomaton):
        return aut.to_generalized()
    if aut.num_sets == 1:
        return aut
    if aut.num_sets == 0:
        return GeneralizedBuchiAutomaton(
            num_states=aut.num_states, initial=aut.initial, edges=aut.edges,
            marks=[{0}] * len(aut.edges), num_sets=1, atoms=aut.atoms, names=aut.names,
            metadata=aut.metadata,
        )  # fmt: skip
    from ltlcomm.omega.degeneralize import degeneralize

    return degeneralize(aut).to_generalized()


def _complete(aut: GeneralizedBuchiAutomaton) -> GeneralizedBuchiAutomaton:
    """``aut`` with a sink reached, without marks, on the letters a state has no edge for."""
    sink = aut.num_states
    edges, marks = list(aut.edges), list(aut.marks)
    for q in aut.states:
        covered = Guard.false(aut.atoms)
        for e in aut.out_edges(q):
            covered = covered | e.guard
        rest = ~covered
        if not rest.is_false:
            edges.append(Edge(q, rest, sink))
            marks.append(frozenset())
    if len(edges) == len(aut.edges) and aut.initial:
        return aut
    edges.append(Edge(sink, Guard.true(aut.atoms), sink))
    marks.append(frozenset())
    return GeneralizedBuchiAutomaton(
        num_states=sink + 1, initial=aut.initial or {sink}, edges=edges, marks=marks,
        num_sets=1, atoms=aut.atoms, metadata=aut.metadata,
    )  # fmt: skip


def _complement_deterministic(
    aut: GeneralizedBuchiAutomaton, meta: dict[str, object]
) -> BuchiAutomaton:
    # aut is complete and deterministic: its unique run on a word takes the accepting
    # edges finitely often iff it eventually takes only unmarked edges (copy 2).
    n = aut.num_states
    edges = []
    for e, m in zip(aut.edges, aut.marks, strict=True):
        edges.append(Edge(e.src, e.guard, e.dst))
        edges.append(Edge(e.src, e.guard, n + e.dst))
        if not m:
            edges.append(Edge(n + e.src, e.guard, n + e.dst))
    names = [aut.state_name(q) for q in aut.states] + [f"{aut.state_name(q)}'" for q in aut.states]
    # a run may also be in copy 2 from the start (then the simulation reduction can drop
    # the copy-1 initial state when copy 2 simulates it)
    return BuchiAutomaton(
        num_states=2 * n,
        initial=set(aut.initial) | {n + q for q in aut.initial},
        edges=edges,
        accepting=range(n, 2 * n),
        atoms=aut.atoms,
        names=names,
        metadata=meta,
    )


def _tight_rankings(
    states: Sequence[int], bounds: Sequence[int], even: frozenset[int], r: int
) -> Iterator[tuple[int, ...]]:
    """The rankings ``f`` of ``states`` with ``0 <= f[j] <= bounds[j]``, even on the
    states of ``even``, that take every odd rank ``1, 3, .., r`` (``r`` odd), as
    tuples aligned with ``states``."""
    k = len(states)
    odd_ok = [q not in even for q in states]
    # suffix maxima of the bounds of the states that may take an odd rank
    best_after = [0] * (k + 1)
    for j in range(k - 1, -1, -1):
        best_after[j] = max(best_after[j + 1], bounds[j] if odd_ok[j] else 0)
    free_after = [0] * (k + 1)
    for j in range(k - 1, -1, -1):
        free_after[j] = free_after[j + 1] + (1 if odd_ok[j] else 0)
    need_all = sum(1 << o for o in range(1, r + 1, 2))
    ranks = [0] * k

    def rec(j: int, missing: int) -> Iterator[tuple[int, ...]]:
        if j == k:
            if not missing:
                yield tuple(ranks)
            return
        if missing and (
            missing.bit_count() > free_after[j] or missing.bit_length() - 1 > best_after[j]
        ):
            return
        step = 2 if not odd_ok[j] else 1
        for v in range(0, bounds[j] + 1, step):
            ranks[j] = v
            yield from rec(j + 1, missing & ~(1 << v) if v & 1 else missing)

    yield from rec(0, need_all)


def _no_fair_escape(aut: GeneralizedBuchiAutomaton) -> frozenset[int]:
    """The states with no infinite path of unmarked edges."""
    from ltlcomm.omega.scc import tarjan

    n = aut.num_states
    adj: list[list[int]] = [[] for _ in range(n)]
    for e, m in zip(aut.edges, aut.marks, strict=True):
        if e.guard.cubes and not m:
            adj[e.src].append(e.dst)
    escape: set[int] = set()
    for comp in tarjan(adj):  # successors' components come first
        cyclic = len(comp) > 1 or comp[0] in adj[comp[0]]
        if cyclic or any(d in escape for q in comp for d in adj[q]):
            escape |= set(comp)
    return frozenset(q for q in range(n) if q not in escape)


def _subset_graph(
    start: int, succ: list[list[int]], odd_capable: int
) -> tuple[dict[int, int], dict[int, int]]:
    """The subset construction from ``start`` (``succ[c][q]``: successor bitmask of ``q``
    on letter class ``c``): the SCC index of every reachable non-empty subset, and its
    *room*: the largest ``m`` such that some run of the subset construction from it stays
    forever in subsets with at least ``m`` states of ``odd_capable`` (or ends in the empty
    subset). A tight ranking of maximal rank ``r`` needs ``(r + 1) / 2`` such states at
    every step, so rankings whose subset has less room are dead and not built."""
    from ltlcomm.omega.scc import tarjan

    if not start:
        return {}, {}
    index = {start: 0}
    order = [start]
    adj: list[list[int]] = []
    dies: list[bool] = []
    k = 0
    while k < len(order):
        s = order[k]
        k += 1
        row = []
        dead_end = False
        for per_class in succ:
            s2 = 0
            q = 0
            rest = s
            while rest:
                if rest & 1:
                    s2 |= per_class[q]
                rest >>= 1
                q += 1
            if s2:
                if s2 not in index:
                    index[s2] = len(order)
                    order.append(s2)
                row.append(index[s2])
            else:
                dead_end = True
        adj.append(row)
        dies.append(dead_end)
    comp = {}
    for c, members in enumerate(tarjan(adj)):
        for v in members:
            comp[order[v]] = c
    count = [(s & odd_capable).bit_count() for s in order]
    room = dict.fromkeys(order, 0)
    for m in range(1, max(count) + 1):
        alive = {v for v in range(len(order)) if count[v] >= m}
        changed = True
        while changed:
            changed = False
            for v in list(alive):
                if not dies[v] and not any(d in alive for d in adj[v]):
                    alive.discard(v)
                    changed = True
        if not alive:
            break
        for v in alive:
            room[order[v]] = m
    return comp, room


_Key = tuple  # a macro-state: _SINK, (subset,) or (ranking, breakpoint, even rank)
_SINK: _Key = ("sink",)


class _RankConstruction:
    """The rank-based complement of one reduced transition-based automaton.

    The steps: letter classes and successor bitmasks of the input (``__init__``), the
    subset graph that decides where rankings may be guessed (``run``), the breadth-first
    exploration of the macro-states (``explore``: subset moves, then ranking moves), and
    the result's edges over unions of letter classes (``automaton``). Macro-states are
    numbered in the order they are first reached.
    """

    def __init__(self, aut: GeneralizedBuchiAutomaton, max_states: int, max_letters: int):
        self.aut = aut
        self.max_states = max_states
        self.n = aut.num_states
        # Only a state with an infinite path of unmarked edges can carry an odd rank in
        # the canonical ranking of a rejected word (an odd-ranked vertex of the run DAG
        # starts such a path); every other state gets even ranks only.
        self.even = _no_fair_escape(aut)
        self.even_mask = sum(1 << q for q in self.even)
        guards = [e.guard for e in aut.edges]
        self.classes = letter_partition(guards, aut.atoms, max_letters=max_letters)
        self.succ, self.marked = self._successor_masks()
        self.ids: dict[_Key, int] = {}
        self.names: list[str] = []
        self.accepting: set[int] = set()
        self.queue: deque[_Key] = deque()
        self.tight_cache: dict[tuple, list[tuple[int, ...]]] = {}
        self.subset_scc: dict[int, int] = {}
        self.room: dict[int, int] = {}

    def _successor_masks(self) -> tuple[list[list[int]], list[list[int]]]:
        """succ[c][q] / marked[c][q]: bitmasks of the successors of q on the letters of
        class c, over any edge / over a marked edge."""
        aut, n = self.aut, self.n
        reps = [g.pick() for g in self.classes]
        succ = [[0] * n for _ in self.classes]
        marked = [[0] * n for _ in self.classes]
        for e, mk in zip(aut.edges, aut.marks, strict=True):
            for c, m in enumerate(reps):
                assert m is not None
                if e.guard.evaluate_mask(m):
                    succ[c][e.src] |= 1 << e.dst
                    if mk:
                        marked[c][e.src] |= 1 << e.dst
        return succ, marked

    def members(self, mask: int) -> list[int]:
        return [q for q in range(self.n) if mask >> q & 1]

    def too_big(self, what: str) -> NotSupportedError:
        return NotSupportedError(
            f"complement: the rank-based construction for a {self.n}-state automaton (after "
            f"reduction; {self.n - len(self.even)} states may take odd ranks, "
            f"{len(self.classes)} letter classes) passed {what}; "
            "raise max_states or use backend='spot'"
        )

    def state(self, key: _Key) -> int:
        """The number of a macro-state, queued for exploration when new."""
        v = self.ids.get(key)
        if v is not None:
            return v
        names = self.names
        if len(names) >= self.max_states:
            raise self.too_big(f"max_states={self.max_states} macro-states")
        v = self.ids[key] = len(names)
        if key == _SINK:
            names.append("sink")
            self.accepting.add(v)
        elif len(key) == 1:
            names.append("{" + ",".join(map(str, self.members(key[0]))) + "}")
        else:
            f, o, i = key
            ranked = ",".join(f"{q}:{x}" for q, x in enumerate(f) if x >= 0)
            names.append(f"{{{ranked}}} O{{{','.join(map(str, self.members(o)))}}} i{i}")
            if not o:
                self.accepting.add(v)
        self.queue.append(key)
        return v

    def tight(self, states: tuple[int, ...], bounds: tuple[int, ...], r: int) -> list:
        key = (states, bounds, r)
        got = self.tight_cache.get(key)
        if got is None:
            got = self.tight_cache[key] = list(_tight_rankings(states, bounds, self.even, r))
        return got

    def as_ranking(self, states: tuple[int, ...], ranks: tuple[int, ...]) -> tuple[int, ...]:
        f = [-1] * self.n
        for q, x in zip(states, ranks, strict=True):
            f[q] = x
        return tuple(f)

    def run(self, meta: dict[str, object]) -> BuchiAutomaton:
        start = sum(1 << q for q in self.aut.initial)
        # The subset automaton first: jumping to the ranking phase only on transitions
        # inside one of its SCCs stays complete (the subset run of every word ends in an
        # SCC and takes its internal transitions infinitely often) and saves most of the
        # guessed rankings.
        odd_capable = ((1 << self.n) - 1) & ~self.even_mask
        self.subset_scc, self.room = _subset_graph(start, self.succ, odd_capable)
        initial = [self.state(_SINK if not start else (start,))]
        return self.automaton(self.explore(), initial, meta)

    def explore(self) -> list[dict[int, list[int]]]:
        """Per macro-state, its moves: destination -> letter classes."""
        ids, queue, limit = self.ids, self.queue, _EDGES_PER_STATE * self.max_states
        out: list[dict[int, list[int]]] = []
        num_edges = 0
        while queue:
            key = queue.popleft()
            src = ids[key]
            # states leave the queue in the order of their numbers: out[src - 1] is complete
            if src:
                num_edges += len(out[src - 1])
                if num_edges > limit:
                    raise self.too_big(f"{limit} edges ({_EDGES_PER_STATE} per allowed state)")
            moves: dict[int, list[int]] = {}
            out.append(moves)
            if key == _SINK:
                for c in range(len(self.classes)):
                    moves.setdefault(src, []).append(c)
            elif len(key) == 1:
                self.subset_moves(key[0], moves)
            else:
                self.ranking_moves(key, moves)
        return out

    def subset_moves(self, s: int, moves: dict[int, list[int]]) -> None:
        """The subset phase: the successor subset on each class, and the guessed tight
        rankings of it when the move stays inside an SCC of the subset graph."""
        subset_scc, state = self.subset_scc, self.state
        here = self.members(s)
        for c, per_class in enumerate(self.succ):
            s2 = 0
            for q in here:
                s2 |= per_class[q]
            if not s2:
                moves.setdefault(state(_SINK), []).append(c)
                continue
            moves.setdefault(state((s2,)), []).append(c)
            if subset_scc[s] == subset_scc[s2]:
                self.guess_rankings(s2, c, moves)

    def guess_rankings(self, s2: int, c: int, moves: dict[int, list[int]]) -> None:
        even, state = self.even, self.state
        states = tuple(self.members(s2))
        free = min(self.room[s2], sum(1 for q in states if q not in even))
        for r in range(1, 2 * free, 2):
            bounds = tuple(r if q not in even else r - 1 for q in states)
            for ranks in self.tight(states, bounds, r):
                d = state((self.as_ranking(states, ranks), 0, 0))
                moves.setdefault(d, []).append(c)

    def rank_bounds(self, f: tuple[int, ...], c: int) -> list[int]:
        """The highest rank each successor may take on class ``c`` (-1: no successor)."""
        succ, marked = self.succ[c], self.marked[c]
        bound = [-1] * self.n
        for q, x in enumerate(f):
            if x < 0:
                continue
            targets = succ[q]
            # an odd rank may not stay the same across a marked edge
            drop = marked[q] if x & 1 else 0
            while targets:
                low = targets & -targets
                targets ^= low
                d = low.bit_length() - 1
                y = x - 1 if drop & low else x
                if bound[d] < 0 or y < bound[d]:
                    bound[d] = y
        return bound

    def ranking_moves(self, key: _Key, moves: dict[int, list[int]]) -> None:
        """The ranking phase: on each class, every tight ranking of the successors below
        the bounds, with the breakpoint set carried along or restarted at the next even
        rank."""
        f, o, i = key
        r = max(f)
        n, even_mask, room, state = self.n, self.even_mask, self.room, self.state
        for c in range(len(self.classes)):
            bound = self.rank_bounds(f, c)
            states = tuple(q for q in range(n) if bound[q] >= 0)
            if not states:
                moves.setdefault(state(_SINK), []).append(c)
                continue
            if 2 * room[sum(1 << q for q in states)] < r + 1:
                continue
            bounds = tuple(
                bound[q] - 1 if (even_mask >> q & 1 and bound[q] & 1) else bound[q] for q in states
            )
            o_next = 0
            if o:
                for q in self.members(o):
                    o_next |= self.succ[c][q]
            for ranks in self.tight(states, bounds, r):
                f2 = self.as_ranking(states, ranks)
                if o:
                    key2 = (f2, o_next & _rank_set(states, ranks, i), i)
                else:
                    i2 = (i + 2) % (r + 1)
                    key2 = (f2, _rank_set(states, ranks, i2), i2)
                moves.setdefault(state(key2), []).append(c)

    def automaton(
        self, out: list[dict[int, list[int]]], initial: list[int], meta: dict[str, object]
    ) -> BuchiAutomaton:
        """The macro-states as a Büchi automaton, each edge guarded by the union of its
        letter classes (minimised once per distinct union)."""
        atoms, classes = self.aut.atoms, self.classes
        guard_cache: dict[tuple[int, ...], Guard] = {}

        def guard(cs: list[int]) -> Guard:
            k = tuple(sorted(set(cs)))
            g = guard_cache.get(k)
            if g is None:
                g = Guard.false(atoms)
                for c in k:
                    g = g | classes[c]
                g = guard_cache[k] = g.minimize()
            return g

        edges = [
            Edge(src, guard(cs), dst) for src, moves in enumerate(out) for dst, cs in moves.items()
        ]
        return BuchiAutomaton(
            num_states=len(self.names),
            initial=initial,
            edges=edges,
            accepting=self.accepting,
            atoms=atoms,
            names=self.names,
            metadata=meta,
        )


def _rank_set(states: tuple[int, ...], ranks: tuple[int, ...], i: int) -> int:
    """The bitmask of the states of rank ``i``."""
    return sum(1 << q for q, x in zip(states, ranks, strict=True) if x == i)


def _complement_ranks(
    aut: GeneralizedBuchiAutomaton, meta: dict[str, object], max_states: int, max_letters: int
) -> BuchiAutomaton:
    return _RankConstruction(aut, max_states, max_letters).run(meta)


def _complement_spot(aut: Automaton) -> BuchiAutomaton:
    try:
        import spot
    except ImportError as exc:
        from ltlcomm.omega.backends import INSTALL_HINTS

        raise BackendUnavailable(
            f"complement(backend='spot') needs Spot's Python bindings: {INSTALL_HINTS['spot']}"
        ) from exc
    from ltlcomm.omega.hoa import read_hoa_all
    from ltlcomm.omega.relabel import with_atoms
    from ltlcomm.omega.trim import trim

    # Spot 2.13's complement can return an empty automaton for an input whose initial
    # state has no edge and whose unreachable states are nondeterministic; trimmed input
    # (no unreachable or dead states) avoids that.
    small: Automaton = trim(cast(Any, aut))
    if not small.initial:
        return _universal(aut.atoms, _meta(aut, "trivial"))
    result = spot.postprocess(spot.complement(spot.automaton(small.to_hoa())), "Buchi", "SBAcc")
    back = read_hoa_all(result.to_str("hoa"))[0]
    assert isinstance(back, BuchiAutomaton)
    meta = {**_meta(aut, "spot"), "backend": "spot"}
    return with_atoms(back, aut.atoms).replace(metadata=meta, names=None)


def complement(
    aut: Automaton,
    *,
    backend: str = "builtin",
    max_states: int = 20_000,
    max_letters: int = 4096,
) -> BuchiAutomaton:
    """A state-based Büchi automaton accepting exactly the words ``aut`` rejects.

    Parameters
    ----------
    aut
        A Büchi automaton, or a generalized one (with one acceptance set it is used as
        it is, with several it is degeneralized first). Words are over the letters
        ``2^aut.atoms``; the result has the same atoms.
    backend
        ``"builtin"``: the rank-based construction described in the module docstring (the
        two-copy construction when the reduced input is deterministic). ``"spot"``:
        Spot's ``complement``, then ``postprocess`` to state-based Büchi.
    max_states
        The most macro-states the built-in construction may create before it gives up.
    max_letters
        The most letter classes (see :func:`letter_partition`) the built-in construction
        works over.

    Returns
    -------
    BuchiAutomaton
        Trimmed, quotiented by bisimulation (and reduced by direct simulation up to 600
        states); at least one state.
        ``metadata["formula"]`` is ``!(f)`` when ``aut`` records a formula ``f``;
        ``metadata["construction"]`` is ``"rank"``, ``"deterministic"``, ``"trivial"``
        or ``"spot"``.

    Raises
    ------
    NotSupportedError
        The built-in construction would need more than ``max_states`` macro-states or
        ``max_letters`` letter classes; the message gives the numbers.
    BackendUnavailable
        ``backend="spot"`` without Spot's Python bindings.
    ParameterError
        An unknown backend name, or ``max_states`` / ``max_letters`` below 1.

    Examples
    --------
    >>> from ltlcomm.omega import translate
    >>> fg_a = translate("F G a", backend="tableau")  # not determinizable as Büchi
    >>> gf_not_a = complement(fg_a)
    >>> gf_not_a.accepts([], [{"a"}, set()]), gf_not_a.accepts([set()], [{"a"}])
    (True, False)
    >>> gf_not_a.metadata["formula"]
    '!(F G a)'
    """
    if backend not in COMPLEMENT_BACKENDS:
        raise ParameterError(
            f"complement: unknown backend {backend!r}; choose one of "
            f"{', '.join(COMPLEMENT_BACKENDS)}"
        )
    for name, value in (("max_states", max_states), ("max_letters", max_letters)):
        if isinstance(value, bool) or not isinstance(value, int) or value < 1:
            raise ParameterError(f"complement: {name} must be an int >= 1, got {value!r}")
    if backend == "spot":
        return _complement_spot(aut)
    from ltlcomm.omega.translate import reduce

    small = reduce(_as_tba(aut))
    if not small.initial or not any(small.marks):
        return _universal(aut.atoms, _meta(aut, "trivial"))
    full = _complete(small)
    if is_deterministic(full):
        return _finish(_complement_deterministic(full, _meta(aut, "deterministic")))
    return _finish(_complement_ranks(small, _meta(aut, "rank"), max_states, max_letters))
