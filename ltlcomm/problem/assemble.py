"""From the parsed sections to the objects of the layers below: the plant with its sets,
the gain, the workspace with the regions and obstacles lifted to the state space, and each
region's initial set."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from ltlcomm.errors import LtlcommError
from ltlcomm.problem import _validate as v
from ltlcomm.problem._validate import FloatArray
from ltlcomm.problem.sections import GainSpec, ProblemSpec, SystemSpec
from ltlcomm.problem.sets import SetSpec, halfspaces_of

if TYPE_CHECKING:  # pragma: no cover
    from ltlcomm.dynamics import LinearSystem
    from ltlcomm.geometry import HPolytope, Workspace

__all__ = ["Assembled", "assemble"]


@dataclass(frozen=True, eq=False)
class Assembled:
    """The objects a :class:`~ltlcomm.problem.Problem` hands to the layers below."""

    system: LinearSystem
    workspace: Workspace
    lifted_obstacles: tuple[HPolytope, ...]
    K: FloatArray
    initial_sets: dict[str, HPolytope]


def _lift(
    A: FloatArray, b: FloatArray, cols: Sequence[int], n: int
) -> tuple[FloatArray, FloatArray]:
    full = np.zeros((A.shape[0], n))
    full[:, list(cols)] = A
    return full, np.asarray(b, dtype=float)


def _hpoly(A: FloatArray, b: FloatArray, path: str) -> HPolytope:
    from ltlcomm.geometry import HPolytope

    try:
        return HPolytope(A, b)
    except LtlcommError as exc:
        raise v.err(path, str(exc)) from None


def _reduced(P: HPolytope) -> HPolytope:
    """Drop the rows that lifting and intersecting with X made redundant (fewer rows, faster
    LPs later); the other rows stay as given, in their order."""
    return P.remove_redundancy(canonical=False)


def _system(spec: SystemSpec, W: SetSpec, X: HPolytope, U: SetSpec | None) -> LinearSystem:
    from ltlcomm.dynamics import LinearSystem

    W_poly = _hpoly(*halfspaces_of(W, "disturbance"), "disturbance")
    if W_poly.is_empty():
        raise v.err("disturbance", "expected a non-empty set")
    U_poly = _hpoly(*halfspaces_of(U, "constraints.input"), "constraints.input") if U else None
    try:
        if spec.time == "continuous":
            assert spec.dt is not None
            return LinearSystem.from_continuous(spec.A, spec.B, spec.dt, W=W_poly, X=X, U=U_poly)
        return LinearSystem(spec.A, spec.B, W_poly, X, U_poly, dt=spec.dt)
    except LtlcommError as exc:
        raise v.err("system", str(exc)) from None


def _gain(gain: GainSpec, system: LinearSystem) -> FloatArray:
    from ltlcomm.dynamics import check_schur, dlqr, held_dlqr

    try:
        if gain.method == "matrix":
            assert gain.K is not None
            K = np.array(gain.K)
        else:
            assert gain.Q is not None and gain.R is not None
            if gain.method == "dlqr":
                K = np.asarray(dlqr(system.A, system.B, gain.Q, gain.R), dtype=np.float64)
            else:
                assert gain.hold is not None
                K = np.asarray(
                    held_dlqr(system.A, system.B, gain.hold, gain.Q, gain.R), dtype=np.float64
                )
        check_schur(system.A, system.B, K)
    except LtlcommError as exc:
        raise v.err("gain", str(exc)) from None
    return v.frozen(K)


def assemble(spec: ProblemSpec) -> Assembled:
    """Make the plant, the gain, the workspace and the initial sets of ``spec``.

    Raises
    ------
    ProblemError
        A set is empty, unbounded where it must be bounded, or misses X; the gain is not
        stabilizing; the regions overlap; ``x0`` is not in its region's initial set.
    """
    from ltlcomm.geometry import Workspace

    n = spec.system.n
    dims, rest = spec.workspace.dims, spec.workspace.rest
    XA, Xb = halfspaces_of(spec.constraints.state, "constraints.state")
    X_poly = _hpoly(XA, Xb, "constraints.state")
    if not X_poly.is_bounded():
        raise v.err("constraints.state", "expected a bounded set")
    if X_poly.is_empty():
        raise v.err("constraints.state", "expected a non-empty set")
    system = _system(spec.system, spec.disturbance, X_poly, spec.constraints.input)
    K = _gain(spec.gain, system)

    def in_x(s: SetSpec, path: str) -> tuple[FloatArray, FloatArray]:
        a, b = _lift(*halfspaces_of(s, path), dims, n)
        return np.vstack([a, XA]), np.concatenate([b, Xb])

    region_polys: dict[str, HPolytope] = {}
    initial_sets: dict[str, HPolytope] = {}
    for i, r in enumerate(spec.regions):
        path = v.join("regions", i)
        RA, Rb = in_x(r.set, path)
        region = _hpoly(RA, Rb, path)
        if region.is_empty():
            raise v.err(path, "the region does not meet constraints.state")
        region_polys[r.name] = region = _reduced(region)
        initial_sets[r.name] = region
        if r.velocity is not None:
            vpath = v.join(path, "velocity")
            la, lb = _lift(*halfspaces_of(r.velocity, vpath), rest, n)
            init = _hpoly(np.vstack([RA, la]), np.concatenate([Rb, lb]), vpath)
            if init.is_empty():
                raise v.err(vpath, "the initial set (region x velocity) is empty")
            initial_sets[r.name] = _reduced(init)
    obstacles = []
    for i, o in enumerate(spec.workspace.obstacles):
        path = v.join("workspace.obstacles", i)
        obstacle = _hpoly(*in_x(o, path), path)
        if obstacle.is_empty():
            raise v.err(path, "the obstacle does not meet constraints.state")
        obstacles.append(_reduced(obstacle))
    try:
        workspace = Workspace(X_poly, obstacles=obstacles, regions=region_polys)
    except LtlcommError as exc:
        raise v.err("regions", str(exc)) from None
    initial = spec.initial
    if not initial_sets[initial.region].contains(initial.x0):
        raise v.err(
            "initial.x0",
            f"x0 = {initial.x0.tolist()} is not in the initial set of region "
            f"{initial.region!r} (the region, times its velocity set if given)",
        )
    return Assembled(system, workspace, tuple(obstacles), K, initial_sets)
