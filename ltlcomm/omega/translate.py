"""From formulas to Büchi automata: :func:`translate` and the reduction pipeline.

Examples
--------
>>> aut = translate("G F p1 & F p2", backend="tableau")
>>> aut.metadata["backend"], aut.accepts([{"p2"}], [{"p1"}, set()])
('tableau', True)
"""

from __future__ import annotations

from typing import TypeVar

from ltlcomm.errors import ParameterError
from ltlcomm.logic import Formula, Not, as_formula
from ltlcomm.logic.normal import is_eventual, is_syntactic_obligation
from ltlcomm.omega.automaton import BuchiAutomaton, GeneralizedBuchiAutomaton
from ltlcomm.omega.cosimulation import reduce_iterated
from ltlcomm.omega.degeneralize import degeneralize
from ltlcomm.omega.determinism import is_deterministic
from ltlcomm.omega.exclusive import restrict_exclusive
from ltlcomm.omega.factoring import product_of_parts, shape, translation_parts
from ltlcomm.omega.relabel import relabel, with_atoms
from ltlcomm.omega.simulation import reduce_simulation, simulation_cost_at_most
from ltlcomm.omega.tableau import Budget, rewritten, tableau
from ltlcomm.omega.trim import trim
from ltlcomm.omega.waiting import loops_everywhere, with_waiting_state
from ltlcomm.omega.wdba import disjoint, powerset_wdba, refuted_on_words

__all__ = ["BACKENDS", "reduce", "translate"]

A = TypeVar("A", BuchiAutomaton, GeneralizedBuchiAutomaton)

BACKENDS = ("auto", "tableau", "spot", "ltl2tgba", "ltl2ba", "spin", "lbt")

# Above this simulation_cost the generalized automaton goes to degeneralization without
# its simulation round (about 0.5-5 s of CPU at the limit). The cost is that of the
# refinement the simulation will use (letter bitsets or sparse products): with it, of 150
# random formulas 7 more get the round (the final states 1663 -> 1574, one of them 159 ->
# 70, Spot 75), no family's count moves, and fair(5) and R(5) take about 0.5 s and 0.2 s
# more (fair(6) 5.5 s: it times out at 5 s, as Spot does).
GBA_SIMULATION_LIMIT = 10**8


def reduce(
    aut: A, *, exclusive: bool = False, max_rounds: int = 4, budget: Budget | None = None
) -> A:
    """Trim, then alternate direct-simulation reduction and trimming until nothing changes.

    The language is unchanged (on exclusive words only, with ``exclusive``). A ``budget``
    (:class:`~ltlcomm.omega.tableau.Budget`) is checked in every round.
    """
    aut = restrict_exclusive(aut) if exclusive else trim(aut)
    return _reduce_trimmed(aut, exclusive=exclusive, max_rounds=max_rounds, budget=budget)


def _reduce_trimmed(aut: A, *, exclusive: bool, max_rounds: int, budget: Budget | None) -> A:
    """:func:`reduce` on an automaton trimmed already (restricted to exclusive letters,
    with ``exclusive``): the pipeline trims before it asks for the simulation's cost, and
    trimming again found nothing (0.35 ms of Q(4)'s 19 ms).

    One round is all the rounds: on a trimmed automaton, the simulation's reduction
    trimmed is a fixpoint of the reduction
    (:func:`~ltlcomm.omega.simulation.reduce_simulation` is idempotent after trimming),
    so a second round would return its input, and the loop over ``max_rounds`` rounds
    ended there."""
    if max_rounds < 1:
        return aut
    smaller = reduce_simulation(aut, exclusive=exclusive, budget=budget)
    return aut if smaller is aut else trim(smaller)


def _nonempty_shape(aut: BuchiAutomaton) -> BuchiAutomaton:
    # An automaton for an unsatisfiable formula keeps one (non-accepting) initial state,
    # so that consumers always find an initial state.
    if aut.num_states:
        return aut
    return BuchiAutomaton(
        num_states=1,
        initial={0},
        edges=(),
        accepting=(),
        atoms=aut.atoms,
        metadata=aut.metadata,
    )


def _smaller(a: BuchiAutomaton, b: BuchiAutomaton) -> BuchiAutomaton:
    # fewer states, then fewer edges; a tie keeps the first
    return b if (b.num_states, len(b.edges)) < (a.num_states, len(a.edges)) else a


def _with_waiting(
    ba: BuchiAutomaton, f: Formula, *, exclusive: bool, budget: Budget
) -> BuchiAutomaton:
    """For a pure eventuality ``f``, the reduced automaton again with a waiting initial
    state (:func:`~ltlcomm.omega.waiting.with_waiting_state`: same language) when that
    reduces to fewer states or edges; else ``ba`` unchanged.

    The conditions under which ``ba`` is returned at once are tested cheapest first (the
    order changes no answer: each alone returns ``ba``): the self-loops on every letter
    before :func:`~ltlcomm.logic.normal.is_eventual` (10 µs of ``G p1 & ... & G p4``,
    whose automaton has no such loop)."""
    if not ba.num_states:
        return ba
    loops = loops_everywhere(ba, exclusive=exclusive)
    if loops & ba.initial:  # waits already (waiting.waits_already): nothing to gain
        return ba
    waiting = loops - ba.initial - ba.accepting
    if not waiting:
        # a cheap filter: on the benchmark formulas every gain came from a non-accepting
        # state that loops on every letter (it skips E(k), twice the reduction time)
        return ba
    if not is_eventual(f):
        return ba
    variant = reduce_iterated(with_waiting_state(ba), exclusive=exclusive, budget=budget)
    return _smaller(ba, variant)


