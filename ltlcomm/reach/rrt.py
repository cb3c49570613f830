"""Algorithm 1: reachability from region R_i to region R_j by an RRT with held inputs.

The tree grows from the root ``(x_cent, X_0)`` (the centre of the initial set and the set
itself). Each iteration follows the paper's lines 4-22:

Sample
    a state of the free space ``X_ij`` (see :class:`~ltlcomm.reach.RRTParams.sampling`);
FindNearest (9)
    the node whose nominal state is closest (Euclidean norm);
Steer (10)-(11)
    for every hold ``L = 1..L_max`` the least-squares input ``u`` that brings
    ``A^L x_nearest + Gamma_L u`` closest to the sample;
IfClose (12)
    keeps the hold that ends closer than the best so far, or within ``epsilon`` of the
    sample, so the largest close-enough ``L`` wins;
GenTraj, UncertainSets (14)
    the nominal states of the hold and the sets
    ``X_l = x_l + (A^l + Gamma_l K)(X_0 - x_0) + sum_{l'<l} A^{l'} W``;
IfFeasible (15)
    every ``X_l`` inside ``X_ij``: inside the workspace bounds (and the system's state
    constraint, and one of the workspace's free cells when it has them), disjoint
    (closed) from every region other than ``R_i`` and ``R_j``, not meeting the interior
    of any obstacle, and, when the system has an input constraint, every input the
    feedback can produce inside it. Position boxes are tested exactly in the plane (a
    separating edge normal of the projected zonotope or of the box), everything else by
    facet screening and then one linear program;

then a new node ``(x_L, X_L)`` and its edge. After the loop,

FindTraj (17)-(18)
    among the nodes whose nominal state and set lie in ``R_j``, the root paths in order
    of increasing ``M / k_M`` (ties: fewer steps, then earlier node);
UpdateTimes (19), GenAllTraj (20)-(23)
    the communication times, all nominal states and inputs, and all sets;
IfReachable (24)
    once a set meets ``R_j``, no later set meets ``R_i``. The first candidate that
    passes is the answer.

Only the seeded :class:`numpy.random.Generator` draws samples, and every tie is broken
by index, so the same seed gives the same tree and the same answer.
"""

from __future__ import annotations

import time
from collections import Counter
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from fractions import Fraction
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ltlcomm.dynamics.system import LinearSystem, as_matrix
from ltlcomm.errors import DimensionError, GeometryError
from ltlcomm.reach import uset as _uset
from ltlcomm.reach.certificate import CertificationReport, certify
from ltlcomm.reach.feasibility import FeasibilityChecker, drop_implied
from ltlcomm.reach.params import RRTParams
from ltlcomm.reach.sampling import Sampler
from ltlcomm.reach.trajectory import Trajectory
from ltlcomm.reach.uset import Halfspaces, UncertainSet, as_halfspaces

if TYPE_CHECKING:  # pragma: no cover
    from ltlcomm.geometry import HPolytope, LazySet, Workspace

__all__ = [
    "ProgressCallback",
    "RRTProgress",
    "RRTStats",
    "RRTTree",
    "TransitionResult",
    "find_transition",
    "if_close",
    "steer",
]

FloatArray = NDArray[np.float64]
ProgressCallback = Callable[["RRTProgress"], None]


@dataclass(frozen=True)
class RRTStats:
    """What the search did: iterations, nodes, and why extensions were rejected.

    ``rejections`` maps a reason (``"outside the bounds"``, ``"meets region R2"``,
    ``"meets obstacle 0"``, ``"input constraint"``, ``"no free sample"``) to a count;
    ``candidates`` counts nodes whose state and set lie in the target, and
    ``unreachable`` those among them whose root path failed IfReachable (24).
    """

    iterations: int
    nodes: int
    rejections: Mapping[str, int]
    candidates: int
    unreachable: int
    lps: int
    seconds: float

    def to_dict(self) -> dict[str, Any]:
        return {
            "iterations": self.iterations,
            "nodes": self.nodes,
            "rejections": dict(self.rejections),
            "candidates": self.candidates,
            "unreachable": self.unreachable,
            "lps": self.lps,
            "seconds": self.seconds,
        }


