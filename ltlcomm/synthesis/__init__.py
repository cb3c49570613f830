"""Synthesis: plans of least communication rate (35) or least time under a rate bound (37)
on a transition system, for a next-free LTL formula.

Examples
--------
>>> from ltlcomm.graphs import TransitionSystem
>>> from ltlcomm.synthesis import synthesize
>>> ts = TransitionSystem(["a", "b"], "a", {"a": {"a"}, "b": {"b"}},
...                       [("a", "b", 1, 10), ("b", "a", 1, 10)])
>>> synthesize(ts, "G F b", rho_bar=0.2).rate
Fraction(1, 10)
>>> synthesize(ts, "F G b", rho_bar=0.2).kind
'no-accepting-run'
"""

from ltlcomm.synthesis.cycles import (
    CYCLE_ENUMERATION_LIMIT,
    CycleOption,
    cycle_options,
    simple_cycles,
)
from ltlcomm.synthesis.plan import NoPlan, Plan, PlanEdge, format_rate
from ltlcomm.synthesis.rate import ComponentSuffix, component_suffix, least_repetitions
from ltlcomm.synthesis.synthesize import as_rate_bound, synthesize
from ltlcomm.synthesis.time import least_time_lasso

__all__ = [
    "CYCLE_ENUMERATION_LIMIT",
    "ComponentSuffix",
    "CycleOption",
    "NoPlan",
    "Plan",
    "PlanEdge",
    "as_rate_bound",
    "component_suffix",
    "cycle_options",
    "format_rate",
    "least_repetitions",
    "least_time_lasso",
    "simple_cycles",
    "synthesize",
]
