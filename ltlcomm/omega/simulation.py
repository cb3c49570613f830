"""Direct simulation: the relation, the quotient, and pruning of little brothers.

State ``r`` *directly simulates* ``q`` when ``r`` can answer every edge of ``q`` on the same
letter with an edge that carries at least the same acceptance (for a Büchi automaton:
``r`` is accepting when ``q`` is) into a state that again simulates ``q``'s target. The
largest such relation is computed by refinement over a finite set of representative
letters (letters that every guard treats alike are one class). Then

* states that simulate each other are merged (the quotient keeps the language), and
* an edge ``q -> x`` loses the letters on which ``q`` also has an edge into a state that
  strictly simulates ``x`` with at least the same marks (Bustan and Grumberg's
  "little brothers"; language-preserving for direct simulation), and an initial state
  strictly simulated by another initial state stops being initial.

Examples
--------
>>> from ltlcomm.omega import BuchiAutomaton, Edge, Guard
>>> t = Guard.true(("p",))
>>> p = Guard.parse("p", ("p",))
>>> aut = BuchiAutomaton(num_states=3, initial={0}, accepting={1, 2}, atoms=("p",),
...     edges=[Edge(0, p, 1), Edge(0, p, 2), Edge(1, t, 1), Edge(2, t, 2)])
>>> small = reduce_simulation(aut)          # 1 and 2 simulate each other
>>> small.num_states, small.accepts([{"p"}], [set()])
(2, True)
"""

from __future__ import annotations

import functools
from collections.abc import Iterable, Sequence
from typing import Any, TypeVar, cast

import numpy as np

from ltlcomm.omega.automaton import BuchiAutomaton, Edge, GeneralizedBuchiAutomaton
from ltlcomm.omega.determinism import deterministic_letter_sets, is_deterministic
from ltlcomm.omega.guard import Guard
from ltlcomm.omega.letters import _ENUMERATE_LIMIT, letter_bits, letter_classes
from ltlcomm.omega.tableau import Budget

__all__ = [
    "difference",
    "direct_simulation",
    "minimized",
    "mutual_classes",
    "quotient_automaton",
    "reduce_simulation",
    "simulation_cost",
    "simulation_cost_at_most",
]

A = TypeVar("A", BuchiAutomaton, GeneralizedBuchiAutomaton)

_FORCE: str | None = None  # tests set "plain", "cover" or "sparse" to force a refinement
# the cost model of _method, in steps of the cover refinement: the sparse refinement's
# fixed cost, and how many of its dense entries cost one cover step (about 1 µs)
_SPARSE_OVERHEAD = 2500
_SPARSE_SPEED = 33
_COVER_CHECK = 256  # pairs of states checked between two looks at the budget
_ENTRIES_CHECK = 1 << 16  # sparse-matrix entries built between two looks at the budget
_CHUNK = 1 << 21  # entries of the stacked intermediate matrices of one product


@functools.lru_cache(maxsize=100_000)
def minimized(g: Guard) -> Guard:
    """``g.minimize()``, remembered (translations meet the same guards again and again)."""
    return g.minimize()


@functools.lru_cache(maxsize=100_000)
def _pruned(g: Guard, h: Guard) -> Guard:
    """``minimized(difference(g, h))``, remembered: the reduction rounds of one
    translation prune the same edges by the same brothers again and again."""
    return minimized(difference(g, h))


def difference(g: Guard, h: Guard) -> Guard:
    """``g & ~h`` without complementing ``h``: each cube of ``g`` minus each cube of ``h``
    by the sharp operation (a cube minus a cube is at most one disjoint cube per literal
    of the second).

    Examples
    --------
    >>> atoms = ("a", "b")
    >>> str(difference(Guard.true(atoms), Guard.parse("a & b", atoms)).minimize())
    '!a | !b'
    """
    cubes = list(g.cubes)
    for p2, n2 in h.cubes:
        nxt: list[tuple[int, int]] = []
        for p, n in cubes:
            if p & n2 or n & p2:  # disjoint: nothing removed
                nxt.append((p, n))
                continue
            # c & ~d = OR over the literals l of d not fixed in c: c & ~l, with the
            # earlier literals of d fixed (keeps the pieces disjoint)
            fp, fn = p, n
            rest_p, rest_n = p2 & ~p, n2 & ~n
            while rest_p:
                b = rest_p & -rest_p
                rest_p ^= b
                nxt.append((fp, fn | b))
                fp |= b
            while rest_n:
                b = rest_n & -rest_n
                rest_n ^= b
                nxt.append((fp | b, fn))
                fn |= b
        cubes = nxt
        if not cubes:
            break
    return Guard(tuple(cubes), g.atoms)


def _overlap(g: Guard, h: Guard) -> bool:
    """Whether some letter satisfies both guards (cube-wise, no complement needed)."""
    return any(not (p1 & n2 or p2 & n1) for p1, n1 in g.cubes for p2, n2 in h.cubes)


def _marked(aut: BuchiAutomaton | GeneralizedBuchiAutomaton) -> list[int]:
    if isinstance(aut, GeneralizedBuchiAutomaton):
        return [sum(1 << x for x in m) for m in aut.marks]
    return [1 if e.src in aut.accepting else 0 for e in aut.edges]


def direct_simulation(
    aut: BuchiAutomaton | GeneralizedBuchiAutomaton,
    *,
    exclusive: bool = False,
    budget: Budget | None = None,
    within: Sequence[int] | None = None,
) -> list[int]:
    """The direct simulation relation: ``sim[q]`` is the bitset of the states that
    simulate ``q`` (``q`` itself included). With ``exclusive`` only the exclusive letters
    are read. With ``within`` (one bitset per state, each holding its own state) the
    result is the largest simulation contained in it: ``sim[q] & ~within[q] == 0``.

    The greatest fixpoint is computed by one of two refinements, whichever a cost model
    expects to be faster (both give the same relation, and check ``budget`` between
    bounded steps): the *cover* refinement over letter sets as bitsets
    (:func:`_cover_simulation`), or sparse products over stacked letter classes
    (:func:`_sparse_simulation`).

    Examples
    --------
    >>> from ltlcomm.omega import BuchiAutomaton, Edge, Guard
    >>> t, p = Guard.true(("p",)), Guard.parse("p", ("p",))
    >>> aut = BuchiAutomaton(num_states=2, initial={0}, accepting={1}, atoms=("p",),
    ...     edges=[Edge(0, t, 0), Edge(0, p, 1), Edge(1, t, 1)])    # F p
    >>> [bin(x) for x in direct_simulation(aut)]     # 1 simulates 0, not the converse
    ['0b11', '0b10']
    """
    n = aut.num_states
    if n == 0:
        return []
    if budget is not None:
        budget.check("direct simulation")
    return _Start(aut, exclusive, within).relation(budget)


