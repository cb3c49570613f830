"""Acceptance of lasso words, emptiness, and shortest accepting lassos.

A lasso word ``prefix . cycle^omega`` has ``L = len(prefix) + len(cycle)`` positions; the
position after the last one is ``len(prefix)``. The automaton accepts the word when the
product of the automaton with these positions has a reachable cycle that meets the
acceptance condition; that product is finite, so the check is exact.

Examples
--------
>>> from ltlcomm.omega import BuchiAutomaton, Edge, Guard
>>> atoms = ("a", "b")
>>> a_until_b = BuchiAutomaton(num_states=2, initial={0}, accepting={1}, atoms=atoms,
...     edges=[Edge(0, Guard.parse("a & !b", atoms), 0), Edge(0, Guard.parse("b", atoms), 1),
...            Edge(1, Guard.true(atoms), 1)])
>>> accepts(a_until_b, [{"a"}, {"a"}], [{"b"}]), accepts(a_until_b, [], [{"a"}])
(True, False)
>>> accepting_lasso(a_until_b)
((frozenset({'b'}),), (frozenset(),))
"""

from __future__ import annotations

from collections import deque
from collections.abc import Iterable

from ltlcomm.errors import ParameterError
from ltlcomm.omega.automaton import BuchiAutomaton, GeneralizedBuchiAutomaton, Lasso, Letter
from ltlcomm.omega.guard import letter_mask, mask_letter
from ltlcomm.omega.scc import tarjan

__all__ = ["accepting_lasso", "accepts", "is_empty"]

Automaton = BuchiAutomaton | GeneralizedBuchiAutomaton


def _marked_edges(aut: Automaton) -> tuple[list[list[tuple[int, int, int]]], int]:
    """Per state: (dst, mark bits, edge index) of its satisfiable edges; and the full mask."""
    out: list[list[tuple[int, int, int]]] = [[] for _ in range(aut.num_states)]
    if isinstance(aut, GeneralizedBuchiAutomaton):
        for k, (e, m) in enumerate(zip(aut.edges, aut.marks, strict=True)):
            if e.guard.cubes:
                out[e.src].append((e.dst, sum(1 << x for x in m), k))
        return out, (1 << aut.num_sets) - 1
    for k, e in enumerate(aut.edges):
        if e.guard.cubes:
            out[e.src].append((e.dst, 1 if e.src in aut.accepting else 0, k))
    return out, 1


def _has_accepting_cycle(
    n: int, succ: list[list[tuple[int, int]]], roots: Iterable[int], full: int
) -> bool:
    adj = [[d for d, _ in s] for s in succ]
    comps = tarjan(adj, sorted(set(roots)))
    comp_of = {}
    for k, c in enumerate(comps):
        for v in c:
            comp_of[v] = k
    got = [0] * len(comps)
    internal = [False] * len(comps)
    for v, k in comp_of.items():
        for d, m in succ[v]:
            if comp_of.get(d) == k:
                internal[k] = True
                got[k] |= m
    return any(internal[k] and got[k] & full == full for k in range(len(comps)))


def _check_word(
    prefix: Iterable[Iterable[str]], cycle: Iterable[Iterable[str]], atoms: tuple[str, ...]
) -> tuple[list[int], list[int]]:
    pre = [letter_mask(x, atoms) for x in prefix]
    cyc = [letter_mask(x, atoms) for x in cycle]
    if not cyc:
        raise ParameterError("the cycle of a lasso word must be non-empty")
    return pre, cyc


def accepts(
    aut: Automaton, prefix: Iterable[Iterable[str]], cycle: Iterable[Iterable[str]]
) -> bool:
    """Whether ``aut`` accepts the word ``prefix . cycle^omega``.

    Parameters
    ----------
    aut
        A Büchi or generalized Büchi automaton.
    prefix, cycle
        Sequences of letters; a letter is an iterable of the true atom names (atoms that
        are not in ``aut.atoms`` are ignored). ``cycle`` must be non-empty.

    Raises
    ------
    ValueError
        If ``cycle`` is empty.
    """
    pre, cyc = _check_word(prefix, cycle, aut.atoms)
    word = pre + cyc
    length = len(word)
    start = len(pre)
    edges, full = _marked_edges(aut)
    guards = [e.guard.cubes for e in aut.edges]
    # product node (q, i) -> q * length + i
    ids: dict[int, int] = {}
    succ: list[list[tuple[int, int]]] = []
    queue: deque[int] = deque()

    def node(q: int, i: int) -> int:
        key = q * length + i
        v = ids.get(key)
        if v is None:
            v = ids[key] = len(succ)
            succ.append([])
            queue.append(key)
        return v

    roots = [node(q, 0) for q in sorted(aut.initial)]
    while queue:
        key = queue.popleft()
        q, i = divmod(key, length)
        v = ids[key]
        m = word[i]
        j = i + 1 if i + 1 < length else start
        for d, marks, k in edges[q]:
            if any(m & p == p and not m & nn for p, nn in guards[k]):
                succ[v].append((node(d, j), marks))
    return _has_accepting_cycle(len(succ), succ, roots, full)


