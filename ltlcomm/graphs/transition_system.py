"""Weighted transition systems: the abstraction T of the paper (Definition 4, (30)).

A state of T is a region of interest; an edge ``s -> s'`` means that the controller can
drive every state of ``s`` into ``s'`` and carries two weights: ``w1`` communications
(the paper's M) and ``w2`` time steps (k_M), plus an optional payload (the trajectory that
realises the edge). The labelling ``g`` gives the propositions true in each state.

Examples
--------
>>> from ltlcomm.graphs import TransitionSystem
>>> ts = TransitionSystem(
...     states=["R1", "R2"],
...     initial="R1",
...     labels={"R1": {"R1"}, "R2": {"R2"}},
...     edges=[("R1", "R2", 3, 30), ("R2", "R1", 2, 25)],
... )
>>> ts.graph.edges["R1", "R2"]["w1"], ts.graph.edges["R1", "R2"]["w2"]
(3, 30)
>>> TransitionSystem.from_json(ts.to_json()) == ts
True
"""

from __future__ import annotations

import json
import math
import os
import reprlib
from collections.abc import Hashable, Iterable, Mapping, Sequence
from typing import Any

import networkx as nx

from ltlcomm.errors import TransitionSystemError

__all__ = ["FORMAT", "VERSION", "TransitionSystem"]

FORMAT = "ltlcomm.transition-system"
VERSION = 1

State = Hashable
EdgeTuple = tuple[Any, Any, int, int, "dict[str, Any] | None"]


def _check_weight(value: object, name: str, minimum: int, where: str) -> int:
    # bool is an int subclass; True as a weight is a bug in the caller, not a 1.
    if isinstance(value, bool) or not isinstance(value, int):
        raise TransitionSystemError(
            f"{where}: {name} must be an integer >= {minimum}, got {value!r} "
            f"({type(value).__name__}); {name} counts "
            f"{'communications' if name == 'w1' else 'time steps'}"
        )
    if value < minimum:
        raise TransitionSystemError(
            f"{where}: {name} must be an integer >= {minimum}, got {value}"
            + (
                "; every transition takes at least one time step"
                if name == "w2"
                else "; a transition cannot use a negative number of communications"
            )
        )
    return int(value)


def _check_states(states: Sequence[State]) -> tuple[list[State], set[State]]:
    """The states as a list, and as a set; each hashable, none twice."""
    if isinstance(states, str | bytes):
        raise TransitionSystemError(
            f"states must be a sequence of state names, got the string {states!r}"
        )
    state_list = list(states)
    if not state_list:
        raise TransitionSystemError("a transition system needs at least one state")
    seen: set[State] = set()
    for s in state_list:
        try:
            hash(s)
        except TypeError:
            raise TransitionSystemError(
                f"state {s!r} is not hashable; use strings as state names"
            ) from None
        if s in seen:
            raise TransitionSystemError(f"state {s!r} is listed twice in states")
        seen.add(s)
    return state_list, seen


def _check_labels(
    labels: Mapping[State, Iterable[str]], state_list: list[State], seen: set[State]
) -> dict[State, frozenset[str]]:
    """Each state's label as a frozenset of non-empty proposition names."""
    if not isinstance(labels, Mapping):
        raise TransitionSystemError(
            f"labels must map each state to its set of propositions, got {type(labels).__name__}"
        )
    for s in labels:
        if s not in seen:
            raise TransitionSystemError(
                f"labels names the state {s!r}, which is not one of the states "
                f"{_preview(state_list)}"
            )
    label_map: dict[State, frozenset[str]] = {}
    for s in state_list:
        if s not in labels:
            raise TransitionSystemError(
                f"state {s!r} has no label: give labels[{s!r}] = the set of propositions "
                "true there (an empty set if none)"
            )
        label_map[s] = _check_label(s, labels[s])
    return label_map


def _check_label(s: State, raw: Iterable[str]) -> frozenset[str]:
    if isinstance(raw, str):
        raise TransitionSystemError(
            f"labels[{s!r}] must be a set of proposition names, got the string "
            f"{raw!r}; write {{{raw!r}}}"
        )
    try:
        label = frozenset(raw)
    except TypeError:
        raise TransitionSystemError(
            f"labels[{s!r}] must be a set of proposition names, got {raw!r}"
        ) from None
    for atom in label:
        if not isinstance(atom, str) or not atom:
            raise TransitionSystemError(
                f"labels[{s!r}] contains {atom!r}; propositions are non-empty strings"
            )
    return label


