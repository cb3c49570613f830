"""Small reachability problems and a closed-loop simulator, shared by the reach tests."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
import pytest

from ltlcomm.dynamics import LinearSystem, held_dlqr
from ltlcomm.geometry import HPolytope, Workspace, box
from ltlcomm.reach import RRTParams, Trajectory


@dataclass
class Pair:
    """A reachability problem: system, workspace, gain, sets, and RRT parameters."""

    system: LinearSystem
    workspace: Workspace
    K: np.ndarray
    initial_sets: dict[str, Any]
    params: RRTParams

    def initial_set(self, name: str) -> Any:
        return self.initial_sets[name]


def cylinder(lo, hi, n):
    """{x : lo <= x[:2] <= hi}, a position box in an n-D state."""
    A = np.zeros((4, n))
    A[0, 0], A[1, 0], A[2, 1], A[3, 1] = 1, -1, 1, -1
    return HPolytope(A, np.array([hi[0], -lo[0], hi[1], -lo[1]], dtype=float))


REGIONS_2D = {
    "a": ((0.5, 0.5), (1.5, 1.5)),
    "b": ((4.5, 0.5), (5.5, 1.5)),
    "c": ((2.5, 2.6), (3.5, 3.5)),
}
OBSTACLE_2D = ((2.5, 0.0), (3.5, 1.8))


@pytest.fixture(scope="session")
def plane() -> Pair:
    """A single integrator x+ = x + u + w in the plane; K = -I/2 (deadbeat after 2 steps).

    The obstacle sits between a and b, region c above it: the path goes through the
    corridor 1.8 < y < 2.6.
    """
    W = box([-0.02, -0.02], [0.02, 0.02])
    system = LinearSystem(np.eye(2), np.eye(2), W=W)
    regions = {k: box(lo, hi) for k, (lo, hi) in REGIONS_2D.items()}
    ws = Workspace(box([0, 0], [6, 4]), [box(*OBSTACLE_2D)], regions)
    params = RRTParams(L_max=3, N_max=300, epsilon=0.25, sampling="near", sample_radius=1.5)
    return Pair(system, ws, -0.5 * np.eye(2), dict(regions), params)


@pytest.fixture(scope="session")
def vehicle() -> Pair:
    """The paper's double integrator (dt = 0.5) on a small map, with position regions."""
    Ac = np.block([[np.zeros((2, 2)), np.eye(2)], [np.zeros((2, 4))]])
    Bc = np.vstack([np.zeros((2, 2)), np.eye(2)])
    system = LinearSystem.from_continuous(Ac, Bc, 0.5, W=box([-0.004] * 4, [0.004] * 4))
    ka = held_dlqr([[1, 0.5], [0, 1]], [[0.125], [0.5]], 8, np.eye(2), [[1.0]])[0]
    K = np.array([[ka[0], 0, ka[1], 0], [0, ka[0], 0, ka[1]]])
    regions = {k: cylinder(lo, hi, 4) for k, (lo, hi) in REGIONS_2D.items()}
    (olo, ohi) = OBSTACLE_2D
    ws = Workspace(
        box([0, 0, -1.5, -1.5], [6, 4, 1.5, 1.5]),
        [box([olo[0], olo[1], -1.5, -1.5], [ohi[0], ohi[1], 1.5, 1.5])],
        regions,
    )
    init = {
        k: box([lo[0], lo[1], -0.2, -0.2], [hi[0], hi[1], 0.2, 0.2])
        for k, (lo, hi) in REGIONS_2D.items()
    }
    params = RRTParams(
        L_max=8,
        N_max=600,
        epsilon=0.5,
        sampling="near",
        sample_radius=(1.5, 1.5, 0.75, 0.75),
        goal_bias=0.1,
    )
    return Pair(system, ws, K, init, params)


# --- closed-loop simulation of one transition (the oracle of the Monte-Carlo tests) ----


def simulate(
    traj: Trajectory, system: LinearSystem, K: np.ndarray, x0: np.ndarray, disturbances: np.ndarray
) -> np.ndarray:
    """States x_0..x_{k_M} under (25)-(26): u = K (x - x_hat) + u_hat at k_m, held after."""
    xs = np.empty((traj.k_M + 1, system.n))
    xs[0] = x0
    comm = set(traj.comm_times[:-1])
    u = None
    for k in range(traj.k_M):
        if k in comm:
            u = K @ (xs[k] - traj.states[k]) + traj.inputs[k]
        assert u is not None
        xs[k + 1] = system.A @ xs[k] + system.B @ u + disturbances[k]
    return xs


