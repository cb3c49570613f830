from __future__ import annotations

import random

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from ltlcomm.omega import BuchiAutomaton, Edge, GeneralizedBuchiAutomaton, Guard, read_hoa_all
from ltlcomm.omega import simulation as simulation_module
from ltlcomm.omega.backends import spot_available
from ltlcomm.omega.cosimulation import backward_simulation, reduce_cosimulation, reduce_iterated
from ltlcomm.omega.guard import exclusive_letters, mask_letter
from ltlcomm.omega.tableau import tableau
from ltlcomm.omega.translate import reduce, translate

needs_spot = pytest.mark.skipif(not spot_available(), reason="Spot's Python bindings absent")

AB = ("a", "b")


def _waiting_states() -> BuchiAutomaton:
    """F G a | F G b with one waiting state per disjunct (as the tableau builds it)."""
    t, a, b = (Guard.parse(x, AB) for x in ("true", "a", "b"))
    return BuchiAutomaton(
        num_states=5,
        initial={0},
        accepting={3, 4},
        atoms=AB,
        edges=[
            Edge(0, t, 1),
            Edge(0, t, 2),
            Edge(1, t, 1),
            Edge(2, t, 2),
            Edge(1, a, 3),
            Edge(2, b, 4),
            Edge(3, a, 3),
            Edge(4, b, 4),
        ],
    )


def test_hand_checked_waiting_states_merge():
    aut = _waiting_states()
    bw = backward_simulation(aut)
    # 1 and 2 are reached by the same words from the initial state; 3 and 4 are not
    assert bw[1] >> 2 & 1 and bw[2] >> 1 & 1
    assert not bw[3] >> 4 & 1 and not bw[4] >> 3 & 1
    # 0 is initial, nothing else is: no other state backward-simulates it
    assert bw[0] == 1
    small = reduce_cosimulation(aut)
    assert small.num_states == 4 and small.initial == {0}
    assert sorted((e.src, str(e.guard), e.dst) for e in small.edges) == [
        (0, "true", 1),
        (1, "a", 2),
        (1, "b", 3),
        (1, "true", 1),
        (2, "a", 2),
        (3, "b", 3),
    ]
    # forward simulation alone merges nothing here
    assert reduce(aut).num_states == 5


def test_acceptance_and_marks_block_merges():
    t = Guard.true(AB)
    # the same past, but only 2 is accepting: 2 backward-simulates 1, not the reverse
    aut = BuchiAutomaton(
        num_states=3,
        initial={0},
        accepting={0, 2},
        atoms=AB,
        edges=[Edge(0, t, 1), Edge(0, t, 2), Edge(1, t, 0), Edge(2, t, 2)],
    )
    bw = backward_simulation(aut)
    assert bw[1] >> 2 & 1 and not bw[2] >> 1 & 1
    assert reduce_cosimulation(aut) is aut
    # generalized: the edges into 1 and 2 carry different marks
    gba = GeneralizedBuchiAutomaton(
        num_states=3,
        initial={0},
        atoms=AB,
        num_sets=2,
        edges=[Edge(0, t, 1), Edge(0, t, 2), Edge(1, t, 0), Edge(2, t, 0)],
        marks=[{0}, {1}, set(), set()],
    )
    assert reduce_cosimulation(gba) is gba
    # the same marks: 1 and 2 merge, and G F (mark 0) & G F (mark 1) stays unsatisfied
    gba2 = GeneralizedBuchiAutomaton(
        num_states=3,
        initial={0},
        atoms=AB,
        num_sets=2,
        edges=[Edge(0, t, 1), Edge(0, t, 2), Edge(1, t, 0), Edge(2, t, 0)],
        marks=[{0}, {0}, set(), set()],
    )
    small = reduce_cosimulation(gba2)
    assert small.num_states == 2 and small.is_empty()


def _exclusive_words(draw, atoms):
    letters = [mask_letter(m, atoms) for m in exclusive_letters(atoms)]
    u = draw(st.lists(st.sampled_from(letters), max_size=3))
    v = draw(st.lists(st.sampled_from(letters), min_size=1, max_size=3))
    return u, v