def _check_edge(
    i: int,
    e: Sequence[Any],
    seen: set[State],
    state_list: list[State],
    allow_self_loops: bool,
    allow_rate_above_one: bool,
) -> EdgeTuple:
    """Edge ``i`` as ``(src, dst, w1, w2, payload)``, its ends, weights and payload checked
    (a second edge between the same states is the caller's check)."""
    if isinstance(e, str | bytes) or not isinstance(e, Sequence) or len(e) not in (4, 5):
        raise TransitionSystemError(
            f"edge {i}: expected (src, dst, w1, w2) or (src, dst, w1, w2, payload), got {e!r}"
        )
    src, dst, w1, w2 = e[0], e[1], e[2], e[3]
    payload = e[4] if len(e) == 5 else None
    where = f"edge {i} ({src!r} -> {dst!r})"
    for end, name in ((src, "source"), (dst, "target")):
        if end not in seen:
            raise TransitionSystemError(
                f"{where}: the {name} {end!r} is not one of the states {_preview(state_list)}"
            )
    if src == dst and not allow_self_loops:
        raise TransitionSystemError(
            f"{where}: self-loop; the transition system of the paper has none (a region "
            "is not reached from itself). Pass allow_self_loops=True if you mean it"
        )
    w1 = _check_weight(w1, "w1", 0, where)
    w2 = _check_weight(w2, "w2", 1, where)
    if w1 > w2 and not allow_rate_above_one:
        raise TransitionSystemError(
            f"{where}: w1 = {w1} communications over w2 = {w2} time steps; the plant "
            "communicates at most once per time step, so w1 <= w2 (pass "
            "allow_rate_above_one=True for a weighted graph that is not a T)"
        )
    if payload is not None and not isinstance(payload, dict):
        raise TransitionSystemError(
            f"{where}: the payload must be a JSON-serialisable dict or None, got "
            f"{type(payload).__name__}"
        )
    return (src, dst, w1, w2, payload)


