from __future__ import annotations

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from ltlcomm.omega import Edge, GeneralizedBuchiAutomaton, Guard, degeneralize, read_hoa_all
from ltlcomm.omega.backends import spot_available

A = ("a", "b")


def test_hand_checked_two_sets():
    gba = GeneralizedBuchiAutomaton(
        num_states=1,
        initial={0},
        atoms=A,
        num_sets=2,
        edges=[Edge(0, Guard.parse(g, A), 0) for g in ("a & b", "a & !b", "!a & b", "!a & !b")],
        marks=[{0, 1}, {0}, {1}, set()],
    )
    ba = degeneralize(gba)
    # levels 0 (waiting for a), 1 (waiting for b), 2 (accepting)
    assert ba.num_states == 3 and len(ba.accepting) == 1
    assert ba.accepts([], [{"a"}, {"b"}]) and ba.accepts([], [{"a", "b"}])
    assert not ba.accepts([], [{"a"}]) and not ba.accepts([{"a"}, {"b"}], [set()])


def test_no_sets_means_every_run_accepts():
    gba = GeneralizedBuchiAutomaton(
        num_states=1,
        initial={0},
        atoms=A,
        num_sets=0,
        edges=[Edge(0, Guard.parse("a", A), 0)],
        marks=[set()],
    )
    ba = degeneralize(gba)
    assert ba.accepting == {0} and ba.accepts([], [{"a"}]) and not ba.accepts([], [set()])


@settings(max_examples=150)
@given(data=st.data())
def test_same_language_as_the_generalized_automaton(data, automaton_strategy, word_strategy):
    # oracle: GeneralizedBuchiAutomaton.accepts reads the marks directly
    gba = data.draw(automaton_strategy(max_states=4, atoms=A, generalized=True))
    ba = degeneralize(gba)
    for _ in range(5):
        u, v = data.draw(word_strategy(A))
        assert ba.accepts(u, v) == gba.accepts(u, v)
    assert ba.is_empty() == gba.is_empty()


def _pipeline_states(formula: str) -> int:
    from ltlcomm.omega.cosimulation import reduce_iterated
    from ltlcomm.omega.tableau import tableau

    return degeneralize(reduce_iterated(tableau(formula))).num_states


def test_entry_levels_and_set_order_are_chosen_per_scc():
    # entering the SCC of G(b -> F c) at level 0 reuses the copy its edges create
    assert _pipeline_states("G(a -> G(b -> F c))") == 3
    # entering at the accepting level: the accepting copy is the only one needed
    assert _pipeline_states("G(a -> F b)") == 2
    # two sets; in the tableau's order 4 copies, in the other order 3 (Spot's count)
    assert _pipeline_states("G(p0 -> (!p1 U (p1 U (p1 & p2))))") == 3


def test_entries_reuse_existing_copies():
    # two entries into one SCC {1, 2} with one set: 1 is entered at level 0, its copies
    # reach 2 at the accepting level, which the second entry reuses (3 states, not 4)
    t = Guard.true(A)
    gba = GeneralizedBuchiAutomaton(
        num_states=3,
        initial={0},
        atoms=A,
        num_sets=1,
        edges=[Edge(0, t, 1), Edge(0, t, 2), Edge(1, t, 2), Edge(2, t, 1)],
        marks=[set(), set(), {0}, set()],
    )
    ba = degeneralize(gba)
    assert ba.num_states == 3 and len(ba.accepting) == 1
    assert ba.accepts([], [set()])


@settings(max_examples=150)
@given(data=st.data())
def test_same_language_with_three_sets(data, automaton_strategy, word_strategy):
    from hypothesis import assume

    gba = data.draw(automaton_strategy(max_states=5, atoms=A, generalized=True))
    assume(gba.num_sets >= 1)
    # spread the marks over three sets: every order of the sets is tried
    three = GeneralizedBuchiAutomaton(
        num_states=gba.num_states,
        initial=gba.initial,
        atoms=A,
        num_sets=3,
        edges=gba.edges,
        marks=[m | ({2} if k % 2 else set()) for k, m in enumerate(gba.marks)],
    )
    ba = degeneralize(three)
    for _ in range(6):
        u, v = data.draw(word_strategy(A))
        assert ba.accepts(u, v) == three.accepts(u, v)
    assert ba.is_empty() == three.is_empty()


@pytest.mark.skipif(not spot_available(), reason="Spot's Python bindings absent")
def test_against_spot_on_random_generalized_automata(random_hoa):
    import random

    import spot

    rng = random.Random(1516)
    for _ in range(250):
        text = random_hoa(
            rng, rng.randint(1, 7), rng.randint(1, 2), trans=True, sets=rng.randint(1, 3)
        )
        gba = read_hoa_all(text, generalized=True)[0]
        ba = degeneralize(gba)
        assert spot.are_equivalent(spot.automaton(ba.to_hoa()), spot.automaton(text)), text


