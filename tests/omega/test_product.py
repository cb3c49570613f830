from __future__ import annotations

from hypothesis import given, settings
from hypothesis import strategies as st

from ltlcomm.omega import complete, intersection, product, translate


def test_hand_checked_intersection():
    both = intersection(translate("G F a", "tableau"), translate("G F b", "tableau"))
    assert both.atoms == ("a", "b")
    assert both.accepts([], [{"a"}, {"b"}]) and not both.accepts([], [{"a"}])
    assert intersection(translate("F a", "tableau"), translate("G !a", "tableau")).is_empty()
    gp = product(translate("G F a", "tableau"), translate("F G b", "tableau"))
    assert gp.num_sets == 2


def test_hand_checked_complete():
    aut = translate("G a", "tableau")
    full = complete(aut)
    assert full.num_states == aut.num_states + 1
    for q in full.states:
        assert full.successors(q, set()) and full.successors(q, {"a"})
    assert full.accepts([], [{"a"}]) and not full.accepts([{"a"}], [set()])


@settings(max_examples=100)
@given(data=st.data())
def test_intersection_and_complete_property(data, automaton_strategy, word_strategy):
    atoms = ("a", "b")
    a = data.draw(automaton_strategy(max_states=3, atoms=atoms))
    b = data.draw(automaton_strategy(max_states=3, atoms=atoms))
    both = intersection(a, b)
    full = complete(a)
    for _ in range(5):
        u, v = data.draw(word_strategy(atoms))
        assert both.accepts(u, v) == (a.accepts(u, v) and b.accepts(u, v))
        assert full.accepts(u, v) == a.accepts(u, v)
    for q in full.states:
        for m in range(4):
            assert full.successors_mask(q, m)
