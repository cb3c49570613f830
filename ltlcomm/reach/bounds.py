"""Lower bounds on the time steps of a transition, from the dynamics alone.

What Algorithm 1 certifies for the pair ``(R_i, R_j)`` implies a plain reachability fact.
Its trajectory starts at a nominal state ``x_0`` in the initial set ``X_0`` of ``R_i``
(the root is its centre); every uncertain set ``X_k`` (14), for ``k = 1..k_M``, lies in the
state constraint and the workspace bounds (IfFeasible (15)); every input the feedback can
produce, ``u_hat + K (x - x_hat)`` for ``x`` in the parent's set, lies in ``U``; and the last
nominal state lies in the target set (FindTraj (18)). The sets hold every realisation of
``x_{k+1} = A x_k + B u_k + w_k`` with ``w_k`` in ``W`` from ``X_0``, in particular the one
that starts at ``x_0`` and meets the disturbances ``w_k = w_bar`` for a fixed ``w_bar`` in
``W`` (``0`` when ``W`` holds it, which makes it the nominal trajectory itself). So for
``k = k_M`` the linear program

    find ``x_0`` in ``X_0``, ``u_0..u_{k-1}`` in ``U``, ``w_0..w_{k-1}`` in ``W`` with
    ``x_t`` in ``S`` (``t = 1..k``) and ``x_k`` in the target set,
    ``x_{t+1} = A x_t + B u_t + w_t``

(``S`` the state constraint intersected with the bounds) is feasible: the least ``k`` for
which it is, :func:`step_lower_bound`, is a lower bound on ``k_M``, and when no
``k <= N_max L_max`` works (a tree of ``N_max`` iterations holds each input at most
``L_max`` steps, so ``k_M <= N_max L_max``), no run of Algorithm 1 can find the pair. The
obstacles are left out (they make the set non-convex): leaving constraints out only makes
the bound smaller, never wrong.

The search is linear in ``k`` (feasibility is not monotone in ``k``: a double integrator
that must arrive at rest cannot always arrive one step later). Before each LP, a screen of
support functions without ``S`` (``min`` over the reachable set of each facet normal of the
target above the facet's offset) rules out a ``k`` at the cost of a few dot products; the
LP decides the rest. Every constraint is loosened by a tolerance, so a rounding error can
only lower the bound.

Examples
--------
A single integrator ``x+ = x + u``, ``|u| <= 1``, from ``[0, 1]`` to ``[5, 6]``: four steps
cover the gap of 4, fewer cannot.

>>> import numpy as np
>>> box = lambda lo, hi: (np.array([[1.0], [-1.0]]), np.array([hi, -lo]))
>>> b = step_lower_bound(np.eye(1), np.eye(1), box(0, 1), box(5, 6), k_max=50, U=box(-1, 1))
>>> b.steps, b.unreachable
(4, False)
>>> step_lower_bound(np.eye(1), np.eye(1), box(0, 1), box(5, 6), k_max=3, U=box(-1, 1))
StepBound(steps=None, k_max=3, checked=3, lps=0)
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from ltlcomm.errors import DimensionError, ParameterError, SolverError

__all__ = ["StepBound", "step_lower_bound"]

FloatArray = NDArray[np.float64]
Halfspaces = tuple[FloatArray, FloatArray]


@dataclass(frozen=True)
class StepBound:
    """The answer of :func:`step_lower_bound`.

    Parameters
    ----------
    steps : int or None
        The least ``k <= k_max`` whose LP is feasible (a lower bound on the steps of every
        certified trajectory); None when no ``k <= checked`` is.
    k_max : int
        The largest number of steps asked about (``N_max L_max`` for Algorithm 1).
    checked : int
        Every ``k <= checked`` was decided (``checked < k_max`` only when the LP budget ran
        out first).
    lps : int
        Linear programs solved (the screen decided the other ``k``).
    """

    steps: int | None
    k_max: int
    checked: int
    lps: int

    @property
    def unreachable(self) -> bool:
        """No ``k <= k_max`` steps can reach the target: the pair has no transition."""
        return self.steps is None and self.checked >= self.k_max

    @property
    def lower(self) -> int:
        """A lower bound on the steps (``checked + 1`` when no ``k`` was found)."""
        return self.steps if self.steps is not None else self.checked + 1

    def reason(self) -> str:
        """Why the pair is unreachable (for build.json), or why the bound is what it is."""
        if self.unreachable:
            return (
                f"unreachable by the input bound: no state of the source's initial set "
                f"reaches the target set in k <= {self.k_max} steps (N_max L_max) of "
                "x+ = A x + B u + w with u in U, w in W and every state in the state "
                "constraint"
            )
        if self.steps is None:
            return f"no k <= {self.checked} steps (LP budget spent before k_max = {self.k_max})"
        return f"at least {self.steps} steps"


def _check(hs: Halfspaces, n: int, name: str) -> Halfspaces:
    A = np.atleast_2d(np.asarray(hs[0], dtype=float))
    b = np.asarray(hs[1], dtype=float).reshape(-1)
    if A.shape[1] != n or A.shape[0] != b.size:
        raise DimensionError(
            f"step_lower_bound: {name} must be (A, b) with A of {n} columns and one b per "
            f"row, got shapes {A.shape} and {b.shape}"
        )
    return A, b


def _support(hs: Halfspaces | None, D: FloatArray) -> FloatArray:
    """Supports of ``{x : A x <= b}`` over the rows of D (inf where unbounded; all inf for
    None, an unconstrained set, except for zero directions)."""
    if hs is None:
        out = np.full(D.shape[0], np.inf)
        out[np.all(np.abs(D) <= 1e-12, axis=1)] = 0.0
        return out
    from ltlcomm.geometry import HPolytope

    return np.asarray(HPolytope(*hs).support_many(D), dtype=float)


def _point(hs: Halfspaces | None, n: int) -> FloatArray:
    """``0`` if the set holds it (or there is no set), else a point of it."""
    if hs is None or np.all(hs[1] >= 0):
        return np.zeros(n)
    from ltlcomm.geometry import HPolytope

    return np.asarray(HPolytope(*hs).chebyshev_center()[0], dtype=float)


class _Screen:
    """Supports of the reachable set ``A^k X_0 + sum_{s<k} A^s (B U + w_bar)`` over the
    target's facet normals, advanced one ``k`` at a time."""

    def __init__(
        self,
        A: FloatArray,
        B: FloatArray,
        X0: Halfspaces,
        target: Halfspaces,
        U: Halfspaces | None,
        w_bar: FloatArray,
    ) -> None:
        self.A, self.B, self.X0, self.U, self.w_bar = A, B, X0, U, w_bar
        self.T_A, self.T_b = target
        self.dirs = -self.T_A  # min a.x over the set = -support(-a)
        self.acc = np.zeros(self.dirs.shape[0])  # sum_{s<k} supports of A^s (B U + w_bar)
        self.V = self.dirs.copy()  # rows: (A^k)' d

    def separated(self, tol: float) -> bool:
        """Whether the set of the current ``k`` misses the target (then advance)."""
        h = _support(self.X0, self.V) + self.acc
        return bool(np.any(-h > self.T_b + tol))

    def advance(self) -> None:
        self.acc = self.acc + _support(self.U, self.V @ self.B) + self.V @ self.w_bar
        self.V = self.V @ self.A