@settings(max_examples=150)
@given(data=st.data(), generalized=st.booleans())
def test_reductions_keep_the_language_on_lasso_words(
    data, generalized, automaton_strategy, word_strategy
):
    aut = data.draw(automaton_strategy(max_states=5, atoms=AB, generalized=generalized))
    co = reduce_cosimulation(aut)
    it = reduce_iterated(aut)
    assert co.num_states <= aut.num_states and it.num_states <= aut.num_states
    for _ in range(8):
        u, v = data.draw(word_strategy(AB))
        want = aut.accepts(u, v)
        assert co.accepts(u, v) == want and it.accepts(u, v) == want
    exc_co = reduce_cosimulation(aut, exclusive=True)
    exc_it = reduce_iterated(aut, exclusive=True)
    for _ in range(6):
        u, v = _exclusive_words(data.draw, AB)
        want = aut.accepts(u, v)
        assert exc_co.accepts(u, v) == want and exc_it.accepts(u, v) == want


def _holds_backward(aut, bw: list[int]) -> bool:
    """Brute force: every pair (q, r) with r in bw[q] satisfies the defining conditions,
    letter by letter."""
    n, k = aut.num_states, len(aut.atoms)
    if isinstance(aut, GeneralizedBuchiAutomaton):
        marks = [sum(1 << x for x in m) for m in aut.marks]
        acc = set(range(n))
    else:
        marks = [0] * len(aut.edges)
        acc = aut.accepting
    for q in range(n):
        for r in range(n):
            if not bw[q] >> r & 1:
                continue
            if (q in aut.initial and r not in aut.initial) or (q in acc and r not in acc):
                return False
            for j, e in enumerate(aut.edges):
                if e.dst != q:
                    continue
                for letter in range(1 << k):
                    if not e.guard.evaluate_mask(letter):
                        continue
                    if not any(
                        f.dst == r
                        and f.guard.evaluate_mask(letter)
                        and marks[j] & ~marks[i] == 0
                        and bw[e.src] >> f.src & 1
                        for i, f in enumerate(aut.edges)
                    ):
                        return False
    return True


@settings(max_examples=80)
@given(data=st.data(), generalized=st.booleans())
def test_backward_simulation_is_a_simulation_and_both_paths_agree(
    data, generalized, automaton_strategy
):
    aut = data.draw(automaton_strategy(max_states=5, atoms=AB, generalized=generalized))
    bw = backward_simulation(aut)
    assert all(bw[q] >> q & 1 for q in range(aut.num_states))
    assert _holds_backward(aut, bw)
    # the sparse-matrix and the cover refinements (used for larger automata) compute the
    # same relation
    for method in ("sparse", "cover"):
        with pytest.MonkeyPatch.context() as mp:
            mp.setattr(simulation_module, "_FORCE", method)
            assert backward_simulation(aut) == bw


def _corpus(random_hoa, seed: int, count: int):
    rng = random.Random(seed)
    for _ in range(count):
        k = rng.randint(1, 2)
        trans = rng.random() < 0.5
        sets = rng.choice([1, 1, 2, 3]) if trans else 1
        yield random_hoa(rng, rng.randint(1, 8), k, trans=trans, sets=sets), trans


@needs_spot
def test_against_spot_on_random_automata(random_hoa):
    import spot

    merged = 0
    for text, trans in _corpus(random_hoa, seed=1515, count=300):
        aut = read_hoa_all(text, generalized=trans)[0]
        theirs = spot.automaton(text)
        # on exclusive words only: both sides intersected with G(at most one atom)
        excl = spot.translate("G !(a & b)" if len(aut.atoms) == 2 else "true")
        for exclusive in (False, True):
            co = reduce_cosimulation(aut, exclusive=exclusive)
            it = reduce_iterated(aut, exclusive=exclusive)
            for small in (co, it):
                mine = spot.automaton(small.to_hoa())
                if exclusive:
                    mine, ref = spot.product(mine, excl), spot.product(theirs, excl)
                else:
                    ref = theirs
                assert spot.are_equivalent(mine, ref), (text, exclusive, small.to_hoa())
            merged += co.num_states < aut.num_states
    # the corpus does exercise merges (else this test could not fail)
    assert merged >= 60, merged


FORMULAS = [
    "(F G a1 & G F b1) | (F G a2 & G F b2)",
    "(F G a1 & G F b1) | (F G a2 & G F b2) | (F G a3 & G F b3)",
    "(G F a1 | F G b1) & (G F a2 | F G b2)",
    "(G F p1 | F G p2) & (G F p2 | F G p3) & (G F p3 | F G p4)",
    "G p2 | G p0 | (G(p0 | G F p1) & G(p2 | G F !p1))",
    "!(G F p0 <-> G F p1)",
    "G(p0 -> (!p1 U (p1 U (!p1 U (p1 U (p1 & p2))))))",
]


