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

import itertools
import time
from collections import Counter
from collections.abc import Mapping
from dataclasses import dataclass, field
from fractions import Fraction
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ltlcomm.dynamics.system import LinearSystem, as_matrix
from ltlcomm.errors import DimensionError, GeometryError
from ltlcomm.reach import uset as _uset
from ltlcomm.reach.params import RRTParams
from ltlcomm.reach.trajectory import Trajectory
from ltlcomm.reach.uset import Halfspaces, UncertainSet, as_halfspaces

__all__ = ["RRTStats", "RRTTree", "TransitionResult", "find_transition", "if_close", "steer"]

FloatArray = NDArray[np.float64]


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
    certificate: Any = None  # the CertificationReport of the trajectory (recheck=True)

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


# --- the problem, prepared once per call ------------------------------------------------


def _workspace_parts(workspace: Any) -> tuple[Any, list[Any], Mapping[str, Any]]:
    bounds = getattr(workspace, "bounds", None)
    if bounds is None:
        raise GeometryError("the workspace has no bounds (a polytope of the state space)")
    obstacles = list(getattr(workspace, "obstacles", ()) or ())
    regions = getattr(workspace, "regions", None) or {}
    return bounds, obstacles, regions


@dataclass
class _Checker:
    """IfFeasible and the region tests, with the fixed directions' supports cached."""

    n: int
    tol: float
    contain: list[Halfspaces]  # sets must lie inside each of these (bounds, X)
    avoid: list[Halfspaces]  # closed-disjoint from these (other regions)
    obstacles: list[Halfspaces]  # interior-disjoint from these
    cells: list[Halfspaces] = field(default_factory=list)  # inside one of these, if any
    lps: int = 0
    dirs: FloatArray = field(init=False)
    slices: dict[str, slice] = field(init=False)

    def __post_init__(self) -> None:
        blocks: list[FloatArray] = []
        self.slices = {}
        pos = 0

        def add(key: str, D: FloatArray) -> None:
            nonlocal pos
            blocks.append(D)
            self.slices[key] = slice(pos, pos + D.shape[0])
            pos += D.shape[0]

        for i, H in enumerate(self.contain):
            add(f"c{i}", H.A)
        for i, H in enumerate(self.avoid):
            add(f"r{i}", -H.A)
        for i, H in enumerate(self.obstacles):
            add(f"o{i}", -H.A)
        for i, H in enumerate(self.cells):
            add(f"f{i}", H.A)
        self.dirs = np.vstack(blocks) if blocks else np.zeros((0, self.n))

    # A set S with precomputed supports h (over self.dirs) meets H ...
    def _separated(
        self, S: UncertainSet, H: Halfspaces, h_neg: FloatArray, x_hat: FloatArray, closed: bool
    ) -> bool | None:
        """True: certainly separated; False: certainly meeting; None: undecided."""
        # min_S a_i x = -h(-a_i); separated if it exceeds b_i (closed) or reaches it
        # (interior only).
        low = -h_neg
        if closed:
            if np.any(low > H.b + self.tol):
                return True
            if np.all(H.A @ x_hat <= H.b):
                return False
        else:
            if np.any(low >= H.b - self.tol):
                return True
            if np.all(H.A @ x_hat < H.b - self.tol):
                return False
        if H.p == 2 and H.vertices is not None and not S.parts:
            return _separated_planar(S, H, self.tol, closed)
        if H.vertices is not None and H.center is not None:
            d = np.zeros(self.n)
            d[: H.p] = x_hat[: H.p] - H.center
            nrm = float(np.linalg.norm(d))
            if nrm > 0:
                d /= nrm
                h_H = float(np.max(H.vertices @ d[: H.p]))
                lo = -S.support(-d)
                if (closed and lo > h_H + self.tol) or (not closed and lo >= h_H - self.tol):
                    return True
        return None

    def meets(
        self, S: UncertainSet, H: Halfspaces, h_neg: FloatArray, x_hat: FloatArray, *, closed: bool
    ) -> bool:
        sep = self._separated(S, H, h_neg, x_hat, closed)
        if sep is not None:
            return not sep
        self.lps += 1
        depth = S.depth_into(H)
        return depth >= -self.tol if closed else depth > self.tol

    def feasible(self, sets: list[UncertainSet], x_hats: FloatArray, H: FloatArray) -> str | None:
        """None if every set is inside ``X_ij``; otherwise the rejection reason.

        ``H[l]`` are the supports of ``sets[l]`` over ``self.dirs``.
        """
        for i, C in enumerate(self.contain):
            if np.any(H[:, self.slices[f"c{i}"]] > C.b + self.tol):
                return "outside the bounds" if i == 0 else "outside the state constraint"
        if self.cells:
            inside = np.zeros(H.shape[0], dtype=bool)
            for i, C in enumerate(self.cells):
                inside |= np.all(H[:, self.slices[f"f{i}"]] <= C.b + self.tol, axis=1)
            if not np.all(inside):
                return "outside the free cells"
        for l, S in enumerate(sets):
            for i, R in enumerate(self.avoid):
                if self.meets(S, R, H[l, self.slices[f"r{i}"]], x_hats[l], closed=True):
                    return f"meets region {R.name}"
            for i, O in enumerate(self.obstacles):
                if self.meets(S, O, H[l, self.slices[f"o{i}"]], x_hats[l], closed=False):
                    return f"meets obstacle {O.name}"
        return None


