"""The low-level controller: the paper's Algorithm 2.

At each communication instant ``k*_m`` the plant sends its state ``x_k``, the controller
answers with

    u_k = K (x_k - x̂*_k) + û*_k                                              (46)

and the plant holds that input until ``k*_{m+1}``; between communications nothing is sent.
The schedule (which nominal state, input and hold applies when) comes from the high-level
controller (:mod:`ltlcomm.control.highlevel`).

The controller runs a batch of plants at once: ``x`` may be one state ``(n,)`` or a stack
``(runs, n)`` of independent runs that share the schedule.

Examples
--------
One segment in 1-D, ``x+ = x + u``, nominal inputs 1 then 0, communication at k = 0 and
k = 2, gain K = -0.5:

>>> import numpy as np
>>> from ltlcomm.control.highlevel import Schedule, Segment
>>> from ltlcomm.control.lowlevel import LowLevelController
>>> seg = Segment("a", "b", [[0.0], [1.0], [2.0], [2.0]], [[1.0], [1.0], [0.0]], (0, 2, 3))
>>> back = Segment("b", "a", [[2.0], [1.0]], [[-1.0]], (0, 1))
>>> ctl = LowLevelController(Schedule((), (seg, back)), K=[[-0.5]], periods=1)
>>> u, sent = ctl.step(np.array([0.2]))     # k = 0: communicate, u = -0.5 * 0.2 + 1
>>> float(u[0]), sent
(0.9, True)
>>> u, sent = ctl.step(np.array([1.1]))     # k = 1: hold
>>> float(u[0]), sent
(0.9, False)
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ltlcomm.control.highlevel import Schedule, Segment
from ltlcomm.errors import SimulationError

__all__ = ["LowLevelController", "Step"]


@dataclass(frozen=True, eq=False)
class Step:
    """Where the schedule is at one time step (for recording a run)."""

    k: int  # global time step
    segment: int  # index of the segment being executed (0 = first prefix edge)
    local: int  # time step inside the segment
    communicate: bool


class LowLevelController:
    """Algorithm 2 over a :class:`~ltlcomm.control.highlevel.Schedule`.

    Parameters
    ----------
    schedule
        The plan's trajectories in execution order.
    K
        ``(m, n)`` feedback gain of (46), the same ``K`` the trajectories were certified with.
    periods
        How many periods of the suffix to execute after the prefix.

    Attributes
    ----------
    compute_times
        Wall-clock seconds spent evaluating (46) at each communication so far (the paper's
        Table 1 measures their mean). For a batch of runs, one evaluation serves all runs.
    """

    def __init__(self, schedule: Schedule, K: ArrayLike, *, periods: int):
        self.schedule = schedule
        self.K = np.atleast_2d(np.asarray(K, dtype=float))
        first = (schedule.prefix or schedule.cycle)[0]
        n, m = first.states.shape[1], first.inputs.shape[1]
        if self.K.shape != (m, n):
            raise SimulationError(
                f"K must be {m}x{n} (inputs x states) to match the plan's trajectories, got "
                f"{self.K.shape[0]}x{self.K.shape[1]}"
            )
        self.n, self.m = n, m
        self.periods = periods
        self.segments: tuple[tuple[int, Segment], ...] = tuple(schedule.segments(periods))
        self.total_steps = schedule.steps(periods)
        self.segment_starts: tuple[int, ...] = tuple(
            np.cumsum([0] + [s.steps for _, s in self.segments[:-1]]).astype(int).tolist()
        )
        self.reset()

    def reset(self) -> None:
        """Go back to k = 0 (first segment, first communication)."""
        self.k = 0
        self._seg = 0
        self._local = 0
        self._comm = 0  # index into the current segment's comm_times
        self._u: NDArray[np.float64] | None = None
        self.compute_times: list[float] = []
        self.comm_times: list[int] = []

    @property
    def done(self) -> bool:
        """True once the prefix and all periods have been executed."""
        return self.k >= self.total_steps

    def where(self) -> Step:
        """The schedule position of the next :meth:`step`."""
        seg = self.segments[self._seg][1]
        return Step(self.k, self._seg, self._local, seg.comm_times[self._comm] == self._local)

    def nominal_state(self) -> NDArray[np.float64]:
        """``x̂*_k`` that (46) uses at the next step: the running trajectory's own state."""
        return self.segments[self._seg][1].states[self._local]

    def step(self, x: ArrayLike) -> tuple[NDArray[np.float64], bool]:
        """Advance one time step from state ``x``; return ``(u_k, communicated)``.

        Raises
        ------
        SimulationError
            The schedule is exhausted, or ``x`` has the wrong number of coordinates.
        """
        if self.done:
            raise SimulationError(
                f"the schedule ends at k = {self.total_steps}; create the controller with "
                "more periods"
            )
        x = np.asarray(x, dtype=float)
        if x.shape[-1] != self.n:
            raise SimulationError(f"x must have {self.n} coordinates, got {x.shape[-1]}")
        seg = self.segments[self._seg][1]
        communicate = seg.comm_times[self._comm] == self._local
        if communicate:
            xhat = seg.states[self._local]
            uhat = seg.inputs[self._local]
            t0 = time.perf_counter()
            u = (x - xhat) @ self.K.T + uhat  # (46)
            self.compute_times.append(time.perf_counter() - t0)
            self._u = u
            self._comm += 1
            self.comm_times.append(self.k)
        assert self._u is not None  # k = 0 is always a communication instant
        u = self._u
        self.k += 1
        self._local += 1
        if self._local == seg.steps:
            self._seg += 1
            self._local = 0
            self._comm = 0
        return u, communicate
