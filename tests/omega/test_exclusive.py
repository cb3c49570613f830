from __future__ import annotations

from hypothesis import given, settings
from hypothesis import strategies as st

from ltlcomm.omega import restrict_exclusive, translate
from ltlcomm.omega.guard import exclusive_letters, mask_letter


def test_hand_checked_exclusive():
    aut = translate("G F a & G F b", "tableau")
    exc = restrict_exclusive(aut)
    assert exc.metadata["exclusive"] is True
    assert all(
        str(e.guard) in ("a", "b", "!a & !b", "!a", "!b", "a | b", "true", "!b & !a")
        for e in exc.edges
    )
    assert exc.accepts([], [{"a"}, {"b"}]) and not exc.accepts([], [{"a"}, set()])


@settings(max_examples=80)
@given(data=st.data())
def test_exclusive_keeps_exclusive_words(data, automaton_strategy):
    atoms = ("a", "b", "c")
    aut = data.draw(automaton_strategy(max_states=3, atoms=atoms))
    exc = restrict_exclusive(aut)
    letters = [mask_letter(m, atoms) for m in exclusive_letters(atoms)]
    for _ in range(5):
        u = data.draw(st.lists(st.sampled_from(letters), max_size=3))
        v = data.draw(st.lists(st.sampled_from(letters), min_size=1, max_size=3))
        assert exc.accepts(u, v) == aut.accepts(u, v)
