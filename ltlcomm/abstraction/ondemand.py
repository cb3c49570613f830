"""On-demand abstraction: compute only the region pairs that a plan can use.

A full build runs Algorithm 1 on all ``N_I (N_I - 1)`` ordered pairs. The on-demand build
plans on the *optimistic* transition system instead: the pairs computed so far with their
true weights, and every pair not yet computed as an edge of the best weights it could
possibly have. It computes the pairs on the best candidate plan, plans again, and stops
when

- ``stop="optimal"`` (the rate objective): the best plan on the optimistic system uses
  only computed pairs (planned without ``rho_bar``, so that a suffix whose infimum is not
  attained contains the best cycle, see :func:`_plan`). Its infimum is then the least rate
  of the full build's T: no pair left out could give a better one;
- ``stop="feasible"``: the computed pairs alone admit a plan whose rate is below
  ``rho_bar`` (the first such plan; not necessarily the least rate). Which pairs to
  compute next is a guess here (:func:`expected_system`: the least-time plan with the
  pairs not yet computed at weights estimated from the computed ones), with the
  optimistic plan as the fallback, so the mode still finds a plan whenever one exists.

**The optimistic weights.** Every trajectory holds the input at most ``L_max`` steps, so an
edge with ``M`` communications over ``k_M`` steps has ``M >= k_M / L_max``, and a tree of
``N_max`` iterations gives at most ``k_M <= N_max L_max``. A pair not yet computed gets
``w1 = N_max``, ``w2 = N_max L_max``: rate ``1 / L_max`` at the longest possible time. Then
the rate of every closed walk on the optimistic system is at most its rate with any true
weights: replacing ``(M, k)`` by ``(k'/L_max, k')`` with ``k' >= k`` moves
``(A + M) / (B + k)`` towards ``1 / L_max`` from above (``A / B >= 1 / L_max`` for the rest
of the walk). A shorter optimistic time would *not* be a bound: a long edge of rate near
``1 / L_max`` pulls a walk's rate down more than a short one.

**Why the rate objective needs (almost) every pair.** A pair not computed yet may have a
trajectory of rate ``1 / L_max`` (every hold as long as allowed), over as many steps as a
tree can take; no bound on ``k_M`` from above is known before its tree has grown. Any
computed accepting cycle of rate above ``1 / L_max`` can then be beaten by a cycle through
that pair, so ``stop="optimal"`` with the rate objective computes every pair that lies on
an accepting cycle, or a path to one, of the optimistic product. That is a fact of the
objective, not a weakness of the bound. What is sound, and done here:

- pairs that cannot exist are never grown: :func:`job_step_bound` (an LP per number of
  steps, :mod:`ltlcomm.reach.bounds`) proves that no ``k <= N_max L_max`` steps reach the
  target, and :func:`~ltlcomm.abstraction.solve_pair` then records the pair as
  "unreachable by the input bound" without running Algorithm 1 (in both modes);
- pairs no plan can use are never computed: :func:`useful_pairs` are those with a product
  edge on a path from an initial state to an accepting component of the optimistic
  product; every candidate plan lies in them, so the other pairs are never asked for.

**Objective "time", exact** (``objective="time"``, ``stop="optimal"``). The least total
time subject to ``rate < rho_bar`` is planned on a *relaxed* system: the computed pairs
with their true weights, every pair not computed yet with ``w2`` = its step lower bound
(:func:`job_step_bound`) and no rate constraint on the cycles through it
(:func:`~ltlcomm.synthesis.time.least_time_lasso` with ``relaxed``). Every lasso of the
full T is a lasso of the relaxed system, no longer and admitted there (a cycle of computed
pairs keeps its rate; one through a pair not computed is admitted whatever its rate), so
the relaxed optimum is at most the full build's least time. First every pair gets its
LP bound (a pair the bound proves unreachable is computed at once, which costs the LP
only); then each round takes the relaxed optimum and computes its pairs not computed yet.
**Stopping rule**: when the relaxed optimum uses computed pairs only, it is a lasso of the
full T with the rate constraint met, of time at most the full build's least time: it *is*
the least time (and when the relaxed system has no admitted lasso, neither has the full
T). Each round computes at least one pair, so the loop ends.

Each pair has the same seed as in the full build (:func:`~ltlcomm.abstraction.pair_seed`),
so each computed pair gives exactly the full build's answer, and checkpoints are shared
between the two modes.
"""

