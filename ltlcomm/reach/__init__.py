"""Reachability between regions: Algorithm 1 and an independent certificate.

:func:`find_transition` runs the paper's Algorithm 1 (an RRT with communication-aware
steering) for one ordered pair of regions and returns a :class:`TransitionResult`; its
:class:`Trajectory` carries the nominal states and inputs, the communication times and the
uncertain sets. :func:`certify` re-checks conditions (C.1)-(C.3) from the trajectory data
alone.
"""

from ltlcomm.reach.certificate import CertificationReport, Check, certify
from ltlcomm.reach.params import RRTParams
from ltlcomm.reach.rrt import (
    RRTProgress,
    RRTStats,
    RRTTree,
    TransitionResult,
    find_transition,
    if_close,
    steer,
)
from ltlcomm.reach.trajectory import Trajectory
from ltlcomm.reach.uset import UncertainSet

__all__ = [
    "CertificationReport",
    "Check",
    "RRTParams",
    "RRTProgress",
    "RRTStats",
    "RRTTree",
    "Trajectory",
    "TransitionResult",
    "UncertainSet",
    "certify",
    "find_transition",
    "if_close",
    "steer",
]
