"""Control: the plan executed on the plant (Section 5 of the paper).

* :mod:`~ltlcomm.control.highlevel` -- a plan of T as a sequence of T's trajectories
  (:func:`schedule`, :class:`Schedule`, :class:`Segment`);
* :mod:`~ltlcomm.control.lowlevel` -- Algorithm 2 (:class:`LowLevelController`);
* :mod:`~ltlcomm.control.disturbances` -- seeded disturbance models (uniform, vertex, zero,
  a callable);
* :mod:`~ltlcomm.control.simulation` -- the closed loop (:func:`simulate`,
  :func:`simulate_runs`, :class:`SimulationResult`) with the checks of Theorem 1;
* :mod:`~ltlcomm.control.trace` -- traces of state trajectories (Definitions 1-2).
"""

from ltlcomm.control.disturbances import disturbance_model
from ltlcomm.control.highlevel import Schedule, Segment, schedule, segment_from_edge
from ltlcomm.control.lowlevel import LowLevelController
from ltlcomm.control.simulation import SimulationResult, Violation, simulate, simulate_runs
from ltlcomm.control.trace import collapse, label_states, trace

__all__ = [
    "LowLevelController",
    "Schedule",
    "Segment",
    "SimulationResult",
    "Violation",
    "collapse",
    "disturbance_model",
    "label_states",
    "schedule",
    "segment_from_edge",
    "simulate",
    "simulate_runs",
    "trace",
]