def _no_set_corpus():
    """Generalized automata without acceptance sets: the tableau's for safety formulas,
    and random ones (several SCCs, trivial ones among them, states off every cycle,
    unreachable states, false guards, two initial states)."""
    import numpy as np

    from ltlcomm.omega.generate import random_automaton
    from ltlcomm.omega.tableau import tableau

    out = [
        tableau(f)
        for f in ("G a", "G(a & b)", "a & G b", "G(a | G b)", "a W b", "a R b", "G(a -> G b)")
    ]
    rng = np.random.default_rng(4)
    for k in range(100):
        n = int(rng.integers(1, 9))
        aut = random_automaton(
            n,
            1 + k % 3,
            density=float(rng.uniform(0.1, 0.5)),
            acceptance="edges",
            sets=1,
            initial=min(n, 1 + k % 2),
            seed=rng,
        )
        out.append(
            GeneralizedBuchiAutomaton(
                num_states=aut.num_states,
                initial=aut.initial,
                edges=aut.edges,
                marks=[set()] * len(aut.edges),
                num_sets=0,
                atoms=aut.atoms,
            )
        )
    return out


def test_the_no_set_path_changes_nothing(with_and_without):
    # without acceptance sets every entry is at level 0 (the accepting one): the very
    # same automaton as by the levels' choice, on automata where SCCs are accepting and
    # where they are not; not taken with sets
    import importlib

    from ltlcomm.omega import degeneralize as module_function

    module = importlib.import_module("ltlcomm.omega.degeneralize")
    assert module_function is module.degeneralize
    corpus = _no_set_corpus()
    accepting = rejecting = 0
    for k, gba in enumerate(corpus):
        fast, slow, calls = with_and_without(
            module, "_no_sets", lambda *args: False, lambda gba=gba: degeneralize(gba)
        )
        assert calls == [True], k
        assert fast == slow and fast.names == slow.names, k
        accepting += bool(fast.accepting)
        rejecting += fast.num_states > len(fast.accepting)
    assert accepting >= 50 and rejecting >= 50, (accepting, rejecting)
    gba = GeneralizedBuchiAutomaton(
        num_states=1,
        initial={0},
        atoms=A,
        num_sets=1,
        edges=[Edge(0, Guard.true(A), 0)],
        marks=[{0}],
    )
    _, _, calls = with_and_without(
        module, "_no_sets", lambda *args: False, lambda: degeneralize(gba)
    )
    assert calls == [False]


@settings(max_examples=100, deadline=None)
@given(data=st.data())
def test_without_names_the_same_automaton(data, automaton_strategy):
    # names=False (the pipeline's) changes the names only
    gba = data.draw(automaton_strategy(max_states=4, atoms=A, generalized=True))
    named = degeneralize(gba)
    plain = degeneralize(gba, names=False)
    assert named.names is not None and plain.names is None
    assert plain == named.replace(names=None)


@settings(max_examples=150, deadline=None)
@given(data=st.data())
def test_trimmed_in_trimmed_out(data, automaton_strategy):
    # the pipeline skips the trim after degeneralizing its trimmed automaton: trimming
    # the degeneralization of a trimmed automaton returns it itself (random automata
    # with up to three sets, so that copies at several levels occur)
    from ltlcomm.omega.trim import trim

    gba = trim(data.draw(automaton_strategy(max_states=5, atoms=A, generalized=True)))
    ba = degeneralize(gba)
    assert trim(ba) is ba


def test_the_pipelines_automata_are_trimmed(corpus, shortcut_corpus):
    # the generalized automaton the pipeline degeneralizes is trimmed, and so is its
    # degeneralization, on random formulas, the families' first members and the
    # shortcuts' corpus (whose automata trimmed first)
    import importlib

    from ltlcomm.omega.tableau import Budget
    from ltlcomm.omega.trim import trim

    tr = importlib.import_module("ltlcomm.omega.translate")
    formulas = [f for f, _ in corpus[:200]]
    formulas += ["G p1 & G p2 & G p3", "G F p1 | G F p2", "(G F a | F G b) & G(c -> F d)"]
    several = 0
    for f in formulas:
        gba = tr._reduced_gba(tr.as_formula(f), exclusive=False, budget=Budget(None))
        assert trim(gba) is gba, str(f)
        ba = degeneralize(gba, names=False)
        assert trim(ba) is ba, str(f)
        several += ba.num_states > gba.num_states
    assert several >= 20, several
    for k, aut in enumerate(shortcut_corpus):
        if isinstance(aut, GeneralizedBuchiAutomaton):
            ba = degeneralize(trim(aut))
            assert trim(ba) is ba, k