def _separated_planar(S: UncertainSet, H: Halfspaces, tol: float, closed: bool) -> bool:
    """Exact test for a zonotope ``S`` and a cylinder over a polygon ``H`` (2 leading axes).

    ``S`` meets ``H`` iff the projection of ``S`` on the two axes meets the polygon, and
    two convex polygons are disjoint iff an edge normal of one of them separates them.
    The polygon's normals were tried already; a zonotope's edge normals are the normals
    of its generators.
    """
    assert H.vertices is not None
    Gp = S.G[:2, :]
    N = np.stack([-Gp[1], Gp[0]], axis=1)
    nrm = np.linalg.norm(N, axis=1)
    N = N[nrm > 1e-12] / nrm[nrm > 1e-12, None]
    if N.shape[0] == 0:
        return False
    mid = N @ S.c[:2]
    rad = np.abs(N @ Gp).sum(axis=1)
    proj = H.vertices @ N.T  # (nv, k)
    lo_h, hi_h = proj.min(axis=0), proj.max(axis=0)
    if closed:
        sep = (mid + rad < lo_h - tol) | (mid - rad > hi_h + tol)
    else:
        sep = (mid + rad <= lo_h + tol) | (mid - rad >= hi_h - tol)
    return bool(np.any(sep))


def _drop_implied(H: Halfspaces, bounds: Halfspaces, n: int) -> Halfspaces:
    from scipy.optimize import linprog

    keep = []
    for a, b in zip(H.A, H.b, strict=True):
        res = linprog(-a, A_ub=bounds.A, b_ub=bounds.b, bounds=[(None, None)] * n, method="highs")
        keep.append(not (res.status == 0 and -res.fun <= b + 1e-12))
    if all(keep) or not any(keep):
        return H
    idx = np.flatnonzero(keep)
    base = _Rows(H.A[idx], H.b[idx])
    return as_halfspaces(base, n, name=H.name)


@dataclass(frozen=True, eq=False)
class _Rows:
    A: FloatArray
    b: FloatArray

    @property
    def dim(self) -> int:
        return int(self.A.shape[1])


def _initial_center(initial_set: Any, X0: UncertainSet) -> FloatArray:
    if not X0.parts:  # a box: its centre is a Chebyshev centre
        return X0.c.copy()
    if hasattr(initial_set, "chebyshev_center"):
        c, _ = initial_set.chebyshev_center()
        return np.asarray(c, dtype=float)
    return X0.c.copy()


def _lp_box(H: Halfspaces, n: int) -> tuple[FloatArray | None, FloatArray | None]:
    """The bounding box of ``{A x <= b}`` by 2 n linear programs (None if unbounded)."""
    from scipy.optimize import linprog

    lo = np.empty(n)
    hi = np.empty(n)
    for i in range(n):
        for sign, arr in ((1.0, hi), (-1.0, lo)):
            c = np.zeros(n)
            c[i] = -sign
            res = linprog(c, A_ub=H.A, b_ub=H.b, bounds=[(None, None)] * n, method="highs")
            if res.status != 0:
                return None, None
            arr[i] = sign * -res.fun
    return lo, hi


