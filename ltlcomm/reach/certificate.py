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
from dataclasses import dataclass
from typing import Any

import numpy as np

from ltlcomm.dynamics.system import LinearSystem
from ltlcomm.errors import CertificationError
from ltlcomm.reach.trajectory import Trajectory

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


def _lift(P: Any, n: int, exact: bool) -> Any:
    from ltlcomm.geometry import HPolytope

    A = np.asarray(P.A, dtype=object if exact else float)
    if A.shape[1] == n:
        return HPolytope(P.A, P.b, exact=exact) if exact else P
    pad = np.zeros((A.shape[0], n - A.shape[1]), dtype=A.dtype)
    return HPolytope(np.hstack([A, pad]), P.b, exact=exact)


def _frac(a: Any) -> np.ndarray:
    from ltlcomm.geometry._numbers import fraction_array

    return fraction_array(np.asarray(a))


def certify(
    traj: Trajectory,
    system: LinearSystem | None = None,
    workspace: Any = None,
    K: Any = None,
    initial_set: Any = None,
    *,
    exact: bool = False,
    target_set: Any = None,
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
        The bounds, obstacles and regions (required).
    exact : bool
        Compute in exact rational arithmetic (slow; a proof).
    target_set : polytope, optional
        A set the last uncertain set must also lie in (see
        :func:`~ltlcomm.reach.find_transition`).
    tol : float
        Slack of the float mode's comparisons (ignored with ``exact=True``).

    Returns
    -------
    CertificationReport
        One :class:`Check` per condition; ``report.ok`` and ``report.raise_if_failed()``.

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
    from ltlcomm.geometry import DisturbanceSums, HPolytope, ReachSet

    sys_ = traj.system if system is None else system
    K_ = traj.K if K is None else np.asarray(K, dtype=float)
    X0p = traj.initial_set if initial_set is None else initial_set
    if workspace is None:
        raise CertificationError("certify needs the workspace (bounds, obstacles, regions)")
    n, m = sys_.n, sys_.m
    checks: list[Check] = []
    src, dst = traj.source, traj.target

    def done() -> CertificationReport:
        return CertificationReport(src, dst, exact, tuple(checks))

    # --- the data ------------------------------------------------------------------
    X, U_ = traj.states, traj.inputs
    times = traj.comm_times
    shape_ok = X.shape == (traj.k_M + 1, n) and U_.shape == (traj.k_M, m) and K_.shape == (m, n)
    checks.append(
        Check(
            "shapes",
            shape_ok,
            f"states {X.shape}, inputs {U_.shape}, K {K_.shape} for n={n}, m={m}",
        )
    )
    if not shape_ok:
        return done()
    held_bad = [
        k
        for a, b in itertools.pairwise(times)
        for k in range(a + 1, b)
        if not np.array_equal(U_[k], U_[a])
    ]
    checks.append(
        Check(
            "inputs held between communications",
            not held_bad,
            "constant on every [k_m, k_{m+1})"
            if not held_bad
            else f"input changes without a communication at step {held_bad[0]}",
            held_bad[0] if held_bad else None,
        )
    )
    regions = workspace.regions
    if src not in regions or dst not in regions:
        checks.append(Check("regions", False, f"{src!r} or {dst!r} is not a workspace region"))
        return done()

    if exact:
        A = _frac(sys_.A)
        B = _frac(sys_.B)
        Kx = _frac(K_)
        Xs = _frac(X)
        Us = _frac(U_)
        defects = Xs[1:] - Xs[:-1] @ A.T - Us @ B.T
        scale = max(1.0, float(np.max(np.abs(X))))
        worst = max(abs(float(v)) for v in defects.ravel()) if defects.size else 0.0
    else:
        A, B, Kx, Xs, Us = sys_.A, sys_.B, K_, X, U_
        defects = Xs[1:] - Xs[:-1] @ A.T - Us @ B.T
        scale = max(1.0, float(np.max(np.abs(X))))
        worst = float(np.max(np.abs(defects))) if defects.size else 0.0
    dyn_ok = worst <= 1e-9 * scale
    checks.append(
        Check("nominal dynamics", dyn_ok, f"largest defect |x_(k+1) - A x_k - B u_k| = {worst:.3g}")
    )
    if not dyn_ok:
        return done()

    # --- the sets of (23), from scratch ----------------------------------------------
    R_i = _lift(regions[src], n, exact)
    R_j = _lift(regions[dst], n, exact)
    others = [(name, _lift(P, n, exact)) for name, P in regions.items() if name not in (src, dst)]
    obstacles = [_lift(O, n, exact) for O in workspace.obstacles]
    contain = [("bounds", _lift(workspace.bounds, n, exact))]
    if sys_.X is not None:
        contain.append(("the state constraint X", _lift(sys_.X, n, exact)))
    T_j = None if target_set is None else _lift(target_set, n, exact)
    X0p_ = _lift(X0p, n, exact) if isinstance(X0p, HPolytope) else X0p
    X0 = ReachSet.from_set(X0p_, exact=exact)
    W = sys_.W
    if W is None:
        W = HPolytope(np.vstack([np.eye(n), -np.eye(n)]), np.zeros(2 * n), exact=exact)
    elif exact:
        W = _lift(W, n, True)
    D = DisturbanceSums(A, W, exact=exact)
    zero = np.zeros(n, dtype=object) if exact else np.zeros(n)
    if exact:
        zero = _frac(zero)
    sets = [X0]
    for a, b in itertools.pairwise(times):
        Phi = np.eye(n, dtype=float)
        Phi = _frac(Phi) if exact else Phi
        power = Phi.copy()
        gamma = _frac(np.zeros((n, m))) if exact else np.zeros((n, m))
        drift = zero.copy()  # accumulated defect: sum_j A^{l-1-j} d_{a+j}
        base = sets[a]
        for l in range(1, b - a + 1):
            gamma = gamma + power @ B
            power = A @ power
            drift = A @ drift + defects[a + l - 1]
            Phi_l = power + gamma @ Kx
            # X_{a+l} = x_{a+l} + Phi_l (X_a - x_a) + D_l + drift
            S = base.affine_map(Phi_l, Xs[a + l] - Phi_l @ Xs[a] + drift).minkowski_sum(D[l])
            sets.append(S)

    def first_failure(pred: Any) -> int | None:
        for k, S in enumerate(sets):
            if not pred(S):
                return k
        return None

    kw: dict[str, Any] = {"exact": exact} if exact else {"tol": tol}

    ok0 = X0.subset_of(R_i, **kw)
    checks.append(
        Check(
            "X_0 inside the source region",
            bool(ok0),
            f"initial set inside {src}" if ok0 else f"initial set leaves {src}",
            0,
        )
    )
    for label, C in contain:
        k = first_failure(lambda S, C=C: S.subset_of(C, **kw))
        checks.append(
            Check(
                f"(C.2) inside {label}",
                k is None,
                f"all {len(sets)} sets inside {label}" if k is None else f"X_{k} leaves {label}",
                k,
            )
        )
    cells = [_lift(C, n, exact) for C in getattr(workspace, "free_cells", ()) or ()]
    if cells:
        k = first_failure(lambda S: any(S.subset_of(C, **kw) for C in cells))
        checks.append(
            Check(
                "(C.2) inside one free cell",
                k is None,
                f"each of the {len(sets)} sets lies in a free cell"
                if k is None
                else f"X_{k} lies in no single free cell",
                k,
            )
        )
    for name, R in others:
        k = first_failure(lambda S, R=R: S.disjoint_from(R, interior=False, **kw))
        checks.append(
            Check(
                f"(C.2) avoids region {name}",
                k is None,
                "no set meets it" if k is None else f"X_{k} meets region {name}",
                k,
            )
        )
    for idx, O in enumerate(obstacles):
        k = first_failure(lambda S, O=O: S.disjoint_from(O, interior=True, **kw))
        checks.append(
            Check(
                f"(C.2) avoids obstacle {idx}",
                k is None,
                "no set meets its interior"
                if k is None
                else f"X_{k} meets the interior of obstacle {idx}",
                k,
            )
        )
    if sys_.U is not None:
        Uset = sys_.U if not exact else _lift(sys_.U, m, True)
        bad = None
        for k0 in times[:-1]:
            # inputs u_hat + K (x - x_hat), x in X_{k0}
            Sk = sets[k0].affine_map(Kx, Us[k0] - Kx @ Xs[k0])
            if not Sk.subset_of(Uset, **kw):
                bad = k0
                break
        checks.append(
            Check(
                "inputs inside U",
                bad is None,
                "every feedback input inside U"
                if bad is None
                else f"the input at k = {bad} may leave U",
                bad,
            )
        )
    okM = sets[-1].subset_of(R_j, **kw)
    checks.append(
        Check(
            "(C.1) X_(k_M) inside the target region",
            bool(okM),
            f"X_{traj.k_M} inside {dst}" if okM else f"X_{traj.k_M} leaves {dst}",
            traj.k_M,
        )
    )
    if T_j is not None:
        okT = sets[-1].subset_of(T_j, **kw)
        checks.append(
            Check(
                "(C.1) X_(k_M) inside the target set",
                bool(okT),
                "inside" if okT else f"X_{traj.k_M} leaves the target set",
                traj.k_M,
            )
        )
    met = None
    back = None
    for k, S in enumerate(sets):
        if met is None and not S.disjoint_from(R_j, interior=False, **kw):
            met = k
        if met is not None and not S.disjoint_from(R_i, interior=False, **kw):
            back = k
            break
    checks.append(
        Check(
            "(C.3) no return to the source after meeting the target (24)",
            back is None,
            f"sets meet {dst} from k = {met} on and never {src} again"
            if back is None
            else f"X_{back} meets {src} after X_{met} met {dst}",
            back,
        )
    )
    return done()
