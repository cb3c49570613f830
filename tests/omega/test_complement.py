from __future__ import annotations

import random

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from ltlcomm.errors import NotSupportedError, ParameterError
from ltlcomm.omega import (
    BuchiAutomaton,
    Edge,
    GeneralizedBuchiAutomaton,
    Guard,
    complement,
    intersection,
    read_hoa_all,
    spot_available,
    translate,
)
from ltlcomm.omega.complement import letter_partition
from ltlcomm.omega.determinism import is_deterministic

needs_spot = pytest.mark.skipif(not spot_available(), reason="Spot's Python bindings absent")

A = ("a",)
AB = ("a", "b")


def g(text: str, atoms: tuple[str, ...] = A) -> Guard:
    return Guard.parse(text, atoms)


def all_words(atoms: tuple[str, ...], rng: random.Random, count: int):
    letters = [
        frozenset(x for i, x in enumerate(atoms) if m >> i & 1) for m in range(2 ** len(atoms))
    ]
    for _ in range(count):
        prefix = [rng.choice(letters) for _ in range(rng.randint(0, 3))]
        cycle = [rng.choice(letters) for _ in range(rng.randint(1, 3))]
        yield prefix, cycle


# --- hand cases ---------------------------------------------------------------------------


def test_empty_automaton_has_universal_complement():
    empty = BuchiAutomaton(num_states=1, initial={0}, edges=[Edge(0, g("true"), 0)],
                           accepting=(), atoms=A)  # fmt: skip
    c = complement(empty)
    assert c.num_states == 1 and c.accepting == {0}
    assert [str(e.guard) for e in c.edges] == ["true"]
    assert c.accepts([], [set()]) and c.accepts([{"a"}], [{"a"}, set()])
    no_initial = BuchiAutomaton(num_states=1, initial=(), edges=[Edge(0, g("true"), 0)],
                                accepting={0}, atoms=A)  # fmt: skip
    assert complement(no_initial).accepts([], [{"a"}])


def test_universal_automaton_has_empty_complement():
    universal = BuchiAutomaton(num_states=1, initial={0}, edges=[Edge(0, g("true"), 0)],
                               accepting={0}, atoms=AB)  # fmt: skip
    c = complement(universal)
    assert c.is_empty() and c.num_states == 1 and c.atoms == AB
    assert c.metadata["construction"] == "deterministic"


def test_contradictory_guard_a_and_not_a():
    # the only edge into the accepting state is unsatisfiable: the language is empty
    aut = BuchiAutomaton(num_states=2, initial={0}, accepting={1}, atoms=A,
                         edges=[Edge(0, g("a & !a"), 1), Edge(1, g("true"), 1),
                                Edge(0, g("true"), 0)])  # fmt: skip
    assert aut.edges[0].guard.is_false
    c = complement(aut)
    assert c.accepts([], [set()]) and c.accepts([], [{"a"}]) and c.num_states == 1


def test_one_state_gf_a_complement_is_fg_not_a():
    # one state, a transition-based mark on the a-edge: G F a
    gf_a = GeneralizedBuchiAutomaton(num_states=1, initial={0}, atoms=A, num_sets=1,
                                     edges=[Edge(0, g("a"), 0), Edge(0, g("!a"), 0)],
                                     marks=[{0}, set()])  # fmt: skip
    c = complement(gf_a)
    assert c.accepts([{"a"}, {"a"}], [set()])  # finitely many a: F G !a
    assert not c.accepts([], [{"a"}, set()])
    assert not c.accepts([], [{"a"}])
    # F G !a needs nondeterminism (2 states: wait, then stay in !a)
    assert c.num_states == 2 and not is_deterministic(c)