def is_empty(aut: Automaton) -> bool:
    """Whether ``aut`` accepts no word.

    Examples
    --------
    >>> from ltlcomm.omega import BuchiAutomaton, Edge, Guard
    >>> t = Guard.true(("p",))
    >>> is_empty(BuchiAutomaton(num_states=2, initial={0}, accepting={1}, atoms=("p",),
    ...     edges=[Edge(0, t, 0), Edge(0, t, 1)]))
    True
    """
    edges, full = _marked_edges(aut)
    succ = [[(d, m) for d, m, _ in s] for s in edges]
    return not _has_accepting_cycle(aut.num_states, succ, aut.initial, full)


def _bfs(
    n: int, edges: list[list[tuple[int, int, int]]], source: int
) -> tuple[list[int], list[tuple[int, int] | None]]:
    dist = [-1] * n
    parent: list[tuple[int, int] | None] = [None] * n
    dist[source] = 0
    queue = deque([source])
    while queue:
        v = queue.popleft()
        for d, _, k in edges[v]:
            if dist[d] == -1:
                dist[d] = dist[v] + 1
                parent[d] = (v, k)
                queue.append(d)
    return dist, parent


def _path(parent: list[tuple[int, int] | None], source: int, target: int) -> list[int]:
    ks: list[int] = []
    v = target
    while v != source:
        p = parent[v]
        assert p is not None
        v, k = p
        ks.append(k)
    return ks[::-1]


def accepting_lasso(aut: Automaton) -> Lasso | None:
    """A shortest accepted lasso word, as letters, or None when the language is empty.

    For a Büchi automaton the word minimises ``len(prefix) + len(cycle)`` over the lassos
    of the automaton whose cycle passes an accepting state; a letter is the smallest one
    (fewest true atoms) that the edge's guard allows, so an automaton with exclusive guards
    yields exclusive letters. A generalized automaton is degeneralized first.
    """
    if isinstance(aut, GeneralizedBuchiAutomaton):
        from ltlcomm.omega.degeneralize import degeneralize

        return accepting_lasso(degeneralize(aut))
    n = aut.num_states
    edges, _ = _marked_edges(aut)
    if not aut.initial:
        return None
    # distances from a virtual source that reaches every initial state in 0 steps
    d0 = [-1] * n
    p0: list[tuple[int, int] | None] = [None] * n
    queue = deque(sorted(aut.initial))
    for q in queue:
        d0[q] = 0
    while queue:
        v = queue.popleft()
        for d, _, k in edges[v]:
            if d0[d] == -1:
                d0[d] = d0[v] + 1
                p0[d] = (v, k)
                queue.append(d)
    reach = [q for q in range(n) if d0[q] >= 0]
    trees = {q: _bfs(n, edges, q) for q in reach}
    best: tuple[int, int, int] | None = None  # (length, s, f)
    for s in reach:
        ds = trees[s][0]
        for f in sorted(aut.accepting):
            if d0[f] < 0:
                continue
            if s == f:
                cyc = min(
                    (1 + trees[d][0][f] for d, _, _ in edges[f] if trees[d][0][f] >= 0),
                    default=-1,
                )
                if cyc < 0:
                    continue
            else:
                if ds[f] < 0 or trees[f][0][s] < 0:
                    continue
                cyc = ds[f] + trees[f][0][s]
            total = d0[s] + cyc
            if best is None or total < best[0]:
                best = (total, s, f)
    if best is None:
        return None
    _, s, f = best
    # prefix: initial state ... s
    pre_ks: list[int] = []
    v = s
    while d0[v] > 0:
        pv = p0[v]
        assert pv is not None
        v, k = pv
        pre_ks.append(k)
    pre_ks.reverse()
    if s == f:
        d, _, k = min(
            ((d, m, k) for d, m, k in edges[f] if trees[d][0][f] >= 0),
            key=lambda t: (trees[t[0]][0][f], t[2]),
        )
        cyc_ks = [k, *_path(trees[d][1], d, f)]
    else:
        cyc_ks = _path(trees[s][1], s, f) + _path(trees[f][1], f, s)

    def letter(k: int) -> Letter:
        mask = aut.edges[k].guard.pick()
        assert mask is not None
        return mask_letter(mask, aut.atoms)

    return tuple(letter(k) for k in pre_ks), tuple(letter(k) for k in cyc_ks)