class _Start:
    """What the refinements of :func:`direct_simulation` start from: the marks, the
    letter classes, the edge groups and the first refinement step
    (:func:`_readable_first`), the last two computed when first asked for. The reductions
    ask for the first step before the refinement: when it already shows that a
    reduction finds nothing, the refinement is skipped (:func:`_nothing_to_reduce`)."""

    def __init__(
        self,
        aut: BuchiAutomaton | GeneralizedBuchiAutomaton,
        exclusive: bool,
        within: Sequence[int] | None,
    ) -> None:
        self.aut, self.within = aut, within
        self.marks = _marked(aut)
        guards = list(dict.fromkeys(e.guard for e in aut.edges))
        self.letters = letter_classes(guards, aut.atoms, exclusive=exclusive)
        self._groups: tuple[Groups, Groups, list[int]] | None = None
        self._first: list[int] | None = None

    def groups(self) -> tuple[Groups, Groups, list[int]]:
        """:func:`_edge_groups` of the automaton."""
        if self._groups is None:
            self._groups = _edge_groups(self.aut, self.marks, self.letters)
        return self._groups

    def first(self) -> list[int]:
        """The relation after the first refinement step (within ``within``): it contains
        the direct simulation."""
        if self._first is None:
            self._first = _readable_first(
                self.groups()[0], _initial_relation(self.aut, self.within)
            )
        return self._first

    def relation(self, budget: Budget | None) -> list[int]:
        """The direct simulation (within ``within``), by the refinement :func:`_method`
        picks; from the first step when it is known (the same relation: the largest
        simulation within a relation that contains the direct simulation)."""
        aut, marks, letters = self.aut, self.marks, self.letters
        method = _method(aut, marks, len(letters))
        if method == "plain":  # the tests' oracle: from ``within`` itself
            return _small_simulation(aut, marks, letters, self.within)
        if method == "cover":
            return _cover_simulation(aut, marks, letters, self.within, budget, start=self)
        start = self.within if self._first is None else self._first
        return _sparse_simulation(aut, marks, letters, start, budget)


def _method(aut: BuchiAutomaton | GeneralizedBuchiAutomaton, marks: list[int], nl: int) -> str:
    """Which refinement computes the relation faster: ``"cover"`` (letter sets as
    bitsets, rows of states in Python) or ``"sparse"`` (sparse products over stacked
    letters), from a cost model fitted on the benchmark families and random formulas
    (bench/simulation.py): the cover refinement costs about ``edge groups x states``
    steps, the sparse one a fixed overhead plus ``stacked letters x states^2`` dense
    entries. (The plain iteration over pairs and letters, slower than both, is the
    tests' oracle.)"""
    if _FORCE is not None:
        return _FORCE
    n = aut.num_states
    groups = len({(e.src, e.dst, m) for e, m in zip(aut.edges, marks, strict=True)})
    stacked = nl * len(set(marks))
    sparse_work = _SPARSE_OVERHEAD + stacked * n * n / _SPARSE_SPEED
    return "cover" if groups * n <= sparse_work else "sparse"