class TransitionSystem:
    """A labelled transition system whose edges carry communications and time steps.

    Parameters
    ----------
    states : sequence of hashable
        The states (region names in practice), in a fixed order. Duplicates are an error.
    initial : hashable
        The initial state ``s_init``; must be one of `states`.
    labels : mapping state -> iterable of str
        The propositions true in each state (``g(s)``). Every state needs an entry; in the
        paper's T each state satisfies exactly its own region proposition, but any set
        (also the empty set) is allowed.
    edges : iterable of tuples
        ``(src, dst, w1, w2)`` or ``(src, dst, w1, w2, payload)``: ``w1`` an int >= 0 (the
        number of communications M), ``w2`` an int >= 1 (the number of time steps k_M),
        ``payload`` a JSON-serialisable dict or None (the trajectory behind the edge). At
        most one edge per ordered pair of states.
    allow_self_loops : bool, default False
        The paper's T has no self-loops (a region is never "reached from itself"); set True
        for general transition systems.
    allow_rate_above_one : bool, default False
        The plant communicates at most once per time step, so every edge of a T has
        ``w1 <= w2``; set True for weighted graphs that are not a T (as in tests of the
        rate algorithms).

    Raises
    ------
    TransitionSystemError
        Naming the bad state or edge: unknown or duplicate state, missing label, unknown
        initial state, negative ``w1``, ``w2 < 1``, non-integer weights, ``w1 > w2`` (more
        communications than time steps) when `allow_rate_above_one` is False, duplicate
        edge, self-loop when `allow_self_loops` is False, payload that is not a dict.

    Examples
    --------
    >>> ts = TransitionSystem(["a", "b"], "a", {"a": {"p"}, "b": set()},
    ...                       [("a", "b", 1, 4), ("b", "a", 0, 2)])
    >>> ts.successors("a")
    ('b',)
    >>> sorted(ts.label("a")), ts.is_exclusive
    (['p'], True)
    """

    __slots__ = (
        "_allow_rate_above_one",
        "_allow_self_loops",
        "_edges",
        "_graph",
        "_initial",
        "_labels",
        "_states",
    )

    def __init__(
        self,
        states: Sequence[State],
        initial: State,
        labels: Mapping[State, Iterable[str]],
        edges: Iterable[Sequence[Any]] = (),
        *,
        allow_self_loops: bool = False,
        allow_rate_above_one: bool = False,
    ) -> None:
        state_list, seen = _check_states(states)
        if initial not in seen:
            raise TransitionSystemError(
                f"the initial state {initial!r} is not one of the states {_preview(state_list)}"
            )
        label_map = _check_labels(labels, state_list, seen)
        graph = nx.DiGraph()
        for s in state_list:
            graph.add_node(s, label=label_map[s])
        edge_list: list[EdgeTuple] = []
        for i, e in enumerate(edges):
            edge = _check_edge(i, e, seen, state_list, allow_self_loops, allow_rate_above_one)
            src, dst, w1, w2, payload = edge
            if graph.has_edge(src, dst):
                raise TransitionSystemError(
                    f"edge {i} ({src!r} -> {dst!r}): a second edge between the same states; "
                    "keep one edge per ordered pair (the best trajectory)"
                )
            graph.add_edge(src, dst, w1=w1, w2=w2, payload=payload)
            edge_list.append(edge)

        self._states: tuple[State, ...] = tuple(state_list)
        self._initial = initial
        self._labels = label_map
        self._edges: tuple[EdgeTuple, ...] = tuple(edge_list)
        self._allow_self_loops = bool(allow_self_loops)
        self._allow_rate_above_one = bool(allow_rate_above_one)
        self._graph: nx.DiGraph = nx.freeze(graph)

    # --- read access ----------------------------------------------------------------------

    @property
    def states(self) -> tuple[State, ...]:
        """The states, in the order given."""
        return self._states

    @property
    def initial(self) -> State:
        """The initial state ``s_init``."""
        return self._initial

    @property
    def labels(self) -> Mapping[State, frozenset[str]]:
        """State -> frozenset of the propositions true there (a copy)."""
        return dict(self._labels)

    @property
    def edges(self) -> tuple[EdgeTuple, ...]:
        """The edges as ``(src, dst, w1, w2, payload)`` tuples, in the order given."""
        return self._edges

    @property
    def allow_rate_above_one(self) -> bool:
        """Whether edges with ``w1 > w2`` were allowed at construction (not stored in JSON:
        a T read from a file always has ``w1 <= w2``)."""
        return self._allow_rate_above_one

    @property
    def allow_self_loops(self) -> bool:
        """Whether self-loops were allowed at construction."""
        return self._allow_self_loops

    @property
    def graph(self) -> nx.DiGraph:
        """The frozen networkx DiGraph (node attr ``label``; edge attrs ``w1 w2 payload``)."""
        return self._graph

    @property
    def atoms(self) -> frozenset[str]:
        """Every proposition that labels some state."""
        return frozenset().union(*self._labels.values())

    @property
    def is_exclusive(self) -> bool:
        """True when each state satisfies at most one proposition (as in the paper's T)."""
        return all(len(label) <= 1 for label in self._labels.values())

    def label(self, state: State) -> frozenset[str]:
        """Return ``g(state)``, the propositions true in `state`."""
        try:
            return self._labels[state]
        except KeyError:
            raise TransitionSystemError(f"{state!r} is not a state of this system") from None

    def successors(self, state: State) -> tuple[State, ...]:
        """Return the successors of `state`, in edge order."""
        if state not in self._labels:
            raise TransitionSystemError(f"{state!r} is not a state of this system")
        return tuple(self._graph.successors(state))

    def edge(self, src: State, dst: State) -> tuple[int, int, dict[str, Any] | None]:
        """Return ``(w1, w2, payload)`` of the edge ``src -> dst``."""
        try:
            d = self._graph.edges[src, dst]
        except KeyError:
            raise TransitionSystemError(f"there is no edge {src!r} -> {dst!r}") from None
        return d["w1"], d["w2"], d["payload"]

    def __len__(self) -> int:
        return len(self._states)

    def __repr__(self) -> str:
        return (
            f"TransitionSystem({len(self._states)} states, {len(self._edges)} edges, "
            f"initial={self._initial!r})"
        )

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, TransitionSystem):
            return NotImplemented
        return (
            self._states == other._states
            and self._initial == other._initial
            and self._labels == other._labels
            and set(self._edges_key()) == set(other._edges_key())
            and self._allow_self_loops == other._allow_self_loops
        )

    __hash__ = None  # type: ignore[assignment]

    def _edges_key(self) -> Iterable[tuple[Any, ...]]:
        for src, dst, w1, w2, payload in self._edges:
            yield (src, dst, w1, w2, json.dumps(payload, sort_keys=True))

    # --- JSON -----------------------------------------------------------------------------

    def to_dict(self) -> dict[str, Any]:
        """Return the JSON-ready form (see :meth:`to_json`)."""
        for s in self._states:
            if isinstance(s, bool) or not isinstance(s, str | int):
                raise TransitionSystemError(
                    f"state {s!r} cannot be written to JSON: state names must be str or int"
                )
        return {
            "format": FORMAT,
            "version": VERSION,
            "initial": self._initial,
            "allow_self_loops": self._allow_self_loops,
            "states": [{"name": s, "label": sorted(self._labels[s])} for s in self._states],
            "edges": [
                {"src": src, "dst": dst, "w1": w1, "w2": w2, "payload": payload}
                for src, dst, w1, w2, payload in self._edges
            ],
        }

    def to_json(self, *, indent: int | None = 1) -> str:
        """Return the system as JSON text.

        The document is ``{"format": "ltlcomm.transition-system", "version": 1,
        "initial": ..., "allow_self_loops": ..., "states": [{"name", "label"}, ...],
        "edges": [{"src", "dst", "w1", "w2", "payload"}, ...]}``.

        Raises
        ------
        TransitionSystemError
            If a state name is not a str or int, or a payload is not JSON-serialisable.
        """
        data = self.to_dict()
        try:
            return json.dumps(data, indent=indent, allow_nan=False)
        except (TypeError, ValueError) as exc:
            raise TransitionSystemError(
                f"the transition system cannot be written as JSON: {exc}; edge payloads must "
                "hold only dicts, lists, str, int, finite float, bool and None"
            ) from None

    @classmethod
    def from_dict(cls, data: Mapping[str, Any]) -> TransitionSystem:
        """Build a system from the form :meth:`to_dict` returns; validates everything."""
        if not isinstance(data, Mapping):
            raise TransitionSystemError(
                f"a transition-system document must be a JSON object, got {type(data).__name__}"
            )
        fmt = data.get("format")
        if fmt != FORMAT:
            raise TransitionSystemError(
                f"'format' must be {FORMAT!r}, got {fmt!r}: this is not an ltlcomm "
                "transition-system file"
            )
        version = data.get("version")
        if version != VERSION:
            raise TransitionSystemError(
                f"'version' {version!r} is not supported; this ltlcomm reads version {VERSION}"
            )
        for key in ("initial", "states", "edges"):
            if key not in data:
                raise TransitionSystemError(f"the document has no {key!r} entry")
        raw_states = data["states"]
        if not isinstance(raw_states, list):
            raise TransitionSystemError("'states' must be a list of {name, label} objects")
        names: list[Any] = []
        labels: dict[Any, Any] = {}
        _check_name(data["initial"], "'initial'")
        for i, entry in enumerate(raw_states):
            if not isinstance(entry, Mapping) or "name" not in entry or "label" not in entry:
                raise TransitionSystemError(
                    f"states[{i}] must be an object with 'name' and 'label', got {_short(entry)}"
                )
            _check_name(entry["name"], f"states[{i}].name")
            if not isinstance(entry["label"], list):
                raise TransitionSystemError(
                    f"states[{i}].label must be a list of proposition names, got "
                    f"{_short(entry['label'])}"
                )
            names.append(entry["name"])
            if entry["name"] in labels:
                raise TransitionSystemError(f"states[{i}]: state {entry['name']!r} listed twice")
            labels[entry["name"]] = entry["label"]
        raw_edges = data["edges"]
        if not isinstance(raw_edges, list):
            raise TransitionSystemError("'edges' must be a list of {src, dst, w1, w2} objects")
        edges = []
        for i, entry in enumerate(raw_edges):
            if not isinstance(entry, Mapping) or not {"src", "dst", "w1", "w2"} <= set(entry):
                raise TransitionSystemError(
                    f"edges[{i}] must be an object with 'src', 'dst', 'w1', 'w2' "
                    f"(and optionally 'payload'), got {_short(entry)}"
                )
            _check_name(entry["src"], f"edges[{i}].src")
            _check_name(entry["dst"], f"edges[{i}].dst")
            for key in ("w1", "w2"):
                w = entry[key]
                if isinstance(w, int) and not isinstance(w, bool) and abs(w) > _MAX_WEIGHT:
                    raise TransitionSystemError(
                        f"edges[{i}].{key} has {len(str(abs(w)))} digits; a count of "
                        f"{'communications' if key == 'w1' else 'time steps'} above 2^53 "
                        "is not plausible (the file is corrupt)"
                    )
            _check_payload(entry.get("payload"), f"edges[{i}].payload")
            edges.append(
                (entry["src"], entry["dst"], entry["w1"], entry["w2"], entry.get("payload"))
            )
        allow = data.get("allow_self_loops", False)
        if not isinstance(allow, bool):
            raise TransitionSystemError(f"'allow_self_loops' must be true or false, got {allow!r}")
        return cls(names, data["initial"], labels, edges, allow_self_loops=allow)

    @classmethod
    def from_json(cls, text: str | bytes) -> TransitionSystem:
        """Read a system from JSON text written by :meth:`to_json`.

        Raises
        ------
        TransitionSystemError
            If the text is not JSON, has the wrong ``format``/``version``, or describes an
            invalid system (the message names the bad state or edge).
        """
        from ltlcomm._files import load_json

        data = load_json(text, error=TransitionSystemError, source="the text")
        return cls.from_dict(data)  # type: ignore[arg-type]  # from_dict checks the type

    def write(self, path: str | os.PathLike[str]) -> None:
        """Write the system as JSON to `path`, atomically.

        Through :func:`ltlcomm._write.atomic_write_text`: a fresh temporary file in the
        same directory, fsynced, then renamed over `path`; a reader sees the old or the
        new file, never a partial one; a symlink at `path` is replaced, not followed; no
        temporary file is left on failure.
        """
        from ltlcomm._write import atomic_write_text

        atomic_write_text(path, self.to_json())

    @classmethod
    def read(cls, path: str | os.PathLike[str]) -> TransitionSystem:
        """Read a system from a JSON file written by :meth:`write`.

        Only a regular file is read (a FIFO or a directory is refused, never waited on).

        Raises
        ------
        TransitionSystemError
            Naming the file and what is wrong: not a regular file, bytes that are not
            UTF-8 (with the byte offset and line), malformed or too deeply nested JSON,
            or an invalid system.
        OSError
            When the file is missing or unreadable.
        """
        from ltlcomm._files import load_json, read_bytes

        data = load_json(
            read_bytes(path, error=TransitionSystemError),
            error=TransitionSystemError,
            source=str(path),
        )
        try:
            return cls.from_dict(data)  # type: ignore[arg-type]  # from_dict checks the type
        except TransitionSystemError as exc:
            raise TransitionSystemError(f"{path}: {exc}") from None


