from __future__ import annotations

import random

import pytest

from ltlcomm.omega import (
    BuchiAutomaton,
    Edge,
    Guard,
    are_equivalent,
    contains,
    difference_word,
    read_hoa_all,
    spot_available,
    translate,
)

needs_spot = pytest.mark.skipif(not spot_available(), reason="Spot's Python bindings absent")


def tab(f: str) -> BuchiAutomaton:
    return translate(f, "tableau")


def empty(atoms: tuple[str, ...]) -> BuchiAutomaton:
    return BuchiAutomaton(num_states=1, initial={0}, edges=(), accepting=(), atoms=atoms)


# --- hand cases ---------------------------------------------------------------------------


def test_hand_checked_inclusions():
    gf_a, gf_ab, fg_a = tab("G F a"), tab("G F (a & b)"), tab("F G a")
    assert contains(gf_a, gf_ab) and not contains(gf_ab, gf_a)
    assert contains(gf_a, fg_a) and not contains(fg_a, gf_a)
    assert contains(gf_a, gf_a) and are_equivalent(gf_a, gf_a)
    assert are_equivalent(tab("G F a & G F b"), tab("G F (a & F b)"))
    assert not are_equivalent(tab("F a"), tab("G F a"))
    # different atoms: an atom an automaton does not mention does not matter to it
    assert contains(tab("F a"), tab("F (a & b)")) and not contains(tab("F (a & b)"), tab("F a"))


def test_difference_word_is_a_witness():
    gf_a, fg_a = tab("G F a"), tab("F G a")
    prefix, cycle = difference_word(gf_a, fg_a)
    assert gf_a.accepts(prefix, cycle) and not fg_a.accepts(prefix, cycle)
    assert frozenset() in cycle and frozenset({"a"}) in cycle  # a and !a infinitely often
    assert difference_word(fg_a, gf_a) is None
    word = difference_word(tab("F (a & b)"), tab("F a & G !b"))
    assert word is not None and {"a", "b"} <= set().union(*word[0], *word[1])


def test_empty_and_universal_sides():
    universal = BuchiAutomaton(num_states=1, initial={0}, accepting={0}, atoms=("a",),
                               edges=[Edge(0, Guard.true(("a",)), 0)])  # fmt: skip
    nothing = empty(("a",))
    contradiction = BuchiAutomaton(num_states=1, initial={0}, accepting={0}, atoms=("a",),
                                   edges=[Edge(0, Guard.parse("a & !a", ("a",)), 0)])  # fmt: skip
    assert contains(universal, tab("G F a")) and contains(tab("G F a"), nothing)
    assert contains(nothing, contradiction) and are_equivalent(nothing, contradiction)
    assert not contains(nothing, universal)
    assert difference_word(nothing, universal) is None
    assert difference_word(universal, nothing) == ((), (frozenset(),))
    prefix, cycle = difference_word(universal, tab("G F a"))
    assert not tab("G F a").accepts(prefix, cycle)


# --- against Spot on random automata ----------------------------------------------------


def spot_automaton(spot, text: str):
    a = spot.automaton(text)
    # see tests/omega/test_complement.py: Spot 2.13 can misjudge inclusion when the initial
    # state has no edge and an unreachable part is nondeterministic
    a.purge_unreachable_states()
    return a


def spot_accepts(spot, aut, atoms: tuple[str, ...], prefix, cycle) -> bool:
    """Whether Spot's automaton accepts the lasso word (Spot's own word automaton)."""

    def letter(x) -> str:
        return " & ".join(a if a in x else f"!{a}" for a in atoms)

    text = "; ".join([*(letter(x) for x in prefix), "cycle{" + "; ".join(map(letter, cycle)) + "}"])
    word = spot.parse_word(text, aut.get_dict()).as_automaton()
    return not spot.product(word, aut).is_empty()


@needs_spot
def test_inclusion_against_spot_on_random_pairs(random_hoa):
    import spot

    rng = random.Random(11)
    counts = {"contained": 0, "not": 0, "equivalent": 0}
    for _ in range(300):
        k = rng.randint(1, 2)
        atoms = ("a", "b")[:k]
        ta = random_hoa(rng, rng.randint(1, 4), k, trans=rng.random() < 0.5)
        tb = random_hoa(rng, rng.randint(1, 4), k, trans=rng.random() < 0.5)
        a, b = read_hoa_all(ta, generalized=True)[0], read_hoa_all(tb)[0]
        sa, sb = spot_automaton(spot, ta), spot_automaton(spot, tb)
        got = contains(a, b)
        assert got == spot.contains(sa, sb), (ta, tb)
        assert are_equivalent(a, b) == spot.are_equivalent(sa, sb), (ta, tb)
        word = difference_word(b, a)
        assert (word is None) == got, (ta, tb)
        counts["contained" if got else "not"] += 1
        counts["equivalent"] += not a.is_empty() and are_equivalent(a, b)
        if word is not None:
            prefix, cycle = word
            assert b.accepts(prefix, cycle) and not a.accepts(prefix, cycle), (ta, tb, word)
            assert spot_accepts(spot, sb, atoms, prefix, cycle), (tb, word)
            assert not spot_accepts(spot, sa, atoms, prefix, cycle), (ta, word)
    # both verdicts occur often, and equivalences of non-empty languages
    assert counts["contained"] >= 50 and counts["not"] >= 50, counts
    assert counts["equivalent"] >= 20, counts


@needs_spot
def test_inclusion_with_spot_backend_on_formulas():
    import spot

    formulas = ["G F a", "F G a", "a U b", "G (a -> F b)", "F a & F b", "G F a | F G b"]
    for f in formulas:
        for h in formulas:
            a, b = tab(f), tab(h)
            expected = spot.contains(spot.translate(f), spot.translate(h))
            assert contains(a, b, backend="spot") == expected, (f, h)
            assert contains(a, b) == expected, (f, h)


def test_simulation_answers_without_complementing():
    from ltlcomm.errors import NotSupportedError

    fg_a, fg_a_or_fg_b = tab("F G a"), tab("F G a | F G b")
    # max_states=1 forbids the rank-based complement; direct simulation suffices here
    assert contains(fg_a_or_fg_b, fg_a, max_states=1)
    with pytest.raises(NotSupportedError, match="max_states=1 macro-states"):
        contains(fg_a, fg_a_or_fg_b, max_states=1)
    assert not contains(fg_a, fg_a_or_fg_b)