from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction
from typing import TYPE_CHECKING, Literal

from ltlcomm.errors import ProblemError

if TYPE_CHECKING:  # pragma: no cover
    from ltlcomm.abstraction.build import PairJob, PairResult, PairRunner
    from ltlcomm.abstraction.spec import AbstractionSpec
    from ltlcomm.graphs import TransitionSystem
    from ltlcomm.omega import BuchiAutomaton
    from ltlcomm.reach.bounds import StepBound
    from ltlcomm.synthesis import NoPlan, Plan

Pair = tuple[str, str]

__all__ = [
    "OnDemandGoal",
    "OnDemandLog",
    "expected_system",
    "job_step_bound",
    "optimistic_system",
    "optimistic_weights",
    "relaxed_time_system",
    "run_on_demand",
    "useful_pairs",
]

Stop = Literal["optimal", "feasible"]
Objective = Literal["rate", "time"]


@dataclass(frozen=True)
class OnDemandGoal:
    """What the plan must satisfy: the formula, the rate bound, when to stop and what
    "optimal" means (the least rate, or the least time under ``rho_bar``)."""

    formula: str
    rho_bar: float | Fraction | str | None = None
    stop: Stop = "optimal"
    objective: Objective = "rate"

    def __post_init__(self) -> None:
        if self.stop not in ("optimal", "feasible"):
            raise ProblemError(f"on-demand stop must be 'optimal' or 'feasible', got {self.stop!r}")
        if self.objective not in ("rate", "time"):
            raise ProblemError(
                f"on-demand objective must be 'rate' or 'time', got {self.objective!r}"
            )
        if self.objective == "time" and self.rho_bar is None:
            raise ProblemError(
                "specification.rho_bar: missing; objective 'time' minimises the time subject "
                "to rate < rho_bar, so an on-demand build for it needs rho_bar",
                path="specification.rho_bar",
            )


@dataclass(frozen=True)
class OnDemandLog:
    """What an on-demand build did: per round, the pairs it computed."""

    rounds: tuple[tuple[tuple[str, str], ...], ...]
    plan: Plan | NoPlan
    bounds: dict[Pair, int] | None = None
    """Objective "time": the step lower bounds of the pairs that got one (LP solved)."""


def optimistic_weights(spec: AbstractionSpec) -> tuple[int, int]:
    """``(w1, w2)`` of a pair not computed yet: ``(N_max, N_max L_max)``, rate 1/L_max."""
    return spec.rrt.N_max, spec.rrt.N_max * spec.rrt.L_max


def optimistic_system(
    spec: AbstractionSpec,
    results: dict[tuple[str, str], PairResult],
    *,
    optimistic: bool = True,
) -> TransitionSystem:
    """T with the computed pairs (true weights) and, with ``optimistic``, every pair not
    computed yet at :func:`optimistic_weights`; pairs computed without a transition are
    left out."""
    from ltlcomm.graphs import TransitionSystem

    w1, w2 = optimistic_weights(spec)
    edges: list[tuple[str, str, int, int]] = []
    for pair in spec.pairs:
        r = results.get(pair)
        if r is None:
            if optimistic:
                edges.append((*pair, w1, w2))
        elif r.found:
            assert r.communications is not None and r.steps is not None
            edges.append((*pair, r.communications, r.steps))
    return TransitionSystem(
        states=list(spec.regions),
        initial=spec.initial_region,
        labels={name: frozenset({name}) for name in spec.regions},
        edges=edges,
    )


