"""LTL model checking of a transition system: :func:`model_check` and its result.

Does every infinite path of the system from an initial state satisfy the formula? The
checker translates the negation ``!f`` into a Büchi automaton, explores the product of the
system with it on the fly (:mod:`ltlcomm.checking.product`) and stops at the first
accepting cycle, which is a behaviour of the system that violates ``f``. A Büchi automaton
can be given instead of the formula: the automaton of the *bad* behaviours, as Spin's
never claims are.

Examples
--------
A light that is red, then green, then yellow, then red again; from red it may also stay
red (``r -> r``):

>>> import networkx as nx
>>> G = nx.DiGraph([("r", "g"), ("g", "y"), ("y", "r"), ("r", "r")])
>>> for s in G:
...     G.nodes[s]["labels"] = {s}
>>> model_check(G, "G (y -> F r)", initial="r").holds
True
>>> result = model_check(G, "G F g", initial="r")
>>> bool(result), result.counterexample.prefix, result.counterexample.cycle
(False, (), ('r',))
>>> str(result.trace())
'cycle{r}'
"""

from __future__ import annotations

import functools
import gc
import time
from collections.abc import Hashable
from dataclasses import dataclass, field

from ltlcomm.checking.product import OnTheFlyProduct
from ltlcomm.checking.system import Kripke, System, kripke
from ltlcomm.checking.word import Word
from ltlcomm.errors import ModelCheckError, NotSupportedError, ParameterTypeError
from ltlcomm.logic import Formula, Not, as_formula
from ltlcomm.omega.automaton import BuchiAutomaton, GeneralizedBuchiAutomaton
from ltlcomm.omega.translate import BACKENDS, translate

__all__ = ["CheckResult", "CheckStats", "Counterexample", "check_backend", "model_check"]

State = Hashable


def check_backend(backend: str) -> str:
    """Return ``backend`` if :func:`~ltlcomm.omega.translate` knows it.

    Raises
    ------
    ModelCheckError
        For any other name; the message lists the known ones.
    """
    if not isinstance(backend, str) or backend not in BACKENDS:
        raise ModelCheckError(
            f"unknown backend {backend!r}; choose one of {', '.join(BACKENDS)} "
            "('tableau' is built in, 'spot' needs Spot's Python bindings)"
        )
    return backend


@functools.lru_cache(maxsize=256)
def negation_automaton(formula: Formula, backend: str, exclusive: bool) -> BuchiAutomaton:
    """The Büchi automaton of ``!formula`` (cached: automata are immutable)."""
    return translate(Not(formula), check_backend(backend), exclusive=exclusive)


@dataclass(frozen=True, slots=True)
class CheckStats:
    """What a model-checking run cost."""

    product_states: int
    """Product states the emptiness check visited (on the fly: it stops at the first
    accepting cycle, so this can be far below ``system_states * automaton_states``)."""
    product_edges: int
    """Product edges it followed."""
    system_states: int
    """The system's states whose successors the search read (the system too is explored
    on the fly)."""
    system_edges: int
    """Their edges (stutter loops included)."""
    automaton_states: int
    """The states of the automaton of the negated property."""
    counterexample_states: int
    """Product states the two searches for a short counterexample visited (0 if none)."""
    seconds: float
    """Wall time of the whole call, translation included."""
    translation_seconds: float
    """The part spent translating ``!formula``."""


