"""An independent re-check of conditions (C.1)-(C.3) for a trajectory.

:func:`certify` trusts nothing the search computed but the trajectory's data: the nominal
states and inputs and the communication times. It rebuilds every uncertain set of (23)
from scratch with :mod:`ltlcomm.geometry` (:class:`~ltlcomm.geometry.ReachSet`,
:class:`~ltlcomm.geometry.DisturbanceSums`), a different implementation from the search's
own arithmetic (:mod:`ltlcomm.reach.uset`), and checks

* the data: comm times ``0 = k_0 < ... < k_M``, inputs constant between communications,
  nominal states following ``x_{k+1} = A x_k + B u_k`` up to rounding;
* ``X_0`` inside ``R_i`` (the transition starts in the source);
* (C.2): every ``X_k`` inside the bounds (and the system's ``X``, and one of the
  workspace's free cells when it has them), disjoint from every
  other region (closed sets), not meeting the interior of any obstacle; every input the
  feedback can produce inside ``U`` when the system has one;
* (C.1): ``X_{k_M}`` inside ``R_j`` (and inside ``target_set`` when given);
* (C.3) through (24): once a set meets ``R_j``, no later set meets ``R_i``.

Rounding in the nominal states is not ignored: the defect
``d_k = x_{k+1} - A x_k - B u_k`` enters the sets as the translation it causes, so with
``exact=True`` (every number as a :class:`fractions.Fraction`, LPs in exact arithmetic)
the answer is a proof about the stored floating-point trajectory.
"""

from __future__ import annotations

import itertools
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, overload

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ltlcomm.dynamics.system import LinearSystem
from ltlcomm.errors import CertificationError, ParameterTypeError
from ltlcomm.reach.trajectory import Trajectory

if TYPE_CHECKING:  # pragma: no cover
    from ltlcomm.geometry import HPolytope, LazySet, ReachSet, Workspace

__all__ = ["CertificationReport", "Check", "certify"]


@dataclass(frozen=True)
class Check:
    """One checked condition: its name, the verdict, and where it failed first."""

    name: str
    ok: bool
    detail: str
    step: int | None = None


@dataclass(frozen=True)
class CertificationReport:
    """The verdict of :func:`certify`: ``ok`` iff every check passed."""

    source: str
    target: str
    exact: bool
    checks: tuple[Check, ...]

    @property
    def ok(self) -> bool:
        return all(c.ok for c in self.checks)

    @property
    def failures(self) -> tuple[Check, ...]:
        return tuple(c for c in self.checks if not c.ok)

    def __bool__(self) -> bool:
        return self.ok

    def summary(self) -> str:
        mode = "exact" if self.exact else "float"
        if self.ok:
            return f"{self.source} -> {self.target}: certified ({mode}, {len(self.checks)} checks)"
        lines = [f"{self.source} -> {self.target}: NOT certified ({mode})"]
        lines += [f"  {c.name}: {c.detail}" for c in self.failures]
        return "\n".join(lines)

    def raise_if_failed(self) -> None:
        """Raise :class:`~ltlcomm.errors.CertificationError` listing the failed checks."""
        if not self.ok:
            raise CertificationError(self.summary())


#: Matrices of floats, or of Fractions (``dtype=object``) in exact mode.
Matrix = NDArray[np.float64] | NDArray[np.object_]


def _lift(P: HPolytope, n: int, exact: bool) -> HPolytope:
    """``P`` (an H-polytope over the first ``p <= n`` coordinates) as an ``n``-D polytope."""
    from ltlcomm.geometry import HPolytope

    A = np.asarray(P.A, dtype=object if exact else float)
    if A.shape[1] == n:
        return HPolytope(P.A, P.b, exact=exact) if exact else P
    pad = np.zeros((A.shape[0], n - A.shape[1]), dtype=A.dtype)
    return HPolytope(np.hstack([A, pad]), P.b, exact=exact)


def _frac(a: ArrayLike) -> NDArray[np.object_]:
    from ltlcomm.geometry._numbers import fraction_array

    return fraction_array(np.asarray(a))


