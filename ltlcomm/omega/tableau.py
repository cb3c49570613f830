"""The built-in translator: a tableau from next-free LTL to generalized Büchi automata.

A Couvreur / LTL2BA-style construction on the negation normal form. A state is a set of
*obligations* (formulas that must hold from the next letter on; the empty set is
``true``), the initial state is ``{f}``. The expansion of a formula is its disjunctive
normal form over "now" literals and "next" obligations, from the fixpoint rules

* ``a U b = b | (a & X(a U b))``,  ``F a = a | X F a``,
* ``a R b = b & (a | X(a R b))``,  ``G a = a & X G a``,
* ``a W b = b | (a & X(a W b))``,  ``a M b = b & (a | X(a M b))``,

with terms that another term dominates (weaker guard and fewer obligations) removed on the
fly. Each eventuality ``e`` (``U``, ``F``, ``M`` subformula) gives one acceptance set: the
edges that do not *promise* ``e`` (Couvreur's rule: a term promises ``e`` when it
postpones ``e`` to the next step). A run is accepting exactly when no eventuality is
postponed forever. Because acceptance is read from the promises, not from the target
state, obligation sets can be simplified (``F x`` is dropped next to ``G F x``, more
generally any conjunct ``c`` next to ``G(... & c)``), which
keeps ``G F p1 & ... & G F pk`` at one state instead of 2^k.

Examples
--------
>>> gba = tableau("a U b")
>>> gba.num_states, gba.num_sets
(2, 1)
>>> gba.accepts([{"a"}, {"a"}], [{"b"}]), gba.accepts([], [{"a"}])
(True, False)
"""

from __future__ import annotations

import functools
import math
import time
from collections import deque
from collections.abc import Callable

from ltlcomm.errors import BackendTimeout, NotSupportedError, ParameterError
from ltlcomm.logic import (
    And,
    Atom,
    Constant,
    Finally,
    Formula,
    Globally,
    Not,
    Or,
    Release,
    StrongRelease,
    Until,
    WeakUntil,
    as_formula,
    nnf,
    simplify,
)
from ltlcomm.logic.normal import temporal_simplify
from ltlcomm.omega.automaton import Edge, GeneralizedBuchiAutomaton
from ltlcomm.omega.guard import Guard, bit_indices

__all__ = ["Budget", "tableau"]


class Budget:
    """A time budget for one translation: :meth:`check` raises
    :class:`~ltlcomm.errors.BackendTimeout` once ``timeout`` seconds have passed since
    the budget was made (``None``: no limit). Every stage of the built-in pipeline checks
    it in its loops, so a translation stops within one step of its limit and never
    returns a partial automaton. ``clock`` (default :func:`time.monotonic`) reads the
    time in seconds; tests pass a clock they control.

    Examples
    --------
    >>> Budget(None).check("tableau")
    >>> Budget(0.5).remaining() <= 0.5
    True
    >>> now = [0.0]
    >>> b = Budget(2.0, clock=lambda: now[0])
    >>> now[0] = 1.5; b.remaining()
    0.5
    """

    __slots__ = ("clock", "deadline", "timeout")

    def __init__(self, timeout: float | None, *, clock: Callable[[], float] = time.monotonic):
        if timeout is not None:
            if isinstance(timeout, bool) or not isinstance(timeout, int | float):
                raise ParameterError(f"timeout must be a number of seconds, got {timeout!r}")
            if not timeout > 0:
                raise ParameterError(
                    f"timeout must be a positive number of seconds, got {timeout!r}"
                )
        self.timeout = timeout
        self.clock = clock
        self.deadline = math.inf if timeout is None else clock() + float(timeout)

    def remaining(self) -> float:
        """Seconds left (``inf`` without a limit)."""
        return self.deadline - self.clock()

    def check(self, stage: str) -> None:
        """Raise BackendTimeout when the budget is spent; ``stage`` names the step."""
        if self.deadline != math.inf and self.clock() > self.deadline:
            raise BackendTimeout(
                f"backend 'tableau': the translation ran longer than {self.timeout} s "
                f"(during {stage}); raise timeout= or use another backend"
            )


_NO_BUDGET = Budget(None)