def _sampler(
    rng: np.random.Generator,
    bounds: Halfspaces,
    n: int,
    free: Any,
    params: RRTParams,
    target: Halfspaces,
) -> tuple[Any, FloatArray, FloatArray]:
    lo, hi = _lp_box(bounds, n)
    if lo is None or hi is None:
        raise GeometryError(
            "the workspace bounds must be a bounded polytope of the state space; add "
            "bounds for every state coordinate"
        )
    # goal-biased samples come from the bounding box of (target and bounds)
    both = Halfspaces(np.vstack([bounds.A, target.A]), np.concatenate([bounds.b, target.b]))
    t_lo, t_hi = _lp_box(both, n)
    if t_lo is None or t_hi is None:
        t_lo, t_hi = lo, hi

    def draw(box_lo: FloatArray, box_hi: FloatArray, accept: Any) -> FloatArray | None:
        for _ in range(params.max_sample_tries):
            x = rng.uniform(box_lo, box_hi)
            if accept(x):
                return x
        return None

    def sample() -> FloatArray | None:
        if params.goal_bias > 0 and rng.random() < params.goal_bias:
            return draw(t_lo, t_hi, lambda x: free(x) and target.contains(x, tol=0.0))
        return draw(lo, hi, free)

    return sample, lo, hi


