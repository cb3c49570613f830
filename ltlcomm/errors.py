"""The exceptions ltlcomm raises, one hierarchy.

Every class derives from :class:`LtlcommError` and from the builtin exception that
describes the same kind of failure, so ``except ValueError`` keeps working for callers
who do not know ltlcomm. A message says what is wrong, where, and what to do about it.

Examples
--------
>>> from ltlcomm.errors import LtlSyntaxError, LtlcommError
>>> issubclass(LtlSyntaxError, ValueError) and issubclass(LtlSyntaxError, LtlcommError)
True
"""

from __future__ import annotations

__all__ = [
    "AutomatonError",
    "AutomatonFormatError",
    "BackendError",
    "BackendTimeout",
    "BackendUnavailable",
    "CertificationError",
    "CheckpointError",
    "DimensionError",
    "EmptySetError",
    "GeometryError",
    "GraphError",
    "LinearSystemError",
    "LtlSyntaxError",
    "LtlcommError",
    "NonFiniteError",
    "NotSupportedError",
    "ParameterError",
    "ParameterTypeError",
    "ProblemError",
    "SimulationError",
    "SolverError",
    "StabilityError",
    "TransitionSystemError",
    "UnboundedSetError",
    "WordSyntaxError",
]


class LtlcommError(Exception):
    """Base class of every error ltlcomm raises on purpose."""


class ParameterError(LtlcommError, ValueError):
    """A function argument has a value the function cannot take (a negative length, an
    empty cycle, an unknown option); the message names the argument and what it expects."""


class ParameterTypeError(LtlcommError, TypeError):
    """A function argument has the wrong type (a string where a sequence of letters is
    expected); the message names the argument, the type given and the type expected."""


# --- logic -----------------------------------------------------------------------------


class LtlSyntaxError(LtlcommError, ValueError):
    """A formula could not be parsed; the message has line, column and a caret."""

    def __init__(self, message: str, *, line: int | None = None, column: int | None = None):
        super().__init__(message)
        self.line = line
        self.column = column


class WordSyntaxError(LtlSyntaxError):
    """A lasso word (``a & !b; cycle{a; !a}``) could not be parsed."""


# --- omega -----------------------------------------------------------------------------


class AutomatonError(LtlcommError, ValueError):
    """An automaton is malformed (bad state index, unknown atom, ...)."""


class AutomatonFormatError(AutomatonError):
    """Text in HOA, never-claim or LBT format could not be read; names the line."""

    def __init__(self, message: str, *, line: int | None = None):
        super().__init__(message)
        self.line = line


class NotSupportedError(LtlcommError, NotImplementedError):
    """A valid input that ltlcomm does not handle (e.g. a Rabin acceptance condition)."""


class BackendError(LtlcommError, RuntimeError):
    """A translator backend failed."""


class BackendUnavailable(BackendError):
    """A translator backend is not installed; the message says how to install it."""


class BackendTimeout(BackendError, TimeoutError):
    """A translator backend ran past its timeout."""


# --- graphs ----------------------------------------------------------------------------


class GraphError(LtlcommError, ValueError):
    """A graph algorithm got a graph it cannot handle (missing weight, no cycle, ...)."""


class TransitionSystemError(GraphError):
    """A transition system is malformed; names the bad state or edge."""


# --- geometry --------------------------------------------------------------------------


class GeometryError(LtlcommError, ValueError):
    """Bad input to a geometric operation; names the argument and the shapes."""


class DimensionError(GeometryError):
    """Arrays or sets whose dimensions do not match."""


class NonFiniteError(GeometryError):
    """NaN or infinity where finite numbers are required."""


class EmptySetError(GeometryError):
    """An empty set where a non-empty one is required."""


class UnboundedSetError(GeometryError):
    """An unbounded set where a bounded one is required."""


class SolverError(LtlcommError, RuntimeError):
    """An LP solver or a polyhedral conversion ended in a state it should not reach on its
    input (numerical trouble); the message gives the solver and its status."""


# --- dynamics, reachability, abstraction -----------------------------------------------


class LinearSystemError(LtlcommError, ValueError):
    """A linear system or gain with bad shapes or properties."""


class StabilityError(LinearSystemError):
    """A closed-loop matrix is not Schur stable; the message gives the spectral radius."""


class CertificationError(LtlcommError, RuntimeError):
    """A trajectory failed the independent check of conditions (C.1)-(C.3)."""


class CheckpointError(LtlcommError, ValueError):
    """A checkpoint file is corrupt or belongs to another problem."""


# --- control ---------------------------------------------------------------------------


class SimulationError(LtlcommError, ValueError):
    """Bad input to the closed-loop simulation (a plan without trajectories, x0 outside
    the initial region, a disturbance outside W); the message names it."""


# --- problem files ---------------------------------------------------------------------


class ProblemError(LtlcommError, ValueError):
    """A problem file is invalid; the message names the key path (``regions[2].vertices``)."""

    def __init__(self, message: str, *, path: str | None = None):
        super().__init__(message)
        self.path = path