def disturbance_sequences(
    rng: np.random.Generator, W: Any, k_M: int, runs: int
) -> list[np.ndarray]:
    """Half uniform in W (rejection in its box), half vertex (worst-case) sequences."""
    V = np.asarray(W.vertices(), dtype=float)
    lo, hi = V.min(axis=0), V.max(axis=0)
    out = []
    for r in range(runs):
        if r % 2 == 0:
            seq = V[rng.integers(0, V.shape[0], size=k_M)]
        else:
            seq = np.empty((k_M, V.shape[1]))
            for k in range(k_M):
                while True:
                    w = rng.uniform(lo, hi)
                    if W.contains(w):
                        break
                seq[k] = w
        out.append(seq)
    return out


def initial_states(rng: np.random.Generator, X0: Any, runs: int) -> list[np.ndarray]:
    """The vertices of X0 first (worst cases), then uniform samples."""
    V = np.asarray(X0.vertices(), dtype=float)
    lo, hi = V.min(axis=0), V.max(axis=0)
    xs = [V[i] for i in range(min(runs, V.shape[0]))]
    while len(xs) < runs:
        x = rng.uniform(lo, hi)
        if X0.contains(x):
            xs.append(x)
    return xs


def monte_carlo(
    traj: Trajectory, pair: Pair, runs: int, seed: int, *, tol: float = 1e-9
) -> list[str]:
    """Simulate ``runs`` closed-loop runs; return every violation found (empty = none).

    Checks for each run: x_k in the claimed uncertain set X_k (traj.sets), x_k in the free
    space of the pair (bounds, no obstacle interior, no other region), x_{k_M} in the
    target, and (C.3): no return to the source after entering the target.
    """
    rng = np.random.default_rng(seed)
    ws, sys = pair.workspace, pair.system
    sets = traj.sets
    others = [R for name, R in ws.regions.items() if name not in (traj.source, traj.target)]
    R_i, R_j = ws.regions[traj.source], ws.regions[traj.target]
    bad: list[str] = []
    x0s = initial_states(rng, traj.initial_set, runs)
    ws_seq = disturbance_sequences(rng, sys.W, traj.k_M, runs)
    for r, (x0, w) in enumerate(zip(x0s, ws_seq, strict=True)):
        xs = simulate(traj, sys, pair.K, x0, w)
        entered = False
        for k, x in enumerate(xs):
            if not sets[k].contains(x, tol=tol):
                bad.append(f"run {r}: x_{k} outside its uncertain set")
            if not ws.bounds.contains(x, tol=tol) or ws.in_obstacle(x, tol=tol):
                bad.append(f"run {r}: x_{k} outside the free space")
            if any(R.contains(x, tol=tol) for R in others):
                bad.append(f"run {r}: x_{k} in another region")
            entered = entered or bool(R_j.contains(x, tol=tol))
            if entered and R_i.contains(x, tol=tol):
                bad.append(f"run {r}: x_{k} back in the source after the target")
        if not R_j.contains(xs[-1], tol=tol):
            bad.append(f"run {r}: x_{traj.k_M} not in the target")
    return bad


@pytest.fixture(scope="session")
def plane_ab(plane):
    """Algorithm 1 on the plane, a -> b, seed 0 (computed once per session)."""
    from ltlcomm.reach import find_transition

    return find_transition(plane.system, plane.workspace, "a", "b", plane.K, plane.params, seed=0)


@pytest.fixture(scope="session")
def vehicle_cb(vehicle):
    """Algorithm 1 on the 4-D vehicle, c -> b, seed 0 (computed once per session)."""
    from ltlcomm.reach import find_transition

    return find_transition(
        vehicle.system,
        vehicle.workspace,
        "c",
        "b",
        vehicle.K,
        vehicle.params,
        seed=0,
        initial_set=vehicle.initial_set("c"),
    )


@pytest.fixture(scope="session")
def mc():
    """The Monte-Carlo checker :func:`monte_carlo` (test modules cannot import conftest)."""
    return monte_carlo