@dataclass(frozen=True, slots=True)
class Counterexample:
    """A behaviour of the system that violates the property: ``prefix . cycle^omega``.

    ``prefix + cycle`` is a path of the system from an initial state (``prefix[0]``, or
    ``cycle[0]`` when the prefix is empty), and the last state of ``cycle`` has an edge
    back to ``cycle[0]`` (under ``deadlocks="stutter"`` that edge may be the added
    self-loop of a deadlock).
    """

    prefix: tuple[State, ...]
    """The states visited once."""
    cycle: tuple[State, ...]
    """The states repeated forever (at least one)."""
    prefix_labels: tuple[frozenset[str], ...]
    """The labels of the prefix states."""
    cycle_labels: tuple[frozenset[str], ...]
    """The labels of the cycle states."""

    def trace(self) -> Word:
        """The letters of the behaviour: the labels of its states."""
        return Word(self.prefix_labels, self.cycle_labels)

    def __str__(self) -> str:
        def part(states: tuple[State, ...], labels: tuple[frozenset[str], ...]) -> str:
            return ", ".join(
                f"{s} {{{', '.join(sorted(x))}}}" for s, x in zip(states, labels, strict=True)
            )

        head = f"prefix: {part(self.prefix, self.prefix_labels)}\n" if self.prefix else ""
        return head + f"cycle:  {part(self.cycle, self.cycle_labels)}"


@dataclass(frozen=True)
class CheckResult:
    """The answer of :func:`model_check`; ``bool(result)`` is :attr:`holds`."""

    holds: bool
    """Whether every infinite path from an initial state satisfies the formula."""
    counterexample: Counterexample | None
    """None when the formula holds, else a violating lasso (see :func:`model_check`)."""
    stats: CheckStats
    """Sizes and times."""
    automaton: BuchiAutomaton
    """The automaton of the bad behaviours that was used."""
    formula: Formula | None
    """The formula checked (None when an automaton was given)."""
    _system: Kripke = field(repr=False, compare=False)

    @functools.cached_property
    def deadlocks(self) -> tuple[State, ...]:
        """The reachable states without successors. The search may have stopped early,
        so the first access explores the rest of the system (once)."""
        return self._system.deadlocks

    def __bool__(self) -> bool:
        return self.holds

    def trace(self) -> Word | None:
        """The letters of the counterexample, or None when the formula holds."""
        return None if self.counterexample is None else self.counterexample.trace()


def _bad_automaton(
    formula: Formula | str | BuchiAutomaton | GeneralizedBuchiAutomaton,
    K: Kripke,
    backend: str,
) -> tuple[BuchiAutomaton, Formula | None]:
    if isinstance(formula, GeneralizedBuchiAutomaton):
        formula = formula.degeneralize()
    if isinstance(formula, BuchiAutomaton):
        if formula.metadata.get("exclusive"):
            alphabet = frozenset(formula.atoms)
            for label in K.all_labels():
                both = sorted(label & alphabet)
                if len(both) > 1:
                    raise NotSupportedError(
                        "the automaton was built for exclusive propositions, but a state "
                        f"satisfies {both}; build it with exclusive=False"
                    )
        return formula, None
    if not isinstance(formula, str | Formula):
        raise ParameterTypeError(
            "the formula must be its text, a Formula, or a BuchiAutomaton of the bad "
            f"behaviours, got {type(formula).__name__}"
        )
    f = as_formula(formula)
    atoms = f.atoms
    # each state carries at most one of the formula's atoms: the automaton only ever reads
    # the empty letter and singletons, and the exclusive-letter automaton is smaller
    exclusive = all(len(label & atoms) <= 1 for label in K.all_labels())
    return negation_automaton(f, backend, exclusive), f


