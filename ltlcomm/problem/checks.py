"""Fail fast: the checks a build runs before any tree grows.

A build of T can take minutes and then end in "no plan" or a table of "no" for reasons that
are visible in the problem alone. :func:`preflight` looks for them first and raises a
:class:`~ltlcomm.errors.ProblemError` (key path, both numbers, what to do), or returns the
warnings that do not make a build pointless:

1. every region lies in the free space: inside the state set X and not through an obstacle;
2. the regions are pairwise disjoint;
3. the held loop is stable for every hold Steer may use: ``rho(A^L + Gamma_L K) < 1`` for
   ``L = 1..L_max``;
4. the disturbance alone, over one hold of ``L_max`` steps, fits the smallest initial set
   (a warning when it does not; an error when not even one step of it fits);
5. the formula's propositions are region names;
6. the formula can be satisfied by a run that keeps moving between regions (T has no
   self-loops, so a formula only "stay in one region forever" satisfies has no plan).

Examples
--------
>>> from ltlcomm.problem import EXAMPLE, Problem
>>> text = EXAMPLE.replace("L_max = 20", "L_max = 9")
>>> preflight(Problem.from_text(text))
()
>>> preflight(Problem.from_text(EXAMPLE))
Traceback (most recent call last):
...
ltlcomm.errors.ProblemError: rrt.L_max: the held loop is unstable for some holds ...
"""

from __future__ import annotations

import weakref
from collections.abc import Callable, Sequence
from typing import TYPE_CHECKING

import numpy as np

from ltlcomm.errors import ProblemError, StabilityError
from ltlcomm.problem import _validate as v
from ltlcomm.problem.model import Problem

if TYPE_CHECKING:  # pragma: no cover
    from ltlcomm.abstraction import BuildProgress
    from ltlcomm.geometry import HPolytope

__all__ = ["preflight"]

_CACHE: weakref.WeakKeyDictionary[Problem, tuple[str, ...]] = weakref.WeakKeyDictionary()


def preflight(
    problem: Problem, *, progress: Callable[[BuildProgress], None] | None = None
) -> tuple[str, ...]:
    """Check ``problem`` for causes of a pointless build; return the warnings.

    The checks run once per problem object (the answer is cached). With ``progress`` (a
    build's progress callback), each warning is also sent to it as a
    :class:`~ltlcomm.abstraction.BuildProgress` event with a ``message``.

    Raises
    ------
    ProblemError
        The first failed check, its message starting with the key path.
    """
    if problem not in _CACHE:
        _CACHE[problem] = _checks(problem)
    out = _CACHE[problem]
    if progress is not None:
        from ltlcomm.abstraction import BuildProgress

        n = len(problem.region_names)
        for message in out:
            progress(BuildProgress(0, n * (n - 1), 0, None, None, False, message))
    return out


def _checks(problem: Problem) -> tuple[str, ...]:
    warnings: list[str] = []
    _regions_in_free_space(problem)
    _regions_disjoint(problem)
    _held_loop_stable(problem)
    warnings.extend(_disturbance_fits(problem))
    _formula_atoms(problem)
    _formula_allows_moving(problem)
    return tuple(warnings)


def _region_path(problem: Problem, name: str) -> str:
    return v.join("regions", problem.region_names.index(name)) + f" ({name})"


def _regions_in_free_space(problem: Problem) -> None:
    from ltlcomm.geometry import HPolytope

    ws = problem.workspace
    X = problem.system.X
    assert X is not None
    dims = list(problem.dims)
    for i, r in enumerate(problem.regions):
        path = v.join("regions", i)
        region = ws.regions[r.name]
        for j, obstacle in enumerate(problem.lifted_obstacles):
            if not region.disjoint_from(obstacle, interior=True):
                oname = problem.obstacle_names[j]
                label = f" ({oname})" if oname else ""
                raise v.err(
                    path,
                    f"region {r.name!r} meets the interior of workspace.obstacles[{j}]{label}: "
                    "a region must lie in the free space; move or shrink the region or the "
                    "obstacle",
                )
        # the map set itself (before it was cut by X) must lie in X's shadow on dims
        if r.set.kind == "vertices" and r.set.points is not None:
            corners = r.set.points
        elif len(dims) <= 6:
            corners = HPolytope(*r.set.halfspaces()).vertices()
        else:  # too many corners to list; the region was cut by X when it was lifted
            continue
        eq = np.eye(problem.n)[dims]
        for c in np.asarray(corners, dtype=float):
            if HPolytope(X.A, X.b, Aeq=eq, beq=c).is_empty():
                raise v.err(
                    path,
                    f"region {r.name!r} reaches outside constraints.state (its corner "
                    f"{np.round(c, 6).tolist()} in the coordinates {dims} is not the "
                    "position of any state in X); move the region inside X",
                )


