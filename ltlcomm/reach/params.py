"""The parameters of Algorithm 1 (the RRT with communication-aware steering).

Examples
--------
>>> from ltlcomm.reach import RRTParams
>>> p = RRTParams(L_max=10, N_max=200, epsilon=0.5, sampling="near")
>>> p.sample_radius
2.0
>>> RRTParams(L_max=0)
Traceback (most recent call last):
...
ltlcomm.errors.ParameterError: RRTParams.L_max must be an integer >= 1, got 0
"""

from __future__ import annotations

from dataclasses import asdict, dataclass
from typing import Any, Literal

from ltlcomm.errors import ParameterError

__all__ = ["RRTParams"]

Sampling = Literal["uniform", "near"]
GoalSampling = Literal["box", "direct"]


@dataclass(frozen=True)
class RRTParams:
    """Parameters of :func:`~ltlcomm.reach.find_transition`.

    Parameters
    ----------
    L_max : int
        The longest hold (inter-communication time steps) that Steer tries: Steer solves
        the least-squares problem (10) for every ``L = 1..L_max``.
    N_max : int
        The number of iterations of the tree-growing loop (lines 4-22 of Algorithm 1).
        Every iteration draws one sample; an iteration whose extension is infeasible adds
        no node.
    epsilon : float
        The threshold of IfClose (12): a hold ``L`` whose end point is within ``epsilon``
        of the sample replaces the current best even when it is not closer, so among
        the close-enough holds the *largest* ``L`` wins.
    sampling : {"uniform", "near"}
        How Sample draws ``x_samp``. ``"uniform"``: uniformly over the free space
        ``X_ij`` (rejection sampling in the bounding box of the workspace bounds), as in
        the paper. ``"near"``: draw a uniform point, then pull it to within
        ``sample_radius`` of its nearest tree node (the classic RRT step size). With
        uniform samples far away, IfClose picks ``L = L_max`` most of the time and such
        long holds are then infeasible (PAPER_NOTES point 8); ``"near"`` gives a useful
        mix of hold lengths.
    sample_radius : float or tuple of float
        The distance limit of ``sampling="near"``: one radius (Euclidean ball in the full
        state) or one per state coordinate (the semi-axes of an ellipsoid; e.g. a smaller
        radius for velocities than for positions keeps the samples' velocities coherent
        with their positions, which lets IfClose pick longer holds).
    goal_bias : float
        Probability that a sample is drawn in the target region instead (0 = the paper's
        algorithm; a common RRT heuristic that speeds up finding the target).
    goal_sampling : {"box", "direct"}
        How the goal-biased samples are drawn in the target set. ``"box"`` (default): by
        rejection from the target's bounding box, which works in low dimension but not
        in high (a simplex fills ~5e-6 of its bounding box at ``n = 10``, so the draws
        fail as ``"no free sample"``). ``"direct"``: uniformly in the target set itself,
        with Dirichlet(1, ..., 1) weights over a simplex's vertices, uniformly in a box,
        or by a hit-and-run walk in any other polytope (:mod:`ltlcomm.reach.sampling`).
    max_sample_tries : int
        Rejection-sampling attempts per sample before the iteration is counted as
        ``"no free sample"``.
    stop_when_found : bool
        Stop growing the tree at the first iteration after which a node certifies a
        transition (its state and set lie in the target, and the root path passes (24)).
        ``False`` (the paper): always run ``N_max`` iterations and then pick the path with
        the least ``M / k_M``.
    sets : {"lazy", "explicit"}
        How the uncertain sets are represented. ``"lazy"`` (default): a centre, zonotope
        generators and vertex summands with closed-form support functions (no vertex
        enumeration). ``"explicit"``: every set is a V-polytope, each Minkowski sum is
        formed by vertex enumeration and reduced by a convex hull (the approach of
        TuLiP/MPT), tested through its vertices and linear programs. Same answers up to
        rounding; it exists as the baseline of the benchmarks.
    lp_tol : float
        Tolerance of the linear programs that decide whether a set meets a region or an
        obstacle: a set counts as meeting a region when it comes within ``lp_tol`` of it
        (conservative), and as meeting an obstacle's interior when it enters it by more
        than ``lp_tol``.

    Raises
    ------
    ParameterError
        A parameter outside its range, naming it (a ``ValueError``).
    """

    L_max: int = 20
    N_max: int = 500
    epsilon: float = 0.5
    sampling: Sampling = "uniform"
    sample_radius: float | tuple[float, ...] = 2.0
    goal_bias: float = 0.0
    goal_sampling: GoalSampling = "box"
    max_sample_tries: int = 1000
    stop_when_found: bool = False
    sets: Literal["lazy", "explicit"] = "lazy"
    lp_tol: float = 1e-9

    def __post_init__(self) -> None:
        for name in ("L_max", "N_max", "max_sample_tries"):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, int) or value < 1:
                raise ParameterError(f"RRTParams.{name} must be an integer >= 1, got {value!r}")
        if not isinstance(self.epsilon, int | float) or not self.epsilon > 0:
            raise ParameterError(f"RRTParams.epsilon must be a number > 0, got {self.epsilon!r}")
        r = self.sample_radius
        if isinstance(r, list | tuple):
            if not r or not all(isinstance(v, int | float) and v > 0 for v in r):
                raise ParameterError(
                    "RRTParams.sample_radius must be a number > 0 or a non-empty tuple of "
                    f"numbers > 0, got {r!r}"
                )
            object.__setattr__(self, "sample_radius", tuple(float(v) for v in r))
        elif not isinstance(r, int | float) or isinstance(r, bool) or not r > 0:
            raise ParameterError(f"RRTParams.sample_radius must be a number > 0, got {r!r}")
        if not isinstance(self.goal_bias, int | float) or not 0 <= self.goal_bias < 1:
            raise ParameterError(f"RRTParams.goal_bias must be in [0, 1), got {self.goal_bias!r}")
        if self.sampling not in ("uniform", "near"):
            raise ParameterError(
                f"RRTParams.sampling must be 'uniform' or 'near', got {self.sampling!r}"
            )
        if self.goal_sampling not in ("box", "direct"):
            raise ParameterError(
                f"RRTParams.goal_sampling must be 'box' or 'direct', got {self.goal_sampling!r}"
            )
        if self.sets not in ("lazy", "explicit"):
            raise ParameterError(f"RRTParams.sets must be 'lazy' or 'explicit', got {self.sets!r}")
        if not isinstance(self.lp_tol, int | float) or not 0 <= self.lp_tol < 1:
            raise ParameterError(f"RRTParams.lp_tol must be in [0, 1), got {self.lp_tol!r}")

    def to_dict(self) -> dict[str, Any]:
        """The parameters as a JSON-ready dict (``RRTParams(**d)`` reads it back)."""
        return asdict(self)
