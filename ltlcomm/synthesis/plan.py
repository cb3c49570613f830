"""The answers of synthesis: a :class:`Plan` (a run ``prefix . cycle^omega`` of T with its
exact rate) or a :class:`NoPlan` that says why there is none.

Examples
--------
>>> from fractions import Fraction
>>> e1 = PlanEdge("R1", "R2", 1, 10, None)
>>> e2 = PlanEdge("R2", "R1", 2, 10, None)
>>> plan = Plan(prefix=(), cycle=("R1", "R2"), prefix_edges=(), cycle_edges=(e1, e2),
...             rate=Fraction(3, 20), infimum=Fraction(3, 20), attained=True)
>>> plan.cycle_steps, plan.cycle_communications, plan.rate
(20, 3, Fraction(3, 20))
>>> plan.to_dict()["rate"]
'3/20'
"""

from __future__ import annotations

from collections.abc import Hashable
from dataclasses import dataclass, field
from fractions import Fraction
from typing import Any, Literal

__all__ = ["NoPlan", "Plan", "PlanEdge", "format_rate"]


def format_rate(r: Fraction) -> str:
    """``p/q (≈ decimal)``, the way rates are shown to users."""
    if r.denominator == 1:
        return str(r.numerator)
    return f"{r.numerator}/{r.denominator} (≈ {float(r):.4g})"


def _fraction_text(r: Fraction | None) -> str | None:
    return None if r is None else f"{r.numerator}/{r.denominator}"


def _name(x: Any) -> Any:
    return x if isinstance(x, str | int) and not isinstance(x, bool) else repr(x)


