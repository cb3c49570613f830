"""ltlcomm: temporal-logic control over a communication network.

A user writes a next-free LTL formula over regions of a workspace, a linear plant
``x+ = A x + B u + w`` with bounded disturbance, and a budget ``rho_bar`` for the average
communication rate. ltlcomm answers with a certified plan: which regions to visit in which
order, a nominal trajectory, and when to communicate.

The public names below are imported lazily (PEP 562), so ``import ltlcomm`` stays cheap
and a layer is loaded only when one of its names is used.

Examples
--------
>>> import ltlcomm as lc
>>> f = lc.parse("G F p1 & (p2 U p3)")
>>> sorted(f.atoms)
['p1', 'p2', 'p3']
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

__version__ = "0.1.0"

# public name -> module that defines it
_EXPORTS: dict[str, str] = {
    # errors
    "LtlcommError": "ltlcomm.errors",
    "LtlSyntaxError": "ltlcomm.errors",
    "WordSyntaxError": "ltlcomm.errors",
    "AutomatonError": "ltlcomm.errors",
    "AutomatonFormatError": "ltlcomm.errors",
    "NotSupportedError": "ltlcomm.errors",
    "ParameterError": "ltlcomm.errors",
    "ParameterTypeError": "ltlcomm.errors",
    "BackendError": "ltlcomm.errors",
    "BackendUnavailable": "ltlcomm.errors",
    "BackendTimeout": "ltlcomm.errors",
    "TransitionSystemError": "ltlcomm.errors",
    "GraphError": "ltlcomm.errors",
    "GeometryError": "ltlcomm.errors",
    "DimensionError": "ltlcomm.errors",
    "NonFiniteError": "ltlcomm.errors",
    "EmptySetError": "ltlcomm.errors",
    "UnboundedSetError": "ltlcomm.errors",
    "SolverError": "ltlcomm.errors",
    "LinearSystemError": "ltlcomm.errors",
    "StabilityError": "ltlcomm.errors",
    "CertificationError": "ltlcomm.errors",
    "CheckpointError": "ltlcomm.errors",
    "ProblemError": "ltlcomm.errors",
    "SimulationError": "ltlcomm.errors",
    "PlanError": "ltlcomm.errors",
    "UnknownAtomError": "ltlcomm.errors",
    "OutputError": "ltlcomm.errors",
    "ModelCheckError": "ltlcomm.errors",
    "DeadlockError": "ltlcomm.errors",
    # logic
    "Formula": "ltlcomm.logic",
    "parse": "ltlcomm.logic",
    "holds": "ltlcomm.logic",
    "nnf": "ltlcomm.logic",
    "simplify": "ltlcomm.logic",
    "to_spin": "ltlcomm.logic",
    "to_lbt": "ltlcomm.logic",
    "parse_word": "ltlcomm.logic",
    # omega
    "BuchiAutomaton": "ltlcomm.omega",
    "GeneralizedBuchiAutomaton": "ltlcomm.omega",
    "Guard": "ltlcomm.omega",
    "translate": "ltlcomm.omega",
    "complement": "ltlcomm.omega",
    "contains": "ltlcomm.omega",
    "are_equivalent": "ltlcomm.omega",
    "random_automaton": "ltlcomm.omega",
    # graphs and synthesis
    "TransitionSystem": "ltlcomm.graphs",
    "min_cycle_ratio": "ltlcomm.graphs",
    "synthesize": "ltlcomm.synthesis",
    "Plan": "ltlcomm.synthesis",
    "NoPlan": "ltlcomm.synthesis",
    # geometry
    "HPolytope": "ltlcomm.geometry",
    "VPolytope": "ltlcomm.geometry",
    "box": "ltlcomm.geometry",
    "simplex": "ltlcomm.geometry",
    "unit_ball_inf": "ltlcomm.geometry",
    "Workspace": "ltlcomm.geometry",
    "LazySet": "ltlcomm.geometry",
    "Zonotope": "ltlcomm.geometry",
    "ReachSet": "ltlcomm.geometry",
    # dynamics, reachability, abstraction
    "LinearSystem": "ltlcomm.dynamics",
    "dlqr": "ltlcomm.dynamics",
    "held_dlqr": "ltlcomm.dynamics",
    "find_transition": "ltlcomm.reach",
    "RRTParams": "ltlcomm.reach",
    "Trajectory": "ltlcomm.reach",
    "certify": "ltlcomm.reach",
    "step_lower_bound": "ltlcomm.reach.bounds",
    "build_transition_system": "ltlcomm.abstraction",
    "AbstractionSpec": "ltlcomm.abstraction",
    # end to end
    "Problem": "ltlcomm.problem",
    "preflight": "ltlcomm.problem",
    "run": "ltlcomm.pipeline",
    "StageProgress": "ltlcomm.pipeline",
    "simulate": "ltlcomm.control",
    "SimulationResult": "ltlcomm.control",
    # model checking and formula checks
    "model_check": "ltlcomm.checking",
    "CheckResult": "ltlcomm.checking",
    "Word": "ltlcomm.checking",
    "is_satisfiable": "ltlcomm.checking",
    "example_word": "ltlcomm.checking",
    "is_valid": "ltlcomm.checking",
    "implies": "ltlcomm.checking",
    "equivalent": "ltlcomm.checking",
    "difference_word": "ltlcomm.checking",
}

__all__ = ["__version__", *sorted(_EXPORTS)]

_SUBMODULES = {
    "logic",
    "omega",
    "graphs",
    "geometry",
    "dynamics",
    "reach",
    "abstraction",
    "synthesis",
    "control",
    "errors",
    "problem",
    "plot",
    "cli",
    "pipeline",
    "checking",
}


def __getattr__(name: str) -> Any:
    if name in _EXPORTS:
        value = getattr(importlib.import_module(_EXPORTS[name]), name)
        globals()[name] = value
        return value
    if name in _SUBMODULES:
        module = importlib.import_module(f"ltlcomm.{name}")
        globals()[name] = module
        return module
    raise AttributeError(f"module 'ltlcomm' has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(_EXPORTS) | _SUBMODULES)


if TYPE_CHECKING:  # pragma: no cover - for type checkers and IDEs only
    from ltlcomm.errors import *  # noqa: F403