def _validated(ba):
    """``ba`` built again through the validating constructor."""
    from ltlcomm.omega import BuchiAutomaton

    return BuchiAutomaton(
        num_states=ba.num_states,
        initial=ba.initial,
        edges=ba.edges,
        accepting=ba.accepting,
        atoms=ba.atoms,
        names=ba.names,
        metadata=ba.metadata,
    )


@settings(max_examples=150, deadline=None)
@given(data=st.data())
def test_the_unvalidated_result_is_valid(data, automaton_strategy):
    # the result is built without validation (BuchiAutomaton._trusted): the validating
    # constructor gives the same automaton (its fields' types, the edges' order by
    # source, the states in range), named or not
    import types

    gba = data.draw(automaton_strategy(max_states=5, atoms=A, generalized=True))
    for names in (True, False):
        ba = degeneralize(gba, names=names)
        again = _validated(ba)
        assert ba == again and ba.names == again.names and ba.edges == again.edges
        assert type(ba.initial) is frozenset and type(ba.accepting) is frozenset
        assert type(ba.edges) is tuple and type(ba.atoms) is tuple
        assert ba.names is None or type(ba.names) is tuple
        assert isinstance(ba.metadata, types.MappingProxyType)
        assert dict(ba.metadata) == dict(gba.metadata)
        for e in ba.edges:
            assert type(e) is Edge and e.guard.atoms == ba.atoms
            assert 0 <= e.src < ba.num_states and 0 <= e.dst < ba.num_states


def test_one_state_sccs_as_tarjan_finds_them(one_state_corpus):
    # one state: its SCC without tarjan (a loop or not), as tarjan gives it
    import importlib

    from ltlcomm.omega.scc import tarjan

    module = importlib.import_module("ltlcomm.omega.degeneralize")
    corpus = [a for a in one_state_corpus if isinstance(a, GeneralizedBuchiAutomaton)]
    corpus.append(
        GeneralizedBuchiAutomaton(
            num_states=1, initial={0}, edges=[], marks=[], num_sets=1, atoms=A
        )
    )
    for k, gba in enumerate(corpus):
        sccs = module._Sccs(gba)
        assert sccs.members == tarjan([[e.dst for e in gba.edges if e.guard.cubes]]), k
        assert sccs.comp_of == [0], k
    assert len(corpus) >= 60, len(corpus)


def _loops_and_chains(rng, n, sets):
    """A random generalized automaton whose states have self-loops (one to three, random
    guards and marks) and edges to later states, and sometimes one back to an earlier
    state (then an SCC has several states)."""
    atoms = ("a", "b")

    def guard():
        cubes = [(int(rng.integers(0, 4)), int(rng.integers(0, 4))) for _ in range(2)]
        return Guard(tuple(cubes), atoms)

    def marks():
        return {i for i in range(sets) if rng.random() < 0.5}

    edges, marks_of = [], []
    for q in range(n):
        for _ in range(int(rng.integers(1, 4))):
            edges.append(Edge(q, guard(), q))
            marks_of.append(marks())
        for d in range(q + 1, n):
            if rng.random() < 0.5:
                edges.append(Edge(q, guard(), d))
                marks_of.append(marks())
        if q and rng.random() < 0.2:
            edges.append(Edge(q, guard(), int(rng.integers(0, q))))
            marks_of.append(marks())
    return GeneralizedBuchiAutomaton(
        num_states=n, initial={0}, edges=edges, marks=marks_of, num_sets=sets, atoms=atoms
    )


@pytest.mark.parametrize("sets", [1, 2, 3])
def test_one_state_sccs_entered_at_the_accepting_level_change_nothing(sets, with_and_without):
    # an SCC of one state: only the accepting level is tried (every other level's
    # copies include its copies); the very same automaton as by trying every level and
    # order, on automata with many SCCs of one state (and some of several), one to three
    # sets
    import importlib

    import numpy as np

    module = importlib.import_module("ltlcomm.omega.degeneralize")
    rng = np.random.default_rng(sets)
    fired = 0
    for k in range(150):
        gba = _loops_and_chains(rng, int(rng.integers(1, 6)), sets)
        fast, slow, calls = with_and_without(
            module, "_one_member", lambda *args: False, lambda gba=gba: degeneralize(gba)
        )
        assert fast == slow and fast.names == slow.names, k
        fired += sum(map(bool, calls))
    assert fired >= 50, fired
