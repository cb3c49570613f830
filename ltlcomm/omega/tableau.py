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

import math
import time
from collections import deque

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
from ltlcomm.omega.guard import Guard

__all__ = ["Budget", "tableau"]


class Budget:
    """A time budget for one translation: :meth:`check` raises
    :class:`~ltlcomm.errors.BackendTimeout` once ``timeout`` seconds have passed since
    the budget was made (``None``: no limit). Every stage of the built-in pipeline checks
    it in its loops, so a translation stops within one step of its limit and never
    returns a partial automaton.

    Examples
    --------
    >>> Budget(None).check("tableau")
    >>> Budget(0.5).remaining() <= 0.5
    True
    """

    __slots__ = ("deadline", "timeout")

    def __init__(self, timeout: float | None):
        if timeout is not None:
            if isinstance(timeout, bool) or not isinstance(timeout, int | float):
                raise ParameterError(f"timeout must be a number of seconds, got {timeout!r}")
            if not timeout > 0:
                raise ParameterError(
                    f"timeout must be a positive number of seconds, got {timeout!r}"
                )
        self.timeout = timeout
        self.deadline = math.inf if timeout is None else time.monotonic() + float(timeout)

    def remaining(self) -> float:
        """Seconds left (``inf`` without a limit)."""
        return self.deadline - time.monotonic()

    def check(self, stage: str) -> None:
        """Raise BackendTimeout when the budget is spent; ``stage`` names the step."""
        if self.deadline != math.inf and time.monotonic() > self.deadline:
            raise BackendTimeout(
                f"backend 'tableau': the translation ran longer than {self.timeout} s "
                f"(during {stage}); raise timeout= or use another backend"
            )


_NO_BUDGET = Budget(None)

# a term: (pos, neg, obligations, promises)
Term = tuple[int, int, frozenset[Formula], frozenset[Formula]]


def _dominated(t: Term, u: Term) -> bool:
    """Whether term ``u`` makes ``t`` redundant (weaker guard, fewer obligations, fewer
    postponed eventualities)."""
    return u[0] & t[0] == u[0] and u[1] & t[1] == u[1] and u[2] <= t[2] and u[3] <= t[3]


def _prune(terms: list[Term], budget: Budget = _NO_BUDGET) -> list[Term]:
    uniq = list(dict.fromkeys(terms))
    uniq.sort(key=lambda t: ((t[0] | t[1]).bit_count(), len(t[2]), len(t[3])))
    kept: list[Term] = []
    for k, t in enumerate(uniq):
        if k % 64 == 63:
            budget.check("the tableau's expansion")
        if not any(_dominated(t, u) for u in kept):
            kept.append(t)
    return kept


def _product(xs: list[Term], ys: list[Term], budget: Budget = _NO_BUDGET) -> list[Term]:
    out = []
    for p1, n1, o1, r1 in xs:
        budget.check("the tableau's expansion")
        for p2, n2, o2, r2 in ys:
            p, n = p1 | p2, n1 | n2
            if p & n:
                continue
            out.append((p, n, o1 | o2, r1 | r2))
    return _prune(out, budget)


class _Expander:
    def __init__(self, atoms: tuple[str, ...], budget: Budget = _NO_BUDGET):
        self.bit = {a: 1 << i for i, a in enumerate(atoms)}
        self.memo: dict[Formula, list[Term]] = {}
        self.budget = budget

    def expand(self, f: Formula) -> list[Term]:
        got = self.memo.get(f)
        if got is None:
            got = self.memo[f] = self._expand(f)
        return got

    def _expand(self, f: Formula) -> list[Term]:
        empty: frozenset[Formula] = frozenset()
        if isinstance(f, Constant):
            return [(0, 0, empty, empty)] if f.value else []
        if isinstance(f, Atom):
            return [(self.bit[f.name], 0, empty, empty)]
        if isinstance(f, Not):
            if not isinstance(f.operand, Atom):  # pragma: no cover - nnf guarantees it
                raise NotSupportedError(f"negation of a non-atom in NNF: {f}")
            return [(0, self.bit[f.operand.name], empty, empty)]
        if isinstance(f, And):
            return _product(self.expand(f.left), self.expand(f.right), self.budget)
        if isinstance(f, Or):
            return _prune(self.expand(f.left) + self.expand(f.right), self.budget)
        me = frozenset((f,))
        # postponing an eventuality promises it; postponing W, R, G promises nothing
        later = [(0, 0, me, me if isinstance(f, Finally | Until | StrongRelease) else empty)]
        if isinstance(f, Finally):
            return _prune(self.expand(f.operand) + later, self.budget)
        if isinstance(f, Globally):
            return _product(self.expand(f.operand), later, self.budget)
        if isinstance(f, Until | WeakUntil):
            return _prune(
                self.expand(f.right) + _product(self.expand(f.left), later, self.budget),
                self.budget,
            )
        if isinstance(f, Release | StrongRelease):
            return _product(
                self.expand(f.right), _prune(self.expand(f.left) + later, self.budget), self.budget
            )
        raise NotSupportedError(  # pragma: no cover - nnf removes everything else
            f"the tableau does not handle {type(f).__name__} (formula {f})"
        )

    def expand_state(self, state: frozenset[Formula], budget: Budget) -> list[Term]:
        terms: list[Term] = [(0, 0, frozenset(), frozenset())]
        for f in sorted(state, key=str):
            terms = _product(terms, self.expand(f), budget)
            if not terms:
                break
        return _prune([(p, n, _simplify_obligations(o), r) for p, n, o, r in terms], budget)