@dataclass
class _Certifier:
    """The checks of :func:`certify`, one method per condition, in the order run."""

    traj: Trajectory
    system: LinearSystem
    workspace: Workspace
    K: NDArray[np.float64]
    initial_set: LazySet
    exact: bool
    target_set: HPolytope | None
    tol: float
    checks: list[Check] = field(default_factory=list)

    def report(self) -> CertificationReport:
        return CertificationReport(
            self.traj.source, self.traj.target, self.exact, tuple(self.checks)
        )

    def subset(self, S: LazySet, H: HPolytope) -> bool:
        if self.exact:
            return bool(S.subset_of(H, exact=True))
        return bool(S.subset_of(H, tol=self.tol))

    def disjoint(self, S: LazySet, H: HPolytope, *, interior: bool) -> bool:
        if self.exact:
            return bool(S.disjoint_from(H, interior=interior, exact=True))
        return bool(S.disjoint_from(H, interior=interior, tol=self.tol))

    # --- the data ------------------------------------------------------------------
    def check_data(self) -> bool:
        """Shapes, and inputs held constant between communications."""
        X, U_, K_ = self.traj.states, self.traj.inputs, self.K
        n, m = self.system.n, self.system.m
        ok = X.shape == (self.traj.k_M + 1, n) and U_.shape == (self.traj.k_M, m)
        ok = ok and K_.shape == (m, n)
        detail = f"states {X.shape}, inputs {U_.shape}, K {K_.shape} for n={n}, m={m}"
        self.checks.append(Check("shapes", ok, detail))
        if not ok:
            return False
        held_bad = [
            k
            for a, b in itertools.pairwise(self.traj.comm_times)
            for k in range(a + 1, b)
            if not np.array_equal(U_[k], U_[a])
        ]
        self.checks.append(
            Check(
                "inputs held between communications",
                not held_bad,
                "constant on every [k_m, k_{m+1})"
                if not held_bad
                else f"input changes without a communication at step {held_bad[0]}",
                held_bad[0] if held_bad else None,
            )
        )
        return True

    def arrays(self) -> tuple[Matrix, Matrix, Matrix, Matrix, Matrix, Matrix]:
        """``A, B, K``, the states, the inputs and the defects ``x_(k+1) - A x_k - B u_k``
        (Fractions in exact mode)."""
        sys_ = self.system
        arrays: list[Matrix] = [sys_.A, sys_.B, self.K, self.traj.states, self.traj.inputs]
        if self.exact:
            arrays = [_frac(a) for a in arrays]
        A, B, Kx, Xs, Us = arrays
        return A, B, Kx, Xs, Us, Xs[1:] - Xs[:-1] @ A.T - Us @ B.T

    def check_dynamics(self, defects: Matrix) -> bool:
        X = self.traj.states
        scale = max(1.0, float(np.max(np.abs(X))))
        if self.exact:
            worst = max(abs(float(v)) for v in defects.ravel()) if defects.size else 0.0
        else:
            worst = float(np.max(np.abs(defects))) if defects.size else 0.0
        ok = worst <= 1e-9 * scale
        detail = f"largest defect |x_(k+1) - A x_k - B u_k| = {worst:.3g}"
        self.checks.append(Check("nominal dynamics", ok, detail))
        return ok

    # --- GenAllTraj (23), from scratch ------------------------------------------------
    def gen_all_sets(
        self, A: Matrix, B: Matrix, Kx: Matrix, Xs: Matrix, defects: Matrix
    ) -> list[ReachSet]:
        """``X_0..X_(k_M)``: ``X_(a+l) = x_(a+l) + Phi_l (X_a - x_a) + D_l + drift``."""
        from ltlcomm.geometry import DisturbanceSums, HPolytope, ReachSet

        n, m, exact = self.system.n, self.system.m, self.exact
        X0p = self.initial_set
        X0p_ = _lift(X0p, n, exact) if isinstance(X0p, HPolytope) else X0p
        W = self.system.W
        if W is None:
            W = HPolytope(np.vstack([np.eye(n), -np.eye(n)]), np.zeros(2 * n), exact=exact)
        elif exact:
            W = _lift(W, n, True)
        D = DisturbanceSums(A, W, exact=exact)
        zero = _frac(np.zeros(n)) if exact else np.zeros(n)
        sets: list[ReachSet] = [ReachSet.from_set(X0p_, exact=exact)]
        for a, b in itertools.pairwise(self.traj.comm_times):
            power = _frac(np.eye(n)) if exact else np.eye(n, dtype=float)
            gamma = _frac(np.zeros((n, m))) if exact else np.zeros((n, m))
            drift = zero.copy()  # accumulated defect: sum_j A^{l-1-j} d_{a+j}
            base = sets[a]
            for l in range(1, b - a + 1):
                gamma = gamma + power @ B
                power = A @ power
                drift = A @ drift + defects[a + l - 1]
                Phi_l = power + gamma @ Kx
                S = base.affine_map(Phi_l, Xs[a + l] - Phi_l @ Xs[a] + drift)
                sets.append(S.minkowski_sum(D[l]))
        return sets

    # --- the conditions ---------------------------------------------------------------
    def first(self, sets: Sequence[LazySet], pred: Callable[[LazySet], bool]) -> int | None:
        """The first ``k`` whose set fails ``pred`` (None: all pass)."""
        return next((k for k, S in enumerate(sets) if not pred(S)), None)

    def first_outside(self, sets: Sequence[LazySet], H: HPolytope) -> int | None:
        return self.first(sets, lambda S: self.subset(S, H))

    def first_meeting(self, sets: Sequence[LazySet], H: HPolytope, interior: bool) -> int | None:
        return self.first(sets, lambda S: self.disjoint(S, H, interior=interior))

    def check_source(self, X0: ReachSet, R_i: HPolytope) -> None:
        ok = self.subset(X0, R_i)
        src = self.traj.source
        detail = f"initial set inside {src}" if ok else f"initial set leaves {src}"
        self.checks.append(Check("X_0 inside the source region", ok, detail, 0))

    def check_free_space(self, sets: list[ReachSet], others: list[tuple[str, HPolytope]]) -> None:
        """(C.2): inside the bounds (and X, and one free cell), away from every other
        region and from the obstacles' interiors."""
        n, exact, ws, N = self.system.n, self.exact, self.workspace, len(sets)
        contain = [("bounds", _lift(ws.bounds, n, exact))]
        if self.system.X is not None:
            contain.append(("the state constraint X", _lift(self.system.X, n, exact)))
        for label, C in contain:
            k = self.first_outside(sets, C)
            detail = f"all {N} sets inside {label}" if k is None else f"X_{k} leaves {label}"
            self.checks.append(Check(f"(C.2) inside {label}", k is None, detail, k))
        cells = [_lift(C, n, exact) for C in getattr(ws, "free_cells", ()) or ()]
        if cells:
            k = self.first(sets, lambda S: any(self.subset(S, C) for C in cells))
            detail = (
                f"each of the {N} sets lies in a free cell"
                if k is None
                else f"X_{k} lies in no single free cell"
            )
            self.checks.append(Check("(C.2) inside one free cell", k is None, detail, k))
        for name, R in others:
            k = self.first_meeting(sets, R, False)
            detail = "no set meets it" if k is None else f"X_{k} meets region {name}"
            self.checks.append(Check(f"(C.2) avoids region {name}", k is None, detail, k))
        for idx, O in enumerate(_lift(O, n, exact) for O in ws.obstacles):
            k = self.first_meeting(sets, O, True)
            detail = (
                "no set meets its interior"
                if k is None
                else f"X_{k} meets the interior of obstacle {idx}"
            )
            self.checks.append(Check(f"(C.2) avoids obstacle {idx}", k is None, detail, k))

    def check_inputs(self, sets: list[ReachSet], Kx: Matrix, Xs: Matrix, Us: Matrix) -> None:
        """Every input ``u_hat + K (x - x_hat)``, ``x`` in ``X_(k_m)``, inside ``U``."""
        U = self.system.U
        if U is None:
            return
        Uset = _lift(U, self.system.m, True) if self.exact else U
        bad = None
        for k0 in self.traj.comm_times[:-1]:
            if not self.subset(sets[k0].affine_map(Kx, Us[k0] - Kx @ Xs[k0]), Uset):
                bad = k0
                break
        detail = (
            "every feedback input inside U"
            if bad is None
            else f"the input at k = {bad} may leave U"
        )
        self.checks.append(Check("inputs inside U", bad is None, detail, bad))

    def check_target(self, last: ReachSet, R_j: HPolytope) -> None:
        """(C.1): ``X_(k_M)`` inside the target region (and the target set)."""
        k_M, dst = self.traj.k_M, self.traj.target
        ok = self.subset(last, R_j)
        detail = f"X_{k_M} inside {dst}" if ok else f"X_{k_M} leaves {dst}"
        self.checks.append(Check("(C.1) X_(k_M) inside the target region", ok, detail, k_M))
        if self.target_set is not None:
            ok = self.subset(last, _lift(self.target_set, self.system.n, self.exact))
            detail = "inside" if ok else f"X_{k_M} leaves the target set"
            self.checks.append(Check("(C.1) X_(k_M) inside the target set", ok, detail, k_M))

    def check_if_reachable(self, sets: list[ReachSet], R_i: HPolytope, R_j: HPolytope) -> None:
        """(C.3) through IfReachable (24): no set meets ``R_i`` after one met ``R_j``."""
        src, dst = self.traj.source, self.traj.target
        met = None
        back = None
        for k, S in enumerate(sets):
            if met is None and not self.disjoint(S, R_j, interior=False):
                met = k
            if met is not None and not self.disjoint(S, R_i, interior=False):
                back = k
                break
        detail = (
            f"sets meet {dst} from k = {met} on and never {src} again"
            if back is None
            else f"X_{back} meets {src} after X_{met} met {dst}"
        )
        name = "(C.3) no return to the source after meeting the target (24)"
        self.checks.append(Check(name, back is None, detail, back))

    def run(self) -> CertificationReport:
        if not self.check_data():
            return self.report()
        regions, src, dst = self.workspace.regions, self.traj.source, self.traj.target
        if src not in regions or dst not in regions:
            detail = f"{src!r} or {dst!r} is not a workspace region"
            self.checks.append(Check("regions", False, detail))
            return self.report()
        A, B, Kx, Xs, Us, defects = self.arrays()
        if not self.check_dynamics(defects):
            return self.report()
        n, exact = self.system.n, self.exact
        R_i, R_j = _lift(regions[src], n, exact), _lift(regions[dst], n, exact)
        others = [(nm, _lift(P, n, exact)) for nm, P in regions.items() if nm not in (src, dst)]
        sets = self.gen_all_sets(A, B, Kx, Xs, defects)
        self.check_source(sets[0], R_i)
        self.check_free_space(sets, others)
        self.check_inputs(sets, Kx, Xs, Us)
        self.check_target(sets[-1], R_j)
        self.check_if_reachable(sets, R_i, R_j)
        return self.report()


