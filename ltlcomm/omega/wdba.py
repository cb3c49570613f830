"""WDBA minimization: the minimal weak deterministic Büchi automaton of an obligation.

An *obligation* property (a Boolean combination of safety and guarantee properties, such
as ``F a -> (b U a)``) is recognised by a weak deterministic Büchi automaton (WDBA), and
weak DBAs have a unique minimal form. The construction (Dax, Eisinger and Klaedtke 2007;
Spot's ``minimize_obligation``):

1. the powerset automaton ``W`` of the Büchi automaton ``A`` over the classes of letters
   its guards distinguish (complete: the empty set is a rejecting sink);
2. an SCC of ``W`` is accepting when the product of the SCC with ``A`` (pairs ``(P, q)``
   with ``q`` in ``P``, moves inside the SCC) has a cycle through an accepting state of
   ``A``; a state of ``W`` is accepting when its SCC is;
3. Löding's normalisation: each SCC gets a colour, the least number at least as large as
   its successors' colours that is even for accepting SCCs and odd for rejecting ones
   (a trivial SCC takes its successors' maximum), and Moore's partition refinement,
   starting from "even" and "odd", merges equivalent states.

``L(A) ⊆ L(W)`` always holds: an accepting run of ``A`` ends inside one SCC of ``W``
and gives that SCC an accepting product cycle. ``L(W) ⊆ L(A)`` holds when ``L(A)`` is an
obligation, and fails otherwise (for ``F G a``, ``W`` accepts ``(a !a)^ω``): callers check
it, with an automaton of the complement (:func:`minimize_wdba` takes one) or with the
guarantee that the formula is a syntactic obligation
(:func:`~ltlcomm.logic.normal.is_syntactic_obligation`).

Examples
--------
>>> from ltlcomm.omega import translate
>>> aut = translate("F a -> (b U a)", "tableau")          # a syntactic obligation
>>> small = minimize_wdba(aut, obligation=True)
>>> small.num_states, small.accepts([{"b"}], [{"a"}]), small.accepts([{"b"}, set()], [{"a"}])
(3, True, False)
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Sequence

import numpy as np

from ltlcomm.errors import NotSupportedError
from ltlcomm.omega.automaton import BuchiAutomaton, Edge
from ltlcomm.omega.complement import letter_partition
from ltlcomm.omega.exclusive import restrict_exclusive
from ltlcomm.omega.guard import Guard, bit_indices, exclusive_letters, letter_mask, mask_letter
from ltlcomm.omega.letters import letter_bits, letter_classes
from ltlcomm.omega.product import product
from ltlcomm.omega.scc import tarjan
from ltlcomm.omega.simulation import minimized
from ltlcomm.omega.tableau import Budget
from ltlcomm.omega.trim import trim

__all__ = [
    "MAX_LETTERS",
    "MAX_SUBSETS",
    "MAX_WORK",
    "disjoint",
    "minimize_wdba",
    "powerset_wdba",
    "refuted_on_words",
]

#: :func:`powerset_wdba` gives up (returns None) above this many subsets, or above this
#: many subsets times letter classes (:data:`MAX_WORK`), or above :data:`MAX_LETTERS`
#: letter classes. On the benchmark formulas every WDBA smaller than the tableau's
#: automaton came from at most 148 subsets and 32 classes.
MAX_SUBSETS = 512
MAX_WORK = 16_384
MAX_LETTERS = 64

_FEW_ATOMS = 8  # up to this many atoms, the letter classes of the simulations are reused

_NO_BUDGET = Budget(None)


class _Powerset:
    """The complete powerset automaton: ``sets[i]`` a bitset of states of ``aut``,
    ``delta[i][c]`` the successor of subset ``i`` on letter class ``c``; ``succ[q][c]``
    the bitset of successors of state ``q`` on class ``c``."""

    def __init__(
        self, aut: BuchiAutomaton, letters: Sequence[int], limit: int, budget: Budget
    ) -> None:
        # the successor table from each guard's set of letters (bits over ``letters``)
        bits = letter_bits(list(dict.fromkeys(e.guard for e in aut.edges)), letters)
        self.succ = [[0] * len(letters) for _ in aut.states]
        for e in aut.edges:
            row, b, dst = self.succ[e.src], bits[e.guard], 1 << e.dst
            while b:
                low = b & -b
                b ^= low
                row[low.bit_length() - 1] |= dst
        self.sets: list[int] = []
        self.delta: list[list[int]] = []
        ids: dict[int, int] = {}
        start = sum(1 << q for q in aut.initial)
        ids[start] = 0
        self.sets.append(start)
        i = 0
        while i < len(self.sets):
            if len(self.sets) > limit:
                raise NotSupportedError(f"more than {limit} subsets")
            if i % 64 == 0:
                budget.check("the powerset construction")
            members = bit_indices(self.sets[i])
            # the successor on each class: the states' rows united column by column, a
            # row at a time (Q(5)'s construction: 5.3 ms one column at a time, 4.1 ms so)
            if members:
                targets = self.succ[members[0]]
                for q in members[1:]:
                    targets = [t | u for t, u in zip(targets, self.succ[q], strict=True)]
            else:  # the empty set: the rejecting sink
                targets = [0] * len(letters)
            row = []
            for t in targets:
                k = ids.get(t)
                if k is None:
                    k = ids[t] = len(self.sets)
                    self.sets.append(t)
                row.append(k)
            self.delta.append(row)
            i += 1


def _accepting_sccs(aut: BuchiAutomaton, ps: _Powerset, comps: list[list[int]]) -> list[bool]:
    """Per SCC of the powerset automaton: does its product with ``aut`` have a cycle
    through an accepting state of ``aut``? Such a cycle projects onto a cycle of ``aut``
    inside one of its SCCs that holds an accepting state, so the product is built on
    those states only, each with the edges that stay in its own SCC of ``aut``."""
    comp_of = [0] * len(ps.sets)
    for k, members in enumerate(comps):
        for v in members:
            comp_of[v] = k
    own = _accepting_components(aut, ps)  # own[q]: q's SCC of aut if it can accept, else 0
    good = 0
    for q, mask in enumerate(own):
        if mask:
            good |= 1 << q
    out = []
    for k, comp in enumerate(comps):
        if len(comp) == 1 and comp[0] not in ps.delta[comp[0]]:
            out.append(False)  # a trivial SCC: no move stays inside it, no cycle
            continue
        if not any(ps.sets[v] & good for v in comp):
            out.append(False)  # among them the empty set, the rejecting sink
            continue
        nodes = [(v, q) for v in comp for q in bit_indices(ps.sets[v] & good)]
        index = {x: j for j, x in enumerate(nodes)}
        adj: list[list[int]] = [[] for _ in nodes]
        for j, (v, q) in enumerate(nodes):
            inside, row = own[q], ps.succ[q]
            reach: dict[int, int] = {}  # per target subset: the states reached (merged classes)
            for c, t in enumerate(ps.delta[v]):
                if comp_of[t] == k:
                    reach[t] = reach.get(t, 0) | row[c] & inside
            adj[j] = [index[(t, r)] for t, rs in reach.items() for r in bit_indices(rs)]
        accepting = False
        for sub in tarjan(adj):
            cyclic = len(sub) > 1 or sub[0] in adj[sub[0]]
            if cyclic and any(nodes[j][1] in aut.accepting for j in sub):
                accepting = True
                break
        out.append(accepting)
    return out


def _accepting_components(aut: BuchiAutomaton, ps: _Powerset) -> list[int]:
    """For each state of ``aut``: the bitset of its SCC when that SCC has a cycle
    through an accepting state, else 0."""
    n = aut.num_states
    adj = [bit_indices(_or(ps.succ[q])) for q in range(n)]
    own = [0] * n
    for sub in tarjan(adj):
        mask = sum(1 << q for q in sub)
        cyclic = len(sub) > 1 or sub[0] in adj[sub[0]]
        if cyclic and any(q in aut.accepting for q in sub):
            for q in sub:
                own[q] = mask
    return own


def _or(values: Iterable[int]) -> int:
    out = 0
    for v in values:
        out |= v
    return out


def _colours(ps: _Powerset, comps: list[list[int]], accepting: list[bool]) -> list[int]:
    """Löding's colours, per state: SCCs in reverse topological order (successors
    first), each at least its successors' maximum, even exactly for accepting SCCs."""
    colour = [-1] * len(ps.sets)
    for k, comp in enumerate(comps):
        members = set(comp)
        succ = [colour[w] for v in comp for w in ps.delta[v] if w not in members]
        low = max(succ, default=0)
        trivial = len(comp) == 1 and comp[0] not in ps.delta[comp[0]]
        keep = trivial or (low % 2 == 0) == accepting[k]
        c = low if keep else low + 1
        for v in comp:
            colour[v] = c
    return colour


