"""The system side of model checking: a Kripke structure read from a transition system.

:func:`kripke` accepts a :class:`~ltlcomm.graphs.TransitionSystem` (weights ignored) or a
:class:`networkx.DiGraph` whose nodes carry a ``labels`` attribute. It validates the labels
of every node once, and numbers the states in the order they are discovered from the
initial ones. Successors are read from the graph only when a state is expanded
(:meth:`Kripke.expand`), so a search that stops early never reads the rest of a large
graph. A state without successors is a deadlock: ``deadlocks="stutter"`` gives it a
self-loop (the last state repeats forever), ``"ignore"`` leaves it without successors (its
finite paths are not behaviours) and ``"error"`` explores the whole reachable part first and
refuses the system if it finds one.

Examples
--------
>>> import networkx as nx
>>> G = nx.DiGraph([("a", "b"), ("b", "a"), ("b", "c")])
>>> G.nodes["a"]["labels"] = ["p"]
>>> K = kripke(G, initial="a")
>>> K.expand(0), K.states
((1,), ['a', 'b'])
>>> K.deadlocks, K.states, K.succ
(('c',), ['a', 'b', 'c'], [(1,), (0, 2), ()])
>>> kripke(G, initial="a", deadlocks="stutter").explore().succ
[(1,), (0, 2), (2,)]
"""

from __future__ import annotations

from collections.abc import Hashable, Iterable, Mapping
from typing import TypeAlias

import networkx as nx

from ltlcomm.errors import (
    DeadlockError,
    ModelCheckError,
    ParameterTypeError,
    TransitionSystemError,
)
from ltlcomm.graphs.transition_system import TransitionSystem

__all__ = ["DEADLOCK_MODES", "Kripke", "System", "graph_from_dict", "kripke"]

State = Hashable
System: TypeAlias = TransitionSystem | nx.DiGraph

#: the values of ``deadlocks=``
DEADLOCK_MODES = ("ignore", "stutter", "error")


class Kripke:
    """The part of a system reachable from its initial states, discovered on demand.

    Use :func:`kripke` to build one. State ``i`` is ``states[i]``, with label
    ``labels[i]``; ``succ[i]`` is None until :meth:`expand` reads its successors.
    """

    __slots__ = ("_adj", "_label_of", "_stutter", "index", "initial", "labels", "states", "succ")

    def __init__(
        self,
        adjacency: Mapping[State, Iterable[State]],
        label_of: Mapping[State, frozenset[str]],
        initial: Iterable[State],
        *,
        stutter: bool,
    ) -> None:
        self._adj = adjacency
        self._label_of = label_of
        self._stutter = stutter
        self.states: list[State] = []
        """``states[i]``: the system's state numbered ``i``."""
        self.labels: list[frozenset[str]] = []
        """``labels[i]``: the atoms true in state ``i``."""
        self.succ: list[tuple[int, ...] | None] = []
        """``succ[i]``: the successors of state ``i`` once expanded (a deadlock's own
        number under ``"stutter"``), else None."""
        self.index: dict[State, int] = {}
        self.initial: tuple[int, ...] = tuple(dict.fromkeys(self._number(s) for s in initial))
        """The initial states' numbers."""

    def _number(self, s: State) -> int:
        i = self.index.get(s)
        if i is None:
            i = self.index[s] = len(self.states)
            self.states.append(s)
            self.labels.append(self._label_of[s])
            self.succ.append(None)
        return i

    def expand(self, i: int) -> tuple[int, ...]:
        """The successors of state ``i`` (read from the graph on the first call)."""
        out = self.succ[i]
        if out is None:
            index = self.index
            numbered = []
            for t in self._adj[self.states[i]]:
                j = index.get(t)
                if j is None:
                    j = self._number(t)
                numbered.append(j)
            out = tuple(numbered)
            if not out and self._stutter:
                out = (i,)
            self.succ[i] = out
        return out

    def explore(self) -> Kripke:
        """Expand every reachable state; returns ``self``."""
        k = 0
        while k < len(self.states):
            if self.succ[k] is None:
                self.expand(k)
            k += 1
        return self

    @property
    def deadlocks(self) -> tuple[State, ...]:
        """The reachable states without successors in the system (explores it all)."""
        self.explore()
        adj = self._adj
        return tuple(s for s in self.states if not adj[s])

    def all_labels(self) -> Iterable[frozenset[str]]:
        """The labels of every state of the system, reachable or not."""
        return self._label_of.values()

    @property
    def num_expanded(self) -> int:
        """How many states have been expanded so far."""
        return sum(1 for x in self.succ if x is not None)

    @property
    def num_edges(self) -> int:
        """The edges of the expanded states (a stutter loop counts as one)."""
        return sum(len(x) for x in self.succ if x is not None)


