"""Synthesis: from a transition system and a formula to a plan (Section 5.1, fixed).

``synthesize`` builds T x B by the standard construction, looks at each accepting strongly
connected component of its reachable part, and answers with a :class:`~ltlcomm.synthesis.Plan`
or a :class:`~ltlcomm.synthesis.NoPlan`:

- ``objective="rate"`` (35): the least suffix rate. Per component the infimum is its minimum
  cycle ratio; when no optimal cycle passes an accepting state the infimum is not attained
  and the suffix is the best cycle repeated k times plus a detour through an accepting
  state, k the least that brings the rate below ``rho_bar`` (PAPER_NOTES point 4; k = 1
  when no ``rho_bar`` is given). The prefix is a least-time path from an initial product
  state to the cycle, entered where that is quickest. Among components of equal infimum an
  attained one is preferred, then the least total time.
- ``objective="time"`` (Remark 4, (37)): the least prefix-plus-cycle time among lassos of T
  whose cycle rate is below ``rho_bar`` (exact, see :mod:`ltlcomm.synthesis.time`).

Examples
--------
Four regions, ``G F R1 & G F R2``: visit R1 and R2 infinitely often.

>>> from ltlcomm.graphs import TransitionSystem
>>> from ltlcomm.synthesis import synthesize
>>> ts = TransitionSystem(
...     states=["R1", "R2", "R3", "R4"], initial="R4",
...     labels={r: {r} for r in ["R1", "R2", "R3", "R4"]},
...     edges=[("R4", "R1", 2, 20), ("R1", "R2", 3, 20), ("R2", "R1", 1, 20),
...            ("R1", "R3", 1, 30), ("R3", "R2", 1, 30), ("R2", "R4", 1, 10)])
>>> plan = synthesize(ts, "G F R1 & G F R2", rho_bar=0.1)
>>> plan.prefix, plan.cycle, plan.rate, plan.attained
(('R4', 'R1'), ('R2', 'R1', 'R3'), Fraction(3, 80), True)
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Hashable, Sequence
from fractions import Fraction
from numbers import Real
from typing import Any, Literal

import networkx as nx

from ltlcomm.errors import NotSupportedError, ParameterError, ParameterTypeError
from ltlcomm.graphs import Product, TransitionSystem, accepting_components, product
from ltlcomm.synthesis.plan import NoPlan, Plan, PlanEdge, format_rate
from ltlcomm.synthesis.rate import MAX_SUFFIX_STATES, ComponentSuffix, component_suffix
from ltlcomm.synthesis.time import least_time_lasso

__all__ = ["as_rate_bound", "synthesize"]

# product states (T state, automaton state); typed loosely, networkx is untyped
Node = Any


def as_rate_bound(rho_bar: Any) -> Fraction | None:
    """Convert a rate bound to an exact Fraction: floats by their decimal text (0.1 is
    1/10, not the binary double just above it), strings ``"1/10"`` or ``"0.1"``.

    Raises
    ------
    ParameterError
        If it is not a positive finite number (a ValueError).
    """
    if rho_bar is None:
        return None
    if isinstance(rho_bar, bool):
        raise ParameterError(f"rho_bar must be a positive number, got {rho_bar!r}")
    try:
        if isinstance(rho_bar, Fraction | int):
            value = Fraction(rho_bar)
        elif isinstance(rho_bar, float | Real):
            if not math.isfinite(float(rho_bar)):
                raise ParameterError("not finite")
            value = Fraction(repr(float(rho_bar)))
        elif isinstance(rho_bar, str):
            value = Fraction(rho_bar.strip())
        else:
            raise ParameterError("not a number")
    except (ValueError, ZeroDivisionError):
        raise ParameterError(
            f"rho_bar must be a positive number (like 0.1 or '1/10'), got {rho_bar!r}"
        ) from None
    if value <= 0:
        raise ParameterError(
            f"rho_bar must be positive, got {rho_bar!r}: a rate below it is needed"
        )
    return value


def _automaton(spec: Any, ts: TransitionSystem, backend: str) -> tuple[Any, str | None]:
    from ltlcomm.omega import BuchiAutomaton, GeneralizedBuchiAutomaton

    if isinstance(spec, BuchiAutomaton):
        return spec, _meta_formula(spec)
    if isinstance(spec, GeneralizedBuchiAutomaton):
        from ltlcomm.omega.degeneralize import degeneralize

        return degeneralize(spec), _meta_formula(spec)
    from ltlcomm.logic import Formula, parse

    f = spec if isinstance(spec, Formula) else parse(spec) if isinstance(spec, str) else None
    if f is None:
        raise ParameterTypeError(
            "synthesize needs a formula (str or Formula) or a BuchiAutomaton, got "
            f"{type(spec).__name__}"
        )
    from ltlcomm.omega import translate

    return translate(f, backend, exclusive=ts.is_exclusive), str(f)


def _meta_formula(aut: Any) -> str | None:
    f = aut.metadata.get("formula")
    return None if f is None else str(f)


def _prefix_search(P: Product) -> tuple[dict[Node, int], dict[Node, list[Node]]]:
    if not P.initial:
        return {}, {}
    dist, paths = nx.multi_source_dijkstra(P.graph, set(P.initial), weight="w2")
    return dist, paths


def _why_no_run(ts: TransitionSystem, aut: Any, formula: str | None, P: Product) -> str:
    what = f"the formula {formula}" if formula else "the automaton"
    if aut.is_empty():
        return (
            f"{what} is unsatisfiable: its Büchi automaton accepts no word at all, so no "
            "system can satisfy it; check the formula for contradictions"
        )
    if not ts.allow_self_loops:
        looped = TransitionSystem(
            ts.states,
            ts.initial,
            ts.labels,
            [*ts.edges, *((s, s, 0, 1) for s in ts.states if not ts.graph.has_edge(s, s))],
            allow_self_loops=True,
        )
        PL = product(looped, aut)
        # Next-free formulas are stutter-invariant: a run of T-with-loops that moves
        # infinitely often becomes a run of T once the loops are dropped. So if only the
        # looped system has accepting runs, they all end by staying in one state forever.
        stay = sorted(
            {
                u[0]
                for comp in accepting_components(PL.graph, PL.accepting)
                for u, v in PL.graph.subgraph(comp).edges
                if u[0] == v[0]
            },
            key=repr,
        )
        if stay:
            where = ", ".join(repr(s) for s in stay)
            return (
                f"no run of T satisfies {what}: with the transitions of T it could only be "
                f"satisfied by staying in one region forever (in {where}), and T has no "
                "self-loops, so every run keeps moving between regions. If the formula asks "
                "to stay (like F G p), ask for visits instead (G F p); otherwise T lacks the "
                "transitions out of that region that the formula needs"
            )
    init = ts.initial
    label = sorted(ts.label(init))
    if not P.initial:
        return (
            f"no run of T satisfies {what}: already the first letter fails, since the initial "
            f"state {init!r} is labelled {label} and the automaton has no transition on it; "
            "start in another region or change the formula"
        )
    return (
        f"no run of T from {init!r} satisfies {what}: the {P.graph.number_of_nodes()} "
        "reachable states of T x B contain no cycle through an accepting state. T may lack "
        "transitions the formula needs (check which ordered region pairs were found "
        "reachable), or the formula asks for an order of regions that T cannot follow"
    )


def _rotate(walk: Sequence[Node], dist: dict[Node, int]) -> list[Node]:
    i = min(range(len(walk)), key=lambda j: (dist.get(walk[j], math.inf), j))
    return [*walk[i:], *walk[:i]]


def _plan(
    P: Product,
    walk: Sequence[Node],
    paths: dict[Node, list[Node]],
    *,
    infimum: Fraction,
    attained: bool,
    objective: Literal["rate", "time"],
    rho_bar: Fraction | None,
    repetitions: int,
    formula: str | None,
) -> Plan:
    ts = P.ts
    path = paths[walk[0]]
    pprefix = tuple(path[:-1])
    pcycle = tuple(walk)
    prefix = tuple(s for s, _ in pprefix)
    cycle = tuple(s for s, _ in pcycle)

    def edge(u: Hashable, v: Hashable) -> PlanEdge:
        w1, w2, payload = ts.edge(u, v)
        return PlanEdge(u, v, w1, w2, payload)

    pre_states = [*prefix, cycle[0]]
    prefix_edges = tuple(edge(u, v) for u, v in itertools.pairwise(pre_states))
    cycle_edges = tuple(edge(u, v) for u, v in zip(cycle, (*cycle[1:], cycle[0]), strict=True))
    rate = Fraction(sum(e.w1 for e in cycle_edges), sum(e.w2 for e in cycle_edges))
    return Plan(
        prefix=prefix,
        cycle=cycle,
        prefix_edges=prefix_edges,
        cycle_edges=cycle_edges,
        rate=rate,
        infimum=infimum,
        attained=attained,
        objective=objective,
        rho_bar=rho_bar,
        repetitions=repetitions,
        product_prefix=pprefix,
        product_cycle=pcycle,
        prefix_labels=tuple(ts.label(s) for s in prefix),
        cycle_labels=tuple(ts.label(s) for s in cycle),
        formula=formula,
    )


def _walk_time(G: nx.DiGraph, walk: Sequence[Node]) -> int:
    return sum(G.edges[u, v]["w2"] for u, v in zip(walk, (*walk[1:], walk[0]), strict=True))


def synthesize(
    ts: TransitionSystem,
    formula_or_automaton: Any,
    rho_bar: float | Fraction | str | None = None,
    objective: Literal["rate", "time"] = "rate",
    backend: str = "auto",
) -> Plan | NoPlan:
    """Find an accepting run of `ts` for a formula, optimal for the rate or the time.

    Parameters
    ----------
    ts : TransitionSystem
        The abstraction T (edges: ``w1`` communications, ``w2`` time steps).
    formula_or_automaton : str, Formula or BuchiAutomaton
        A next-free LTL formula over the labels of `ts` (translated with ``exclusive=True``
        when every state of `ts` has at most one label), or a ready Büchi automaton.
    rho_bar : float, Fraction, str or None
        The bound of Theorem 1: the plan's rate must be strictly below it. A float is read
        by its decimal text (0.1 means 1/10). Required for ``objective="time"``.
    objective : "rate" or "time"
        Least suffix rate (35), or least prefix-plus-cycle time subject to
        ``rate < rho_bar`` (37).
    backend : str
        The translator (see :func:`ltlcomm.omega.translate`).

    Returns
    -------
    Plan or NoPlan
        Never None. ``NoPlan.kind`` is "no-accepting-run" or "rate-too-high".

    Raises
    ------
    ParameterError
        A bad `rho_bar` or `objective`, or ``objective="time"`` without `rho_bar` (a
        ValueError).
    ParameterTypeError
        `ts` is not a TransitionSystem or the specification is neither formula nor automaton.
    NotSupportedError
        The best infimum is not attained and `rho_bar` is so close to it that the suffix
        would exceed :data:`~ltlcomm.synthesis.rate.MAX_SUFFIX_STATES` states.
    """
    if not isinstance(ts, TransitionSystem):
        raise ParameterTypeError(f"ts must be a TransitionSystem, got {type(ts).__name__}")
    if objective not in ("rate", "time"):
        raise ParameterError(f"objective must be 'rate' or 'time', got {objective!r}")
    rho = as_rate_bound(rho_bar)
    if objective == "time" and rho is None:
        raise ParameterError(
            "objective='time' minimises time subject to rate < rho_bar: give rho_bar"
        )
    aut, formula = _automaton(formula_or_automaton, ts, backend)
    P = product(ts, aut)
    comps = accepting_components(P.graph, P.accepting)
    if not comps:
        return NoPlan(
            "no-accepting-run", _why_no_run(ts, aut, formula, P), rho_bar=rho, formula=formula
        )
    dist, paths = _prefix_search(P)
    answers = [component_suffix(P.graph, c, P.accepting, rho, dist) for c in comps]
    best_inf = min(a.infimum for a in answers)
    if rho is not None and best_inf >= rho:
        attained = any(a.attained for a in answers if a.infimum == best_inf)
        best = next(a for a in answers if a.infimum == best_inf and a.attained == attained)
        cyc = " -> ".join(str(s) for s, _ in (*best.best_cycle, best.best_cycle[0]))
        return NoPlan(
            "rate-too-high",
            f"the least achievable average communication rate is {format_rate(best_inf)} "
            f"({'attained by' if attained else 'approached, never reached, by repeating'} the "
            f"cycle {cyc}), which is not below rho_bar = {format_rate(rho)}, so Theorem 1 does "
            "not apply. Raise rho_bar above it, or rebuild T with transitions that "
            "communicate less often (fewer communications per time step)",
            best_rate=best_inf,
            attained=attained,
            rho_bar=rho,
            formula=formula,
        )
    if objective == "rate":
        plan = _rate_plan(P, answers, dist, paths, rho, formula)
    else:
        assert rho is not None
        plan = _time_plan(P, answers, dist, paths, rho, formula)
    # Theorem 1 needs the strict inequality; a plan that misses it is a bug here
    assert rho is None or plan.rate < rho, (plan.rate, rho)
    return plan


def _rate_plan(
    P: Product,
    answers: list[ComponentSuffix],
    dist: dict[Node, int],
    paths: dict[Node, list[Node]],
    rho: Fraction | None,
    formula: str | None,
) -> Plan:
    def key(a: ComponentSuffix) -> tuple[Fraction, bool, float]:
        assert a.suffix is not None
        walk = _rotate(a.suffix, dist)
        return (a.infimum, not a.attained, dist[walk[0]] + _walk_time(P.graph, walk))

    usable = [
        a
        for a in answers
        if a.suffix is not None and (rho is None or (a.rate is not None and a.rate < rho))
    ]
    if not usable:
        worst = max(answers, key=lambda a: a.repetitions)  # the one refused as too long
        raise NotSupportedError(
            f"rho_bar = {format_rate(rho or Fraction(0))} is so close to the least achievable "
            f"rate {format_rate(worst.infimum)} (not attained) that the suffix would repeat the "
            f"best cycle k = {worst.repetitions} times, more than {MAX_SUFFIX_STATES} states "
            "per period; raise rho_bar a little"
        )
    best = min(usable, key=key)
    assert best.suffix is not None
    walk = _rotate(best.suffix, dist)
    return _plan(
        P,
        walk,
        paths,
        infimum=best.infimum,
        attained=best.attained,
        objective="rate",
        rho_bar=rho,
        repetitions=best.repetitions,
        formula=formula,
    )


def _time_plan(
    P: Product,
    answers: list[ComponentSuffix],
    dist: dict[Node, int],
    paths: dict[Node, list[Node]],
    rho: Fraction,
    formula: str | None,
) -> Plan:
    rate_plan = _rate_plan(P, answers, dist, paths, rho, formula)
    # the rate-optimal plan is admissible, so the optimum takes at most its time
    found = least_time_lasso(P.ts, P.automaton, rho, rate_plan.total_steps)
    assert found is not None, "the rate-optimal plan is an admissible lasso"
    total, prefix, cycle, _ = found
    best_inf = min(a.infimum for a in answers)
    attained = any(a.attained for a in answers if a.infimum == best_inf)
    plan = _t_plan(P.ts, prefix, cycle, best_inf, attained, rho, formula)
    assert plan.total_steps == total <= rate_plan.total_steps
    return plan


def _t_plan(
    ts: TransitionSystem,
    prefix: tuple[Hashable, ...],
    cycle: tuple[Hashable, ...],
    infimum: Fraction,
    attained: bool,
    rho: Fraction,
    formula: str | None,
) -> Plan:
    def edge(u: Hashable, v: Hashable) -> PlanEdge:
        w1, w2, payload = ts.edge(u, v)
        return PlanEdge(u, v, w1, w2, payload)

    prefix_edges = tuple(edge(u, v) for u, v in itertools.pairwise([*prefix, cycle[0]]))
    cycle_edges = tuple(edge(u, v) for u, v in zip(cycle, (*cycle[1:], cycle[0]), strict=True))
    return Plan(
        prefix=prefix,
        cycle=cycle,
        prefix_edges=prefix_edges,
        cycle_edges=cycle_edges,
        rate=Fraction(sum(e.w1 for e in cycle_edges), sum(e.w2 for e in cycle_edges)),
        infimum=infimum,
        attained=attained,
        objective="time",
        rho_bar=rho,
        repetitions=0,
        prefix_labels=tuple(ts.label(s) for s in prefix),
        cycle_labels=tuple(ts.label(s) for s in cycle),
        formula=formula,
    )