@needs_spot
@pytest.mark.parametrize("formula", FORMULAS)
def test_pipeline_with_iterated_reduction_against_spot(formula):
    import spot

    from ltlcomm.omega.degeneralize import degeneralize

    gba = reduce_iterated(tableau(formula))
    ba = reduce_iterated(degeneralize(gba))
    old = reduce(degeneralize(reduce(tableau(formula))))
    assert ba.num_states <= old.num_states
    theirs = spot.translate(formula)
    assert spot.are_equivalent(spot.automaton(gba.to_hoa()), theirs)
    assert spot.are_equivalent(spot.automaton(ba.to_hoa()), theirs)


def test_fg_gf_disjunction_reaches_spots_size(monkeypatch):
    # Spot's state-based automaton has 1 + 2k states for k disjuncts; the pipeline
    # (forward reduction of the GBA, the iterated one of the Büchi automaton) gets there.
    # The tableau's rewriting (F G x & q -> F(G x & q)) now merges the waiting states
    # itself, so the backward merge is checked on the tableau of the formula as written.
    import importlib

    from ltlcomm.logic import nnf, simplify
    from ltlcomm.omega.degeneralize import degeneralize

    tableau_module = importlib.import_module("ltlcomm.omega.tableau")

    fs = [" | ".join(f"(F G a{i} & G F b{i})" for i in range(1, k + 1)) for k in (2, 3)]
    for k, f in zip((2, 3), fs, strict=True):
        assert translate(f, "tableau").num_states == 1 + 2 * k, f
    monkeypatch.setattr(tableau_module, "rewritten", lambda g: nnf(simplify(g)))
    for k, f in zip((2, 3), fs, strict=True):
        before = reduce(degeneralize(reduce(tableau(f))))
        ba = reduce_iterated(degeneralize(reduce(tableau(f))))
        assert before.num_states == 3 * k + 1 and ba.num_states == 1 + 2 * k, (f, ba.num_states)


def test_a_spent_budget_stops_every_stage():
    import time

    from ltlcomm.errors import BackendTimeout
    from ltlcomm.omega.degeneralize import degeneralize
    from ltlcomm.omega.tableau import Budget

    gba = tableau("(G F a1 | F G b1) & (G F a2 | F G b2)")
    spent = Budget(0.001)
    time.sleep(0.01)
    for stage in (
        lambda: reduce_iterated(gba, budget=spent),
        lambda: reduce_cosimulation(gba, budget=spent),
        lambda: backward_simulation(_waiting_states(), budget=spent),
        lambda: degeneralize(gba, budget=spent),
    ):
        with pytest.raises(BackendTimeout, match=r"longer than 0\.001 s"):
            stage()


def test_deterministic_automata_have_no_two_states_with_the_same_past():
    # reduce_cosimulation returns a deterministic automaton (one initial state, every
    # state reachable) as it is without computing the relation; the relation, computed
    # anyway on random deterministic automata, has only trivial classes
    from ltlcomm.omega.cosimulation import _deterministic_and_reachable
    from ltlcomm.omega.simulation import mutual_classes

    rng = random.Random(7)
    letters = [Guard(((p, 3 & ~p),), AB) for p in range(4)]  # the four letters of a, b
    checked = 0
    for _ in range(300):
        n = rng.randint(2, 7)
        edges = [
            Edge(q, g, rng.randrange(n)) for q in range(n) for g in letters if rng.random() < 0.7
        ]
        aut = BuchiAutomaton(
            num_states=n,
            initial={0},
            edges=edges,
            accepting={q for q in range(n) if rng.random() < 0.4},
            atoms=AB,
        )
        if not _deterministic_and_reachable(aut, False):
            continue
        checked += 1
        _, reps = mutual_classes(backward_simulation(aut))
        assert len(reps) == n
        assert reduce_cosimulation(aut) is aut
    assert checked >= 50
    # two initial states, or an unreachable state: the shortcut does not apply
    t = Guard.true(AB)
    two = BuchiAutomaton(
        num_states=2,
        initial={0, 1},
        edges=[Edge(0, t, 0), Edge(1, t, 1)],
        accepting={0, 1},
        atoms=AB,
    )
    assert not _deterministic_and_reachable(two, False)
    assert reduce_cosimulation(two).num_states == 1