@dataclass(frozen=True, eq=False)
class RRTTree:
    """The grown tree, as arrays indexed by node (node 0 is the root).

    ``parents[i]`` is the parent (``-1`` for the root); the edge into node ``i`` holds
    ``inputs[i]`` for ``holds[i]`` steps; ``times[i]`` and ``comms[i]`` are the time step
    ``k`` and the number of communications ``M`` at node ``i``; ``goal[i]`` says whether
    its state and set lie in the target region.
    """

    states: FloatArray
    parents: NDArray[np.int64]
    inputs: FloatArray
    holds: NDArray[np.int64]
    times: NDArray[np.int64]
    comms: NDArray[np.int64]
    goal: NDArray[np.bool_]

    @property
    def size(self) -> int:
        return int(self.states.shape[0])

    def segment(self, i: int, system: LinearSystem) -> FloatArray:
        """The nominal states along the edge into node ``i`` (``holds[i] + 1`` rows)."""
        p = int(self.parents[i])
        if p < 0:
            return self.states[:1].copy()
        return _uset.rollout(system.A, system.B, self.states[p], self.inputs[i], int(self.holds[i]))

    def path(self, i: int) -> list[int]:
        """Node indices from the root to node ``i``."""
        out = [int(i)]
        while self.parents[out[-1]] >= 0:
            out.append(int(self.parents[out[-1]]))
        return out[::-1]


@dataclass(frozen=True, eq=False)
class TransitionResult:
    """The answer of :func:`find_transition` for one ordered pair of regions.

    ``found`` is True when ``trajectory`` certifies the transition; otherwise
    ``reason`` says why not in words and ``stats`` has the numbers.
    """

    source: str
    target: str
    found: bool
    trajectory: Trajectory | None
    stats: RRTStats
    tree: RRTTree
    params: RRTParams
    reason: str = ""
    certificate: CertificationReport | None = None  # of the trajectory (recheck=True)

    def to_dict(self) -> dict[str, Any]:
        """A JSON-ready summary (the trajectory as :meth:`Trajectory.to_dict`)."""
        return {
            "source": self.source,
            "target": self.target,
            "found": self.found,
            "reason": self.reason,
            "trajectory": None if self.trajectory is None else self.trajectory.to_dict(),
            "stats": self.stats.to_dict(),
            "params": self.params.to_dict(),
        }


def steer(
    Apow: FloatArray, Gam: FloatArray, Gpinv: FloatArray, x_near: FloatArray, x_samp: FloatArray
) -> tuple[FloatArray, FloatArray]:
    """Steer (10)-(11) for every hold ``L = 1..L_max`` at once.

    ``Apow[L]`` is ``A^L``, ``Gam[L]`` is ``Gamma_L`` (index 0 unused) and ``Gpinv[L-1]``
    the pseudo-inverse of ``Gamma_L``, so ``u_L = Gamma_L^+ (x_samp - A^L x_near)`` is the
    least-squares input. Returns ``(ends, inputs)``, row ``L - 1`` for hold ``L``.

    Examples
    --------
    >>> from ltlcomm.reach.uset import closed_loop_maps
    >>> Apow, Gam, _ = closed_loop_maps(np.eye(1), np.eye(1), np.zeros((1, 1)), 2)
    >>> Gpinv = np.stack([np.linalg.pinv(Gam[l]) for l in (1, 2)])
    >>> ends, us = steer(Apow, Gam, Gpinv, np.array([0.0]), np.array([3.0]))
    >>> ends.ravel().tolist(), us.ravel().tolist()       # x+ = x + u reaches 3 exactly
    ([3.0, 3.0], [3.0, 1.5])
    """
    free_part = np.einsum("lij,j->li", Apow[1:], x_near)  # (L_max, n)
    us = np.einsum("lij,lj->li", Gpinv, x_samp - free_part)  # (L_max, m)
    ends = free_part + np.einsum("lij,lj->li", Gam[1:], us)
    return ends, us