def _moore(ps: _Powerset, parity: list[int]) -> list[int]:
    """The coarsest partition refining ``parity`` that the transitions respect."""
    block = parity
    count = len(set(block))
    while True:
        sig: dict[tuple[int, ...], int] = {}
        of = block.__getitem__
        new = [
            sig.setdefault((b, *map(of, row)), len(sig))
            for b, row in zip(block, ps.delta, strict=True)
        ]
        if len(sig) == count or len(sig) == len(block):
            # stable, or every subset apart (numbered in order, as the next round would
            # number them): each round refines the last one
            return new
        block, count = new, len(sig)


def _pick(g: Guard) -> int:
    m = g.pick()
    assert m is not None  # letter classes are not empty
    return m


def _regions(guards: Sequence[Guard], atoms: tuple[str, ...], budget: Budget) -> list[Guard]:
    """The classes of letters that every guard treats alike, as guards: enumerated when
    the guards use at most 8 atoms, else refined guard by guard; NotSupportedError above
    :data:`MAX_LETTERS` classes (checked at every step, so the refinement stays cheap)."""
    distinct = list(dict.fromkeys(guards))
    used = 0
    for g in distinct:
        for p, n in g.cubes:
            used |= p | n
    if used.bit_count() <= 8:
        return letter_partition(distinct, atoms, max_letters=MAX_LETTERS)
    regions = [Guard.true(atoms)]
    for k, g in enumerate(distinct):
        if k % 16 == 0:
            budget.check("the letter classes of the powerset construction")
        ng = ~g
        regions = [part for r in regions for part in (r & g, r & ng) if not part.is_false]
        if len(regions) > MAX_LETTERS:
            raise NotSupportedError(f"more than {MAX_LETTERS} letter classes")
    return regions


