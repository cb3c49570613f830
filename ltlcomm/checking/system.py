"""The system side of model checking: a Kripke structure read from a transition system.

:func:`kripke` accepts a :class:`~ltlcomm.graphs.TransitionSystem` (weights ignored) or a
:class:`networkx.DiGraph` whose nodes carry a ``labels`` attribute, explores the states
reachable from the initial ones once, and numbers them ``0 .. n-1`` in breadth-first order.
The model checker then works on integers only. A state without successors is a deadlock;
``deadlocks="stutter"`` gives it a self-loop (the last state repeats forever),
``"ignore"`` leaves it without successors (its finite paths are not behaviours) and
``"error"`` refuses the system.

Examples
--------
>>> import networkx as nx
>>> G = nx.DiGraph([("a", "b"), ("b", "a"), ("b", "c")])
>>> G.nodes["a"]["labels"] = ["p"]
>>> K = kripke(G, initial="a", deadlocks="ignore")
>>> K.states, K.succ, [sorted(x) for x in K.labels], K.deadlocks
(('a', 'b', 'c'), ((1,), (0, 2), ()), [['p'], [], []], ('c',))
>>> kripke(G, initial="a", deadlocks="stutter").succ
((1,), (0, 2), (2,))
"""

from __future__ import annotations

from collections.abc import Hashable, Iterable
from dataclasses import dataclass

import networkx as nx

from ltlcomm.errors import DeadlockError, ModelCheckError, TransitionSystemError
from ltlcomm.graphs.transition_system import TransitionSystem

__all__ = ["DEADLOCK_MODES", "Kripke", "System", "kripke"]

State = Hashable
System = TransitionSystem | nx.DiGraph

#: the values of ``deadlocks=``
DEADLOCK_MODES = ("ignore", "stutter", "error")


@dataclass(frozen=True, slots=True)
class Kripke:
    """The reachable part of a system, its states numbered in breadth-first order."""

    states: tuple[State, ...]
    """``states[i]`` is the system's state numbered ``i``."""
    succ: tuple[tuple[int, ...], ...]
    """``succ[i]``: the successors of state ``i`` (a deadlock's own number under
    ``"stutter"``)."""
    labels: tuple[frozenset[str], ...]
    """``labels[i]``: the atoms true in state ``i``."""
    initial: tuple[int, ...]
    """The initial states' numbers."""
    deadlocks: tuple[State, ...]
    """The reachable states without successors (in the system, before stuttering)."""

    @property
    def num_edges(self) -> int:
        """The number of edges (a stutter loop counts as one)."""
        return sum(len(s) for s in self.succ)


def _label(G: nx.DiGraph, s: State) -> frozenset[str]:
    data = G.nodes[s]
    raw = data.get("labels")
    if raw is None:
        if "label" in data:
            raise TransitionSystemError(
                f"node {s!r} has a 'label' attribute but no 'labels': the model checker reads "
                "the atoms true in a state from 'labels' (an iterable of atom names); set "
                f"G.nodes[{s!r}]['labels'], or pass the TransitionSystem itself"
            )
        return frozenset()
    if isinstance(raw, str):
        raise TransitionSystemError(
            f"node {s!r} has labels {raw!r}, a string; labels is an iterable of atom "
            f"names: write [{raw!r}]"
        )
    try:
        atoms = frozenset(raw)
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


def _initial_states(system: System, initial: object) -> list[State]:
    if initial is None:
        if isinstance(system, TransitionSystem):
            return [system.initial]
        raise ModelCheckError(
            "model checking a networkx graph needs its initial states: pass initial=<a "
            "state> or initial=[<states>]"
        )
    graph = system.graph if isinstance(system, TransitionSystem) else system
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
    """Explore the states of ``system`` reachable from its initial states.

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
        No or unknown initial state, an unknown deadlock mode, a system of another type.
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
        label_of = system.label
    elif isinstance(system, nx.DiGraph):
        G = system

        def label_of(s: State) -> frozenset[str]:
            return _label(G, s)

    else:
        kind = "an undirected graph" if isinstance(system, nx.Graph) else type(system).__name__
        raise ModelCheckError(
            f"the system must be a TransitionSystem or a networkx.DiGraph, got {kind}"
        )
    roots = _initial_states(system, initial)
    index: dict[State, int] = {}
    states: list[State] = []
    for s in roots:
        if s not in index:
            index[s] = len(states)
            states.append(s)
    succ: list[tuple[int, ...]] = []
    adj = G.adj
    k = 0
    while k < len(states):
        out = []
        for t in adj[states[k]]:
            i = index.get(t)
            if i is None:
                i = index[t] = len(states)
                states.append(t)
            out.append(i)
        succ.append(tuple(out))
        k += 1
    dead = [i for i, s in enumerate(succ) if not s]
    if dead and deadlocks == "error":
        names = tuple(states[i] for i in dead)
        shown = ", ".join(repr(s) for s in names[:10]) + (", ..." if len(names) > 10 else "")
        raise DeadlockError(
            f"{len(names)} reachable state{'s' if len(names) > 1 else ''} without "
            f"successors: {shown}; add their outgoing edges, or choose deadlocks='ignore' "
            "(finite paths are not behaviours) or 'stutter' (the last state repeats)",
            states=names,
        )
    if deadlocks == "stutter":
        for i in dead:
            succ[i] = (i,)
    return Kripke(
        states=tuple(states),
        succ=tuple(succ),
        labels=tuple(label_of(s) for s in states),
        initial=tuple(dict.fromkeys(index[s] for s in roots)),
        deadlocks=tuple(states[i] for i in dead),
    )