def find_transition(
    system: LinearSystem,
    workspace: Any,
    source: str,
    target: str,
    K: ArrayLike,
    params: RRTParams | None = None,
    seed: int | np.random.Generator | None = 0,
    initial_set: Any = None,
    target_set: Any = None,
    *,
    recheck: bool = True,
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
    initial_set : polytope, optional
        ``X_0``, the set of initial states the transition must handle. Defaults to the
        source region, which must then be a bounded polytope of the state space; for a
        position region of a larger state pass, e.g., the region times a velocity box.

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
    A, B = system.A, system.B
    n, m = system.n, system.m
    K_ = as_matrix(K, "K", rows=m, cols=n, context=f"(K is m x n = {m}x{n}, u = K x)")
    bounds_p, obstacles_p, regions = _workspace_parts(workspace)
    for role, name in (("source", source), ("target", target)):
        if name not in regions:
            known = ", ".join(sorted(regions)) or "none"
            raise GeometryError(
                f"{role} region {name!r} is not in the workspace (regions: {known})"
            )
    if source == target:
        raise GeometryError(f"source and target are the same region {source!r}; pick two regions")
    R_i = as_halfspaces(regions[source], n, name=source)
    R_j = as_halfspaces(regions[target], n, name=target)
    # FindTraj (18) asks for the last set inside T: the target region, or a smaller set
    # (e.g. the target's own initial set, so that transitions chain soundly)
    T_j = R_j if target_set is None else as_halfspaces(target_set, n, name=f"{target} (target set)")
    others = [
        as_halfspaces(P, n, name=str(name))
        for name, P in regions.items()
        if name not in (source, target)
    ]
    obstacles = [as_halfspaces(P, n, name=str(k)) for k, P in enumerate(obstacles_p)]
    contain = [as_halfspaces(bounds_p, n, name="bounds")]
    if system.X is not None:
        contain.append(as_halfspaces(system.X, n, name="X"))
    U = None if system.U is None else as_halfspaces(system.U, m, name="U")
    # Every set is checked inside the bounds first, so rows of a region or obstacle that
    # the bounds imply can go: the intersection with the set is the same (for interiors
    # the test only gets more conservative). A position box that spans the whole velocity
    # range becomes a cylinder over its position base, which has an exact planar test.
    others = [_drop_implied(R, contain[0], n) for R in others]
    obstacles = [_drop_implied(O, contain[0], n) for O in obstacles]
    cells = [
        as_halfspaces(C, n, name=f"cell {k}")
        for k, C in enumerate(getattr(workspace, "free_cells", ()) or ())
    ]
    checker = _Checker(
        n=n, tol=params.lp_tol, contain=contain, avoid=others, obstacles=obstacles, cells=cells
    )

    if initial_set is None:
        initial_set = regions[source]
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

    Lmax = params.L_max
    Apow, Gam, Phi = _uset.closed_loop_maps(A, B, K_, Lmax)
    Gpinv = np.stack([np.linalg.pinv(Gam[l]) for l in range(1, Lmax + 1)])  # (Lmax, m, n)
    explicit = params.sets == "explicit"
    if explicit:
        D = _uset.explicit_disturbance_sums(A, system.W, Lmax)
        X0 = _uset.explicit(X0)
    else:
        D = _uset.disturbance_sums(A, system.W, Lmax)
    dirs = checker.dirs
    # hD[l] = supports of D_l; DPhi[l] = rows (Phi_l^T d)^T for every fixed direction d
    hD = np.stack([Dl.support_many(dirs) for Dl in D])
    DPhi = np.einsum("kj,lji->lki", dirs, Phi)
    tgtA, tgtb = T_j.A, T_j.b
    TPhi = np.einsum("kj,lji->lki", tgtA, Phi)
    hDt = np.stack([Dl.support_many(tgtA) for Dl in D])

    # tree storage
    cap = params.N_max + 1
    states = np.empty((cap, n))
    parents = np.full(cap, -1, dtype=np.int64)
    inputs = np.zeros((cap, m))
    holds = np.zeros(cap, dtype=np.int64)
    times = np.zeros(cap, dtype=np.int64)
    comms = np.zeros(cap, dtype=np.int64)
    goal = np.zeros(cap, dtype=bool)
    devs: list[UncertainSet] = []
    states[0] = x_root
    devs.append(X0.translate(-x_root))
    size = 1
    rejections: Counter[str] = Counter()
    candidates = 0
    unreachable = 0

    def tree() -> RRTTree:
        return RRTTree(
            states[:size].copy(),
            parents[:size].copy(),
            inputs[:size].copy(),
            holds[:size].copy(),
            times[:size].copy(),
            comms[:size].copy(),
            goal[:size].copy(),
        )

    def result(
        found: bool, traj: Trajectory | None, reason: str, iters: int, certificate: Any = None
    ) -> TransitionResult:
        stats = RRTStats(
            iterations=iters,
            nodes=size,
            rejections=dict(rejections),
            candidates=candidates,
            unreachable=unreachable,
            lps=checker.lps,
            seconds=time.perf_counter() - t_start,
        )
        return TransitionResult(
            source, target, found, traj, stats, tree(), params, reason, certificate
        )

    # X_0 itself must be feasible (it is the first set of every path)
    h0 = X0.support_many(dirs)[None, :] if dirs.shape[0] else np.zeros((1, 0))
    why = checker.feasible([X0], x_root[None, :], h0)
    if why is None and not X0.subset_of(R_i, tol=params.lp_tol):
        why = f"the initial set is not inside region {source}"
    if why is not None:
        return result(False, None, f"the initial set is infeasible: {why}", 0)

    def free(x: FloatArray) -> bool:
        for C in contain:
            if not C.contains(x, tol=0.0):
                return False
        for R in others:
            if R.contains(x, tol=0.0):
                return False
        if cells and not any(C.contains(x, tol=0.0) for C in cells):
            return False
        return all(not np.all(O.A @ x < O.b) for O in obstacles)

    radii = np.broadcast_to(np.asarray(params.sample_radius, dtype=float), (n,))
    if np.ndim(params.sample_radius) and len(params.sample_radius) != n:  # type: ignore[arg-type]
        raise DimensionError(
            f"RRTParams.sample_radius has {len(params.sample_radius)} entries but the "  # type: ignore[arg-type]
            f"state has {n} coordinates; give one radius or one per coordinate"
        )
    sample, _, _ = _sampler(rng, contain[0], n, free, params, T_j)

    def path_trajectory(node: int) -> Trajectory:
        nodes = tree().path(node)
        comm_times = [0]
        seg_inputs = []
        xs = [states[0][None, :]]
        for _a, b_ in itertools.pairwise(nodes):
            L = int(holds[b_])
            comm_times.append(comm_times[-1] + L)
            seg = _uset.rollout(A, B, xs[-1][-1], inputs[b_], L)
            xs.append(seg[1:])
            seg_inputs.append(np.repeat(inputs[b_][None, :], L, axis=0))
        return Trajectory(
            source=source,
            target=target,
            states=np.vstack(xs),
            inputs=np.vstack(seg_inputs),
            comm_times=tuple(comm_times),
            K=K_,
            initial_set=initial_set,
            system=system,
        )

    certificates: dict[int, Any] = {}

    def accept(traj: Trajectory) -> bool:
        """IfReachable (24), then the independent re-check."""
        if not if_reachable(traj):
            return False
        if recheck:
            from ltlcomm.reach.certificate import certify

            report = certify(traj, workspace=workspace, target_set=target_set)
            certificates[id(traj)] = report
            if not report.ok:
                rejections["failed the re-check"] += 1
                return False
        return True

    def if_reachable(traj: Trajectory) -> bool:
        sets = traj.uncertain_sets()
        met = False
        for k, S in enumerate(sets):
            x = traj.states[k]
            if not met:
                met = checker.meets(S, R_j, S.support_many(-R_j.A), x, closed=True)
            if met and checker.meets(S, R_i, S.support_many(-R_i.A), x, closed=True):
                return False
        return True

    iters = 0
    for N in range(1, params.N_max + 1):
        iters = N
        x_samp = sample()
        if x_samp is None:
            rejections["no free sample"] += 1
            continue
        if params.sampling == "near":
            d2 = np.einsum("ij,ij->i", states[:size] - x_samp, states[:size] - x_samp)
            near = int(np.argmin(d2))
            # pull the sample into the ellipsoid of semi-axes sample_radius around it
            gap = float(np.linalg.norm((x_samp - states[near]) / radii))
            if gap > 1.0:
                x_samp = states[near] + (x_samp - states[near]) / gap
        d2 = np.einsum("ij,ij->i", states[:size] - x_samp, states[:size] - x_samp)
        p = int(np.argmin(d2))  # FindNearest (9); ties: the earliest node
        x_near = states[p]
        # Steer (10) for every L at once, then IfClose (12) in increasing L
        ends, us = steer(Apow, Gam, Gpinv, x_near, x_samp)
        L_opt = if_close(np.linalg.norm(ends - x_samp, axis=1), params.epsilon)
        u = us[L_opt - 1]
        # GenTraj and UncertainSets (14)
        xs = _uset.rollout(A, B, x_near, u, L_opt)
        E = devs[p]
        if U is not None:
            # every input u_hat + K (x - x_hat), x in the parent's set, must lie in U
            KE = E.affine_map(K_)
            if not np.all(u @ U.A.T + KE.support_many(U.A) <= U.b + params.lp_tol):
                rejections["input constraint"] += 1
                continue
        Y = DPhi[1 : L_opt + 1].reshape(-1, n)
        H = (xs[1:] @ dirs.T) + E.support_many(Y).reshape(L_opt, -1) + hD[1 : L_opt + 1]
        if explicit:
            child_devs = [
                _uset.explicit_sum(E.affine_map(Phi[l]), D[l]) for l in range(1, L_opt + 1)
            ]
        else:
            child_devs = [_uset.propagate(E, Phi[l], D[l]) for l in range(1, L_opt + 1)]
        child_sets = [dv.translate(xs[l + 1]) for l, dv in enumerate(child_devs)]
        why = checker.feasible(child_sets, xs[1:], H)
        if why is not None:
            rejections[why] += 1
            continue
        # a new node and its edge
        i = size
        states[i] = xs[-1]
        parents[i] = p
        inputs[i] = u
        holds[i] = L_opt
        times[i] = times[p] + L_opt
        comms[i] = comms[p] + 1
        devs.append(child_devs[-1])
        size += 1
        ht = xs[-1] @ tgtA.T + E.support_many(TPhi[L_opt]) + hDt[L_opt]
        if T_j.contains(xs[-1], tol=0.0) and np.all(ht <= tgtb):
            goal[i] = True
            candidates += 1
            if params.stop_when_found:
                traj = path_trajectory(i)
                if accept(traj):
                    return result(True, traj, "", iters, certificates.get(id(traj)))
                unreachable += 1

    # FindTraj (17)-(18): least M / k_M first; then UpdateTimes, GenAllTraj, IfReachable
    cands = [int(i) for i in np.flatnonzero(goal[:size])]
    cands.sort(key=lambda i: (Fraction(int(comms[i]), int(times[i])), int(times[i]), i))
    tried_unreachable = 0
    for i in cands:
        if params.stop_when_found:
            break  # every candidate was already tried as it appeared
        traj = path_trajectory(i)
        if accept(traj):
            unreachable += tried_unreachable
            return result(True, traj, "", iters, certificates.get(id(traj)))
        tried_unreachable += 1
    unreachable += tried_unreachable
    if candidates == 0:
        top = ", ".join(f"{k} ({v})" for k, v in rejections.most_common(3)) or "none"
        reason = (
            f"no node of the tree ({size} nodes after {iters} iterations) has its state and "
            f"uncertain set inside {target}; most frequent rejections: {top}. Try a larger "
            "N_max, sampling='near', a smaller L_max or a smaller disturbance set"
        )
    else:
        reason = (
            f"all {candidates} nodes inside {target} have root paths whose uncertain sets "
            f"meet {source} after meeting {target} (IfReachable (24) fails) or fail the "
            "independent re-check"
        )
    return result(False, None, reason, iters)