def test_fg_a_is_not_deterministic_and_its_complement_is_gf_not_a():
    fg_a = BuchiAutomaton(num_states=2, initial={0}, accepting={1}, atoms=A,
                          edges=[Edge(0, g("true"), 0), Edge(0, g("a"), 1),
                                 Edge(1, g("a"), 1)])  # fmt: skip
    c = complement(fg_a)
    assert c.metadata["construction"] == "rank"
    assert c.accepts([], [set()]) and c.accepts([{"a"}], [{"a"}, {"a"}, set()])
    assert not c.accepts([set(), {"a"}], [{"a"}])
    assert c.accepts([], [{"a"}, set()]) and not fg_a.accepts([], [{"a"}, set()])
    # L(c) and L(fg_a) are disjoint and cover every word
    assert intersection(c, fg_a).is_empty()
    rng = random.Random(1)
    for prefix, cycle in all_words(A, rng, 100):
        assert c.accepts(prefix, cycle) != fg_a.accepts(prefix, cycle)


def test_deterministic_input_uses_two_copies():
    g_a = translate("G a", "tableau")
    c = complement(g_a)
    assert c.metadata["construction"] == "deterministic"
    assert c.metadata["formula"] == "!(G a)"
    assert c.accepts([{"a"}, set()], [{"a"}]) and not c.accepts([], [{"a"}])


def test_generalized_input_is_degeneralized():
    both = GeneralizedBuchiAutomaton(num_states=1, initial={0}, atoms=AB, num_sets=2,
                                     edges=[Edge(0, g(x, AB), 0) for x in
                                            ("a & b", "a & !b", "!a & b", "!a & !b")],
                                     marks=[{0, 1}, {0}, {1}, set()])  # fmt: skip
    c = complement(both)  # F G !a | F G !b
    assert c.accepts([], [{"a"}]) and c.accepts([{"a", "b"}], [{"b"}])
    assert not c.accepts([], [{"a"}, {"b"}]) and not c.accepts([], [{"a", "b"}])


def test_size_guard_names_the_numbers():
    fg_ab = translate("F G a | F G b", "tableau")
    with pytest.raises(NotSupportedError, match=r"max_states=3 macro-states") as info:
        complement(fg_ab, max_states=3)
    assert "letter classes" in str(info.value) and "backend='spot'" in str(info.value)
    with pytest.raises(
        NotSupportedError,
        match=r"letters over the 2 atoms they use into 3 classes, more than max_letters=2",
    ):
        complement(translate("F G (a & b) | G F (!a & b)", "tableau"), max_letters=2)


def test_bad_parameters():
    with pytest.raises(ParameterError, match="unknown backend 'nope'; choose one of builtin"):
        complement(translate("F a", "tableau"), backend="nope")
    with pytest.raises(ParameterError, match="max_states must be an int >= 1, got 0"):
        complement(translate("F a", "tableau"), max_states=0)


def test_letter_partition_enumerated_and_symbolic():
    parts = letter_partition([g("a & b", AB), g("a", AB)], AB)
    assert sorted(str(p) for p in parts) == ["!a", "a & !b", "a & b"]
    many = tuple(f"x{i}" for i in range(14))
    few_used = letter_partition([Guard.parse("x0 & x13", many), Guard.parse("x5", many)], many)
    assert sorted(map(str, few_used)) == [
        "(!x0 & !x5) | (!x5 & !x13)",
        "(!x0 & x5) | (x5 & !x13)",
        "x0 & !x5 & x13",
        "x0 & x5 & x13",
    ]
    # guards that use all 14 atoms: symbolic refinement
    every = Guard.parse(" & ".join(many), many)
    sym = letter_partition([Guard.parse("x0 & x13", many), Guard.parse("x5", many), every], many)
    assert len(sym) == 5
    for parts in (few_used, sym):
        for m in (0, 1, 1 << 5, 1 << 13 | 1, (1 << 14) - 1):  # each letter in one class
            assert sum(p.evaluate_mask(m) for p in parts) == 1


def test_many_atoms_use_the_symbolic_alphabet():
    atoms = tuple(f"x{i}" for i in range(13))
    fg = BuchiAutomaton(num_states=2, initial={0}, accepting={1}, atoms=atoms,
                        edges=[Edge(0, Guard.true(atoms), 0),
                               Edge(0, Guard.parse("x3 | x12", atoms), 1),
                               Edge(1, Guard.parse("x3 | x12", atoms), 1)])  # fmt: skip
    c = complement(fg)  # G F (!x3 & !x12)
    assert c.atoms == atoms
    assert c.accepts([], [{"x3"}, {"x0"}]) and not c.accepts([{"x0"}], [{"x12"}, {"x3"}])


