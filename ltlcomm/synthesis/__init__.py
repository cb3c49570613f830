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
from ltlcomm.synthesis.plan import (
    PLAN_FORMAT,
    PLAN_VERSION,
    NoPlan,
    Plan,
    PlanEdge,
    format_rate,
    plan_from_dict,
    read_plan,
    write_plan,
)
from ltlcomm.synthesis.rate import ComponentSuffix, component_suffix, least_repetitions
from ltlcomm.synthesis.synthesize import as_rate_bound, check_atoms, synthesize
from ltlcomm.synthesis.time import least_time_lasso

__all__ = [
    "CYCLE_ENUMERATION_LIMIT",
    "PLAN_FORMAT",
    "PLAN_VERSION",
    "ComponentSuffix",
    "CycleOption",
    "NoPlan",
    "Plan",
    "PlanEdge",
    "as_rate_bound",
    "check_atoms",
    "component_suffix",
    "cycle_options",
    "format_rate",
    "least_repetitions",
    "least_time_lasso",
    "plan_from_dict",
    "read_plan",
    "simple_cycles",
    "synthesize",
    "write_plan",
]
