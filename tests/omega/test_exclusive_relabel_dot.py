from __future__ import annotations

import shutil
import subprocess

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from ltlcomm.errors import AutomatonError
from ltlcomm.omega import relabel, restrict_exclusive, to_dot, to_text, translate, with_atoms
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


def test_dot_and_text():
    aut = translate("G F p", "tableau")
    dot = to_dot(aut)
    assert dot.count("->") == len(aut.edges) + len(aut.initial)
    assert "doublecircle" in dot
    assert "State 1 (accepting)" in to_text(aut)
    if shutil.which("dot"):
        svg = subprocess.run(
            ["dot", "-Tsvg"], input=dot, capture_output=True, text=True, check=True, timeout=30
        ).stdout
        assert "<svg" in svg