def if_close(dist: ArrayLike, epsilon: float) -> int:
    """IfClose (12) over ``L = 1, 2, ...``: the hold ``L_opt`` that Algorithm 1 keeps.

    ``dist[L - 1]`` is ``||x_L - x_samp||``. Hold ``L`` replaces the current best when it
    ends closer than the best, or closer than ``epsilon``; so among the holds within
    ``epsilon`` the largest wins.

    Examples
    --------
    >>> if_close([3.0, 2.0, 0.4, 0.45, 1.0], epsilon=0.5)
    4
    >>> if_close([1.0, 2.0, 3.0], epsilon=0.5)
    1
    """
    d = np.asarray(dist, dtype=float)
    best = 1
    for L in range(2, d.size + 1):
        if d[L - 1] < d[best - 1] or d[L - 1] < epsilon:
            best = L
    return best


@dataclass(frozen=True)
class RRTProgress:
    """Where a growing tree is, passed to ``find_transition(..., progress=f)``.

    ``iteration`` of ``N_max`` iterations are done; the tree has ``nodes`` nodes, of
    which ``candidates`` have their state and set inside the target set.
    """

    source: str
    target: str
    iteration: int
    N_max: int
    nodes: int
    candidates: int


# --- the problem, prepared once per call ------------------------------------------------


@dataclass(frozen=True, eq=False)
class _Pair:
    """One ordered pair ``(R_i, R_j)`` with everything the steps need, as arrays."""

    system: LinearSystem
    K: FloatArray
    source: str
    target: str
    R_i: Halfspaces
    R_j: Halfspaces
    T_j: Halfspaces  # the set FindTraj (18) aims at: R_j or the given target set
    checker: FeasibilityChecker
    U: Halfspaces | None
    initial_set: LazySet
    X0: UncertainSet
    x_root: FloatArray


def _region(workspace: Workspace, role: str, name: str) -> LazySet:
    regions = workspace.regions
    if name not in regions:
        known = ", ".join(sorted(regions)) or "none"
        raise GeometryError(f"{role} region {name!r} is not in the workspace (regions: {known})")
    return regions[name]


def _initial_center(initial_set: LazySet, X0: UncertainSet) -> FloatArray:
    if not X0.parts:  # a box: its centre is a Chebyshev centre
        return X0.c.copy()
    chebyshev = getattr(initial_set, "chebyshev_center", None)
    if chebyshev is not None:
        c, _ = chebyshev()
        return np.asarray(c, dtype=float)
    return X0.c.copy()


def _initial_set(
    initial_set: LazySet, n: int, source: str, explicit: bool
) -> tuple[UncertainSet, FloatArray]:
    """``X_0`` as an uncertain set and the root's nominal state (its centre)."""
    if getattr(initial_set, "dim", n) != n:
        raise DimensionError(
            f"the initial set has dimension {initial_set.dim} but the state has {n}; the "
            f"region {source!r} constrains only some coordinates: pass initial_set, e.g. "
            "the region times a velocity box"
        )
    try:
        X0 = UncertainSet.from_polytope(initial_set)
    except Exception as exc:
        raise GeometryError(f"the initial set must be a bounded polytope: {exc}") from None
    x_root = _initial_center(initial_set, X0)
    return (_uset.explicit(X0) if explicit else X0), x_root