@functools.lru_cache(maxsize=1024)
def rewritten(formula: Formula) -> Formula:
    """The formula the tableau translates: simplified (:func:`~ltlcomm.logic.simplify`),
    in negation normal form, rewritten by
    :func:`~ltlcomm.logic.normal.temporal_simplify`, and simplified again when that
    changed something (:func:`~ltlcomm.logic.simplify` keeps negation normal form).
    Remembered: the pipeline asks for it again after the tableau (its last steps depend
    on the formula's class).

    Examples
    --------
    >>> str(rewritten(as_formula("G(a & (b | F G c)) & true")))
    'G a & (G b | F G c)'
    """
    f = nnf(simplify(formula))
    g = temporal_simplify(f)
    return f if g is f else simplify(g)


# a term: (pos, neg, obligations, promises); the last two are bitsets over the ids of
# the hash-consed subformulas (bit i: subformula i)
Term = tuple[int, int, int, int]

_TEMPORAL = (Finally, Globally, Until, WeakUntil, Release, StrongRelease)
_EVENTUALITY = (Finally, Until, StrongRelease)


def _prune(terms: list[Term], budget: Budget = _NO_BUDGET) -> list[Term]:
    """The terms no other term makes redundant (a term ``u`` does when its guard is
    weaker and it has fewer obligations and fewer postponed eventualities)."""
    if len(terms) < 2:
        return terms
    uniq = list(dict.fromkeys(terms))
    uniq.sort(key=lambda t: ((t[0] | t[1]).bit_count(), t[2].bit_count(), t[3].bit_count()))
    if len(uniq) < 16:
        kept: list[Term] = []
        for t in uniq:
            p, n, o, r = t
            for u in kept:
                if u[0] & p == u[0] and u[1] & n == u[1] and u[2] & o == u[2] and u[3] & r == u[3]:
                    break
            else:
                kept.append(t)
        return kept
    # each term packed into one int (the four bitsets side by side): dominance is one test
    a = b = 0
    for p, n, o, _ in uniq:
        a = max(a, (p | n).bit_length())
        b = max(b, o.bit_length())
    kept = []
    packed: list[int] = []
    for k, t in enumerate(uniq):
        if k & 63 == 63:
            budget.check("the tableau's expansion")
        p, n, o, r = t
        c = p | n << a | o << 2 * a | r << 2 * a + b
        for w in packed:
            if w & c == w:
                break
        else:
            kept.append(t)
            packed.append(c)
    return kept


def _sharpen(terms: list[Term], budget: Budget = _NO_BUDGET) -> list[Term]:
    """The terms of one state with each guard restricted to the letters on which no
    better term applies.

    A term ``u`` is *better* than ``t`` when its obligations and promises are subsets of
    ``t``'s, not both equal: the state it leads to accepts at least as much (a state is
    the conjunction of its obligations) and it postpones no more eventualities. Where
    ``u``'s guard holds whenever ``t``'s and one more literal ``l`` do (``u``'s guard
    has no other literal that ``t``'s lacks, and none contradicting it), ``t`` is given
    ``!l``; it is dropped when it gets both ``l`` and ``!l``. A run taking ``t`` on such a
    letter can take ``u`` instead and go on as accepting. The comparisons are against
    the original terms, and "better" is a strict order on (obligations, promises), so
    the letters taken from ``t`` stay covered by a chain that ends in a term kept whole.
    """
    if len(terms) < 2:
        return terms
    groups: dict[tuple[int, int], list[tuple[int, int]]] = {}
    for p, n, o, r in terms:
        groups.setdefault((o, r), []).append((p, n))
    if len(groups) < 2:
        return terms
    keys = list(groups)
    # per (obligations, promises) that has some: the guards of the strictly better terms
    better: dict[tuple[int, int], list[tuple[int, int]]] = {}
    for key in keys:
        o, r = key
        found: list[tuple[int, int]] | None = None
        for other in keys:
            uo, ur = other
            if uo & o == uo and ur & r == ur and other != key:
                if found is None:
                    found = better[key] = []
                found += groups[other]
    if not better:
        return terms  # no term has a better one: nothing to sharpen
    out: list[Term] = []
    changed = False
    for k, t in enumerate(terms):
        if k & 63 == 63:
            budget.check("the tableau's expansion")
        p, n, o, r = t
        candidates = better.get((o, r))
        if candidates is None:
            out.append(t)
            continue
        neg = pos = 0  # literals to add to the guard
        for up, un in candidates:
            if up & n or un & p:
                continue  # never on the same letter
            ep, en = up & ~p, un & ~n
            extra = ep | en
            if extra & (extra - 1):
                continue  # two literals or more
            if ep:
                neg |= ep
            elif en:
                pos |= en
            else:  # u holds wherever t does (not after _prune, which drops t)
                neg = pos = -1
                break
        if neg or pos:
            changed = True
            if neg & pos:
                continue
            out.append((p | pos, n | neg, o, r))
        else:
            out.append((p, n, o, r))
    return _prune(out, budget) if changed else terms