def _regions_disjoint(problem: Problem) -> None:
    names = problem.region_names
    regions = problem.workspace.regions
    for a in range(len(names)):
        for b in range(a + 1, len(names)):
            if not regions[names[a]].disjoint_from(regions[names[b]]):
                raise v.err(
                    v.join("regions", b),
                    f"region {names[b]!r} overlaps region {names[a]!r} (regions[{a}]); "
                    "regions of interest must be pairwise disjoint",
                )


def _held_loop_stable(problem: Problem) -> None:
    from ltlcomm.dynamics import check_held_schur, held_spectral_radii

    L_max = problem.rrt.L_max
    sys = problem.system
    try:
        check_held_schur(sys.A, sys.B, problem.K, L_max)
    except StabilityError as exc:
        radii = held_spectral_radii(sys.A, sys.B, problem.K, L_max)
        stable = next((L for L in range(1, L_max + 1) if radii[L - 1] >= 1), L_max + 1) - 1
        hint = (
            f"lower rrt.L_max to {stable} (every hold up to {stable} is stable), or "
            if stable >= 1
            else ""
        )
        raise v.err(
            "rrt.L_max",
            f"the held loop is unstable for some holds L <= L_max = {L_max}: {exc}. "
            f"Steer would try those holds and their uncertain sets grow without bound: "
            f'{hint}use a gain designed for long holds ([gain] method = "held_dlqr" with '
            "hold near L_max)",
        ) from None


def _disturbance_extent(problem: Problem, L: int) -> np.ndarray:
    """Width per state coordinate of ``sum_{l < L} A^l W`` (the disturbance's own
    uncertain set after a hold of ``L`` steps, from an exactly known state)."""
    A = np.asarray(problem.system.A, dtype=float)
    W = problem.system.W
    n = problem.n
    width = np.zeros(n)
    if W is None:
        return width
    eye = np.eye(n)
    power = np.eye(n)
    for _ in range(L):
        for i in range(n):
            d = power.T @ eye[i]
            width[i] += float(W.support(d)) + float(W.support(-d))
        power = A @ power
    return width


def _set_extent(P: HPolytope, n: int) -> np.ndarray:
    eye = np.eye(n)
    return np.array([float(P.support(eye[i])) + float(P.support(-eye[i])) for i in range(n)])


def _disturbance_fits(problem: Problem) -> Sequence[str]:
    n, L_max = problem.n, problem.rrt.L_max
    one = _disturbance_extent(problem, 1)
    hold = _disturbance_extent(problem, L_max)
    worst: tuple[float, str, int, float] | None = None
    for name in problem.region_names:
        ext = _set_extent(problem.initial_set(name), n)
        for i in range(n):
            if one[i] > ext[i] + 1e-12:
                raise v.err(
                    "disturbance",
                    f"one step of the disturbance alone spreads x[{i}] over a width of "
                    f"{one[i]:.4g}, but the initial set of region {name!r} is only "
                    f"{ext[i]:.4g} wide there: no transition can ever end in it; lower the "
                    "disturbance or enlarge the region (or its velocity set)",
                )
            ratio = float(hold[i] / ext[i]) if ext[i] > 0 else np.inf
            if worst is None or ratio > worst[0]:
                worst = (ratio, name, i, float(ext[i]))
    if worst is None or worst[0] <= 1:
        return ()
    _, name, i, width = worst
    return (
        f"after one hold of L_max = {L_max} steps the disturbance alone spreads x[{i}] over "
        f"a width of {hold[i]:.4g}, but the initial set of region {name!r} is only "
        f"{width:.4g} "
        "wide there: transitions into it can only use shorter holds (more communication); "
        "lower the disturbance or rrt.L_max, or enlarge the region (or its velocity set)",
    )


def _formula_atoms(problem: Problem) -> None:
    if problem.formula is None:
        return
    from ltlcomm.logic import parse

    atoms = set(parse(problem.formula).atoms)
    unknown = sorted(atoms - set(problem.region_names))
    if unknown:
        raise v.err(
            "specification.formula",
            f"proposition(s) {', '.join(unknown)} name no region; the regions are "
            f"{', '.join(problem.region_names)}",
        )


def _formula_allows_moving(problem: Problem) -> None:
    """Plan on the complete T (every pair a transition): if even it has no accepting run,
    no build can give one; synthesis says why (e.g. the formula needs staying put)."""
    if problem.formula is None:
        return
    from ltlcomm.graphs import TransitionSystem
    from ltlcomm.synthesis import NoPlan, synthesize

    names = problem.region_names
    complete = TransitionSystem(
        states=list(names),
        initial=problem.initial_region,
        labels={r: frozenset({r}) for r in names},
        edges=[(a, b, 1, 1) for a in names for b in names if a != b],
    )
    plan = synthesize(complete, problem.formula)
    if isinstance(plan, NoPlan):
        raise ProblemError(
            f"specification.formula: no transition system over these regions can satisfy "
            f"it, even with every transition: {plan.reason}",
            path="specification.formula",
        )