def _prepare(
    system: LinearSystem,
    workspace: Workspace,
    source: str,
    target: str,
    K: ArrayLike,
    params: RRTParams,
    initial_set: LazySet | None,
    target_set: HPolytope | None,
) -> _Pair:
    """Check the input and lift every set to the state dimension (``X_ij`` of (15))."""
    n, m = system.n, system.m
    K_ = as_matrix(K, "K", rows=m, cols=n, context=f"(K is m x n = {m}x{n}, u = K x)")
    src_set = _region(workspace, "source", source)
    dst_set = _region(workspace, "target", target)
    if source == target:
        raise GeometryError(f"source and target are the same region {source!r}; pick two regions")
    R_i = as_halfspaces(src_set, n, name=source)
    R_j = as_halfspaces(dst_set, n, name=target)
    # FindTraj (18) asks for the last set inside T: the target region, or a smaller set
    # (e.g. the target's own initial set, so that transitions chain soundly)
    T_j = R_j if target_set is None else as_halfspaces(target_set, n, name=f"{target} (target set)")
    others = [
        as_halfspaces(P, n, name=str(name))
        for name, P in workspace.regions.items()
        if name not in (source, target)
    ]
    obstacles = [as_halfspaces(P, n, name=str(k)) for k, P in enumerate(workspace.obstacles)]
    contain = [as_halfspaces(workspace.bounds, n, name="bounds")]
    if system.X is not None:
        contain.append(as_halfspaces(system.X, n, name="X"))
    U = None if system.U is None else as_halfspaces(system.U, m, name="U")
    cells = [
        as_halfspaces(C, n, name=f"cell {k}")
        for k, C in enumerate(getattr(workspace, "free_cells", ()) or ())
    ]
    checker = FeasibilityChecker(
        n=n,
        tol=params.lp_tol,
        contain=contain,
        avoid=[drop_implied(R, contain[0], n) for R in others],
        obstacles=[drop_implied(O, contain[0], n) for O in obstacles],
        cells=cells,
    )
    X0_set = src_set if initial_set is None else initial_set
    X0, x_root = _initial_set(X0_set, n, source, params.sets == "explicit")
    return _Pair(system, K_, source, target, R_i, R_j, T_j, checker, U, X0_set, X0, x_root)


@dataclass(frozen=True, eq=False)
class _Maps:
    """The held closed-loop maps of (10) and (14) and their supports over the fixed
    directions, for ``l = 0..L_max`` (axis 0)."""

    Apow: FloatArray  # A^l
    Gam: FloatArray  # Gamma_l
    Gpinv: FloatArray  # pinv(Gamma_l), row l - 1
    Phi: FloatArray  # A^l + Gamma_l K
    D: list[UncertainSet]  # sum_{l' < l} A^l' W
    hD: FloatArray  # supports of D_l over the checker's directions
    DPhi: FloatArray  # rows (Phi_l^T d)^T for every checker direction d
    TPhi: FloatArray  # the same for the target set's facets
    hDt: FloatArray  # supports of D_l over the target set's facets


def _maps(pair: _Pair, params: RRTParams) -> _Maps:
    A, B, W = pair.system.A, pair.system.B, pair.system.W
    Lmax = params.L_max
    Apow, Gam, Phi = _uset.closed_loop_maps(A, B, pair.K, Lmax)
    Gpinv = np.stack([np.linalg.pinv(Gam[l]) for l in range(1, Lmax + 1)])  # (Lmax, m, n)
    if params.sets == "explicit":
        D = _uset.explicit_disturbance_sums(A, W, Lmax)
    else:
        D = _uset.disturbance_sums(A, W, Lmax)
    dirs = pair.checker.dirs
    tgtA = pair.T_j.A
    return _Maps(
        Apow=Apow,
        Gam=Gam,
        Gpinv=Gpinv,
        Phi=Phi,
        D=D,
        hD=np.stack([Dl.support_many(dirs) for Dl in D]),
        DPhi=np.einsum("kj,lji->lki", dirs, Phi),
        TPhi=np.einsum("kj,lji->lki", tgtA, Phi),
        hDt=np.stack([Dl.support_many(tgtA) for Dl in D]),
    )


# --- the tree ----------------------------------------------------------------------------


