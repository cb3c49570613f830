"""The high-level controller: a plan of T as a sequence of T's trajectories (Section 5.1).

A plan is a run ``prefix . cycle^omega`` of the transition system T; each edge of T carries
the trajectory that Algorithm 1 found for it (nominal states ``x̂_0..x̂_{k_M}``, inputs
``û_0..û_{k_M-1}``, communication instants ``k_0..k_M``). The low-level controller executes
these trajectories one after another: the prefix edges once, then the cycle edges over and
over, as in (38)-(45).

Every trajectory starts from the Chebyshev center of its source region, with the whole
region (times a velocity box, if the problem says so) as its initial set; it was certified
for *any* state of that set. At the junction of two edges the controller therefore uses the
new trajectory's own ``x̂_0`` in (46), not the previous trajectory's end point: (38) writes
the sequences back to back, but the guarantee of Lemma 1 is about ``x - x̂_0`` of the
trajectory being executed.

Examples
--------
>>> import numpy as np
>>> from types import SimpleNamespace as NS
>>> from ltlcomm.control.highlevel import Segment, schedule
>>> seg = Segment("R1", "R2", np.zeros((5, 2)), np.zeros((4, 1)), (0, 3, 4))
>>> seg.steps, seg.communications, seg.holds
(4, 2, (3, 1))
>>> edge = lambda s, d: NS(src=s, dst=d, w1=2, w2=4,
...     payload=Segment(s, d, np.zeros((5, 2)), np.zeros((4, 1)), (0, 3, 4)))
>>> plan = NS(prefix=("R4",), cycle=("R1", "R2"), prefix_edges=(edge("R4", "R1"),),
...           cycle_edges=(edge("R1", "R2"), edge("R2", "R1")))
>>> sch = schedule(plan)
>>> sch.prefix_steps, sch.cycle_steps, sch.cycle_communications
(4, 8, 4)
>>> [(s.source, s.target) for _, s in sch.segments(periods=2)]
[('R4', 'R1'), ('R1', 'R2'), ('R2', 'R1'), ('R1', 'R2'), ('R2', 'R1')]
"""

from __future__ import annotations

import itertools
from collections.abc import Iterator, Mapping, Sequence
from dataclasses import dataclass
from fractions import Fraction
from typing import TYPE_CHECKING, Protocol, TypeVar, runtime_checkable

import numpy as np
from numpy.typing import NDArray

from ltlcomm.errors import SimulationError

if TYPE_CHECKING:  # pragma: no cover
    from ltlcomm.reach import Trajectory
    from ltlcomm.synthesis import NoPlan

__all__ = ["Schedule", "Segment", "schedule", "segment_from_edge"]

_T = TypeVar("_T")


@dataclass(frozen=True, eq=False)
class Segment:
    """One edge of T as the low-level controller executes it."""

    source: str
    """The region (state of T) the edge leaves."""
    target: str
    """The region the edge enters."""
    states: NDArray[np.float64]
    """``(k_M + 1, n)`` nominal states ``x̂_0 .. x̂_{k_M}`` of (22)."""
    inputs: NDArray[np.float64]
    """``(k_M, m)`` nominal inputs ``û_0 .. û_{k_M - 1}`` (held between communications)."""
    comm_times: tuple[int, ...]
    """``k_0 = 0 < k_1 < ... < k_M``: the plant communicates at ``k_0 .. k_{M-1}``;
    ``k_M`` is the arrival, where the next edge's ``k_0`` takes over."""

    def __post_init__(self) -> None:
        states = np.atleast_2d(np.asarray(self.states, dtype=float))
        inputs = np.asarray(self.inputs, dtype=float)
        if inputs.ndim == 1:
            inputs = inputs.reshape(-1, 1)
        times = tuple(int(k) for k in self.comm_times)
        where = f"the trajectory {self.source} -> {self.target}"
        if len(times) < 2 or times[0] != 0 or any(b <= a for a, b in _pairs(times)):
            raise SimulationError(
                f"{where} has communication times {list(times)}; expected 0 = k_0 < k_1 < "
                "... < k_M with M >= 1"
            )
        k_M = times[-1]
        if states.shape[0] != k_M + 1 or inputs.shape[0] != k_M:
            raise SimulationError(
                f"{where} has {states.shape[0]} states and {inputs.shape[0]} inputs, but "
                f"k_M = {k_M} needs k_M + 1 = {k_M + 1} states and k_M inputs"
            )
        object.__setattr__(self, "states", states)
        object.__setattr__(self, "inputs", inputs)
        object.__setattr__(self, "comm_times", times)

    @property
    def steps(self) -> int:
        """``k_M``, the weight ``W_2`` of the edge (time steps)."""
        return self.comm_times[-1]

    @property
    def communications(self) -> int:
        """``M``, the weight ``W_1`` of the edge (communications)."""
        return len(self.comm_times) - 1

    @property
    def holds(self) -> tuple[int, ...]:
        """Inter-communication times ``L_m = k_{m+1} - k_m`` of (29)."""
        return tuple(b - a for a, b in _pairs(self.comm_times))