def _support(terms: list[Term]) -> tuple[int, int]:
    """The atoms and the obligations that occur in some term."""
    lits = obls = 0
    for p, n, o, _ in terms:
        lits |= p | n
        obls |= o
    return lits, obls


def _product(xs: list[Term], ys: list[Term], budget: Budget = _NO_BUDGET) -> list[Term]:
    """The pruned conjunction of two pruned term lists. When they share no atom and no
    obligation (promises are obligations too) the cross product is already pruned: a
    term dominating another would dominate it in each factor."""
    if len(xs) == 1 and xs[0] == (0, 0, 0, 0):
        return ys
    if len(ys) == 1 and ys[0] == (0, 0, 0, 0):
        return xs
    (lx, ox), (ly, oy) = _support(xs), _support(ys)
    if not (lx & ly or ox & oy):
        return [
            (p1 | p2, n1 | n2, o1 | o2, r1 | r2) for p1, n1, o1, r1 in xs for p2, n2, o2, r2 in ys
        ]
    out = []
    for k, x in enumerate(xs):
        if k & 15 == 0:
            budget.check("the tableau's expansion")
        p1, n1, o1, r1 = x
        for p2, n2, o2, r2 in ys:
            if p2 & p1 == p2 and n2 & n1 == n2 and o2 & o1 == o2 and r2 & r1 == r2:
                # x & y == x for this y: x dominates x & y' for every other y'
                out.append(x)
                break
        else:
            for p2, n2, o2, r2 in ys:
                p, n = p1 | p2, n1 | n2
                if not p & n:
                    out.append((p, n, o1 | o2, r1 | r2))
    return _prune(out, budget)