class _Tree:
    """The tree's nodes in arrays preallocated for ``N_max + 1`` nodes (root = node 0).

    Node ``i`` has the nominal state ``states[i]``, the deviation set ``devs[i]`` (its
    uncertain set minus its state), the edge from ``parents[i]`` holding ``inputs[i]``
    for ``holds[i]`` steps, its time ``times[i]`` and communication count ``comms[i]``.
    """

    def __init__(self, capacity: int, x_root: FloatArray, dev_root: UncertainSet, m: int):
        n = x_root.size
        self.states = np.empty((capacity, n))
        self.parents = np.full(capacity, -1, dtype=np.int64)
        self.inputs = np.zeros((capacity, m))
        self.holds = np.zeros(capacity, dtype=np.int64)
        self.times = np.zeros(capacity, dtype=np.int64)
        self.comms = np.zeros(capacity, dtype=np.int64)
        self.goal = np.zeros(capacity, dtype=bool)
        self.states[0] = x_root
        self.devs: list[UncertainSet] = [dev_root]
        self.size = 1

    def find_nearest(self, x: FloatArray) -> int:
        """FindNearest (9): the node whose state is closest to ``x`` (ties: earliest)."""
        d2 = np.einsum("ij,ij->i", self.states[: self.size] - x, self.states[: self.size] - x)
        return int(np.argmin(d2))

    def add(self, parent: int, x: FloatArray, u: FloatArray, L: int, dev: UncertainSet) -> int:
        """A new node at ``x``, reached from ``parent`` by holding ``u`` for ``L`` steps."""
        i = self.size
        self.states[i] = x
        self.parents[i] = parent
        self.inputs[i] = u
        self.holds[i] = L
        self.times[i] = self.times[parent] + L
        self.comms[i] = self.comms[parent] + 1
        self.devs.append(dev)
        self.size += 1
        return i

    def path(self, i: int) -> list[int]:
        """Node indices from the root to node ``i``."""
        out = [int(i)]
        while self.parents[out[-1]] >= 0:
            out.append(int(self.parents[out[-1]]))
        return out[::-1]

    def snapshot(self) -> RRTTree:
        k = self.size
        return RRTTree(
            self.states[:k].copy(),
            self.parents[:k].copy(),
            self.inputs[:k].copy(),
            self.holds[:k].copy(),
            self.times[:k].copy(),
            self.comms[:k].copy(),
            self.goal[:k].copy(),
        )


# --- the steps of Algorithm 1 ------------------------------------------------------------


