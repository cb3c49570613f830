from __future__ import annotations

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from ltlcomm.errors import AutomatonError
from ltlcomm.omega import relabel, translate, with_atoms


def test_relabel_hand_checked_and_errors():
    aut = translate("a U b", "tableau")
    r = relabel(aut, {"a": "R1", "b": "R2"})
    assert r.atoms == ("R1", "R2")
    assert r.accepts([{"R1"}], [{"R2"}]) and not r.accepts([], [{"R1"}])
    with pytest.raises(AutomatonError, match="merges atoms"):
        relabel(aut, {"a": "b"})
    with pytest.raises(AutomatonError, match="not among"):
        with_atoms(aut, ("a",))


@settings(max_examples=60)
@given(data=st.data(), order=st.permutations(["a", "b", "c"]))
def test_with_atoms_and_relabel_keep_language(data, order, automaton_strategy, word_strategy):
    aut = data.draw(automaton_strategy(max_states=3, atoms=("a", "b")))
    moved = with_atoms(aut, order)
    renamed = relabel(aut, {"a": "x", "b": "y"})
    for _ in range(5):
        u, v = data.draw(word_strategy(("a", "b")))
        assert moved.accepts(u, v) == aut.accepts(u, v)
        ren = {"a": "x", "b": "y"}
        assert renamed.accepts(
            [{ren[x] for x in w} for w in u], [{ren[x] for x in w} for w in v]
        ) == aut.accepts(u, v)