def _digraph_labels(G: nx.DiGraph) -> dict[State, frozenset[str]]:
    out: dict[State, frozenset[str]] = {}
    empty: frozenset[str] = frozenset()
    shared: dict[object, frozenset[str]] = {}  # equal labels validated once, stored once
    for s, data in G.nodes(data=True):
        raw = data.get("labels")
        if raw is None:
            if "label" in data:
                raise TransitionSystemError(
                    f"node {s!r} has a 'label' attribute but no 'labels': the model checker "
                    "reads the atoms true in a state from 'labels' (an iterable of atom "
                    f"names); set G.nodes[{s!r}]['labels'], or pass the TransitionSystem itself"
                )
            out[s] = empty
            continue
        label = None
        if type(raw) is tuple or type(raw) is frozenset:
            try:
                label = shared.get(raw)
            except TypeError:  # a tuple holding something unhashable
                label = _coerce_label(s, raw)
        if label is None:
            label = _coerce_label(s, raw)
            label = shared.setdefault(label, label)
            if type(raw) is tuple:
                shared[raw] = label
        out[s] = label
    return out


def _coerce_label(s: State, raw: object) -> frozenset[str]:
    if isinstance(raw, str | bytes):
        raise TransitionSystemError(
            f"node {s!r} has labels {raw!r}, a string; labels is an iterable of atom "
            f"names: write [{raw!r}]"
        )
    try:
        atoms = frozenset(raw)  # type: ignore[call-overload]
    except TypeError:
        raise TransitionSystemError(
            f"node {s!r} has labels {raw!r}, which is not an iterable of atom names"
        ) from None
    for a in atoms:
        if not isinstance(a, str) or not a:
            raise TransitionSystemError(
                f"node {s!r}: labels must be non-empty atom names (str), got {a!r}"
            )
    return atoms


def _initial_states(system: System, graph: nx.DiGraph, initial: object) -> list[State]:
    if initial is None:
        if isinstance(system, TransitionSystem):
            return [system.initial]
        raise ModelCheckError(
            "model checking a networkx graph needs its initial states: pass initial=<a "
            "state> or initial=[<states>]"
        )
    try:
        single = initial in graph
    except TypeError:  # unhashable: a list of states
        single = False
    if single:
        return [initial]
    if isinstance(initial, str | bytes) or not isinstance(initial, Iterable):
        raise ModelCheckError(f"the initial state {initial!r} is not a state of the system")
    out = list(initial)
    if not out:
        raise ModelCheckError("initial is empty: give at least one initial state")
    for s in out:
        try:
            ok = s in graph
        except TypeError:
            ok = False
        if not ok:
            raise ModelCheckError(f"the initial state {s!r} is not a state of the system")
    return out


def kripke(system: System, initial: object = None, *, deadlocks: str = "ignore") -> Kripke:
    """The Kripke structure of ``system`` from its initial states, explored on demand.

    Parameters
    ----------
    system
        A :class:`~ltlcomm.graphs.TransitionSystem`, or a :class:`networkx.DiGraph` whose
        nodes may carry ``labels`` (an iterable of atom names; missing means no atom).
    initial
        A state, or an iterable of states; required for a DiGraph, for a transition system
        it defaults to its initial state.
    deadlocks
        ``"ignore"``, ``"stutter"`` or ``"error"`` (see the module docstring).

    Raises
    ------
    ModelCheckError
        No or unknown initial state, an unknown deadlock mode.
    ParameterTypeError
        A system of another type.
    DeadlockError
        ``deadlocks="error"`` and some reachable state has no successor; names them.
    TransitionSystemError
        A node's ``labels`` is not an iterable of atom names.
    """
    if deadlocks not in DEADLOCK_MODES:
        raise ModelCheckError(
            f"unknown deadlock mode {deadlocks!r}; choose one of {', '.join(DEADLOCK_MODES)}"
        )
    if isinstance(system, TransitionSystem):
        G = system.graph
        labels: Mapping[State, frozenset[str]] = system.labels
    elif isinstance(system, nx.DiGraph):
        G = system
        labels = _digraph_labels(G)
    else:
        kind = "an undirected graph" if isinstance(system, nx.Graph) else type(system).__name__
        raise ParameterTypeError(
            f"the system must be a TransitionSystem or a networkx.DiGraph, got {kind}"
        )
    roots = _initial_states(system, G, initial)
    # networkx's successor dicts (G.succ without the view layer: this is the hot path)
    K = Kripke(G._succ, labels, roots, stutter=deadlocks == "stutter")
    if deadlocks == "error":
        names = K.deadlocks
        if names:
            shown = ", ".join(repr(s) for s in names[:10]) + (", ..." if len(names) > 10 else "")
            raise DeadlockError(
                f"{len(names)} reachable state{'s' if len(names) > 1 else ''} without "
                f"successors: {shown}; add their outgoing edges, or choose "
                "deadlocks='ignore' (finite paths are not behaviours) or 'stutter' (the "
                "last state repeats forever)",
                states=names,
            )
    return K