class _Table:
    """The distinct subformulas of one formula in negation normal form, hash-consed
    (children numbered before parents), with the expansion of each computed once, from
    its children's, without recursion.

    ``obligations`` sets and ``promises`` are bitsets over these numbers, so that a
    state is an ``int`` and dominance between terms is four ``&``.
    """

    def __init__(self, root: Formula, atoms: tuple[str, ...], budget: Budget):
        self.budget = budget
        self.bit = {a: 1 << i for i, a in enumerate(atoms)}
        self.nodes: list[Formula] = []
        self.kids: list[tuple[int, ...]] = []
        self.root = self._intern(root)
        self.expansion: list[list[Term]] = []
        for i in range(len(self.nodes)):
            self.expansion.append(self._expand(i))
        self.drops = self._drops()
        self.with_drops = sum(1 << i for i in self.drops)
        self.memo: dict[int, list[Term]] = {}

    def _intern(self, root: Formula) -> int:
        keys: dict[object, int] = {}
        by_obj: dict[int, int] = {}
        ready: set[int] = set()  # the nodes whose children were pushed
        stack: list[Formula] = [root]
        nodes, kids = self.nodes, self.kids
        while stack:
            node = stack.pop()
            k = id(node)
            if k in by_obj:
                continue
            children = node.children
            if children and k not in ready:
                ready.add(k)
                stack.append(node)
                for c in children:  # (no generator: a call of its own)
                    if id(c) not in by_obj:
                        stack.append(c)
                continue
            if not children:
                ch: tuple[int, ...] = ()
            elif len(children) == 1:
                ch = (by_obj[id(children[0])],)
            else:
                ch = (by_obj[id(children[0])], by_obj[id(children[1])])
            key: object = (type(node), ch) if ch else node
            got = keys.get(key)
            if got is None:
                got = keys[key] = len(nodes)
                nodes.append(node)
                kids.append(ch)
            by_obj[k] = got
        return by_obj[id(root)]

    def _expand(self, i: int) -> list[Term]:
        f, kids, ex, b = self.nodes[i], self.kids[i], self.expansion, self.budget
        if isinstance(f, Constant):
            return [(0, 0, 0, 0)] if f.value else []
        if isinstance(f, Atom):
            return [(self.bit[f.name], 0, 0, 0)]
        if isinstance(f, Not):
            if not isinstance(f.operand, Atom):  # pragma: no cover - nnf guarantees it
                raise NotSupportedError(f"negation of a non-atom in NNF: {f}")
            return [(0, self.bit[f.operand.name], 0, 0)]
        if isinstance(f, And):
            return _product(ex[kids[0]], ex[kids[1]], b)
        if isinstance(f, Or):
            return _prune(ex[kids[0]] + ex[kids[1]], b)
        me = 1 << i
        # postponing an eventuality promises it; postponing W, R, G promises nothing
        later = [(0, 0, me, me if isinstance(f, _EVENTUALITY) else 0)]
        if isinstance(f, Finally):
            return _prune(ex[kids[0]] + later, b)
        if isinstance(f, Globally):
            return _product(ex[kids[0]], later, b)
        if isinstance(f, Until | WeakUntil):
            return _prune(ex[kids[1]] + _product(ex[kids[0]], later, b), b)
        if isinstance(f, Release | StrongRelease):
            return _product(ex[kids[1]], _prune(ex[kids[0]] + later, b), b)
        raise NotSupportedError(  # pragma: no cover - nnf removes everything else
            f"the tableau does not handle {type(f).__name__} (formula {f})"
        )

    def _drops(self) -> dict[int, int]:
        """For each ``G x`` with a temporal conjunct in ``x`` (only those can be
        obligations): the bitset of these conjuncts (see :meth:`simplified`)."""
        drops: dict[int, int] = {}
        for i, f in enumerate(self.nodes):
            if isinstance(f, Globally):
                mask, stack = 0, [self.kids[i][0]]
                while stack:
                    c = stack.pop()
                    if isinstance(self.nodes[c], And):
                        stack += self.kids[c]
                    elif isinstance(self.nodes[c], _TEMPORAL):
                        mask |= 1 << c
                if mask:
                    drops[i] = mask
        return drops

    def simplified(self, obligations: int) -> int:
        """Drop every conjunct ``c`` of ``G(... & c & ...)`` from the other obligations:
        the ``G`` implies it and re-creates ``c`` at every step (an eventuality ``c`` is
        then fulfilled or promised again), so the promise already recorded on the
        transition keeps the acceptance condition exact."""
        gs = obligations & self.with_drops
        if not gs:
            return obligations
        drop = 0
        for i in bit_indices(gs):
            drop |= self.drops[i]
        return obligations & ~drop

    def expand_state(self, state: int) -> list[Term]:
        """The terms of a state: the product of its obligations' expansions, largest
        subformulas first (their terms often carry the smaller ones already, which then
        add nothing), products of equal prefixes shared between states; obligations
        simplified."""
        terms: list[Term] = [(0, 0, 0, 0)]
        prefix = 0
        for i in reversed(bit_indices(state)):
            prefix |= 1 << i
            got = self.memo.get(prefix)
            if got is None:
                got = self.memo[prefix] = _product(terms, self.expansion[i], self.budget)
            terms = got
            if not terms:
                break
        if not self.with_drops:  # no G with a temporal conjunct: nothing to simplify
            return _sharpen(terms, self.budget)
        simplified = self.simplified
        out = []
        changed = False
        for t in terms:
            p, n, o, r = t
            so = simplified(o)
            if so != o:
                changed = True
                t = (p, n, so, r)
            out.append(t)
        if changed:
            out = _prune(out, self.budget)
        return _sharpen(out, self.budget)