def test_complement_of_complement_is_equivalent():
    from ltlcomm.omega import are_equivalent

    for f in ("F G a", "G F a & F b", "a U b", "G (a -> F b)"):
        aut = translate(f, "tableau")
        assert are_equivalent(complement(complement(aut)), aut), f


# --- against Spot on random automata ----------------------------------------------------


def spot_automaton(spot, text: str):
    a = spot.automaton(text)
    # Spot 2.13's complement (and contains) can answer wrongly for an automaton whose
    # initial state has no edge and whose unreachable part is nondeterministic; unreachable
    # states do not change the language, so the oracle gets them removed.
    a.purge_unreachable_states()
    return a


def corpus(random_hoa, seed: int, count: int, max_n: int = 5):
    rng = random.Random(seed)
    for _ in range(count):
        k = rng.randint(1, 2)
        if rng.random() < 0.15:  # generalized: degeneralizing doubles the states
            yield random_hoa(rng, rng.randint(1, 3), k, trans=rng.random() < 0.5, sets=2), k
        else:
            yield random_hoa(rng, rng.randint(1, max_n), k, trans=rng.random() < 0.5), k


@needs_spot
def test_complement_against_spot_on_random_automata(random_hoa):
    import spot

    rng = random.Random(5)
    constructions: dict[str, int] = {}
    for j, (text, k) in enumerate(corpus(random_hoa, seed=2024, count=400)):
        # read as it is written (marks on edges: transition-based input) or as Büchi
        ours = read_hoa_all(text, generalized=j % 2 == 0)[0]
        c = complement(ours)
        constructions[str(c.metadata["construction"])] = (
            constructions.get(str(c.metadata["construction"]), 0) + 1
        )
        theirs = spot.complement(spot_automaton(spot, text))
        assert spot.are_equivalent(spot.automaton(c.to_hoa()), theirs), text
        assert intersection(ours, c).is_empty(), text
        back = read_hoa_all(spot.postprocess(theirs, "Buchi", "SBAcc").to_str("hoa"))[0]
        assert intersection(back, ours).is_empty(), text
        for prefix, cycle in all_words(AB[:k], rng, 8):
            assert c.accepts(prefix, cycle) != ours.accepts(prefix, cycle), (text, prefix, cycle)
    # the corpus exercises all three constructions
    assert constructions.keys() == {"trivial", "deterministic", "rank"}, constructions
    assert constructions["rank"] >= 60 and constructions["deterministic"] >= 100, constructions


@needs_spot
def test_spot_backend_agrees_with_builtin(random_hoa):
    import spot

    for j, (text, _) in enumerate(corpus(random_hoa, seed=99, count=80, max_n=4)):
        ours = read_hoa_all(text, generalized=j % 2 == 0)[0]
        via_spot = complement(ours, backend="spot")
        assert via_spot.atoms == ours.atoms
        builtin = complement(ours)
        assert spot.are_equivalent(
            spot.automaton(via_spot.to_hoa()), spot.automaton(builtin.to_hoa())
        ), text


@settings(max_examples=60)
@given(data=st.data())
def test_complement_rejects_exactly_the_accepted_words(data, automaton_strategy, word_strategy):
    aut = data.draw(automaton_strategy(max_states=4, atoms=AB))
    c = complement(aut)
    assert intersection(aut, c).is_empty()
    for _ in range(8):
        u, v = data.draw(word_strategy(AB))
        assert c.accepts(u, v) != aut.accepts(u, v)


@settings(max_examples=40)
@given(data=st.data())
def test_complement_of_generalized_automata(data, automaton_strategy, word_strategy):
    aut = data.draw(automaton_strategy(max_states=3, atoms=AB, generalized=True))
    c = complement(aut)
    assert intersection(aut, c).is_empty()
    for _ in range(8):
        u, v = data.draw(word_strategy(AB))
        assert c.accepts(u, v) != aut.accepts(u, v)