def _sparse_simulation(
    aut: BuchiAutomaton | GeneralizedBuchiAutomaton,
    marks: list[int],
    letters: list[int],
    within: Sequence[int] | None,
    budget: Budget | None,
) -> list[int]:
    """The refinement of :func:`direct_simulation` by sparse products (large automata
    with many edges): for each mark value ``m``, ``P_m`` holds the edges ``(letter class
    i, r) -> r2`` carrying at least ``m``, and ``D_m`` the edges ``q -> (i, q2)``
    carrying exactly ``m``. One round computes which ``r`` can answer on ``i`` into
    ``sim[q2]`` (``P_m`` times the relation) and removes ``r`` from ``sim[q]`` wherever
    some edge of ``q`` has no answer (``D_m`` times the complement); after the first
    round only the rows of the relation that changed are propagated, until nothing
    changes."""
    n = aut.num_states
    parts = _stacked_parts(aut, marks, letters, budget)
    rel = np.ones((n, n), dtype=bool)  # rel[q, r]: r simulates q
    if isinstance(aut, BuchiAutomaton):
        acc = np.zeros(n, dtype=bool)
        acc[sorted(aut.accepting)] = True
        rel[acc] &= acc[None, :]
    if within is not None:
        rel &= _unpack(within, n)
    # Only the relation rows that changed in the last round (the columns q2 of ``can``)
    # can create new violations: each round recomputes just those, in steps of at most
    # about _CHUNK dense entries, with the budget checked before every step.
    changed: np.ndarray = np.arange(n)
    while changed.size:
        old = rel.copy()
        rel_t = np.ascontiguousarray(rel[changed].T)  # rel_t[r2, c] = rel[changed[c], r2]
        for width, pm, dm in parts:
            step = max(1, _CHUNK // (width * n))  # columns of rel_t per step
            for start in range(0, changed.size, step):
                if budget is not None:
                    budget.check("direct simulation")
                piece = changed[start : start + step]
                rel &= _violations(pm, dm, rel_t[:, start : start + step], piece, width, n) == 0
        changed = np.flatnonzero((old != rel).any(axis=1))
    packed = np.packbits(rel, axis=1, bitorder="little")
    return [int.from_bytes(row.tobytes(), "little") for row in packed]


def _stacked_parts(
    aut: BuchiAutomaton | GeneralizedBuchiAutomaton,
    marks: list[int],
    letters: list[int],
    budget: Budget | None,
) -> list[tuple[int, Any, Any]]:
    """The matrices of :func:`direct_simulation`, for blocks of stacked letters.

    For each mark value ``m``, ``P_m`` holds the edges ``(letter class i, r) -> r2``
    carrying at least ``m``, and ``D_m`` the edges ``q -> (i, q2)`` carrying exactly
    ``m``. The pairs (mark value, letter class) are stacked into one letter dimension
    and cut into blocks of ``width`` stacked letters with ``width * n * n`` at most about
    ``_CHUNK`` (at least one letter), so that no product is larger. scipy.sparse
    products do not go through BLAS, whose threads stall on a busy machine.
    """
    from scipy import sparse

    n = aut.num_states
    total, (pl, ps, pd), (dl, ds, dd) = _stacked_entries(aut, marks, letters, budget)
    width = max(1, min(total, _CHUNK // max(1, n * n)))
    starts = np.arange(0, total, width)
    p_at = [*np.searchsorted(pl, starts).tolist(), len(pl)]
    d_at = [*np.searchsorted(dl, starts).tolist(), len(dl)]
    parts = []
    for b, start in enumerate(starts.tolist()):
        if budget is not None:
            budget.check("direct simulation")
        w = min(width, total - start)
        d0, d1 = d_at[b], d_at[b + 1]
        if d0 == d1:
            continue  # no edge of q reads these letters: nothing to violate
        p0, p1 = p_at[b], p_at[b + 1]
        pm = sparse.csr_matrix(
            (np.ones(p1 - p0, dtype=bool), ((pl[p0:p1] - start) * n + ps[p0:p1], pd[p0:p1])),
            shape=(w * n, n),
        )
        dm = sparse.csc_matrix(
            (np.ones(d1 - d0, dtype=bool), (ds[d0:d1], (dl[d0:d1] - start) * n + dd[d0:d1])),
            shape=(n, w * n),
        )
        parts.append((w, pm, dm))
    return parts


Entries = tuple[np.ndarray, np.ndarray, np.ndarray]


def _stacked_entries(
    aut: BuchiAutomaton | GeneralizedBuchiAutomaton,
    marks: list[int],
    letters: list[int],
    budget: Budget | None,
) -> tuple[int, Entries, Entries]:
    """The entries of the matrices ``P`` (stacked letter, ``r``, ``r2``) and ``D``
    (stacked letter, ``q``, ``q2``) of :func:`direct_simulation`, as arrays sorted by
    stacked letter (stable: equal letters in the order of the edges), and the number of
    stacked letters: the stacked letter of (mark value ``m``, letter class ``i``) is
    ``index[m] * len(letters) + i``.

    The pairs (edge, letter class it reads) come from the guards' letter sets
    (:func:`~ltlcomm.omega.letters.letter_bits`, remembered across the stages of a
    translation) unpacked into a boolean table, in blocks of edges of about ``_CHUNK``
    entries: on the automaton of Q(4) (183 edges, 32 letters) 0.2 ms, where one array
    per edge built in Python took 1.7 ms, the larger part of the whole refinement."""
    nl = len(letters)
    edges = aut.edges
    used = sorted(set(marks))
    total = len(used) * nl
    if not edges:
        empty = np.zeros(0, dtype=np.int64)
        return total, (empty, empty, empty), (empty, empty, empty)
    guards = list(dict.fromkeys(e.guard for e in edges))
    bits = letter_bits(guards, letters)
    table = _unpack([bits[g] for g in guards], nl)  # table[guard, letter class]
    number = {g: i for i, g in enumerate(guards)}
    index = {m: j for j, m in enumerate(used)}
    of_guard = np.array([number[e.guard] for e in edges], dtype=np.int64)
    src = np.array([e.src for e in edges], dtype=np.int64)
    dst = np.array([e.dst for e in edges], dtype=np.int64)
    mark = np.array([index[m] for m in marks], dtype=np.int64)
    step = max(1, _CHUNK // max(1, nl))  # edges per block of the table
    edge_parts, letter_parts = [], []
    for start in range(0, len(edges), step):
        if budget is not None:
            budget.check("direct simulation")
        e_at, l_at = np.nonzero(table[of_guard[start : start + step]])
        edge_parts.append(e_at + start)
        letter_parts.append(l_at)
    on_edge = np.concatenate(edge_parts)  # the pairs, by edge then letter class
    on_letter = np.concatenate(letter_parts)
    # D: each pair at the stacked letter of the edge's own marks
    d_let = mark[on_edge] * nl + on_letter
    # P: each pair at the stacked letters of every mark value the edge's contains
    contains = np.array([[not m & ~m2 for m in used] for m2 in used], dtype=bool)
    pair, j = np.nonzero(contains[mark[on_edge]])
    p_edge = on_edge[pair]
    p_let = j * nl + on_letter[pair]
    if budget is not None:
        budget.check("direct simulation")
    d_order = np.argsort(d_let, kind="stable")
    p_order = np.argsort(p_let, kind="stable")
    d_edge = on_edge[d_order]
    p_edge = p_edge[p_order]
    return (
        total,
        (p_let[p_order], src[p_edge], dst[p_edge]),
        (d_let[d_order], src[d_edge], dst[d_edge]),
    )


def _violations(
    pm: Any, dm: Any, rel_t: np.ndarray, piece: np.ndarray, width: int, n: int
) -> np.ndarray:
    """One step of a refinement round, on one block of stacked letters and the relation
    rows ``piece``: ``rel_t[r2, c]`` is the relation's row ``piece[c]`` (the states
    simulating it); the result ``bad[q, r]`` tells whether some edge ``q -> piece[c]``
    on a letter of the block (with its marks) is one that ``r`` cannot answer, on that
    letter with at least those marks, into a state simulating ``piece[c]``.

    The matrices are boolean: scipy's products of boolean matrices add by OR, so no
    count is built (with 32-bit counts, Q(5)'s refinement took 15.5 ms, now 11.5)."""
    k = piece.size
    # can[(j, r), c]: r has an edge on letter j carrying >= m into sim[piece[c]]
    can = np.asarray(pm @ rel_t)
    # reorder to [(j, c), r]
    cant = ~can.reshape(width, n, k).transpose(0, 2, 1).reshape(width * k, n)
    if k == n and (piece == np.arange(n)).all():
        return np.asarray(dm @ cant)  # every row: all the columns, in order
    cols = (np.arange(width)[:, None] * n + piece[None, :]).ravel()
    return np.asarray(dm[:, cols] @ cant)


def simulation_cost(
    aut: BuchiAutomaton | GeneralizedBuchiAutomaton, *, exclusive: bool = False
) -> int:
    """The estimated work of :func:`direct_simulation` on ``aut``, by the refinement it
    will use, in dense entries of the sparse products (states squared, times letter
    classes, times distinct mark values, for one full round); a step of the cover
    refinement (an edge group against a state) counts as ``_SPARSE_SPEED`` entries, the
    cost model's exchange rate. Cheap: the letter classes are remembered for the
    simulation.

    Examples
    --------
    >>> from ltlcomm.omega import BuchiAutomaton, Edge, Guard
    >>> p = Guard.parse("p", ("p",))
    >>> simulation_cost(BuchiAutomaton(num_states=2, initial={0}, accepting={1},
    ...     atoms=("p",), edges=[Edge(0, p, 1), Edge(1, ~p, 1)]))     # 2 groups x 2 x 33
    132
    """
    guards = list(dict.fromkeys(e.guard for e in aut.edges))
    letters = letter_classes(guards, aut.atoms, exclusive=exclusive)
    marks = _marked(aut)
    n = aut.num_states
    if _method(aut, marks, len(letters)) == "cover":
        groups = len({(e.src, e.dst, m) for e, m in zip(aut.edges, marks, strict=True)})
        return groups * n * _SPARSE_SPEED
    return n * n * len(letters) * max(1, len(set(marks)))


def simulation_cost_at_most(
    aut: BuchiAutomaton | GeneralizedBuchiAutomaton, limit: int, *, exclusive: bool = False
) -> bool:
    """Whether ``simulation_cost(aut, exclusive=exclusive) <= limit``, from the sizes
    alone when they show it (no letter classes: 20 µs of the 0.6 ms of ``G p1 & ... &
    G p4``), else by :func:`simulation_cost`.

    The cost is at most ``_SPARSE_SPEED x edges x states``: by the cover refinement it
    is ``_SPARSE_SPEED x groups x states`` with at most one group per edge; the sparse
    refinement is chosen (:func:`_method`) only when ``groups x states`` exceeds
    ``_SPARSE_OVERHEAD + stacked x states^2 / _SPARSE_SPEED``, with ``stacked`` the
    letter classes times the distinct mark values (at least one of each: with no edge the
    cover refinement is chosen), so its cost ``states^2 x stacked`` is below
    ``_SPARSE_SPEED x groups x states`` too. Not when the tests force a refinement
    (``_FORCE``), which the bound does not follow.

    Examples
    --------
    >>> from ltlcomm.omega import BuchiAutomaton, Edge, Guard
    >>> p = Guard.parse("p", ("p",))
    >>> aut = BuchiAutomaton(num_states=2, initial={0}, accepting={1},
    ...     atoms=("p",), edges=[Edge(0, p, 1), Edge(1, ~p, 1)])
    >>> simulation_cost_at_most(aut, 132), simulation_cost_at_most(aut, 131)
    (True, False)
    """
    if _FORCE is None and _SPARSE_SPEED * len(aut.edges) * aut.num_states <= limit:
        return True
    return simulation_cost(aut, exclusive=exclusive) <= limit


def _unpack(bitsets: Sequence[int], n: int) -> np.ndarray:
    """The boolean matrix ``m[q, r] = bitsets[q] >> r & 1`` (``len(bitsets)`` rows, ``n``
    columns; every bitset below ``1 << n``)."""
    raw = b"".join(int(b).to_bytes((n + 7) // 8, "little") for b in bitsets)
    rows = np.frombuffer(raw, dtype=np.uint8).reshape(len(bitsets), (n + 7) // 8)
    return np.unpackbits(rows, axis=1, count=n, bitorder="little").astype(bool)


Groups = list[list[tuple[int, int, int]]]


def _edge_groups(
    aut: BuchiAutomaton | GeneralizedBuchiAutomaton, marks: list[int], letters: list[int]
) -> tuple[Groups, Groups, list[int]]:
    """The edges merged per (source, target, marks), their letters as bitsets over
    ``letters``: ``out[q]`` holds ``(letters, target, marks)``, ``ins[d]`` holds
    ``(source, letters, marks)``, ``preds[d]`` is the bitset of the sources."""
    n = aut.num_states
    bits = letter_bits([e.guard for e in aut.edges], letters)
    grouped: dict[tuple[int, int, int], int] = {}
    for e, m in zip(aut.edges, marks, strict=True):
        key = (e.src, e.dst, m)
        grouped[key] = grouped.get(key, 0) | bits[e.guard]
    out: Groups = [[] for _ in range(n)]
    ins: Groups = [[] for _ in range(n)]
    preds = [0] * n
    for (q, d, m), letters_of in grouped.items():
        if letters_of:
            out[q].append((letters_of, d, m))
            ins[d].append((q, letters_of, m))
            preds[d] |= 1 << q
    return out, ins, preds


class _Covers:
    """The covers of :func:`_cover_simulation`, per target ``q2`` and marks ``m``:
    ``[{r: its cover}, the bitset of the r with a nonempty cover, the row of q2 they
    were computed for]``, brought up to date when the row (``sim``, shared with the
    refinement) has shrunk: only the predecessors of the states that left change."""

    def __init__(self, out: Groups, ins: Groups, preds: list[int], sim: list[int]):
        self.out, self.ins, self.preds, self.sim = out, ins, preds, sim
        self.known: dict[tuple[int, int], list[Any]] = {}

    def get(self, q2: int, m: int) -> list[Any]:
        got = self.known.get((q2, m))
        target = self.sim[q2]
        if got is None:
            letters_by: dict[int, int] = {}
            present = 0
            rest = target
            while rest:
                low = rest & -rest
                rest ^= low
                for r, l2, m2 in self.ins[low.bit_length() - 1]:
                    if not m & ~m2:
                        letters_by[r] = letters_by.get(r, 0) | l2
                        present |= 1 << r
            got = self.known[(q2, m)] = [letters_by, present, target]
        elif got[2] != target:
            self._update(got, target, m)
        return got

    def _update(self, got: list[Any], target: int, m: int) -> None:
        letters_by, present, gone = got[0], got[1], got[2] & ~target
        touched = 0
        while gone:
            low = gone & -gone
            gone ^= low
            touched |= self.preds[low.bit_length() - 1]
        while touched:
            low = touched & -touched
            touched ^= low
            r = low.bit_length() - 1
            mine = 0
            for l2, r2, m2 in self.out[r]:
                if target >> r2 & 1 and not m & ~m2:
                    mine |= l2
            if mine:
                letters_by[r] = mine
            else:
                letters_by.pop(r, None)
                present &= ~low
        got[1] = present
        got[2] = target


def _cover_simulation(
    aut: BuchiAutomaton | GeneralizedBuchiAutomaton,
    marks: list[int],
    letters: list[int],
    within: Sequence[int] | None,
    budget: Budget | None,
    start: _Start | None = None,
) -> list[int]:
    """The greatest fixpoint with letter sets as bitsets. For a target ``q2`` and marks
    ``m``, the *cover* of a state ``r`` is the set of letters on which ``r`` has an edge
    carrying at least ``m`` into ``sim[q2]``; ``r`` keeps simulating ``q`` while, for
    every edge group of ``q`` (one per target and marks, its letters united), the cover
    of ``r`` contains the group's letters. The covers of a target are computed from the
    incoming edges of ``sim[q2]``; when ``sim[q2]`` shrinks, only the covers of the
    predecessors of the states that left are computed again (:class:`_Covers`). The
    refinement goes in rounds that read the relation as it was at their start; a round
    checks the rows that may have to shrink (the predecessors of the rows the last
    round shrank). ``start`` (for the same automaton, letters and ``within``) gives the
    edge groups and the first step, when already computed."""
    if start is None:
        out, ins, preds = _edge_groups(aut, marks, letters)
        sim = _readable_first(out, _initial_relation(aut, within))
    else:
        out, ins, preds = start.groups()
        sim = list(start.first())  # refined in place
    covers = _Covers(out, ins, preds, sim)
    pending = (1 << aut.num_states) - 1  # states whose row is to be checked in this round
    checked = 0
    while pending:
        # one round reads the relation as it was at its start (its covers stay valid)
        changed: dict[int, int] = {}
        while pending:
            low = pending & -pending
            pending ^= low
            q = low.bit_length() - 1
            row = sim[q]
            for letters_of, q2, m in out[q]:
                checked += 1
                if budget is not None and checked % _COVER_CHECK == 0:
                    budget.check("direct simulation")
                letters_by, present, _ = covers.get(q2, m)
                row &= present | low  # no answer at all
                rest = row & ~low
                while rest:
                    rb = rest & -rest
                    rest ^= rb
                    if letters_of & ~letters_by[rb.bit_length() - 1]:
                        row &= ~rb
            if row != sim[q]:
                changed[q] = row
        for q, row in changed.items():
            sim[q] = row
            pending |= preds[q]
    return sim


def _readable_first(out: Groups, sim: list[int]) -> list[int]:
    """The first refinement step, cheaply: ``r`` can only simulate ``q`` if it reads
    every letter ``q`` reads with at least the same marks (into any state). For each
    mark value ``m`` and letter set ``L`` that some state needs, the states reading all
    of ``L`` with marks containing ``m`` are found once (over the distinct letter sets
    read per mark value) and shared by every state that needs them: on the GBA of Q(4)
    (42 states, 16 mark values) this costs about 0.3 ms where comparing each state with
    each class of equal readers cost 2.2 ms."""
    used = sorted({m for groups in out for _, _, m in groups})
    index = {m: j for j, m in enumerate(used)}
    # below[m2]: the mark values m (their indices) that m2 contains
    below = {m2: [j for j, m in enumerate(used) if not m & ~m2] for m2 in used}
    # readers[j]: letters read with marks containing used[j] -> the states reading them
    readers: list[dict[int, int]] = [{} for _ in used]
    for r, groups in enumerate(out):
        per: dict[int, int] = {}  # marks -> letters, this state's groups merged
        for l2, _, m2 in groups:
            per[m2] = per.get(m2, 0) | l2
        have = [0] * len(used)
        for m2, l2 in per.items():
            for j in below[m2]:
                have[j] |= l2
        bit = 1 << r
        for j, h in enumerate(have):
            readers[j][h] = readers[j].get(h, 0) | bit
    covering: dict[tuple[int, int], int] = {}  # (j, letters) -> the states reading them

    def cover(j: int, letters_of: int) -> int:
        got = covering.get((j, letters_of))
        if got is None:
            got = 0
            for h, states in readers[j].items():
                if not letters_of & ~h:
                    got |= states
            covering[(j, letters_of)] = got
        return got

    for q, groups in enumerate(out):
        need: dict[int, int] = {}
        for letters_of, _, m in groups:
            j = index[m]
            need[j] = need.get(j, 0) | letters_of
        row = sim[q]
        for j, letters_of in need.items():
            row &= cover(j, letters_of)
        sim[q] = row | sim[q] & 1 << q  # q reads its own letters
    return sim


def _initial_relation(
    aut: BuchiAutomaton | GeneralizedBuchiAutomaton, within: Sequence[int] | None
) -> list[int]:
    """Every pair, but a Büchi automaton's accepting states are simulated by accepting
    states only, and within ``within``."""
    n = aut.num_states
    sim = [(1 << n) - 1] * n
    if isinstance(aut, BuchiAutomaton):
        acc_bits = sum(1 << q for q in aut.accepting)
        for q in aut.accepting:
            sim[q] = acc_bits
    if within is not None:
        sim = [s & w for s, w in zip(sim, within, strict=True)]
    return sim


def _small_simulation(
    aut: BuchiAutomaton | GeneralizedBuchiAutomaton,
    marks: list[int],
    letters: list[int],
    within: Sequence[int] | None = None,
) -> list[int]:
    """The same greatest fixpoint by plain iteration over pairs (small automata)."""
    n = aut.num_states
    succ: list[list[list[tuple[int, int]]]] = [[[] for _ in letters] for _ in range(n)]
    for k, e in enumerate(aut.edges):
        for i, m in enumerate(letters):
            if e.guard.evaluate_mask(m):
                succ[e.src][i].append((e.dst, marks[k]))
    sim = _initial_relation(aut, within)
    changed = True
    while changed:
        changed = False
        for q in range(n):
            s = sim[q]
            for r in range(n):
                if r == q or not s >> r & 1:
                    continue
                for i in range(len(letters)):
                    answers = succ[r][i]
                    if not all(
                        any(m & ~m2 == 0 and sim[q2] >> r2 & 1 for r2, m2 in answers)
                        for q2, m in succ[q][i]
                    ):
                        s &= ~(1 << r)
                        changed = True
                        break
            sim[q] = s
    return sim


def reduce_simulation(aut: A, *, exclusive: bool = False, budget: Budget | None = None) -> A:
    """Quotient by direct-simulation equivalence, then prune little brothers (see the
    module docstring). With ``exclusive`` only the exclusive letters matter, and the
    guards of the result are restricted to them.

    Idempotent after trimming: for a trimmed ``aut`` (restricted to exclusive letters,
    with ``exclusive``), ``reduce_simulation(trim(reduce_simulation(aut)))`` returns its
    input itself, so the callers do not ask again (tested on random automata):

    - the quotient's simulation is the order ``aut``'s induces on the classes;
    - pruning keeps that relation: a pruned move is answered by the kept move into a
      maximal bigger brother (with at least its marks), and conversely "simulated in
      ``aut`` then simulated after pruning" is a simulation of ``aut``. The same
      argument keeps every state's language, so every state stays live, and trimming
      only removes states no longer reachable, which changes no other state's moves;
    - so on the result no two states simulate each other, no initial state is
      simulated by another, there is one edge per (source, target, marks), and no edge
      shares a letter with an edge into a strictly bigger brother (those letters were
      removed from it; restricting to exclusive letters again changes nothing): nothing
      merges, nothing is pruned, and the guards come out as they went in.
    """
    n = aut.num_states
    if n == 0:
        return aut
    marks = _marked(aut)
    one = _one_state(aut, exclusive)
    if one:
        # one state: the relation is the identity (a simulation is reflexive), so
        # nothing merges and no initial state is dropped; only the edges are merged and
        # pruned, by the loops below, with overlaps decided cube-wise (the same decisions
        # as by letter sets, without the letter classes: 10 µs of G p1 & ... & G p4).
        # The same automaton as by the paths below: the refinement would find the
        # identity too, and when the automaton is deterministic (its exit) no two edges
        # of the state share a letter, so the pruning finds nothing
        if _one_state_kept(aut, marks):
            return aut  # what the loops below would find, without them
        bisim = None
        cls, reps, up = [0], [0], [1]
    else:
        cls, reps, up, bisim = _relation(aut, marks, exclusive, budget)
        if not up:
            return aut
    m = len(reps)

    def above(c: int, d: int) -> bool:  # d simulates c (on the quotient)
        return bool(up[c] >> d & 1)

    # letter sets (bitsets over the letter classes of every guard) decide overlaps; a
    # deterministic automaton has none to decide; neither has one state
    bits = {} if bisim is not None or one else _pruning_bits(aut, exclusive)
    merged: dict[tuple[int, int, int], tuple[Guard, int]] = {}
    touched: set[tuple[int, int, int]] = set()  # guards built here, not yet minimal
    for k, e in enumerate(aut.edges):
        key = (cls[e.src], cls[e.dst], marks[k])
        eb = bits.get(e.guard, -1)
        if key in merged:
            g0, b0 = merged[key]
            merged[key] = (g0 | e.guard, b0 | eb)
            touched.add(key)
        else:
            merged[key] = (e.guard, eb)
    by_src: dict[int, list[tuple[int, int, Guard, int]]] = {}
    for (c, d, mk), (g, gb) in merged.items():
        by_src.setdefault(c, []).append((d, mk, g, gb))
    edges: list[tuple[int, Guard, int, int]] = []
    for c, outs in by_src.items():
        if budget is not None:
            budget.check("simulation pruning")
        for d1, m1, g1, b1 in outs:
            g = minimized(g1) if (c, d1, m1) in touched else g1
            u1 = up[d1]
            for d2, m2, g2, b2 in () if bisim is not None else outs:
                # d2 simulates d1 with at least m1's marks, strictly (as a state or by
                # the marks): its letters leave the edge into d1
                if not u1 >> d2 & 1 or m1 & ~m2 or (m1 == m2 and up[d2] >> d1 & 1):
                    continue
                if b1 & b2 if bits else _overlap(g, g2):
                    g = _pruned(g, g2)
                    b1 &= ~b2
            if exclusive:
                g = g.restrict_exclusive()
            if not g.is_false:
                edges.append((c, g, d1, m1))
    init = sorted({cls[q] for q in aut.initial})
    initial = [c for c in init if not any(d != c and above(c, d) and not above(d, c) for d in init)]
    if (
        m == n
        and set(initial) == set(aut.initial)
        and len(edges) == len(aut.edges)
        and all(g == e.guard for (_, g, _, _), e in zip(edges, aut.edges, strict=True))
    ):
        return aut  # nothing merged, pruned or restricted: the very same automaton
    return quotient_automaton(
        aut, cls, reps, initial, [(c, g, d) for c, g, d, _ in edges], [mk for *_, mk in edges]
    )


def _one_state(aut: BuchiAutomaton | GeneralizedBuchiAutomaton, exclusive: bool) -> bool:
    """Whether :func:`reduce_simulation` takes the one-state path: one state, and all
    letters read (with ``exclusive`` the other paths restrict guards)."""
    return aut.num_states == 1 and not exclusive


def _apart_by_marks(aut: BuchiAutomaton | GeneralizedBuchiAutomaton, marks: list[int]) -> bool:
    """Whether no two states have the same set of mark values on their edges with a
    satisfiable guard (``marks`` those of the edges, as :func:`_marked` gives them)."""
    n = aut.num_states
    if n > 1 << len(set(marks)):  # more states than sets of mark values
        return False
    per: list[set[int]] = [set() for _ in range(n)]
    for e, m in zip(aut.edges, marks, strict=True):
        if e.guard.cubes:
            per[e.src].add(m)
    return len({frozenset(x) for x in per}) == n


def _one_state_kept(aut: BuchiAutomaton | GeneralizedBuchiAutomaton, marks: list[int]) -> bool:
    """Whether the loops of :func:`reduce_simulation` keep the one-state ``aut`` as it is
    (they return it itself exactly then): no two edges with the same marks (they would
    be united), no false guard (it would be dropped), and no edge sharing a letter with
    an edge of strictly more marks (it would lose those letters: the only brothers, the
    relation being the identity)."""
    if len(set(marks)) < len(marks):
        return False
    guards = [e.guard.cubes for e in aut.edges]
    if not all(guards):
        return False
    for i, m1 in enumerate(marks):
        for j, m2 in enumerate(marks):
            if i != j and not m1 & ~m2:  # m1 strictly below m2 (the marks differ)
                for p1, n1 in guards[i]:
                    for p2, n2 in guards[j]:
                        if not (p1 & n2 or p2 & n1):
                            return False
    return True


def _relation(
    aut: BuchiAutomaton | GeneralizedBuchiAutomaton,
    marks: list[int],
    exclusive: bool,
    budget: Budget | None,
) -> tuple[list[int], list[int], list[int], tuple[list[int], list[int]] | None]:
    """What :func:`reduce_simulation` reduces by: ``(cls, reps, up, bisim)``, the classes
    of mutual simulation, their least members, the classes simulating each class (as
    bitsets), and the classes of a deterministic ``aut`` (else None); ``up`` empty when
    ``aut`` is returned itself (shown before the refinement or the loops)."""
    n = aut.num_states
    if (
        not exclusive
        and _apart_by_marks(aut, marks)
        and is_deterministic(aut)
        and _edges_kept(aut, marks, exclusive)
    ):
        # deterministic, and no two states read the same mark values: in a deterministic
        # automaton two states that simulate each other read the same letters, each
        # with the same marks (one edge per letter on either side, each answering the
        # other with at least its marks), so nothing merges, and then the deterministic
        # exit below holds without the letter classes and the refinement of
        # _deterministic_classes (15 µs of the two-state automaton of G F(p1 | ... | p4))
        return [], [], [], None
    bisim = _deterministic_classes(aut, marks, exclusive, budget)
    if bisim is not None:
        # deterministic: mutual simulation is bisimulation, and no two edges of a state
        # share a letter, so no edge has a brother to lose letters to
        cls, reps = bisim
        if len(reps) == n and _edges_kept(aut, marks, exclusive):
            # no two states merge, and then the loops below keep every edge as it is:
            # the very automaton (the check at the end, without building it)
            return cls, reps, [], bisim
        return cls, reps, [1 << c for c in range(len(reps))], bisim
    if budget is not None:
        budget.check("direct simulation")
    start = _Start(aut, exclusive, None)
    if _nothing_to_reduce(aut, marks, start.first(), exclusive):
        # the first refinement step already shows that nothing merges or is pruned:
        # so on the generalized automata of Q(k) (the cover refinement's other rounds
        # and the pruning were 1.5 ms of Q(4)'s 25 ms)
        return [], [], [], None
    sim = start.relation(budget)
    cls, reps = mutual_classes(sim)
    # up[c]: the classes simulating c (with no two states merged, class q is state q)
    up = sim if len(reps) == n else [_class_bits(sim[q], cls) for q in reps]
    return cls, reps, up, None


def _edges_kept(
    aut: BuchiAutomaton | GeneralizedBuchiAutomaton, marks: list[int], exclusive: bool
) -> bool:
    """Whether the quotient by the identity keeps every edge of ``aut`` unchanged: one
    edge per (source, target, marks) (nothing to unite), no guard false (nothing to
    drop), and with ``exclusive`` every guard restricted to exclusive letters already."""
    seen: set[tuple[int, int, int]] = set()
    for e, m in zip(aut.edges, marks, strict=True):
        key = (e.src, e.dst, m)
        if key in seen or not e.guard.cubes:
            return False
        if exclusive and e.guard.restrict_exclusive() != e.guard:
            return False
        seen.add(key)
    return True


def _nothing_to_reduce(
    aut: BuchiAutomaton | GeneralizedBuchiAutomaton,
    marks: list[int],
    first: Sequence[int],
    exclusive: bool,
) -> bool:
    """Whether :func:`reduce_simulation` returns ``aut`` itself, shown with a relation
    ``first`` that contains the direct simulation (``first[q]`` the states that may
    simulate ``q``): no two states may simulate each other (nothing merges), no initial
    state may be simulated by another (none stops being initial), no edge has a possible
    brother (an edge of the same state on a common letter, into a state that may simulate
    its target, with at least its marks), and the edges come out unchanged: one per
    (source, target, marks), each source's edges together, no guard false (and with
    ``exclusive``, every guard restricted to exclusive letters already). False when any
    of these fails (then the relation decides)."""
    n = aut.num_states
    for q in range(n):
        later = first[q] >> (q + 1)  # the states r > q that may simulate q
        while later:
            low = later & -later
            later ^= low
            if first[q + low.bit_length()] >> q & 1:
                return False
    initial = sum(1 << q for q in aut.initial)
    if any(first[q] & initial & ~(1 << q) for q in aut.initial):
        return False
    by_src: dict[int, list[tuple[int, int, Guard]]] = {}
    last = -1
    for e, m in zip(aut.edges, marks, strict=True):
        if e.src != last:
            if e.src in by_src:  # apart (the constructors sort the edges by source)
                return False
            by_src[e.src] = []
            last = e.src
        if e.guard.is_false or (exclusive and e.guard.restrict_exclusive() != e.guard):
            return False
        by_src[e.src].append((e.dst, m, e.guard))
    bits: dict[Guard, int] | None = None  # the pruning's letter sets, when first needed
    for outs in by_src.values():
        if len({(d, m) for d, m, _ in outs}) < len(outs):
            return False  # two edges would merge
        for d1, m1, g1 in outs:
            may = first[d1]
            for d2, m2, g2 in outs:
                if may >> d2 & 1 and not m1 & ~m2 and (d1, m1) != (d2, m2):
                    # a common letter, decided as the pruning decides it (on the whole
                    # alphabet): by letter sets, cube-wise without them (on Q(5)'s
                    # generalized automaton, 22000 pairs: 2.4 -> 2.1 ms)
                    if bits is None:
                        bits = _pruning_bits(aut, exclusive)
                    if bits[g1] & bits[g2] if bits else _overlap(g1, g2):
                        return False
    return True


def _deterministic_classes(
    aut: BuchiAutomaton | GeneralizedBuchiAutomaton,
    marks: list[int],
    exclusive: bool,
    budget: Budget | None,
) -> tuple[list[int], list[int]] | None:
    """For a deterministic ``aut`` (see :func:`~ltlcomm.omega.determinism.is_deterministic`),
    the classes of mutual direct simulation as :func:`mutual_classes` numbers them; None
    when ``aut`` is not deterministic.

    In a deterministic automaton ``q`` and ``r`` simulate each other exactly when they
    read the same letters with the same marks into states that again simulate each
    other (each letter has one answer, and the marks must hold both ways): the coarsest
    bisimulation, computed by Moore's refinement of the signatures "letters read, per
    (marks, class of the target)".
    """
    bits = deterministic_letter_sets(aut, exclusive=exclusive)
    if bits is None:
        return None
    n = aut.num_states
    out: list[list[tuple[int, int, int]]] = [[] for _ in range(n)]
    for k, e in enumerate(aut.edges):
        b = bits[e.guard]
        if b:
            out[e.src].append((marks[k], e.dst, b))
    block = [0] * n
    count = 1
    while True:
        if budget is not None:
            budget.check("direct simulation")
        sig: dict[frozenset[tuple[tuple[int, int], int]], int] = {}
        new = []
        for q in range(n):
            per: dict[tuple[int, int], int] = {}
            for mk, d, b in out[q]:
                key = (mk, block[d])
                per[key] = per.get(key, 0) | b
            new.append(sig.setdefault(frozenset(per.items()), len(sig)))
        if len(sig) == count or len(sig) == n:
            # stable, or every state apart: a round refines the last one (finer targets'
            # classes give finer signatures), so a partition into singletons stays one
            break
        block, count = new, len(sig)
    # number the classes by their least member, as mutual_classes does
    cls = [-1] * n
    reps: list[int] = []
    number: dict[int, int] = {}
    for q in range(n):
        c = number.get(new[q])
        if c is None:
            c = number[new[q]] = len(reps)
            reps.append(q)
        cls[q] = c
    return cls, reps


def _pruning_bits(
    aut: BuchiAutomaton | GeneralizedBuchiAutomaton, exclusive: bool
) -> dict[Guard, int]:
    """Each guard's letter set over the letter classes of all the guards of ``aut`` (on
    the whole alphabet): two unions of classes overlap exactly when their bitsets do.
    Empty (overlaps are then decided on the cubes) with ``exclusive`` and more atoms
    than are enumerated, where the classes of the whole alphabet could be many."""
    if exclusive and len(aut.atoms) > _ENUMERATE_LIMIT:
        return {}
    guards = list(dict.fromkeys(e.guard for e in aut.edges))
    return letter_bits(guards, letter_classes(guards, aut.atoms))


def _class_bits(states: int, cls: Sequence[int]) -> int:
    """The bitset of the classes of the states in the bitset ``states``."""
    out = 0
    while states:
        low = states & -states
        states ^= low
        out |= 1 << cls[low.bit_length() - 1]
    return out


def mutual_classes(rel: Sequence[int]) -> tuple[list[int], list[int]]:
    """The classes of the equivalence ``q ~ r`` iff ``rel[q]`` has bit ``r`` and ``rel[r]``
    bit ``q`` (``rel`` a reflexive preorder as row bitsets): ``(cls, reps)`` with ``cls[q]``
    the class of ``q`` and ``reps[c]`` its least member.

    >>> mutual_classes([0b011, 0b011, 0b100])
    ([0, 0, 1], [0, 2])
    """
    n = len(rel)
    cls = [-1] * n
    reps: list[int] = []
    free = (1 << n) - 1  # the states in no class yet: all above q (q's turn included)
    for q in range(n):
        if cls[q] >= 0:
            continue
        c = cls[q] = len(reps)
        free &= ~(1 << q)
        # only the states of q's row are candidates (a few, in a sparse relation)
        candidates = rel[q] & free
        while candidates:
            low = candidates & -candidates
            candidates ^= low
            r = low.bit_length() - 1
            if rel[r] >> q & 1:
                cls[r] = c
                free ^= low
        reps.append(q)
    return cls, reps


def quotient_automaton(
    aut: A,
    cls: Sequence[int],
    reps: Sequence[int],
    initial: Iterable[int],
    edges: Iterable[tuple[int, Guard, int]],
    marks: Iterable[int],
) -> A:
    """An automaton of ``aut``'s kind on the classes ``cls`` (represented by ``reps``):
    the given ``(class, guard, class)`` edges, each with its acceptance marks as a bitset
    (ignored for a Büchi automaton, whose accepting states are the classes of ``aut``'s)."""
    names = None if aut.names is None else [aut.names[q] for q in reps]
    edge_list = [Edge(c, g, d) for c, g, d in edges]
    if isinstance(aut, GeneralizedBuchiAutomaton):
        return cast(
            Any,
            GeneralizedBuchiAutomaton(
                num_states=len(reps),
                initial=set(initial),
                edges=edge_list,
                marks=[frozenset(i for i in range(aut.num_sets) if m >> i & 1) for m in marks],
                num_sets=aut.num_sets,
                atoms=aut.atoms,
                names=names,
                metadata=aut.metadata,
            ),
        )
    return cast(
        Any,
        BuchiAutomaton(
            num_states=len(reps),
            initial=set(initial),
            edges=edge_list,
            accepting={cls[q] for q in aut.accepting},
            atoms=aut.atoms,
            names=names,
            metadata=aut.metadata,
        ),
    )