def _simplify_obligations(obligations: frozenset[Formula]) -> frozenset[Formula]:
    """Drop every conjunct ``c`` of ``G(... & c & ...)`` from the other obligations: the
    ``G`` implies it and re-creates ``c`` at every step (an eventuality ``c`` is then
    fulfilled or promised again), so the promise already recorded on the transition
    keeps the acceptance condition exact."""
    drop: set[Formula] = set()
    for g in obligations:
        if isinstance(g, Globally):
            stack = [g.operand]
            while stack:
                c = stack.pop()
                if isinstance(c, And):
                    stack += [c.left, c.right]
                else:
                    drop.add(c)
    return obligations - drop if drop else obligations


def _eventualities(f: Formula) -> list[Formula]:
    out: list[Formula] = []
    stack = [f]
    seen: set[Formula] = set()
    while stack:
        g = stack.pop()
        if g in seen:
            continue
        seen.add(g)
        if isinstance(g, Until | Finally | StrongRelease):
            out.append(g)
        stack.extend(g.children)
    return sorted(out, key=lambda g: (g.size, str(g)))


def tableau(
    formula: Formula | str,
    *,
    atoms: tuple[str, ...] | None = None,
    timeout: float | None = None,
    budget: Budget | None = None,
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

    Returns
    -------
    GeneralizedBuchiAutomaton
        One acceptance set per eventuality; states are named by their obligations.

    Raises
    ------
    BackendTimeout
        The construction ran past ``timeout`` (nothing partial is returned).
    """
    from ltlcomm.omega.simulation import minimized

    if budget is None:
        budget = Budget(timeout) if timeout is not None else _NO_BUDGET
    f0 = as_formula(formula)
    f = nnf(simplify(temporal_simplify(nnf(simplify(f0)))))
    atoms_t = tuple(sorted(f0.atoms)) if atoms is None else tuple(atoms)
    ex = _Expander(atoms_t, budget)
    events = _eventualities(f)
    start: frozenset[Formula] = frozenset() if f == Constant(True) else frozenset((f,))
    ids: dict[frozenset[Formula], int] = {start: 0}
    order = [start]
    queue = deque([start])
    grouped: dict[tuple[int, int, frozenset[Formula]], list[tuple[int, int]]] = {}
    while queue:
        s = queue.popleft()
        src = ids[s]
        budget.check("the tableau construction")
        for p, n, nxt, promised in ex.expand_state(s, budget):
            dst = ids.get(nxt)
            if dst is None:
                dst = ids[nxt] = len(order)
                order.append(nxt)
                queue.append(nxt)
            grouped.setdefault((src, dst, promised), []).append((p, n))
    edges = []
    marks = []
    for k, ((src, dst, promised), cubes) in enumerate(grouped.items()):
        if k % 64 == 0:
            budget.check("the tableau's guards")
        edges.append(Edge(src, minimized(Guard(tuple(cubes), atoms_t)), dst))
        marks.append(frozenset(i for i, e in enumerate(events) if e not in promised))
    names = [" & ".join(sorted(str(g) for g in s)) if s else "true" for s in order]
    return GeneralizedBuchiAutomaton(
        num_states=len(order),
        initial={0},
        edges=edges,
        marks=marks,
        num_sets=len(events),
        atoms=atoms_t,
        names=names,
        metadata={"backend": "tableau", "formula": str(f0)},
    )