def _alphabet(
    aut: BuchiAutomaton, exclusive: bool, budget: Budget
) -> tuple[list[int], Callable[[], list[Guard]]]:
    """One letter (bitmask) per class of letters, and a function giving the guard of
    each class, in the same order: the classes the guards distinguish, or the exclusive
    letters one by one.

    Over at most :data:`_FEW_ATOMS` atoms the letters are those of
    :func:`~ltlcomm.omega.letters.letter_classes`, remembered from the simulations
    of the same guards, and the guards are built only when the automaton is (after the
    size check against ``below``): the guards of the classes cost 1.7 ms of the 7 ms of
    Q(4)'s construction, which the size check then refuses."""
    if exclusive:
        letters = list(exclusive_letters(aut.atoms))
        return letters, lambda: [Guard.from_masks([m], aut.atoms) for m in letters]
    guards = list(dict.fromkeys(e.guard for e in aut.edges))
    if len(aut.atoms) > _FEW_ATOMS:
        classes = _regions(guards, aut.atoms, budget)
        return [_pick(g) for g in classes], lambda: classes
    reps = letter_classes(guards, aut.atoms)
    if len(reps) > MAX_LETTERS:
        raise NotSupportedError(f"more than {MAX_LETTERS} letter classes")

    def in_order() -> list[Guard]:
        # the same partition (the letters every guard treats alike), in the order of the
        # representatives: the class of each is the one guard of the partition it meets
        regions = letter_partition(guards, aut.atoms, max_letters=MAX_LETTERS)
        assert len(regions) == len(reps)
        return [
            g if g.evaluate_mask(m) else next(r for r in regions if r.evaluate_mask(m))
            for m, g in zip(reps, regions, strict=True)
        ]

    return reps, in_order