def graph_from_dict(data: Mapping[str, object]) -> tuple[nx.DiGraph, list[State]]:
    """A plain JSON graph ``{"states", "initial", "labels", "edges"}`` as a DiGraph.

    ``states`` lists the state names (str or int); ``initial`` is one of them or a list of
    them; ``labels`` (optional) maps a state to the list of atoms true there (missing: none;
    JSON object keys are strings, so a state is found by its name written as text);
    ``edges`` is a list of ``[source, target]`` pairs.

    Returns
    -------
    (graph, initial)
        The graph with a ``labels`` attribute on every node, and the initial states.

    Raises
    ------
    TransitionSystemError
        Naming the entry that is wrong.

    Examples
    --------
    >>> G, init = graph_from_dict({"states": ["a", "b"], "initial": "a",
    ...     "labels": {"b": ["p"]}, "edges": [["a", "b"], ["b", "a"]]})
    >>> init, sorted(G.edges), G.nodes["b"]["labels"]
    (['a'], [('a', 'b'), ('b', 'a')], ('p',))
    """
    if not isinstance(data, Mapping):
        raise TransitionSystemError(
            f"a system must be a JSON object with 'states', 'initial', 'labels' and 'edges', "
            f"got {type(data).__name__}"
        )
    for key in ("states", "initial", "edges"):
        if key not in data:
            raise TransitionSystemError(
                f"the system has no {key!r} entry; a plain graph is {{'states': [...], "
                "'initial': ..., 'labels': {state: [atoms]}, 'edges': [[s, t], ...]}"
            )
    unknown = sorted(set(data) - {"states", "initial", "labels", "edges"})
    if unknown:
        raise TransitionSystemError(
            f"unknown entr{'ies' if len(unknown) > 1 else 'y'} {', '.join(map(repr, unknown))}; "
            "a plain graph has only 'states', 'initial', 'labels' and 'edges'"
        )
    states = data["states"]
    if not isinstance(states, list) or not states:
        raise TransitionSystemError("'states' must be a non-empty list of state names")
    by_name: dict[str, State] = {}
    for k, s in enumerate(states):
        if isinstance(s, bool) or not isinstance(s, str | int):
            raise TransitionSystemError(f"states[{k}] = {s!r}: a state name is a string or int")
        if str(s) in by_name:
            raise TransitionSystemError(f"states[{k}]: the state {s!r} is listed twice")
        by_name[str(s)] = s

    def state(value: object, where: str) -> State:
        if isinstance(value, bool) or not isinstance(value, str | int) or str(value) not in by_name:
            raise TransitionSystemError(f"{where} = {value!r} is not one of the states")
        return by_name[str(value)]

    raw_init = data["initial"]
    if isinstance(raw_init, list):
        if not raw_init:
            raise TransitionSystemError("'initial' is an empty list: give at least one state")
        initial = [state(s, f"initial[{k}]") for k, s in enumerate(raw_init)]
    else:
        initial = [state(raw_init, "initial")]
    G = nx.DiGraph()
    for s in states:
        G.add_node(s, labels=())
    labels = data.get("labels", {})
    if not isinstance(labels, Mapping):
        raise TransitionSystemError("'labels' must be an object: state -> list of atoms")
    for name, atoms in labels.items():
        s = state(name, "a key of 'labels'")
        if not isinstance(atoms, list) or not all(isinstance(a, str) and a for a in atoms):
            raise TransitionSystemError(
                f"labels[{name!r}] = {atoms!r}: the atoms true in a state are a list of "
                "non-empty strings"
            )
        G.nodes[s]["labels"] = tuple(atoms)
    edges = data["edges"]
    if not isinstance(edges, list):
        raise TransitionSystemError("'edges' must be a list of [source, target] pairs")
    for k, e in enumerate(edges):
        if not isinstance(e, list) or len(e) != 2:
            raise TransitionSystemError(f"edges[{k}] = {e!r}: an edge is a [source, target] pair")
        G.add_edge(state(e[0], f"edges[{k}][0]"), state(e[1], f"edges[{k}][1]"))
    return G, initial