class _Search:
    """Algorithm 1 for one pair: each method is one named step of the paper."""

    def __init__(
        self,
        pair: _Pair,
        params: RRTParams,
        rng: np.random.Generator,
        workspace: Workspace,
        target_set: HPolytope | None,
        *,
        recheck: bool,
        progress: ProgressCallback | None,
        t_start: float,
    ) -> None:
        self.pair, self.params, self.rng = pair, params, rng
        self.workspace, self.target_set = workspace, target_set
        self.recheck, self.progress, self.t_start = recheck, progress, t_start
        self.maps = _maps(pair, params)
        self.tree = _Tree(
            params.N_max + 1, pair.x_root, pair.X0.translate(-pair.x_root), pair.system.m
        )
        self.rejections: Counter[str] = Counter()
        self.candidates = 0
        self.unreachable = 0
        self.iterations = 0
        self.certificates: dict[int, CertificationReport] = {}
        self.sampler: Sampler | None = None
        self.radii = np.ones(pair.system.n)

    def result(self, traj: Trajectory | None, reason: str = "") -> TransitionResult:
        stats = RRTStats(
            iterations=self.iterations,
            nodes=self.tree.size,
            rejections=dict(self.rejections),
            candidates=self.candidates,
            unreachable=self.unreachable,
            lps=self.pair.checker.lps,
            seconds=time.perf_counter() - self.t_start,
        )
        cert = None if traj is None else self.certificates.get(id(traj))
        return TransitionResult(
            self.pair.source,
            self.pair.target,
            traj is not None,
            traj,
            stats,
            self.tree.snapshot(),
            self.params,
            reason,
            cert,
        )

    def initial_set_infeasible(self) -> str | None:
        """Why ``X_0`` itself is not inside ``X_ij`` and ``R_i`` (it starts every path)."""
        pair, checker = self.pair, self.pair.checker
        dirs = checker.dirs
        h0 = pair.X0.support_many(dirs)[None, :] if dirs.shape[0] else np.zeros((1, 0))
        why = checker.feasible([pair.X0], pair.x_root[None, :], h0)
        if why is None and not pair.X0.subset_of(pair.R_i, tol=self.params.lp_tol):
            why = f"the initial set is not inside region {pair.source}"
        return why

    def point_free(self, x: FloatArray) -> bool:
        """Whether a sample lies in ``X_ij`` (bounds, free cells, no other region, no
        obstacle's interior)."""
        ch = self.pair.checker
        for C in ch.contain:
            if not C.contains(x, tol=0.0):
                return False
        for R in ch.avoid:
            if R.contains(x, tol=0.0):
                return False
        if ch.cells and not any(C.contains(x, tol=0.0) for C in ch.cells):
            return False
        return all(not np.all(O.A @ x < O.b) for O in ch.obstacles)

    def start_sampling(self) -> None:
        n = self.pair.system.n
        r = self.params.sample_radius
        if isinstance(r, tuple) and len(r) != n:
            raise DimensionError(
                f"RRTParams.sample_radius has {len(r)} entries but the state has {n} "
                "coordinates; give one radius or one per coordinate"
            )
        self.radii = np.broadcast_to(np.asarray(r, dtype=float), (n,))
        self.sampler = Sampler(
            self.rng, self.pair.checker.contain[0], n, self.point_free, self.params, self.pair.T_j
        )

    def sample(self) -> FloatArray | None:
        """Sample, then (``sampling="near"``) pull the sample to within ``sample_radius``
        of its nearest node."""
        assert self.sampler is not None
        x_samp = self.sampler()
        if x_samp is None or self.params.sampling != "near":
            return x_samp
        near = self.tree.find_nearest(x_samp)
        x_near = self.tree.states[near]
        # pull the sample into the ellipsoid of semi-axes sample_radius around it
        gap = float(np.linalg.norm((x_samp - x_near) / self.radii))
        if gap > 1.0:
            x_samp = x_near + (x_samp - x_near) / gap
        return x_samp

    def steer(self, x_near: FloatArray, x_samp: FloatArray) -> tuple[FloatArray, int]:
        """Steer (10) for every hold at once, then IfClose (12) in increasing ``L``."""
        mp = self.maps
        ends, us = steer(mp.Apow, mp.Gam, mp.Gpinv, x_near, x_samp)
        L_opt = if_close(np.linalg.norm(ends - x_samp, axis=1), self.params.epsilon)
        return us[L_opt - 1], L_opt

    def gen_traj(self, x_near: FloatArray, u: FloatArray, L: int) -> FloatArray:
        """GenTraj: the nominal states ``x_0..x_L`` of the hold."""
        return _uset.rollout(self.pair.system.A, self.pair.system.B, x_near, u, L)

    def input_feasible(self, E: UncertainSet, u: FloatArray) -> bool:
        """Every input ``u_hat + K (x - x_hat)``, ``x`` in the parent's set, inside U."""
        U = self.pair.U
        if U is None:
            return True
        KE = E.affine_map(self.pair.K)
        return bool(np.all(u @ U.A.T + KE.support_many(U.A) <= U.b + self.params.lp_tol))

    def uncertain_sets(
        self, E: UncertainSet, xs: FloatArray, L: int
    ) -> tuple[list[UncertainSet], list[UncertainSet], FloatArray]:
        """UncertainSets (14): the deviation sets, the sets ``X_1..X_L`` and their
        supports over the checker's directions."""
        mp, n = self.maps, self.pair.system.n
        Y = mp.DPhi[1 : L + 1].reshape(-1, n)
        H = (
            (xs[1:] @ self.pair.checker.dirs.T)
            + E.support_many(Y).reshape(L, -1)
            + mp.hD[1 : L + 1]
        )
        if self.params.sets == "explicit":
            devs = [_uset.explicit_sum(E.affine_map(mp.Phi[l]), mp.D[l]) for l in range(1, L + 1)]
        else:
            devs = [_uset.propagate(E, mp.Phi[l], mp.D[l]) for l in range(1, L + 1)]
        return devs, [dv.translate(xs[l + 1]) for l, dv in enumerate(devs)], H

    def in_target(self, E: UncertainSet, x: FloatArray, L: int) -> bool:
        """The test of FindTraj (18) for a new node: its state and set inside ``T_j``."""
        T_j, mp = self.pair.T_j, self.maps
        ht = x @ T_j.A.T + E.support_many(mp.TPhi[L]) + mp.hDt[L]
        return T_j.contains(x, tol=0.0) and bool(np.all(ht <= T_j.b))

    def iterate(self) -> int | None:
        """One iteration of lines 4-22; the new node, or None (the reason is counted)."""
        x_samp = self.sample()
        if x_samp is None:
            self.rejections["no free sample"] += 1
            return None
        tree = self.tree
        p = tree.find_nearest(x_samp)
        x_near = tree.states[p]
        u, L = self.steer(x_near, x_samp)
        xs = self.gen_traj(x_near, u, L)
        E = tree.devs[p]
        if not self.input_feasible(E, u):
            self.rejections["input constraint"] += 1
            return None
        devs, sets, H = self.uncertain_sets(E, xs, L)
        why = self.pair.checker.feasible(sets, xs[1:], H)  # IfFeasible (15)
        if why is not None:
            self.rejections[why] += 1
            return None
        i = tree.add(p, xs[-1], u, L, devs[-1])
        if self.in_target(E, xs[-1], L):
            tree.goal[i] = True
            self.candidates += 1
        return i

    def gen_all_traj(self, node: int) -> Trajectory:
        """UpdateTimes (19) and GenAllTraj (20)-(23) along the root path to ``node``."""
        tree, A, B = self.tree, self.pair.system.A, self.pair.system.B
        comm_times = [0]
        seg_inputs = []
        xs = [tree.states[0][None, :]]
        for b_ in tree.path(node)[1:]:
            L = int(tree.holds[b_])
            comm_times.append(comm_times[-1] + L)
            seg = _uset.rollout(A, B, xs[-1][-1], tree.inputs[b_], L)
            xs.append(seg[1:])
            seg_inputs.append(np.repeat(tree.inputs[b_][None, :], L, axis=0))
        return Trajectory(
            source=self.pair.source,
            target=self.pair.target,
            states=np.vstack(xs),
            inputs=np.vstack(seg_inputs),
            comm_times=tuple(comm_times),
            K=self.pair.K,
            initial_set=self.pair.initial_set,
            system=self.pair.system,
        )

    def if_reachable(self, traj: Trajectory) -> bool:
        """IfReachable (24): once a set meets ``R_j``, no later set meets ``R_i``."""
        checker, R_i, R_j = self.pair.checker, self.pair.R_i, self.pair.R_j
        met = False
        for k, S in enumerate(traj.uncertain_sets()):
            x = traj.states[k]
            if not met:
                met = checker.meets(S, R_j, S.support_many(-R_j.A), x, closed=True)
            if met and checker.meets(S, R_i, S.support_many(-R_i.A), x, closed=True):
                return False
        return True

    def accept(self, traj: Trajectory) -> bool:
        """IfReachable (24), then the independent re-check."""
        if not self.if_reachable(traj):
            return False
        if self.recheck:
            report = certify(traj, workspace=self.workspace, target_set=self.target_set)
            self.certificates[id(traj)] = report
            if not report.ok:
                self.rejections["failed the re-check"] += 1
                return False
        return True

    def find_traj(self) -> list[int]:
        """FindTraj (17)-(18): the nodes inside the target, least ``M / k_M`` first (ties:
        fewer steps, then the earlier node)."""
        tr = self.tree
        cands = [int(i) for i in np.flatnonzero(tr.goal[: tr.size])]
        cands.sort(
            key=lambda i: (Fraction(int(tr.comms[i]), int(tr.times[i])), int(tr.times[i]), i)
        )
        return cands

    def grow(self) -> Trajectory | None:
        """Lines 4-22 (``N_max`` iterations); with ``stop_when_found`` each new candidate
        is tried at once and the first accepted trajectory ends the loop."""
        for N in range(1, self.params.N_max + 1):
            self.iterations = N
            i = self.iterate()
            if self.progress is not None:
                self.progress(self._progress())
            if i is not None and self.tree.goal[i] and self.params.stop_when_found:
                traj = self.gen_all_traj(i)
                if self.accept(traj):
                    return traj
                self.unreachable += 1
        return None

    def _progress(self) -> RRTProgress:
        p = self.pair
        return RRTProgress(
            p.source, p.target, self.iterations, self.params.N_max, self.tree.size, self.candidates
        )

    def pick(self) -> Trajectory | None:
        """After the loop: the candidates in FindTraj order through UpdateTimes,
        GenAllTraj and IfReachable; the first that passes."""
        if self.params.stop_when_found:
            return None  # every candidate was already tried as it appeared
        tried = 0
        for i in self.find_traj():
            traj = self.gen_all_traj(i)
            if self.accept(traj):
                self.unreachable += tried
                return traj
            tried += 1
        self.unreachable += tried
        return None

    def why_not(self) -> str:
        src, dst = self.pair.source, self.pair.target
        if self.candidates == 0:
            top = ", ".join(f"{k} ({v})" for k, v in self.rejections.most_common(3)) or "none"
            return (
                f"no node of the tree ({self.tree.size} nodes after {self.iterations} "
                f"iterations) has its state and uncertain set inside {dst}; most frequent "
                f"rejections: {top}. Try a larger N_max, sampling='near', a smaller L_max or "
                "a smaller disturbance set"
            )
        return (
            f"all {self.candidates} nodes inside {dst} have root paths whose uncertain sets "
            f"meet {src} after meeting {dst} (IfReachable (24) fails) or fail the "
            "independent re-check"
        )

    def run(self) -> TransitionResult:
        why = self.initial_set_infeasible()
        if why is not None:
            return self.result(None, f"the initial set is infeasible: {why}")
        self.start_sampling()
        traj = self.grow()
        if traj is None:
            traj = self.pick()
        return self.result(traj) if traj is not None else self.result(None, self.why_not())