def _with_wdba(
    ba: BuchiAutomaton, f: Formula, *, exclusive: bool, budget: Budget
) -> BuchiAutomaton:
    """The minimal weak deterministic automaton (:mod:`~ltlcomm.omega.wdba`) when it is
    smaller than ``ba`` and has the same language: ``f`` (the rewritten formula) is a
    syntactic obligation, or the product with the tableau's automaton of ``!f`` is
    empty. Else ``ba`` unchanged; not tried when ``ba`` is deterministic already."""
    if ba.num_states <= 1 or is_deterministic(ba, exclusive=exclusive):
        # already deterministic: of 118 such automata among the 290 benchmark formulas
        # none got smaller (E(k), U-left(k), response(k) spent half their time here)
        return ba
    below = (ba.num_states, len(ba.edges))
    small = powerset_wdba(ba, exclusive=exclusive, below=below, budget=budget)
    if small is None:
        return ba
    if not is_syntactic_obligation(f):
        # a cheap refutation before the negation's translation (which decides either
        # way): 12 words for an automaton of up to 6 states, whose negation is cheap to
        # translate too, else 60 (of 313 refutations on the benchmark formulas, 270 came
        # within 12 words; dwyer 10 % and the random formulas 4 % faster, same automata)
        samples = 12 if ba.num_states <= 6 else 60
        if refuted_on_words(small, ba, exclusive=exclusive, samples=samples):
            return ba
        negation = _translate(Not(f), exclusive=exclusive, budget=budget, wdba=False)
        if not disjoint(small, negation, exclusive=exclusive):
            return ba  # not an obligation: the powerset automaton accepts more
    return small


def _gba_round(
    gba: GeneralizedBuchiAutomaton, *, exclusive: bool, budget: Budget, rounds: int = 1
) -> GeneralizedBuchiAutomaton:
    # one simulation round on the generalized automaton: further rounds changed the
    # final state count of none of 280 benchmark formulas (150 random, the pattern
    # lists, the families up to k = 4); skipped when too costly
    gba = restrict_exclusive(gba) if exclusive else trim(gba)
    if simulation_cost_at_most(gba, GBA_SIMULATION_LIMIT, exclusive=exclusive):
        gba = _reduce_trimmed(gba, exclusive=exclusive, budget=budget, max_rounds=rounds)
    return gba


def _reduced_gba(f: Formula, *, exclusive: bool, budget: Budget) -> GeneralizedBuchiAutomaton:
    """The tableau's generalized automaton after one simulation round; for a conjunction
    of parts that share no atom (:func:`~ltlcomm.omega.factoring.translation_parts`),
    the product of the parts' automata, each reduced until nothing changes. Trimmed
    (restricted to exclusive letters, with ``exclusive``), either way.

    The product is not reduced again: over disjoint atoms, with every state of a part
    live, a pair is simulated by a pair exactly when each component is (a move of one
    part, paired with any move of the other, must be answered in that part), so a round
    on the product finds what the rounds on the parts found. Measured: the same sizes on
    the 280 formulas of bench/rewrite_sizes.py with and without that round; response(5)
    spent 30 of its 90 ms in it.

    Not split with ``exclusive``: exclusive letters tie the atoms of the parts together
    (the product would still be right, restricted afterwards, but the parts' reductions
    could not use the restriction)."""
    parts = [f] if exclusive else translation_parts(rewritten(f))
    if len(parts) < 2:
        return _gba_round(
            tableau(f, budget=budget, names=False), exclusive=exclusive, budget=budget
        )
    atoms = tuple(sorted(f.atoms))
    # parts of one shape (G(a1 -> F b1), G(a2 -> F b2), ...) are translated once: the
    # others are renamings of the first one's automaton
    done: dict[object, tuple[GeneralizedBuchiAutomaton, tuple[str, ...]]] = {}
    reduced = []
    for p in parts:
        key, order = shape(p)
        seen = done.get(key)
        if seen is not None:
            reduced.append(_renamed(seen[0], seen[1], order, atoms))
            continue
        gba = _gba_round(
            tableau(p, atoms=atoms, budget=budget, names=False),
            exclusive=False,
            budget=budget,
            rounds=4,
        )
        done[key] = (gba, order)
        reduced.append(gba)
    return trim(product_of_parts(reduced, budget))