@overload
def certify(
    traj: Trajectory,
    system: LinearSystem | None,
    workspace: Workspace,
    K: ArrayLike | None = None,
    initial_set: LazySet | None = None,
    *,
    exact: bool = False,
    target_set: HPolytope | None = None,
    tol: float = 1e-9,
) -> CertificationReport: ...


@overload
def certify(
    traj: Trajectory,
    *,
    workspace: Workspace,
    system: LinearSystem | None = None,
    K: ArrayLike | None = None,
    initial_set: LazySet | None = None,
    exact: bool = False,
    target_set: HPolytope | None = None,
    tol: float = 1e-9,
) -> CertificationReport: ...


def certify(
    traj: Trajectory,
    system: LinearSystem | None = None,
    workspace: Workspace | None = None,
    K: ArrayLike | None = None,
    initial_set: LazySet | None = None,
    *,
    exact: bool = False,
    target_set: HPolytope | None = None,
    tol: float = 1e-9,
) -> CertificationReport:
    """Re-check (C.1)-(C.3) for ``traj`` from its data alone.

    Parameters
    ----------
    traj : Trajectory
        The nominal states and inputs and the communication times to check.
    system, K, initial_set
        The plant, the gain and ``X_0``; default to those the trajectory carries.
    workspace : Workspace
        The bounds, obstacles and regions (required; by keyword or as the third
        argument).
    exact : bool
        Compute in exact rational arithmetic (slow; a proof).
    target_set : LazySet, optional
        A set the last uncertain set must also lie in (see
        :func:`~ltlcomm.reach.find_transition`).
    tol : float
        Slack of the float mode's comparisons (ignored with ``exact=True``).

    Returns
    -------
    CertificationReport
        One :class:`Check` per condition; ``report.ok`` and ``report.raise_if_failed()``.

    Raises
    ------
    ParameterTypeError
        No workspace given.

    Examples
    --------
    A 1-D plant that moves right by 1 per step from [0, 1] to the region [3, 5]:

    >>> from ltlcomm.dynamics import LinearSystem
    >>> from ltlcomm.geometry import Workspace, box
    >>> from ltlcomm.reach import Trajectory, certify
    >>> sys = LinearSystem([[1.0]], [[1.0]], W=box([-0.1], [0.1]))
    >>> ws = Workspace(box([-1], [6]), regions={"a": box([0], [1]), "b": box([3], [5])})
    >>> t = Trajectory("a", "b", states=[[0.5], [1.5], [2.5], [3.5], [4.0]],
    ...                inputs=[[1.0]] * 3 + [[0.5]], comm_times=(0, 3, 4), K=[[-0.5]],
    ...                initial_set=box([0], [1]), system=sys)
    >>> report = certify(t, workspace=ws)
    >>> report.ok
    True
    >>> certify(t, workspace=ws, exact=True).ok
    True
    """
    if workspace is None:
        raise ParameterTypeError(
            "certify needs the workspace (bounds, obstacles, regions): pass workspace=..."
        )
    return _Certifier(
        traj,
        traj.system if system is None else system,
        workspace,
        traj.K if K is None else np.asarray(K, dtype=float),
        traj.initial_set if initial_set is None else initial_set,
        exact,
        target_set,
        tol,
    ).run()