def expected_system(
    spec: AbstractionSpec, results: dict[tuple[str, str], PairResult]
) -> TransitionSystem | None:
    """T with the computed pairs and every other pair at *estimated* weights: the time
    from the distance between the regions' centres at the median speed of the computed
    transitions, the communications at their median rate. A guess, not a bound: the
    feasible mode uses it only to choose which pairs to compute next (short, likely
    pairs first); None before any transition has been found."""
    import math

    import numpy as np

    from ltlcomm.graphs import TransitionSystem

    found = [r for r in results.values() if r.found]
    if not found:
        return None
    centre = {name: spec.workspace.regions[name].chebyshev_center()[0] for name in spec.regions}

    def distance(a: str, b: str) -> float:
        return float(np.linalg.norm(np.asarray(centre[a]) - np.asarray(centre[b])))

    speed = float(np.median([distance(r.source, r.target) / (r.steps or 1) for r in found]))
    rate = float(np.median([(r.communications or 1) / (r.steps or 1) for r in found]))
    edges: list[tuple[str, str, int, int]] = []
    for pair in spec.pairs:
        r = results.get(pair)
        if r is None:
            k = max(1, math.ceil(distance(*pair) / max(speed, 1e-9)))
            edges.append((*pair, max(1, math.ceil(k * rate)), k))
        elif r.found:
            assert r.communications is not None and r.steps is not None
            edges.append((*pair, r.communications, r.steps))
    return TransitionSystem(
        states=list(spec.regions),
        initial=spec.initial_region,
        labels={name: frozenset({name}) for name in spec.regions},
        edges=edges,
    )


def job_step_bound(job: PairJob) -> StepBound:
    """The step lower bound of one pair (:func:`ltlcomm.reach.bounds.step_lower_bound`
    with ``k_max = N_max L_max``, the state constraint ``X`` of the job, its ``U`` and
    ``W``): every trajectory Algorithm 1 can certify for the pair takes at least
    ``.lower`` steps, and none exists when ``.unreachable``."""
    from ltlcomm.reach.bounds import step_lower_bound

    k_max = int(job.rrt["N_max"]) * int(job.rrt["L_max"])
    return step_lower_bound(
        job.A, job.B, job.initial_set, job.target_set, k_max=k_max, U=job.U, X=job.X, W=job.W
    )


def useful_pairs(
    spec: AbstractionSpec, results: dict[Pair, PairResult], formula: str
) -> frozenset[Pair]:
    """The pairs a plan for ``formula`` could use: those with an edge of the optimistic
    product (:func:`optimistic_system` x the formula's automaton, reachable part) from
    which an accepting component can be reached. A plan is a path from an initial state
    into an accepting component and a cycle inside it, so it never takes another pair,
    and adding the true weights of other pairs to T changes no plan: leaving them out is
    sound in every mode and for both objectives."""
    import networkx as nx

    from ltlcomm.graphs import accepting_components, product
    from ltlcomm.omega import translate

    ts = optimistic_system(spec, results)
    P = product(ts, translate(formula, "auto", exclusive=ts.is_exclusive))
    targets = set().union(*accepting_components(P.graph, P.accepting))
    live = set(targets)
    for v in targets:
        if v in live:
            live |= nx.ancestors(P.graph, v)
    return frozenset((str(u[0]), str(v[0])) for u, v in P.graph.edges if v in live and u in live)


