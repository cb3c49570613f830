"""The result of Algorithm 1 for one pair: a nominal trajectory and its communication times.

A :class:`Trajectory` holds what the paper's Algorithm 1 returns, ``k_{0:M}``,
``x_hat_{0:k_M}``, ``u_hat_{0:k_M-1}``, and recomputes the uncertain sets
``X_{0:k_M}`` of (23) on demand from the data it carries (the system, the gain and the
initial set), so a trajectory read back from JSON has the same sets.

Examples
--------
>>> from ltlcomm.dynamics import LinearSystem
>>> from ltlcomm.geometry import box
>>> from ltlcomm.reach import Trajectory
>>> sys = LinearSystem([[1.0]], [[1.0]], W=box([-0.1], [0.1]))
>>> t = Trajectory(source="a", target="b", states=[[0.0], [1.0], [2.0], [2.5]],
...                inputs=[[1.0], [1.0], [0.5]], comm_times=(0, 2, 3), K=[[-0.5]],
...                initial_set=box([-0.2], [0.2]), system=sys)
>>> t.M, t.k_M, t.holds, t.rate
(2, 3, (2, 1), Fraction(2, 3))

After the hold of 2 steps the feedback has cancelled the initial uncertainty
(``A^2 + Gamma_2 K = 1 - 2 * 0.5 = 0``); what is left is ``W + A W``:

>>> lo, hi = t.sets[2].bounding_box()
>>> round(float(lo[0]), 6), round(float(hi[0]), 6)
(1.8, 2.2)
>>> Trajectory.from_dict(t.to_dict()).states.tolist() == t.states.tolist()
True
"""

from __future__ import annotations

import itertools
from collections.abc import Mapping
from dataclasses import dataclass, field
from fractions import Fraction
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ltlcomm._json import JSONDict
from ltlcomm.dynamics.system import LinearSystem
from ltlcomm.errors import LinearSystemError, ParameterError, ParameterTypeError
from ltlcomm.reach import uset as _uset
from ltlcomm.reach.uset import HRep, UncertainSet

if TYPE_CHECKING:  # pragma: no cover
    from ltlcomm.geometry import HPolytope, LazySet

__all__ = ["TRAJECTORY_FORMAT", "Trajectory"]

TRAJECTORY_FORMAT = "ltlcomm.trajectory"
FloatArray = NDArray[np.float64]


def _poly_to_dict(P: object) -> JSONDict | None:
    if P is None:
        return None
    if not isinstance(P, HRep):
        raise ParameterTypeError(
            f"a trajectory's sets are written as H-polytopes (A, b); got a {type(P).__name__}"
        )
    return {
        "A": np.asarray(P.A, dtype=float).tolist(),
        "b": np.asarray(P.b, dtype=float).reshape(-1).tolist(),
    }


def _poly_from_dict(d: Mapping[str, Any] | None) -> HPolytope | None:
    if d is None:
        return None
    from ltlcomm.geometry import HPolytope

    return HPolytope(np.asarray(d["A"], dtype=float), np.asarray(d["b"], dtype=float))


def _readonly(a: ArrayLike, name: str, ndim: int) -> FloatArray:
    arr = np.array(a, dtype=float)
    if arr.ndim != ndim:
        raise LinearSystemError(f"Trajectory.{name} must be a {ndim}-D array, got {arr.shape}")
    arr.setflags(write=False)
    return arr


