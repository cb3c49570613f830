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
    from ltlcomm.abstraction.build import PairResult, PairRunner
    from ltlcomm.abstraction.spec import AbstractionSpec
    from ltlcomm.graphs import TransitionSystem
    from ltlcomm.synthesis import NoPlan, Plan

__all__ = [
    "OnDemandGoal",
    "OnDemandLog",
    "expected_system",
    "optimistic_system",
    "optimistic_weights",
    "run_on_demand",
]

Stop = Literal["optimal", "feasible"]


@dataclass(frozen=True)
class OnDemandGoal:
    """What the plan must satisfy: the formula, the rate bound and when to stop."""

    formula: str
    rho_bar: float | Fraction | str | None = None
    stop: Stop = "optimal"

    def __post_init__(self) -> None:
        if self.stop not in ("optimal", "feasible"):
            raise ProblemError(f"on-demand stop must be 'optimal' or 'feasible', got {self.stop!r}")


@dataclass(frozen=True)
class OnDemandLog:
    """What an on-demand build did: per round, the pairs it computed."""

    rounds: tuple[tuple[tuple[str, str], ...], ...]
    plan: Plan | NoPlan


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