def relaxed_time_system(
    spec: AbstractionSpec, results: dict[Pair, PairResult], bounds: dict[Pair, int]
) -> tuple[TransitionSystem, frozenset[Pair]]:
    """The relaxed system of objective "time" (module docstring) and its relaxed edges:
    the computed pairs at their true weights, every other pair at ``w2 = bounds.get(pair,
    1)`` (``w1 = ceil(w2 / L_max)``, which the relaxation ignores)."""
    from ltlcomm.graphs import TransitionSystem

    L = spec.rrt.L_max
    edges: list[tuple[str, str, int, int]] = []
    relaxed: list[Pair] = []
    for pair in spec.pairs:
        r = results.get(pair)
        if r is None:
            k = max(1, int(bounds.get(pair, 1)))
            edges.append((*pair, -(-k // L), k))
            relaxed.append(pair)
        elif r.found:
            assert r.communications is not None and r.steps is not None
            edges.append((*pair, r.communications, r.steps))
    ts = TransitionSystem(
        states=list(spec.regions),
        initial=spec.initial_region,
        labels={name: frozenset({name}) for name in spec.regions},
        edges=edges,
    )
    return ts, frozenset(relaxed)


def _time_budget(
    ts: TransitionSystem,
    computed: TransitionSystem,
    aut: BuchiAutomaton,
    relaxed: frozenset[Pair],
    goal: OnDemandGoal,
) -> int | None:
    """An admitted lasso's time on the relaxed system (an upper bound of its optimum), or
    None when it has none: the rate plan of the computed pairs, and for every accepting
    component with a relaxed edge ``u -> v``, the lasso ``init .. u -> v .. f .. u``
    through an accepting ``f`` of it."""
    import networkx as nx

    from ltlcomm.graphs import accepting_components, product
    from ltlcomm.synthesis import Plan, synthesize

    best: int | None = None
    plan = synthesize(computed, aut, rho_bar=goal.rho_bar, objective="rate")
    if isinstance(plan, Plan):
        best = plan.total_steps
    P = product(ts, aut)
    if not P.initial:
        return best
    dist = nx.multi_source_dijkstra_path_length(P.graph, set(P.initial), weight="w2")
    for comp in accepting_components(P.graph, P.accepting):
        C = P.graph.subgraph(comp)
        loose = [(u, v) for u, v in C.edges if (u[0], v[0]) in relaxed and u in dist]
        if not loose:
            continue
        f = min((c for c in comp if c in P.accepting), key=repr)
        to_f = nx.single_source_dijkstra_path_length(C.reverse(copy=False), f, weight="w2")
        from_f = nx.single_source_dijkstra_path_length(C, f, weight="w2")
        for u, v in loose:
            t = dist[u] + C.edges[u, v]["w2"] + to_f[v] + from_f[u]
            best = t if best is None else min(best, t)
    return None if best is None else int(best)


def _run_time(runner: PairRunner, goal: OnDemandGoal) -> OnDemandLog:
    """Objective "time", ``stop="optimal"``: the loop of the module docstring."""
    import itertools

    from ltlcomm.omega import translate
    from ltlcomm.synthesis import NoPlan, Plan, synthesize
    from ltlcomm.synthesis.synthesize import as_rate_bound
    from ltlcomm.synthesis.time import least_time_lasso

    spec = runner.spec
    rho = as_rate_bound(goal.rho_bar)
    assert rho is not None  # OnDemandGoal checks it
    step_bound = getattr(runner.solver, "step_bound", job_step_bound)
    bounds: dict[Pair, int] = {}
    rounds: list[tuple[Pair, ...]] = []
    ruled_out = []
    for pair in spec.pairs:  # an LP search per pair: far cheaper than a tree, or a round
        if pair not in runner.results:
            b = step_bound(runner.jobs[pair])
            bounds[pair] = b.lower
            if b.unreachable:
                ruled_out.append(pair)
    if ruled_out:  # the solver records them (solve_pair: without growing a tree)
        runner.compute(ruled_out)
        rounds.append(tuple(ruled_out))
    aut = translate(goal.formula, "auto", exclusive=True)  # each region labelled by its name
    while True:
        ts, relaxed = relaxed_time_system(spec, runner.results, bounds)
        computed = optimistic_system(spec, runner.results, optimistic=False)
        budget = _time_budget(ts, computed, aut, relaxed, goal)
        found = None if budget is None else least_time_lasso(ts, aut, rho, budget, relaxed=relaxed)
        needed: list[Pair] = []
        if found is not None:
            _, prefix, cycle, _ = found
            walk = [*prefix, *cycle, cycle[0]]
            needed = list(dict.fromkeys(p for p in itertools.pairwise(walk) if p in relaxed))
        if not needed:  # the least time of the full T, or no admitted lasso at all
            plan = synthesize(computed, aut, rho_bar=rho, objective="time")
            assert found is None or isinstance(plan, Plan), "the relaxed optimum is admitted"
            assert found is not None or isinstance(plan, NoPlan), "a plan is admitted relaxed"
            return OnDemandLog(tuple(rounds), plan, dict(bounds))
        runner.compute(needed)
        rounds.append(tuple(needed))


def _plan_pairs(plan: Plan) -> list[tuple[str, str]]:
    seen: dict[tuple[str, str], None] = {}
    for e in (*plan.prefix_edges, *plan.cycle_edges):
        seen[(str(e.src), str(e.dst))] = None
    return list(seen)


def _plan(ts: TransitionSystem, goal: OnDemandGoal, *, bound: bool) -> Plan | NoPlan:
    """The rate plan of ``ts``; with ``bound``, below ``goal.rho_bar``.

    Without the bound, a suffix whose infimum is not attained holds the best cycle once
    (k = 1) besides the detour, so its pairs are asked for too: with rho_bar, k can be 0
    and a plan of computed pairs could stand for an infimum that only a cycle of pairs not
    yet computed reaches.
    """
    from ltlcomm.synthesis import synthesize

    rho_bar = goal.rho_bar if bound else None
    return synthesize(ts, goal.formula, rho_bar=rho_bar, objective="rate")


def _guess(
    spec: AbstractionSpec, results: dict[tuple[str, str], PairResult], goal: OnDemandGoal
) -> Plan | None:
    """The feasible mode's next candidate: the least-time plan below rho_bar on
    :func:`expected_system` (None: no estimate yet, or no such plan)."""
    from ltlcomm.synthesis import Plan, synthesize

    if goal.rho_bar is None:
        return None
    guess = expected_system(spec, results)
    if guess is None:
        return None
    plan = synthesize(guess, goal.formula, rho_bar=goal.rho_bar, objective="time")
    if not isinstance(plan, Plan) or all(p in results for p in _plan_pairs(plan)):
        return None
    return plan


def run_on_demand(runner: PairRunner, goal: OnDemandGoal) -> OnDemandLog:
    """Compute pairs on ``runner`` until ``goal`` is decided (see the module docstring).

    Returns the rounds (the pairs computed in each) and the last plan on the optimistic
    system (a :class:`~ltlcomm.synthesis.NoPlan` when not even it has one, or, for
    ``stop="feasible"``, the plan found on the computed pairs).
    """
    from ltlcomm.synthesis import Plan

    if goal.objective == "time" and goal.stop == "optimal":
        return _run_time(runner, goal)
    spec = runner.spec
    rounds: list[tuple[tuple[str, str], ...]] = []
    while True:
        feasible = goal.stop == "feasible"
        if feasible and runner.results:
            computed = optimistic_system(spec, runner.results, optimistic=False)
            found = _plan(computed, goal, bound=True)
            if isinstance(found, Plan):
                return OnDemandLog(tuple(rounds), found)
        guess = _guess(spec, runner.results, goal) if feasible else None
        plan: Plan | NoPlan = (
            guess
            if guess is not None
            else _plan(optimistic_system(spec, runner.results), goal, bound=feasible)
        )
        if not isinstance(plan, Plan):
            return OnDemandLog(tuple(rounds), plan)
        needed = [p for p in _plan_pairs(plan) if p not in runner.results]
        if not needed:
            return OnDemandLog(tuple(rounds), plan)
        runner.compute(needed)
        rounds.append(tuple(needed))