def powerset_wdba(
    aut: BuchiAutomaton,
    *,
    exclusive: bool = False,
    max_subsets: int = MAX_SUBSETS,
    below: tuple[int, int] | None = None,
    budget: Budget | None = None,
) -> BuchiAutomaton | None:
    """The minimal weak deterministic automaton of the powerset construction (steps 1-3
    of the module's description), trimmed; None above ``max_subsets`` subsets (or the
    limits :data:`MAX_WORK`, :data:`MAX_LETTERS`), or when its (states, edges) would not
    be smaller than ``below`` (compared in that order; checked before the guards are
    built).

    Its language contains ``L(aut)``, and equals it when ``L(aut)`` is an obligation.
    With ``exclusive``, the alphabet is the exclusive letters (the empty letter and the
    singletons) and guards are restricted to them: the statements hold on exclusive
    words.
    """
    budget = budget or _NO_BUDGET
    try:
        letters, class_guards = _alphabet(aut, exclusive, budget)
        limit = min(max_subsets, MAX_WORK // max(1, len(letters)))
        ps = _Powerset(aut, letters, limit, budget)
    except NotSupportedError:
        return None
    # each successor once (the same components: a repeated edge changes nothing in
    # Tarjan's algorithm); Q(4)'s 77 subsets have 32 successors each, mostly the same
    comps = tarjan([list(dict.fromkeys(row)) for row in ps.delta])
    budget.check("the powerset construction")
    colour = _colours(ps, comps, _accepting_sccs(aut, ps, comps))
    block = _moore(ps, [c % 2 for c in colour])
    n = max(block) + 1
    rep: dict[int, int] = {}
    for v, b in enumerate(block):
        rep.setdefault(b, v)
    if below is not None:
        # the empty subset's class has no accepting future: trimmed away with its edges
        dead = {block[v] for v, p in enumerate(ps.sets) if not p}
        pairs = {(b, block[t]) for b in range(n) if b not in dead for t in ps.delta[rep[b]]}
        size = (n - len(dead), sum(1 for _, d in pairs if d not in dead))
        if size >= below:
            return None
    classes = class_guards()
    edges = []
    for b in range(n):
        # per target, the cubes of the classes leading there, normalised once: the same
        # guard as their union class by class (normalising keeps the cubes that no other
        # cube absorbs, whatever the grouping), without the repeated normalisations
        targets: dict[int, list[tuple[int, int]]] = {}
        row = ps.delta[rep[b]]
        for c, g in enumerate(classes):
            targets.setdefault(block[row[c]], []).extend(g.cubes)
        for d, cubes in targets.items():
            g = Guard(tuple(cubes), aut.atoms)
            edges.append(Edge(b, g.restrict_exclusive() if exclusive else minimized(g), d))
    small = BuchiAutomaton(
        num_states=n,
        initial={block[0]},
        edges=edges,
        accepting={block[v] for v in range(len(block)) if colour[v] % 2 == 0},
        atoms=aut.atoms,
    )
    return trim(small)


def minimize_wdba(
    aut: BuchiAutomaton,
    *,
    complement: BuchiAutomaton | None = None,
    obligation: bool = False,
    exclusive: bool = False,
    max_subsets: int = MAX_SUBSETS,
    budget: Budget | None = None,
) -> BuchiAutomaton | None:
    """The minimal WDBA of ``aut``, or None when it is not known to be equivalent.

    Parameters
    ----------
    aut
        A Büchi automaton.
    complement
        An automaton of the complement of ``L(aut)`` (the negated formula's): the WDBA
        is returned only if its product with ``complement`` is empty.
    obligation
        The caller knows that ``L(aut)`` is an obligation (the formula is a syntactic
        obligation): no check.
    exclusive, max_subsets, budget
        See :func:`powerset_wdba`.

    Returns
    -------
    BuchiAutomaton | None
        None when the construction gave up, or when neither ``obligation`` nor
        ``complement`` shows the languages equal.
    """
    if not obligation and complement is None:
        return None
    small = powerset_wdba(aut, exclusive=exclusive, max_subsets=max_subsets, budget=budget)
    if small is None:
        return None
    if not obligation:
        assert complement is not None
        if not disjoint(small, complement, exclusive=exclusive):
            return None
    return small


def refuted_on_words(
    w: BuchiAutomaton,
    aut: BuchiAutomaton,
    *,
    exclusive: bool = False,
    samples: int = 60,
    seed: int = 0,
) -> bool:
    """Whether one of ``samples`` random lasso words (prefix 0-3, cycle 1-3 letters,
    each letter drawn uniformly from the classes of letters the guards of both automata
    distinguish; exclusive letters with ``exclusive``) is accepted by ``w`` and not by
    ``aut``: a cheap refutation of ``L(w) ⊆ L(aut)`` before the complement's product.

    The words are run on tables of successors per letter class (:class:`_LassoRuns`),
    not through :func:`~ltlcomm.omega.emptiness.accepts`: the same verdict on every
    word (tested), 4-6x faster (the checks were 16 % of the time of translating the
    dwyer, sb and p pattern lists).

    Examples
    --------
    >>> from ltlcomm.omega import translate
    >>> fg = translate("F G a", "tableau")
    >>> refuted_on_words(powerset_wdba(fg), fg), refuted_on_words(fg, fg)
    (True, False)
    """
    guards = [e.guard for e in (*w.edges, *aut.edges)]
    masks = letter_classes(guards, aut.atoms, exclusive=exclusive)
    runs_aut = _LassoRuns(aut, masks)
    if w.atoms == aut.atoms:
        runs_w = _LassoRuns(w, masks)
    else:  # the same letters, as masks over w's atoms
        runs_w = _LassoRuns(w, [letter_mask(mask_letter(m, aut.atoms), w.atoms) for m in masks])
    # all the draws at once (one call of numpy's generator costs as much as a word's
    # check): per word, the lengths of its prefix and cycle and six letters, of which
    # the first ones are used
    rng = np.random.default_rng(seed)
    starts = rng.integers(0, 4, samples).tolist()
    turns = rng.integers(1, 4, samples).tolist()
    picks = rng.integers(0, len(masks), (samples, 6)).tolist()
    for i, j, word in zip(starts, turns, picks, strict=True):
        u, v = word[:i], word[i : i + j]
        if runs_w.accepts(u, v) and not runs_aut.accepts(u, v):
            return True
    return False


class _LassoRuns:
    """Lasso words over ``letters`` (bitmasks over ``aut.atoms``; a word is a list of
    indices into ``letters``) checked on ``aut`` by tables: ``succ[c][q]``, the bitset of
    the successors of ``q`` on ``letters[c]``.

    :meth:`accepts` follows the run of a deterministic automaton; otherwise it takes the
    set of states reached after the prefix and the graph of one turn of the cycle:
    ``turn[q]`` the states reached from ``q`` after the whole cycle, ``hits[q]`` those
    reached along a path through an accepting state (the source of one of its steps). A
    run is accepting exactly when it passes accepting states in infinitely many turns,
    that is, when a turn ``p -> r`` of ``hits`` lies inside one SCC of the turn graph
    reachable from the prefix's states (the turns ``p -> r -> ... -> p`` repeat).
    """

    def __init__(self, aut: BuchiAutomaton, letters: Sequence[int]) -> None:
        bits = letter_bits(list(dict.fromkeys(e.guard for e in aut.edges)), letters)
        self.n = aut.num_states
        self.succ = succ = [[0] * self.n for _ in letters]
        for e in aut.edges:
            b, dst = bits[e.guard], 1 << e.dst
            while b:
                low = b & -b
                b ^= low
                succ[low.bit_length() - 1][e.src] |= dst
        self.initial = sum(1 << q for q in aut.initial)
        self.accepting = sum(1 << q for q in aut.accepting)
        self.deterministic = self.initial & (self.initial - 1) == 0 and all(
            x & (x - 1) == 0 for row in succ for x in row
        )

    def accepts(self, prefix: Sequence[int], cycle: Sequence[int]) -> bool:
        succ, acc = self.succ, self.accepting
        now = self.initial
        if self.deterministic:
            for c in prefix:
                if not now:
                    return False
                now = succ[c][now.bit_length() - 1]
            if not now:
                return False
            q = now.bit_length() - 1
            first: dict[int, int] = {}  # state at the start of a turn -> the turn's index
            hit: list[bool] = []  # per turn: did it pass an accepting state?
            while q not in first:
                first[q] = len(hit)
                passed = False
                for c in cycle:
                    passed = passed or acc >> q & 1 == 1
                    nxt = succ[c][q]
                    if not nxt:
                        return False
                    q = nxt.bit_length() - 1
                hit.append(passed)
            return any(hit[first[q] :])
        for c in prefix:
            now = _post(succ[c], now)
        turn: list[list[int]] = [[] for _ in range(self.n)]
        hits = [0] * self.n
        seen = 0
        todo = bit_indices(now)
        while todo:
            q = todo.pop()
            if seen >> q & 1:
                continue
            seen |= 1 << q
            plain, good = 1 << q, 0
            for c in cycle:
                row = succ[c]
                good = _post(row, good | plain & acc)
                plain = _post(row, plain)
            hits[q] = good
            turn[q] = bit_indices(plain)
            todo.extend(turn[q])
        # the answers without the SCCs: no accepting turn at all, or one back to its start
        if not any(hits):
            return False
        if any(h >> q & 1 for q, h in enumerate(hits)):
            return True
        for comp in tarjan(turn, bit_indices(now)):
            inside = sum(1 << q for q in comp)
            if any(hits[q] & inside for q in comp):
                return True
        return False


def _post(row: Sequence[int], states: int) -> int:
    """The successors of the bitset ``states`` in the table ``row`` (one letter's)."""
    out = 0
    while states:
        low = states & -states
        states ^= low
        out |= row[low.bit_length() - 1]
    return out


def disjoint(a: BuchiAutomaton, b: BuchiAutomaton, *, exclusive: bool = False) -> bool:
    """Whether no word (no exclusive word, with ``exclusive``) is accepted by both.

    Decided on the generalized product itself (emptiness needs no degeneralization,
    nor state names)."""
    both = product(a, b, names=False)
    return (restrict_exclusive(both) if exclusive else both).is_empty()