def _pairs(seq: Sequence[_T]) -> Iterator[tuple[_T, _T]]:
    return itertools.pairwise(seq)


@runtime_checkable
class TrajectoryLike(Protocol):
    """What a trajectory of T gives the controller: a :class:`~ltlcomm.reach.Trajectory`."""

    states: NDArray[np.float64]
    inputs: NDArray[np.float64]
    comm_times: Sequence[int] | NDArray[np.int64]


class EdgeLike(Protocol):
    """An edge of a plan: a :class:`~ltlcomm.synthesis.PlanEdge` (or anything shaped so)."""

    @property
    def src(self) -> object: ...
    @property
    def dst(self) -> object: ...
    @property
    def w1(self) -> int: ...
    @property
    def w2(self) -> int: ...
    @property
    def payload(self) -> object: ...


class PlanLike(Protocol):
    """A run of T with its edges: a :class:`~ltlcomm.synthesis.Plan` (or shaped so)."""

    @property
    def prefix_edges(self) -> Sequence[EdgeLike]: ...
    @property
    def cycle_edges(self) -> Sequence[EdgeLike]: ...


def _from_payload(payload: object, src: str, dst: str) -> Segment:
    if isinstance(payload, Segment):
        return payload
    if isinstance(payload, Mapping):
        from ltlcomm.reach import Trajectory

        payload = Trajectory.from_dict(dict(payload))
    if not isinstance(payload, TrajectoryLike):
        raise SimulationError(
            f"the edge {src} -> {dst} carries no trajectory (payload {type(payload).__name__});"
            " simulate needs a plan over a transition system built by "
            "build_transition_system, whose edges carry Trajectory payloads"
        )
    times = tuple(int(k) for k in np.asarray(payload.comm_times).ravel())
    return Segment(src, dst, payload.states, payload.inputs, times)


def segment_from_edge(edge: EdgeLike) -> Segment:
    """The :class:`Segment` of a :class:`~ltlcomm.synthesis.PlanEdge`.

    The edge's payload is a :class:`~ltlcomm.reach.Trajectory` or its ``to_dict()``.

    Raises
    ------
    SimulationError
        The edge has no trajectory, or its weights ``w1``/``w2`` disagree with the
        trajectory's ``M``/``k_M``.
    """
    src, dst = str(edge.src), str(edge.dst)
    if edge.payload is None:
        raise SimulationError(
            f"the edge {src} -> {dst} carries no trajectory; simulate needs a plan over a "
            "transition system built by build_transition_system"
        )
    seg = _from_payload(edge.payload, src, dst)
    if (int(edge.w1), int(edge.w2)) != (seg.communications, seg.steps):
        raise SimulationError(
            f"the edge {src} -> {dst} has weights w1 = {edge.w1}, w2 = {edge.w2} but its "
            f"trajectory has M = {seg.communications}, k_M = {seg.steps}"
        )
    if seg.source != src or seg.target != dst:
        seg = Segment(src, dst, seg.states, seg.inputs, seg.comm_times)
    return seg