@dataclass(frozen=True, eq=False)
class Trajectory:
    """A certified-by-construction transition ``source -> target`` (Algorithm 1's output).

    Parameters
    ----------
    source, target : str
        The region names.
    states : array_like
        Shape (k_M + 1, n); the nominal states ``x_hat_0..x_hat_{k_M}`` ((22)).
    inputs : array_like
        Shape (k_M, m); the nominal inputs ``u_hat_0..u_hat_{k_M - 1}``, constant
        between communications.
    comm_times : sequence of int
        ``k_0 = 0 < k_1 < ... < k_M``; the plant communicates at ``k_0..k_{M-1}``.
    K : array_like
        Shape (m, n); the gain of the feedback ``u = K (x - x_hat) + u_hat`` at communication times.
    initial_set : polytope
        ``X_0``, the initial states covered.
    system : LinearSystem
        The plant (its ``W`` enters the sets).

    """

    source: str
    target: str
    states: FloatArray
    inputs: FloatArray
    comm_times: tuple[int, ...]
    K: FloatArray
    initial_set: LazySet
    system: LinearSystem
    _cache: dict[str, list[UncertainSet]] = field(default_factory=dict, repr=False, compare=False)

    def __post_init__(self) -> None:
        states = _readonly(self.states, "states", 2)
        inputs = _readonly(self.inputs, "inputs", 2)
        K = _readonly(self.K, "K", 2)
        times = tuple(int(k) for k in self.comm_times)
        if len(times) < 2 or times[0] != 0 or any(b <= a for a, b in itertools.pairwise(times)):
            raise LinearSystemError(
                f"comm_times must start at 0 and increase strictly, got {list(times)}"
            )
        k_M = times[-1]
        if states.shape[0] != k_M + 1 or inputs.shape[0] != k_M:
            raise LinearSystemError(
                f"a trajectory with k_M = {k_M} needs {k_M + 1} states and {k_M} inputs, "
                f"got {states.shape[0]} and {inputs.shape[0]}"
            )
        object.__setattr__(self, "states", states)
        object.__setattr__(self, "inputs", inputs)
        object.__setattr__(self, "K", K)
        object.__setattr__(self, "comm_times", times)

    @property
    def M(self) -> int:
        """The number of communications, the weight ``W1`` of the edge (30)."""
        return len(self.comm_times) - 1

    @property
    def k_M(self) -> int:
        """The number of time steps, the weight ``W2`` of the edge (30)."""
        return self.comm_times[-1]

    @property
    def holds(self) -> tuple[int, ...]:
        """The inter-communication times ``L_m = k_{m+1} - k_m`` ((29))."""
        return tuple(b - a for a, b in zip(self.comm_times, self.comm_times[1:], strict=False))

    @property
    def rate(self) -> Fraction:
        """``M / k_M`` as an exact fraction."""
        return Fraction(self.M, self.k_M)

    @property
    def comm_states(self) -> FloatArray:
        """The nominal states at the communication instants ``k_0..k_{M-1}``."""
        return self.states[list(self.comm_times[:-1])]

    def uncertain_sets(self) -> list[UncertainSet]:
        """The sets ``X_0..X_{k_M}`` of (23), recomputed from this trajectory's data."""
        if "sets" not in self._cache:
            X0 = UncertainSet.from_polytope(self.initial_set)
            self._cache["sets"] = _uset.path_sets(
                self.system.A,
                self.system.B,
                self.K,
                self.system.W,
                X0,
                self.states,
                self.comm_times,
            )
        return list(self._cache["sets"])

    @property
    def sets(self) -> tuple[UncertainSet, ...]:
        """The uncertain sets ``X_0..X_{k_M}`` (lazy sets with ``support``, ``contains``,
        ``bounding_box``)."""
        return tuple(self.uncertain_sets())

    # --- JSON ----------------------------------------------------------------------
    def to_dict(self) -> JSONDict:
        """A JSON-ready dict: the edge payload of the transition system.

        Floats are written as Python floats, whose JSON form reads back bit for bit.
        """
        s = self.system
        return {
            "format": TRAJECTORY_FORMAT,
            "version": 1,
            "source": self.source,
            "target": self.target,
            "M": self.M,
            "k_M": self.k_M,
            "comm_times": list(self.comm_times),
            "states": self.states.tolist(),
            "inputs": self.inputs.tolist(),
            "K": self.K.tolist(),
            "initial_set": _poly_to_dict(self.initial_set),
            "system": {
                "A": s.A.tolist(),
                "B": s.B.tolist(),
                "W": _poly_to_dict(s.W),
                "dt": s.dt,
            },
        }

    @classmethod
    def from_dict(cls, d: dict[str, Any]) -> Trajectory:
        """Read :meth:`to_dict`'s output back.

        Raises
        ------
        ParameterError
            If ``d`` is not a trajectory payload of a known version (a ``ValueError``).
        """
        if not isinstance(d, dict) or d.get("format") != TRAJECTORY_FORMAT:
            raise ParameterError(
                f"not a trajectory payload: expected format {TRAJECTORY_FORMAT!r}, got "
                f"{d.get('format') if isinstance(d, dict) else type(d).__name__!r}"
            )
        if d.get("version") != 1:
            raise ParameterError(f"unknown trajectory payload version {d.get('version')!r}")
        sd = d["system"]
        system = LinearSystem(
            sd["A"],
            sd["B"],
            _poly_from_dict(sd.get("W")),
            dt=sd.get("dt"),
            require_controllable=False,
        )
        initial_set = _poly_from_dict(d["initial_set"])
        if initial_set is None:
            raise ParameterError("trajectory payload: initial_set is missing")
        traj = cls(
            source=d["source"],
            target=d["target"],
            states=d["states"],
            inputs=d["inputs"],
            comm_times=tuple(d["comm_times"]),
            K=d["K"],
            initial_set=initial_set,
            system=system,
        )
        if d.get("M", traj.M) != traj.M or traj.k_M != d.get("k_M", traj.k_M):
            raise ParameterError("trajectory payload: M or k_M disagree with comm_times")
        return traj

    def summary(self) -> str:
        return (
            f"{self.source} -> {self.target}: M = {self.M} communications, "
            f"k_M = {self.k_M} steps, holds {list(self.holds)}"
        )