def find_transition(
    system: LinearSystem,
    workspace: Workspace,
    source: str,
    target: str,
    K: ArrayLike,
    params: RRTParams | None = None,
    seed: int | np.random.Generator | None = 0,
    initial_set: LazySet | None = None,
    target_set: HPolytope | None = None,
    *,
    recheck: bool = True,
    progress: ProgressCallback | None = None,
) -> TransitionResult:
    """Run Algorithm 1 for the ordered pair ``(source, target)``.

    Parameters
    ----------
    system : LinearSystem
        The plant; its ``W`` is the disturbance set (``None``: no disturbance), its
        optional ``X`` and ``U`` state and input constraints.
    workspace : Workspace
        The bounds (a bounded polytope of the state space), the obstacles and the regions
        (name -> polytope). A polytope of dimension ``p`` smaller than the state
        dimension constrains the first ``p`` coordinates (a position region).
    source, target : str
        Region names, ``source != target``.
    K : array_like
        Shape (m, n); the feedback gain (``u = K (x - x_hat) + u_hat`` at communication times).
    params : RRTParams, optional
        The algorithm's parameters (defaults: the paper's ``L_max = 20``, ``N_max = 500``).
    seed : int or numpy.random.Generator
        The only source of randomness.
    initial_set : LazySet, optional
        ``X_0``, the set of initial states the transition must handle (a bounded
        polytope, e.g. an :class:`~ltlcomm.geometry.HPolytope`). Defaults to the source
        region, which must then be a bounded polytope of the state space; for a position
        region of a larger state pass, e.g., the region times a velocity box.
    target_set : LazySet, optional
        A set inside the target region that the last uncertain set must lie in
        (FindTraj (18)); defaults to the target region.
    recheck : bool
        Re-check every accepted trajectory with :func:`~ltlcomm.reach.certify`.
    progress : callable, optional
        Called with an :class:`RRTProgress` after every iteration of the loop (the
        nodes and iterations so far); it has no effect on the result.

    Returns
    -------
    TransitionResult
        ``found``, the :class:`Trajectory` (or ``None`` and a ``reason``), statistics and
        the tree.

    Raises
    ------
    GeometryError
        Unknown region names, ``source == target``, dimensions that do not fit, an
        unbounded initial set or workspace.
    LinearSystemError
        A gain of the wrong shape.
    """
    t_start = time.perf_counter()
    params = RRTParams() if params is None else params
    rng = seed if isinstance(seed, np.random.Generator) else np.random.default_rng(seed)
    pair = _prepare(system, workspace, source, target, K, params, initial_set, target_set)
    search = _Search(
        pair,
        params,
        rng,
        workspace,
        target_set,
        recheck=recheck,
        progress=progress,
        t_start=t_start,
    )
    return search.run()