def _renamed(
    gba: GeneralizedBuchiAutomaton,
    old: tuple[str, ...],
    new: tuple[str, ...],
    atoms: tuple[str, ...],
) -> GeneralizedBuchiAutomaton:
    """The automaton of a part (over ``atoms``, its guards on the atoms ``old`` only)
    for the part with ``old[i]`` renamed ``new[i]``: the atoms of the two parts swapped
    (both lie in ``atoms`` and share none), then put back in the order of ``atoms``."""
    swap = {**dict(zip(old, new, strict=True)), **dict(zip(new, old, strict=True))}
    return with_atoms(relabel(gba, swap), atoms)


def _translate(
    f: Formula, *, exclusive: bool, budget: Budget, reduced: bool = True, wdba: bool = True
) -> BuchiAutomaton:
    """The stages of :func:`translate_tableau` (without its metadata); ``wdba`` tries
    the WDBA minimization (off for the negation that checks it)."""
    if reduced:
        gba = _reduced_gba(f, exclusive=exclusive, budget=budget)
    else:
        gba = tableau(f, budget=budget, names=False)
        if exclusive:
            gba = restrict_exclusive(gba)
    ba = degeneralize(gba, budget=budget, names=False)  # the names are dropped at the end
    if not reduced:
        return ba
    # forward simulation and the backward-simulation quotient, alternated; the
    # generalized automaton is trimmed (so is its degeneralization: no first trim)
    ba = reduce_iterated(ba, exclusive=exclusive, budget=budget, trimmed=True)
    g = rewritten(f)
    # on the reduced automaton (cheaper than before the reduction, same counts on R(k)
    # and fair(k), k <= 5): R(k), fair(k) one state fewer, as Spot
    ba = _with_waiting(ba, g, exclusive=exclusive, budget=budget)
    if wdba:
        ba = _with_wdba(ba, g, exclusive=exclusive, budget=budget)
    return ba


def translate_tableau(
    formula: Formula | str,
    *,
    exclusive: bool = False,
    reduced: bool = True,
    timeout: float | None = None,
) -> BuchiAutomaton:
    """The built-in pipeline: tableau, then GBA reduction, degeneralization, BA
    reduction, and for obligations the minimal weak deterministic automaton when smaller.

    ``timeout`` (seconds, default none) bounds the whole pipeline: every stage checks it
    in its loops and raises :class:`~ltlcomm.errors.BackendTimeout` when it is spent.
    """
    budget = Budget(timeout)
    f = as_formula(formula)
    ba = _translate(f, exclusive=exclusive, budget=budget, reduced=reduced)
    budget.check("the last reduction")
    meta = {**ba.metadata, "backend": "tableau", "formula": str(f), "exclusive": exclusive}
    return _nonempty_shape(ba._with_metadata(meta))


def translate(
    formula: Formula | str,
    backend: str = "auto",
    *,
    exclusive: bool = False,
    timeout: float = 30.0,
) -> BuchiAutomaton:
    """Translate a next-free LTL formula into a state-based Büchi automaton.

    Parameters
    ----------
    formula
        A :class:`~ltlcomm.logic.Formula` or its text in Spot syntax.
    backend
        ``"tableau"`` (built in), ``"spot"`` (Spot's Python bindings), the command-line
        tools ``"ltl2tgba"``, ``"ltl2ba"``, ``"spin"``, ``"lbt"``, or ``"auto"``: Spot when
        ``import spot`` works, else the tableau.
    exclusive
        The automaton will only read exclusive letters (the empty letter and singletons):
        guards are restricted to them and edges no exclusive letter takes are removed.
    timeout
        Seconds allowed to the translation (a positive number): a command-line tool is
        stopped after it, and the built-in tableau checks it in every stage.

    Returns
    -------
    BuchiAutomaton
        Its atoms are the formula's atoms, sorted; ``metadata`` holds ``backend``,
        ``formula`` and ``exclusive``.

    Raises
    ------
    LtlSyntaxError
        The formula does not parse.
    BackendUnavailable
        The backend is not installed; the message says how to install it.
    BackendTimeout
        The translation (the tableau, or a command-line tool) ran past ``timeout``; no
        partial automaton is returned.
    AutomatonFormatError
        A tool printed something that cannot be read.
    ParameterError
        An unknown backend name, or a timeout that is not a positive number.

    Examples
    --------
    >>> aut = translate("p U q", backend="tableau")
    >>> aut.num_states, aut.accepts([{"p"}], [{"q"}])
    (2, True)
    """
    from ltlcomm.omega import backends

    f = as_formula(formula)
    if backend not in BACKENDS:
        raise ParameterError(f"unknown backend {backend!r}; choose one of {', '.join(BACKENDS)}")
    if backend == "auto":
        backend = "spot" if backends.spot_available() else "tableau"
    budget = Budget(timeout)  # validates timeout for every backend
    if backend == "tableau":
        return translate_tableau(f, exclusive=exclusive, timeout=budget.timeout)
    aut = backends.run_backend(backend, f, timeout=timeout)
    atoms = tuple(sorted(f.atoms))

    aut = with_atoms(aut, atoms)
    aut = restrict_exclusive(aut) if exclusive else trim(aut)
    meta = {"backend": backend, "formula": str(f), "exclusive": exclusive}
    return _nonempty_shape(aut.replace(metadata=meta))
