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
>>> d = plan.to_dict()
>>> d["format"], d["version"], d["rate"]
('ltlcomm.plan', 1, '3/20')
>>> Plan.from_dict(d) == plan
True
"""

from __future__ import annotations

import itertools
import json
import os
from collections.abc import Callable, Hashable, Mapping
from dataclasses import dataclass, field
from fractions import Fraction
from typing import TYPE_CHECKING, Any, Literal, TypeVar, cast

from ltlcomm.errors import PlanError

if TYPE_CHECKING:  # pragma: no cover
    from ltlcomm.graphs import TransitionSystem

__all__ = [
    "PLAN_FORMAT",
    "PLAN_VERSION",
    "NoPlan",
    "Plan",
    "PlanEdge",
    "format_rate",
    "plan_from_dict",
    "read_plan",
    "write_plan",
]

#: The ``"format"`` of a plan document (``plan.json``).
PLAN_FORMAT = "ltlcomm.plan"
#: Its ``"version"``; readers refuse other versions.
PLAN_VERSION = 1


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
        """JSON-ready form, without the payload (the trajectory is T's, in ``ts.json``)."""
        return {"src": _name(self.src), "dst": _name(self.dst), "w1": self.w1, "w2": self.w2}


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
    """``sum w1 / sum w2`` over *all* cycle edges (docs/paper.md, erratum 2): the average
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
    attained; the least k of docs/paper.md, erratum 4, otherwise, possibly 0 when the detour alone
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
        """The plan document, version :data:`PLAN_VERSION`; Fractions as exact ``"p/q"``.

        Edges carry their weights, not their trajectories (those are T's, in ``ts.json``):
        :meth:`from_dict` with ``ts=`` attaches them again. The sums ``prefix_steps`` ..
        ``cycle_communications`` are stored for readers and checked on reading.
        """
        return {
            "format": PLAN_FORMAT,
            "version": PLAN_VERSION,
            "found": True,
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
            "prefix_labels": [sorted(x) for x in self.prefix_labels],
            "cycle_labels": [sorted(x) for x in self.cycle_labels],
        }

    @classmethod
    def from_dict(cls, data: Mapping[str, Any], *, ts: TransitionSystem | None = None) -> Plan:
        """Read a plan document written by :meth:`to_dict`.

        With ``ts``, every state and edge must be T's and carry T's weights; the edges get
        T's trajectories as payloads (what the simulation executes).

        Raises
        ------
        PlanError
            Not a plan document of this version, a missing or mistyped key, a rate that is
            not ``"p/q"``, edges that do not chain or disagree with the stored sums or rate,
            or (with ``ts``) a state or edge that T does not have.
        """
        r = _Reader(data)
        r.envelope()
        if r.get("found", bool) is not True:
            raise PlanError("plan document: 'found' is false, this document holds no plan")
        prefix = tuple(r.states("prefix"))
        cycle = tuple(r.states("cycle"))
        if not cycle:
            raise PlanError("plan document: 'cycle' is empty; a plan repeats a non-empty cycle")
        if ts is not None:
            _check_states(ts, (*prefix, *cycle))
        prefix_edges = tuple(r.edges("prefix_edges"))
        cycle_edges = tuple(r.edges("cycle_edges"))
        _check_chain("prefix_edges", prefix_edges, [*prefix, cycle[0]] if prefix else [])
        _check_chain("cycle_edges", cycle_edges, [*cycle, cycle[0]])
        objective = r.get("objective", str)
        if objective not in ("rate", "time"):
            raise PlanError(
                f"plan document: 'objective' must be 'rate' or 'time', got {objective!r}"
            )
        plan = cls(
            prefix=prefix,
            cycle=cycle,
            prefix_edges=prefix_edges,
            cycle_edges=cycle_edges,
            rate=r.rate("rate"),
            infimum=r.rate("infimum"),
            attained=r.get("attained", bool),
            objective=cast(Literal["rate", "time"], objective),
            rho_bar=r.opt_rate("rho_bar"),
            repetitions=r.get("repetitions", int),
            product_prefix=tuple(r.product("product_prefix")),
            product_cycle=tuple(r.product("product_cycle")),
            prefix_labels=tuple(r.labels("prefix_labels")),
            cycle_labels=tuple(r.labels("cycle_labels")),
            formula=r.opt("formula", str),
        )
        steps = sum(e.w2 for e in cycle_edges)
        if steps <= 0 or Fraction(sum(e.w1 for e in cycle_edges), steps) != plan.rate:
            raise PlanError(
                f"plan document: 'rate' {r.raw('rate')} is not the cycle's communications "
                f"over its steps ({sum(e.w1 for e in cycle_edges)}/{steps})"
            )
        for key in ("prefix_steps", "prefix_communications", "cycle_steps", "cycle_communications"):
            if key in data and r.get(key, int) != getattr(plan, key):
                raise PlanError(
                    f"plan document: '{key}' is {data[key]} but the edges sum to "
                    f"{getattr(plan, key)}"
                )
        return plan if ts is None else plan.with_transition_system(ts)

    def with_transition_system(self, ts: TransitionSystem) -> Plan:
        """This plan with T's trajectories as edge payloads, after checking that every state
        and edge is T's with the same weights.

        Raises
        ------
        PlanError
            A state or edge T does not have, or an edge whose weights differ from T's.
        """
        import dataclasses

        _check_states(ts, (*self.prefix, *self.cycle))

        def attach(e: PlanEdge) -> PlanEdge:
            if not ts.graph.has_edge(e.src, e.dst):
                raise PlanError(
                    f"plan: the edge {e.src} -> {e.dst} is not a transition of the transition "
                    "system; the plan was made for another T (plan again on this ts.json)"
                )
            w1, w2, payload = ts.edge(e.src, e.dst)
            if (w1, w2) != (e.w1, e.w2):
                raise PlanError(
                    f"plan: the edge {e.src} -> {e.dst} has w1 = {e.w1}, w2 = {e.w2} in the "
                    f"plan but w1 = {w1}, w2 = {w2} in the transition system; plan again"
                )
            return PlanEdge(e.src, e.dst, w1, w2, payload)

        return dataclasses.replace(
            self,
            prefix_edges=tuple(attach(e) for e in self.prefix_edges),
            cycle_edges=tuple(attach(e) for e in self.cycle_edges),
        )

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
                "detour through an accepting state; the least repetitions that get below "
                "rho_bar, i.e. the shortest such suffix, not the least rate: more repetitions "
                "come closer to the infimum)"
            ),
            f"time:   {self.prefix_steps} steps of prefix + {self.cycle_steps} steps per cycle"
            f" ({self.prefix_communications} + {self.cycle_communications} communications)",
        ]
        return "\n".join(lines)


@dataclass(frozen=True)
class NoPlan:
    """Why synthesis found no plan."""

    kind: Literal["no-accepting-run", "rate-too-high", "suffix-too-long"]
    """``"no-accepting-run"``: no run of T satisfies the formula at all;
    ``"rate-too-high"``: some do, but the least achievable rate is not below `rho_bar`
    (Theorem 1 needs ``rate < rho_bar``); ``"suffix-too-long"``: every suffix that meets the
    bound is longer than the ``max_cycle_steps`` asked for."""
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
        """The plan document of "no plan" (``"found": false``); Fractions as ``"p/q"``."""
        return {
            "format": PLAN_FORMAT,
            "version": PLAN_VERSION,
            "found": False,
            "kind": self.kind,
            "reason": self.reason,
            "best_rate": _fraction_text(self.best_rate),
            "attained": self.attained,
            "rho_bar": _fraction_text(self.rho_bar),
            "formula": self.formula,
        }

    @classmethod
    def from_dict(cls, data: Mapping[str, Any]) -> NoPlan:
        """Read a "no plan" document written by :meth:`to_dict`.

        Raises
        ------
        PlanError
            Not a plan document of this version, or a missing or mistyped key.
        """
        r = _Reader(data)
        r.envelope()
        if r.get("found", bool) is not False:
            raise PlanError("plan document: 'found' is true, this document holds a plan")
        kind = r.get("kind", str)
        if kind not in ("no-accepting-run", "rate-too-high", "suffix-too-long"):
            raise PlanError(
                "plan document: 'kind' must be 'no-accepting-run', 'rate-too-high' or "
                f"'suffix-too-long', got {kind!r}"
            )
        return cls(
            kind=cast(Literal["no-accepting-run", "rate-too-high", "suffix-too-long"], kind),
            reason=r.get("reason", str),
            best_rate=r.opt_rate("best_rate"),
            attained=r.opt("attained", bool),
            rho_bar=r.opt_rate("rho_bar"),
            formula=r.opt("formula", str),
        )


def plan_from_dict(data: Mapping[str, Any], *, ts: TransitionSystem | None = None) -> Plan | NoPlan:
    """A :class:`Plan` or :class:`NoPlan` from a plan document (``"found"`` decides).

    Examples
    --------
    >>> no = NoPlan("no-accepting-run", "T has no cycle through p")
    >>> plan_from_dict(no.to_dict()) == no
    True
    """
    if not isinstance(data, Mapping):
        raise PlanError(f"plan document: expected a JSON object, got {type(data).__name__}")
    _Reader(data).envelope()
    if data.get("found") is False:
        return NoPlan.from_dict(data)
    return Plan.from_dict(data, ts=ts)


def write_plan(plan: Plan | NoPlan, path: str | os.PathLike[str]) -> None:
    """Write the plan document of ``plan`` to ``path`` (indented JSON, atomically)."""
    from ltlcomm._write import atomic_write_text

    atomic_write_text(path, json.dumps(plan.to_dict(), indent=1) + "\n")


def read_plan(path: str | os.PathLike[str], *, ts: TransitionSystem | None = None) -> Plan | NoPlan:
    """Read a plan document from ``path`` (see :func:`plan_from_dict`).

    Raises
    ------
    PlanError
        The file is not JSON or not a valid plan document; the message names the file.
    OSError
        The file cannot be read.
    """
    from ltlcomm._files import read_text

    # a regular file only, bounded, UTF-8 (a bad byte is named with its line and column)
    text = read_text(path, error=PlanError)
    try:
        data = json.loads(text)
    except json.JSONDecodeError as exc:
        raise PlanError(
            f"{os.fspath(path)}: not JSON (line {exc.lineno}, column {exc.colno}: {exc.msg}); "
            "write it with `ltlcomm plan --json` or `ltlcomm run`"
        ) from None
    except (RecursionError, ValueError):
        # Python's parser recurses per nesting level and refuses integers of > 4,300 digits
        raise PlanError(
            f"{os.fspath(path)}: nested too deeply or a number too long for a plan document; "
            "write it with `ltlcomm plan --json` or `ltlcomm run`"
        ) from None
    try:
        return plan_from_dict(data, ts=ts)
    except PlanError as exc:
        raise PlanError(f"{os.fspath(path)}: {exc}") from None


# --- reading ---------------------------------------------------------------------------

T = TypeVar("T")
_MISSING = object()


def _check_states(ts: TransitionSystem, states: tuple[Hashable, ...]) -> None:
    known = set(ts.states)
    for s in states:
        if s not in known:
            raise PlanError(
                f"plan: state {s!r} is not a state of the transition system (its states: "
                f"{', '.join(map(str, ts.states))}); the plan was made for another T"
            )


def _check_chain(key: str, edges: tuple[PlanEdge, ...], walk: list[Hashable]) -> None:
    got = [(e.src, e.dst) for e in edges]
    want = list(itertools.pairwise(walk))
    if got != want:
        raise PlanError(f"plan document: '{key}' are {got} but the states ask for the edges {want}")


class _Reader:
    """Typed access to a plan document; every failure is a PlanError naming the key."""

    def __init__(self, data: Mapping[str, Any]):
        if not isinstance(data, Mapping):
            raise PlanError(f"plan document: expected a JSON object, got {type(data).__name__}")
        self.data = data

    def raw(self, key: str) -> Any:
        return self.data.get(key)

    def envelope(self) -> None:
        fmt, version = self.data.get("format"), self.data.get("version")
        if fmt != PLAN_FORMAT:
            raise PlanError(
                f"plan document: 'format' is {fmt!r}, expected {PLAN_FORMAT!r} (a file written "
                "by `ltlcomm plan --json` or `ltlcomm run`)"
            )
        if version != PLAN_VERSION or isinstance(version, bool):
            raise PlanError(
                f"plan document: version {version!r} is not supported (this ltlcomm reads "
                f"version {PLAN_VERSION}); write it again with this version"
            )

    def get(self, key: str, kind: type[T]) -> T:
        value = self.data.get(key, _MISSING)
        if value is _MISSING:
            raise PlanError(f"plan document: missing key '{key}'")
        if not isinstance(value, kind) or (kind is int and isinstance(value, bool)):
            raise PlanError(
                f"plan document: '{key}' must be {kind.__name__}, got {type(value).__name__} "
                f"{value!r}"
            )
        return value

    def opt(self, key: str, kind: type[T]) -> T | None:
        """Like :meth:`get`, but a missing key or null is None."""
        if self.data.get(key) is None:
            return None
        return self.get(key, kind)

    def _list(self, key: str, item: Callable[[Any, str], T], *, optional: bool = False) -> list[T]:
        if optional and self.data.get(key) is None:
            return []
        values = self.get(key, list)
        return [item(v, f"{key}[{i}]") for i, v in enumerate(values)]

    @staticmethod
    def _state(value: Any, where: str) -> Hashable:
        if isinstance(value, str) or (isinstance(value, int) and not isinstance(value, bool)):
            return value
        raise PlanError(f"plan document: {where} must be a state name, got {value!r}")

    def states(self, key: str) -> list[Hashable]:
        return self._list(key, self._state)

    def edges(self, key: str) -> list[PlanEdge]:
        def edge(value: Any, where: str) -> PlanEdge:
            if not isinstance(value, Mapping):
                raise PlanError(f"plan document: {where} must be an object, got {value!r}")
            w = []
            for name, least in (("w1", 0), ("w2", 1)):
                x = value.get(name)
                if not isinstance(x, int) or isinstance(x, bool) or x < least:
                    raise PlanError(
                        f"plan document: {where}.{name} must be an integer >= {least}, got {x!r}"
                    )
                w.append(x)
            return PlanEdge(
                self._state(value.get("src"), f"{where}.src"),
                self._state(value.get("dst"), f"{where}.dst"),
                w[0],
                w[1],
            )

        return self._list(key, edge)

    def product(self, key: str) -> list[tuple[Hashable, int]]:
        def pair(value: Any, where: str) -> tuple[Hashable, int]:
            if (
                not isinstance(value, list)
                or len(value) != 2
                or not isinstance(value[1], int)
                or isinstance(value[1], bool)
            ):
                raise PlanError(
                    f"plan document: {where} must be [state, automaton state], got {value!r}"
                )
            return (self._state(value[0], f"{where}[0]"), value[1])

        return self._list(key, pair, optional=True)

    def labels(self, key: str) -> list[frozenset[str]]:
        def label(value: Any, where: str) -> frozenset[str]:
            if not isinstance(value, list) or not all(isinstance(a, str) for a in value):
                raise PlanError(f"plan document: {where} must be a list of atoms, got {value!r}")
            return frozenset(value)

        return self._list(key, label, optional=True)

    def opt_rate(self, key: str) -> Fraction | None:
        """Like :meth:`rate`, but a missing key or null is None."""
        return None if self.data.get(key) is None else self.rate(key)

    def rate(self, key: str) -> Fraction:
        text = self.get(key, str)
        num, sep, den = (t.strip() for t in text.partition("/"))
        if not (sep and num.lstrip("-").isdigit() and den.isdigit() and int(den) > 0):
            raise PlanError(
                f"plan document: '{key}' must be an exact fraction \"p/q\", got {text!r}"
            )
        return Fraction(int(num), int(den))