@dataclass(frozen=True, eq=False)
class Schedule:
    """A plan's trajectories in execution order: the prefix once, then the cycle repeated.

    Attributes
    ----------
    prefix, cycle
        The segments of the plan's prefix edges and cycle edges. The cycle may be empty
        for a finite sequence of transitions (``Schedule((segment,), ())`` runs one edge).
    """

    prefix: tuple[Segment, ...]
    cycle: tuple[Segment, ...]

    def __post_init__(self) -> None:
        if not self.cycle and not self.prefix:
            raise SimulationError("nothing to execute: the schedule has no edges")
        chain = [*self.prefix, *self.cycle, *self.cycle[:1]]
        for a, b in _pairs(chain):
            if a.target != b.source:
                raise SimulationError(
                    f"the plan's edges do not chain: {a.source} -> {a.target} is followed "
                    f"by {b.source} -> {b.target}"
                )

    @property
    def prefix_steps(self) -> int:
        """``K_pref``: time steps of the prefix."""
        return sum(s.steps for s in self.prefix)

    @property
    def prefix_communications(self) -> int:
        """``M_pref``: communications of the prefix."""
        return sum(s.communications for s in self.prefix)

    @property
    def cycle_steps(self) -> int:
        """``K_suf``: time steps of one period of the suffix (all its edges, closing one too)."""
        return sum(s.steps for s in self.cycle)

    @property
    def cycle_communications(self) -> int:
        """``M_suf``: communications of one period of the suffix."""
        return sum(s.communications for s in self.cycle)

    @property
    def rate(self) -> Fraction:
        """The asymptotic rate (51), ``M_suf / K_suf`` over all edges of the cycle."""
        if not self.cycle:
            raise SimulationError("a schedule without a cycle has no asymptotic rate")
        return Fraction(self.cycle_communications, self.cycle_steps)

    @property
    def regions(self) -> tuple[str, ...]:
        """The regions the run visits: prefix states, then one period of the cycle."""
        return tuple(s.source for s in (*self.prefix, *self.cycle))

    def steps(self, periods: int) -> int:
        """Total time steps of the prefix and ``periods`` periods of the suffix."""
        return self.prefix_steps + periods * self.cycle_steps

    def segments(self, periods: int) -> Iterator[tuple[int, Segment]]:
        """Yield ``(period, segment)``: period -1 for the prefix, then 0 .. periods-1."""
        if periods < 0:
            raise SimulationError(f"periods must be >= 0, got {periods}")
        for seg in self.prefix:
            yield -1, seg
        for p in range(periods if self.cycle else 0):
            for seg in self.cycle:
                yield p, seg

    def nominal(
        self, periods: int
    ) -> tuple[NDArray[np.float64], NDArray[np.float64], tuple[int, ...]]:
        """The concatenated nominal sequences (38)-(45) over the prefix and ``periods``.

        Returns
        -------
        states, inputs, comm_times
            ``x̂*_0 .. x̂*_K`` (at a junction, the arriving trajectory's end point),
            ``û*_0 .. û*_{K-1}``, and the communication instants ``k*_m < K``.
        """
        xs: list[NDArray[np.float64]] = []
        us: list[NDArray[np.float64]] = []
        times: list[int] = []
        start = 0
        last: NDArray[np.float64] | None = None
        for _, seg in self.segments(periods):
            xs.append(seg.states[:-1])
            us.append(seg.inputs)
            times.extend(start + k for k in seg.comm_times[:-1])
            start += seg.steps
            last = seg.states[-1:]
        if last is None:
            raise SimulationError("nothing to execute: the plan has no edges")
        return np.vstack([*xs, last]), np.vstack(us), tuple(times)


def schedule(plan: PlanLike | NoPlan | Schedule | Segment | Trajectory) -> Schedule:
    """The :class:`Schedule` of a :class:`~ltlcomm.synthesis.Plan`.

    Parameters
    ----------
    plan
        A plan whose ``prefix_edges`` and ``cycle_edges`` carry trajectories; or a single
        :class:`Segment` or :class:`~ltlcomm.reach.Trajectory`, which gives the one-edge
        schedule without a cycle (for simulating one transition of T).

    Raises
    ------
    SimulationError
        The plan has no cycle, its edges do not chain, or an edge has no trajectory.
    """
    if isinstance(plan, Schedule):
        return plan
    if isinstance(plan, Segment):
        return Schedule((plan,), ())
    prefix_edges = getattr(plan, "prefix_edges", None)
    cycle_edges = getattr(plan, "cycle_edges", None)
    if prefix_edges is not None and cycle_edges is not None:
        return Schedule(
            tuple(segment_from_edge(e) for e in prefix_edges),
            tuple(segment_from_edge(e) for e in cycle_edges),
        )
    if isinstance(plan, TrajectoryLike) and hasattr(plan, "source"):
        src, dst = str(plan.source), str(getattr(plan, "target", ""))
        return Schedule((_from_payload(plan, src, dst),), ())
    reason = getattr(plan, "reason", None)
    raise SimulationError(
        "cannot simulate: there is no plan"
        + (f" ({reason})" if reason else f" (got {type(plan).__name__})")
    )