@dataclass(frozen=True)
class PlanEdge:
    """One transition of T used by a plan: ``w1`` communications, ``w2`` time steps, and
    the payload of the T edge (the trajectory behind it, or None)."""

    src: Hashable
    dst: Hashable
    w1: int
    w2: int
    payload: Any = field(default=None, compare=False, repr=False)

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready form (payload included as given)."""
        return {
            "src": _name(self.src),
            "dst": _name(self.dst),
            "w1": self.w1,
            "w2": self.w2,
            "payload": self.payload,
        }


@dataclass(frozen=True)
class Plan:
    """An accepting run ``prefix . cycle^omega`` of T and its communication rate."""

    prefix: tuple[Hashable, ...]
    """T states ``s_0 .. s_{n1-1}`` (``s_0`` is ``ts.initial``); empty only when the cycle
    starts at ``ts.initial``."""
    cycle: tuple[Hashable, ...]
    """T states ``s_{n1} .. s_{n1+n2-1}``, repeated forever; states may repeat (the best
    cycle taken k times plus a detour, when the infimum is not attained)."""
    prefix_edges: tuple[PlanEdge, ...]
    """``prefix[0] -> ... -> prefix[-1] -> cycle[0]``."""
    cycle_edges: tuple[PlanEdge, ...]
    """``cycle[0] -> cycle[1] -> ... -> cycle[-1] -> cycle[0]`` (closing edge included)."""
    rate: Fraction
    """``sum w1 / sum w2`` over *all* cycle edges (PAPER_NOTES point 2): the average
    communication rate (51) of the closed loop."""
    infimum: Fraction
    """For objective "rate": the least rate over all accepting runs in the strongly
    connected component of the product that holds the cycle (its minimum cycle ratio), which
    is the least over all accepting runs (unless that component's suffix would be too long,
    see :data:`~ltlcomm.synthesis.rate.MAX_SUFFIX_STATES`). For objective "time": the least
    over all accepting runs."""
    attained: bool
    """Whether some accepting run has rate `infimum` (a cycle through an accepting state)."""
    objective: Literal["rate", "time"] = "rate"
    """Which objective produced the plan: ``"rate"`` (35) or ``"time"`` (37)."""
    rho_bar: Fraction | None = None
    """The bound the plan was asked to meet (``rate < rho_bar``)."""
    repetitions: int = 1
    """Objective "rate": how many times the best cycle is repeated inside `cycle` (1 when
    attained; the least k of PAPER_NOTES point 4 otherwise, possibly 0 when the detour alone
    is below rho_bar). Objective "time": 0 (not applicable)."""
    product_prefix: tuple[tuple[Hashable, int], ...] = ()
    """Objective "rate": the prefix as states ``(state, automaton state)`` of T x B. Empty
    for objective "time", whose lasso is one of T (the product may need several passes of
    the cycle before it repeats)."""
    product_cycle: tuple[tuple[Hashable, int], ...] = ()
    """Objective "rate": the cycle as states of T x B (empty for objective "time")."""
    prefix_labels: tuple[frozenset[str], ...] = ()
    """The trace ``g(s)`` of the prefix: the word's prefix the formula is checked on."""
    cycle_labels: tuple[frozenset[str], ...] = ()
    """The trace ``g(s)`` of the cycle: the word's repeated part."""
    formula: str | None = None
    """The formula's text (None for an automaton given without one)."""

    @property
    def prefix_steps(self) -> int:
        """Time steps of the prefix (sum of ``w2`` over `prefix_edges`)."""
        return sum(e.w2 for e in self.prefix_edges)

    @property
    def prefix_communications(self) -> int:
        """Communications of the prefix (sum of ``w1`` over `prefix_edges`)."""
        return sum(e.w1 for e in self.prefix_edges)

    @property
    def cycle_steps(self) -> int:
        """Time steps of one pass of the cycle (sum of ``w2`` over `cycle_edges`)."""
        return sum(e.w2 for e in self.cycle_edges)

    @property
    def cycle_communications(self) -> int:
        """Communications of one pass of the cycle (sum of ``w1`` over `cycle_edges`)."""
        return sum(e.w1 for e in self.cycle_edges)

    @property
    def total_steps(self) -> int:
        """``prefix_steps + cycle_steps``: the quantity objective="time" minimises."""
        return self.prefix_steps + self.cycle_steps

    def __bool__(self) -> bool:
        return True

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready form; Fractions as ``"p/q"`` strings."""
        return {
            "objective": self.objective,
            "formula": self.formula,
            "rho_bar": _fraction_text(self.rho_bar),
            "prefix": [_name(s) for s in self.prefix],
            "cycle": [_name(s) for s in self.cycle],
            "prefix_edges": [e.to_dict() for e in self.prefix_edges],
            "cycle_edges": [e.to_dict() for e in self.cycle_edges],
            "rate": _fraction_text(self.rate),
            "infimum": _fraction_text(self.infimum),
            "attained": self.attained,
            "repetitions": self.repetitions,
            "prefix_steps": self.prefix_steps,
            "prefix_communications": self.prefix_communications,
            "cycle_steps": self.cycle_steps,
            "cycle_communications": self.cycle_communications,
            "product_prefix": [[_name(s), q] for s, q in self.product_prefix],
            "product_cycle": [[_name(s), q] for s, q in self.product_cycle],
        }

    def summary(self) -> str:
        """A few lines for people: the run, the rate, the infimum, the time."""
        pre = " -> ".join(str(s) for s in self.prefix) or "(none)"
        cyc = " -> ".join(str(s) for s in (*self.cycle, self.cycle[0]))
        lines = [
            f"prefix: {pre}",
            f"cycle:  {cyc}   (repeated forever)",
            f"rate:   {format_rate(self.rate)} = {self.cycle_communications} communications"
            f" / {self.cycle_steps} steps per cycle"
            + (f" < rho_bar = {format_rate(self.rho_bar)}" if self.rho_bar is not None else ""),
            f"infimum: {format_rate(self.infimum)} "
            + (
                "(attained)"
                if self.attained
                else f"(not attained: best cycle repeated {self.repetitions} times, then a "
                "detour through an accepting state)"
            ),
            f"time:   {self.prefix_steps} steps of prefix + {self.cycle_steps} steps per cycle"
            f" ({self.prefix_communications} + {self.cycle_communications} communications)",
        ]
        return "\n".join(lines)


@dataclass(frozen=True)
class NoPlan:
    """Why synthesis found no plan."""

    kind: Literal["no-accepting-run", "rate-too-high"]
    """``"no-accepting-run"``: no run of T satisfies the formula at all;
    ``"rate-too-high"``: some do, but the least achievable rate is not below `rho_bar`
    (Theorem 1 needs ``rate < rho_bar``)."""
    reason: str
    """What is wrong and what to do about it, in words."""
    best_rate: Fraction | None = None
    """For "rate-too-high": the least achievable rate (the infimum over accepting runs)."""
    attained: bool | None = None
    """For "rate-too-high": whether `best_rate` is attained by some run."""
    rho_bar: Fraction | None = None
    """The bound that was asked for (None if none)."""
    formula: str | None = None
    """The formula's text (None for an automaton given without one)."""

    def __bool__(self) -> bool:
        return False

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready form; Fractions as ``"p/q"`` strings."""
        return {
            "kind": self.kind,
            "reason": self.reason,
            "best_rate": _fraction_text(self.best_rate),
            "attained": self.attained,
            "rho_bar": _fraction_text(self.rho_bar),
            "formula": self.formula,
        }