def model_check(
    system: System,
    formula: Formula | str | BuchiAutomaton,
    *,
    initial: object = None,
    backend: str = "tableau",
    deadlocks: str = "ignore",
) -> CheckResult:
    """Check that every infinite path of ``system`` from an initial state satisfies
    ``formula``.

    Parameters
    ----------
    system
        A :class:`~ltlcomm.graphs.TransitionSystem` (weights are ignored), or a
        :class:`networkx.DiGraph` whose nodes carry a ``labels`` attribute: an iterable of
        the atoms true there (a missing attribute means none). An atom that no state
        carries is false everywhere.
    formula
        A next-free LTL formula (text or :class:`~ltlcomm.logic.Formula`), or a
        :class:`~ltlcomm.omega.BuchiAutomaton` of the behaviours to exclude (the negated
        property, like a Spin never claim): the property holds when no path is accepted.
    initial
        A state or an iterable of states. Required for a DiGraph; for a transition system
        it defaults to its initial state.
    backend
        The translator of ``!formula`` (:func:`~ltlcomm.omega.translate`): ``"tableau"``
        (built in) or ``"spot"``, or a command-line tool.
    deadlocks
        What a reachable state without successors means. ``"ignore"``: the finite paths
        that end there are not behaviours (they are listed in
        :attr:`CheckResult.deadlocks`). ``"stutter"``: the last state repeats forever.
        ``"error"``: raise :class:`~ltlcomm.errors.DeadlockError` naming them.

    Returns
    -------
    CheckResult
        ``holds``, and when it is False a :class:`Counterexample`. The search stops at the
        first accepting cycle of the product; the counterexample is then made short:

        * its prefix is a shortest path of the product from an initial state to the
          nearest accepting product state of the accepting component that was found;
        * its cycle is a shortest cycle of the product through that accepting state.

        It is not necessarily the shortest violating lasso of the whole system (another
        component may give a shorter one), and the cycle, a cycle of the product, may go
        round a cycle of the system more than once.

    Raises
    ------
    ModelCheckError
        Unknown backend or deadlock mode, missing or unknown initial state.
    ParameterTypeError
        A formula or system of the wrong type.
    DeadlockError
        ``deadlocks="error"`` and some reachable state has no successor.
    TransitionSystemError
        A node's ``labels`` is not an iterable of atom names.
    NotSupportedError
        An automaton built for exclusive letters, and a state carrying two of its atoms.
    LtlSyntaxError
        Formula text that does not parse.

    Examples
    --------
    Two states that alternate; ``p`` holds in one of them. ``F p`` holds from both,
    ``G p`` fails, and with two initial states the counterexample starts where it must:

    >>> from ltlcomm.graphs import TransitionSystem
    >>> ts = TransitionSystem(["s", "t"], "s", {"s": set(), "t": {"p"}},
    ...                       [("s", "t", 1, 1), ("t", "s", 1, 1)])
    >>> model_check(ts, "G F p").holds
    True
    >>> r = model_check(ts, "G p", initial=["t", "s"])
    >>> r.counterexample.prefix, r.counterexample.cycle
    ((), ('s', 't'))
    """
    start = time.perf_counter()
    check_backend(backend)
    K = kripke(system, initial, deadlocks=deadlocks)
    t0 = time.perf_counter()
    aut, f = _bad_automaton(formula, K, backend)
    translation = time.perf_counter() - t0
    P = OnTheFlyProduct(K, aut)
    # The search allocates millions of small lists and ints and no reference cycles: the
    # cyclic garbage collector would only re-scan the system's graph (about 20% of the time
    # on large systems) without freeing anything.
    collecting = gc.isenabled()
    gc.disable()
    try:
        targets = P.find_accepting_component()
        lasso = None if targets is None else P.shortest_lasso(targets)
    finally:
        if collecting:
            gc.enable()
    cex = None
    if lasso is not None:
        pre, cyc = lasso
        nq = P.nq
        pre_i = [v // nq for v in pre]
        cyc_i = [v // nq for v in cyc]
        cex = Counterexample(
            prefix=tuple(K.states[i] for i in pre_i),
            cycle=tuple(K.states[i] for i in cyc_i),
            prefix_labels=tuple(K.labels[i] for i in pre_i),
            cycle_labels=tuple(K.labels[i] for i in cyc_i),
        )
    stats = CheckStats(
        product_states=P.explored_states,
        product_edges=P.explored_edges,
        system_states=K.num_expanded,
        system_edges=K.num_edges,
        automaton_states=aut.num_states,
        counterexample_states=P.lasso_states,
        seconds=time.perf_counter() - start,
        translation_seconds=translation,
    )
    return CheckResult(
        holds=cex is None,
        counterexample=cex,
        stats=stats,
        automaton=aut,
        formula=f,
        _system=K,
    )