def _lp_feasible(
    A: FloatArray,
    B: FloatArray,
    X0: Halfspaces,
    target: Halfspaces,
    U: Halfspaces | None,
    S: Halfspaces | None,
    w_bar: FloatArray,
    k: int,
    tol: float,
) -> bool:
    """Whether the LP of the module docstring is feasible for ``k`` steps (the
    disturbance fixed at ``w_bar``; variables ``x_0`` and ``u_0..u_{k-1}``)."""
    from ltlcomm.geometry.lp import solve_lp

    n, m = B.shape
    N = n + k * m
    # x_t = P_t z + c_t, z = (x_0, u_0, ..., u_{k-1})
    P = np.zeros((n, N))
    P[:, :n] = np.eye(n)
    c = np.zeros(n)
    rows, rhs = [X0[0] @ P], [X0[1] + tol]
    if U is not None:
        for t in range(k):
            block = np.zeros((U[0].shape[0], N))
            block[:, n + t * m : n + (t + 1) * m] = U[0]
            rows.append(block)
            rhs.append(U[1] + tol)
    for t in range(k):
        P = A @ P
        P[:, n + t * m : n + (t + 1) * m] += B
        c = A @ c + w_bar
        if S is not None:
            rows.append(S[0] @ P)
            rhs.append(S[1] - S[0] @ c + tol)
    rows.append(target[0] @ P)
    rhs.append(target[1] - target[0] @ c + tol)
    try:
        res = solve_lp(np.zeros(N), np.vstack(rows), np.concatenate(rhs))
    except SolverError:  # undecided: it cannot rule k out
        return True
    return res.status != "infeasible"