@pytest.mark.parametrize("exclusive", [False, True])
def test_the_shortcut_of_reduce_cosimulation_changes_nothing(
    exclusive, shortcut_corpus, with_and_without
):
    # with and without the shortcut (no two states entered alike, by the first
    # refinement step of the backward simulation), the very same result; it fires often
    from ltlcomm.omega import cosimulation
    from ltlcomm.omega.hoa import to_hoa

    fired = 0
    for k, aut in enumerate(shortcut_corpus):
        fast, slow, calls = with_and_without(
            cosimulation,
            "_mutual_pair",
            lambda rel: True,
            lambda aut=aut: reduce_cosimulation(aut, exclusive=exclusive),
        )
        assert to_hoa(fast) == to_hoa(slow), k
        if calls and not calls[0] and fast is aut:  # (exclusive: and the guards are)
            fired += 1
            assert slow is aut, k
    assert fired >= (20 if exclusive else 100), fired  # of 326 (28 and 134 now)


def _iterated_to_the_end(aut, *, exclusive=False, max_rounds=6):
    # reduce_iterated without its early stop: the stages alternate until two in a row
    # remove nothing; and the number of forward stages run
    from ltlcomm.omega.exclusive import restrict_exclusive
    from ltlcomm.omega.simulation import reduce_simulation
    from ltlcomm.omega.trim import trim

    aut = restrict_exclusive(aut) if exclusive else trim(aut)
    stages = (reduce_simulation, reduce_cosimulation)
    clean = forward = 0
    for k in range(2 * max_rounds):
        forward += k % 2 == 0
        smaller = stages[k % 2](aut, exclusive=exclusive)
        if smaller is not aut:
            smaller = trim(smaller)
        same = (smaller.num_states, len(smaller.edges)) == (aut.num_states, len(aut.edges))
        clean = clean + 1 if same else 0
        aut = smaller
        if clean == 2:
            break
    return aut, forward


@pytest.mark.parametrize("exclusive", [False, True])
def test_the_early_stop_of_reduce_iterated_changes_nothing(exclusive, shortcut_corpus):
    # reduce_iterated stops when the backward stage keeps its input (the forward stage
    # would keep it too): the very same automaton as alternating to the end, on the
    # automata of the shortcuts' corpus and the waiting states (where the forward stage
    # finds nothing, the backward one merges); the stop saves a forward stage on many
    from ltlcomm.omega import cosimulation
    from ltlcomm.omega.hoa import to_hoa

    saved = 0
    for k, aut in enumerate([_waiting_states(), *shortcut_corpus]):
        calls: list[int] = []
        original = cosimulation.reduce_simulation

        def spy(x, original=original, calls=calls, **kw):
            calls.append(1)
            return original(x, **kw)

        with pytest.MonkeyPatch.context() as mp:
            mp.setattr(cosimulation, "reduce_simulation", spy)
            fast = reduce_iterated(aut, exclusive=exclusive)
        slow, forward = _iterated_to_the_end(aut, exclusive=exclusive)
        assert to_hoa(fast) == to_hoa(slow), k
        assert len(calls) <= forward, k
        saved += len(calls) < forward
    assert saved >= (20 if exclusive else 40), saved


@pytest.mark.parametrize("exclusive", [False, True])
def test_the_one_state_exit_of_reduce_cosimulation_changes_nothing(
    exclusive, one_state_corpus, with_and_without
):
    # one state: returned at once, as the determinism check or the first refinement
    # step would show (not with exclusive, where guards may need restricting)
    from ltlcomm.omega import cosimulation
    from ltlcomm.omega.hoa import to_hoa

    fired = 0
    for k, aut in enumerate(one_state_corpus):
        fast, slow, calls = with_and_without(
            cosimulation,
            "_one_state",
            lambda *args: False,
            lambda aut=aut: reduce_cosimulation(aut, exclusive=exclusive),
        )
        assert (fast is aut) == (slow is aut), k
        assert to_hoa(fast) == to_hoa(slow), k
        fired += bool(calls and calls[0])
    assert fired == (0 if exclusive else len(one_state_corpus))