_MAX_WEIGHT = 1 << 53


def _short(value: object, limit: int = 80) -> str:
    text = reprlib.repr(value)
    return text if len(text) <= limit else text[:limit] + "..."


def _check_name(value: object, where: str) -> None:
    # state names in a document are JSON strings or integers (what to_dict writes)
    if isinstance(value, bool) or not isinstance(value, str | int):
        raise TransitionSystemError(
            f"{where} must be a state name (a string or an integer), got {_short(value)}"
        )


def _finite(x: object) -> bool:
    if isinstance(x, float):
        return math.isfinite(x)
    return isinstance(x, int) and not isinstance(x, bool) and abs(x) < _MAX_NUMBER


_MAX_NUMBER = 10**300


def _check_payload(payload: object, where: str) -> None:
    """The shape of a payload's arrays: ``states``/``inputs``/``K`` are lists of rows of
    finite numbers, ``comm_times`` a list of integers (what a trajectory writes)."""
    if not isinstance(payload, Mapping):
        return  # None, or a non-dict that the constructor reports
    for key in ("states", "inputs", "K"):
        if key not in payload:
            continue
        rows = payload[key]
        ok = isinstance(rows, list) and all(
            isinstance(r, list) and all(_finite(x) for x in r) for r in rows
        )
        if ok and rows and len({len(r) for r in rows}) != 1:
            ok = False
        if not ok:
            raise TransitionSystemError(
                f"{where}.{key} must be a list of rows of equal length holding finite "
                f"numbers, got {_short(rows)}"
            )
    if "comm_times" in payload:
        times = payload["comm_times"]
        if not isinstance(times, list) or not all(
            isinstance(t, int) and not isinstance(t, bool) for t in times
        ):
            raise TransitionSystemError(
                f"{where}.comm_times must be a list of integers, got {_short(times)}"
            )


def _preview(items: Sequence[Any], limit: int = 6) -> str:
    shown = ", ".join(repr(x) for x in items[:limit])
    return "[" + shown + (", ..." if len(items) > limit else "") + "]"