def step_lower_bound(
    A: FloatArray,
    B: FloatArray,
    initial: Halfspaces,
    target: Halfspaces,
    *,
    k_max: int,
    U: Halfspaces | None = None,
    X: Halfspaces | None = None,
    W: Halfspaces | None = None,
    tol: float = 1e-7,
    max_lps: int = 400,
) -> StepBound:
    """The least ``k <= k_max`` such that some state of ``initial`` can reach ``target`` in
    exactly ``k`` steps of ``x+ = A x + B u + w`` with ``u`` in ``U`` and every state in
    ``X`` (see the module docstring: a lower bound on the steps of every trajectory that
    Algorithm 1 certifies for the pair).

    Parameters
    ----------
    A, B : ndarray
        The discrete-time plant, ``n x n`` and ``n x m``.
    initial, target : (A, b)
        The source's initial set and the target set, ``{x : A x <= b}``.
    k_max : int
        The most steps to consider (``N_max L_max``).
    U, X, W : (A, b) or None
        The input constraint, the state constraint (with the workspace bounds), the
        disturbance set; None: none.
    tol : float
        Every constraint is loosened by this much (so rounding can only lower the bound).
    max_lps : int
        At most this many LPs; when they run out the answer has ``checked < k_max`` (a
        lower bound still, but not a proof of unreachability).

    Returns
    -------
    StepBound
    """
    A = np.atleast_2d(np.asarray(A, dtype=float))
    B = np.atleast_2d(np.asarray(B, dtype=float))
    n = A.shape[0]
    if A.shape != (n, n) or B.shape[0] != n:
        raise DimensionError(
            f"step_lower_bound: A must be n x n and B n x m, got {A.shape} and {B.shape}"
        )
    if isinstance(k_max, bool) or not isinstance(k_max, int | np.integer) or k_max < 1:
        raise ParameterError(f"step_lower_bound: k_max must be an integer >= 1, got {k_max!r}")
    X0 = _check(initial, n, "initial")
    T = _check(target, n, "target")
    Uh = None if U is None else _check(U, B.shape[1], "U")
    S = None if X is None else _check(X, n, "X")
    w_bar = _point(None if W is None else _check(W, n, "W"), n)
    screen = _Screen(A, B, X0, T, Uh, w_bar)
    lps = 0
    for k in range(1, int(k_max) + 1):
        screen.advance()
        if screen.separated(tol):
            continue
        if lps >= max_lps:
            return StepBound(None, int(k_max), k - 1, lps)
        lps += 1
        if _lp_feasible(A, B, X0, T, Uh, S, w_bar, k, tol):
            return StepBound(k, int(k_max), k, lps)
    return StepBound(None, int(k_max), int(k_max), lps)