def tableau(
    formula: Formula | str,
    *,
    atoms: tuple[str, ...] | None = None,
    timeout: float | None = None,
    budget: Budget | None = None,
    names: bool = True,
) -> GeneralizedBuchiAutomaton:
    """Translate a next-free formula into a transition-based generalized Büchi automaton.

    Parameters
    ----------
    formula
        The formula (or its text). It is simplified and put in negation normal form.
    atoms
        The atom order of the result (a superset of the formula's atoms); default: the
        formula's atoms, sorted.
    timeout
        Seconds allowed (default: no limit); or pass a running ``budget``.
    names
        Name the states by their obligations (default); ``False`` leaves them unnamed
        (cheaper, for pipelines that drop the names).

    Returns
    -------
    GeneralizedBuchiAutomaton
        One acceptance set per eventuality; states are named by their obligations.

    Raises
    ------
    BackendTimeout
        The construction ran past ``timeout`` (nothing partial is returned).
    """
    if budget is None:
        budget = Budget(timeout) if timeout is not None else _NO_BUDGET
    f0 = as_formula(formula)
    f = rewritten(f0)
    atoms_t = tuple(sorted(f0.atoms)) if atoms is None else tuple(atoms)
    table = _Table(f, atoms_t, budget)
    order, grouped = _explore(table, budget)
    events = sorted(
        (i for i, g in enumerate(table.nodes) if isinstance(g, _EVENTUALITY)),
        key=lambda i: (table.nodes[i].size, i),
    )
    events = _needed(events, grouped)
    edges, marks = _edges(grouped, events, atoms_t, budget)
    state_names = tuple(_names(table, order)) if names else None
    metadata = {"backend": "tableau", "formula": str(f0)}
    if atoms is None:
        # valid by construction (states numbered as found, edges grouped by source in
        # that order, guards over the formula's atoms, marks below num_sets): not
        # validated again
        return GeneralizedBuchiAutomaton._trusted(
            len(order),
            frozenset((0,)),
            tuple(edges),
            tuple(marks),
            len(events),
            atoms_t,
            state_names,
            metadata,
        )
    return GeneralizedBuchiAutomaton(
        num_states=len(order),
        initial={0},
        edges=edges,
        marks=marks,
        num_sets=len(events),
        atoms=atoms_t,
        names=state_names,
        metadata=metadata,
    )


_Grouped = dict[tuple[int, int, int], list[tuple[int, int]]]


def _needed(events: list[int], grouped: _Grouped) -> list[int]:
    """The eventualities whose acceptance sets matter: a set with every edge is always
    met, and of sets with the same edges one is enough."""
    promised = [r for _, _, r in grouped]
    seen: set[tuple[bool, ...]] = set()
    out = []
    for e in events:
        column = tuple(not r >> e & 1 for r in promised)
        if all(column) or column in seen:
            continue
        seen.add(column)
        out.append(e)
    return out


def _explore(table: _Table, budget: Budget) -> tuple[list[int], _Grouped]:
    """The states reachable from the initial one, breadth first, and the cubes of the
    edges grouped by (source, target, promises)."""
    root = table.nodes[table.root]
    start = 0 if isinstance(root, Constant) and root.value else 1 << table.root
    ids: dict[int, int] = {start: 0}
    order = [start]
    queue = deque([start])
    grouped: _Grouped = {}
    while queue:
        s = queue.popleft()
        src = ids[s]
        budget.check("the tableau construction")
        for p, n, nxt, promised in table.expand_state(s):
            dst = ids.get(nxt)
            if dst is None:
                dst = ids[nxt] = len(order)
                order.append(nxt)
                queue.append(nxt)
            grouped.setdefault((src, dst, promised), []).append((p, n))
    return order, grouped


def _edges(
    grouped: _Grouped, events: list[int], atoms: tuple[str, ...], budget: Budget
) -> tuple[list[Edge], list[frozenset[int]]]:
    """One edge per group, its guard minimised, marked by the eventualities it does not
    postpone."""
    from ltlcomm.omega.simulation import minimized

    guards: dict[tuple[tuple[int, int], ...], Guard] = {}
    fulfilled: dict[int, frozenset[int]] = {}
    edges, marks = [], []
    for k, ((src, dst, promised), cubes) in enumerate(grouped.items()):
        if k & 63 == 0:
            budget.check("the tableau's guards")
        key = tuple(cubes)
        g = guards.get(key)
        if g is None:
            g = guards[key] = minimized(Guard(key, atoms))
        m = fulfilled.get(promised)
        if m is None:
            m = fulfilled[promised] = frozenset(
                j for j, e in enumerate(events) if not promised >> e & 1
            )
        edges.append(Edge(src, g, dst))
        marks.append(m)
    return edges, marks


def _names(table: _Table, order: list[int]) -> list[str]:
    text: dict[int, str] = {}

    def name(i: int) -> str:
        got = text.get(i)
        if got is None:
            got = text[i] = str(table.nodes[i])
        return got

    return [" & ".join(sorted(name(i) for i in bit_indices(s))) if s else "true" for s in order]
