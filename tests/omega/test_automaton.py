from __future__ import annotations

import pytest

from ltlcomm.errors import AutomatonError
from ltlcomm.omega import BuchiAutomaton, Edge, GeneralizedBuchiAutomaton, Guard

A = ("a", "b")


def make(**kw):
    base = dict(
        num_states=2,
        initial={0},
        accepting={1},
        atoms=A,
        edges=[Edge(0, Guard.parse("a", A), 1), Edge(1, Guard.true(A), 1)],
    )
    base.update(kw)
    return BuchiAutomaton(**base)


def test_hand_checked_successors_and_equality():
    aut = make()
    assert aut.successors(0, {"a", "zz"}) == {1}
    assert aut.successors(0, {"b"}) == frozenset()
    assert aut.successors(0, "a") == {1}
    assert aut == make(metadata={"backend": "x"})  # metadata is not part of equality
    assert hash(aut) == hash(make())
    assert aut.num_edges == 2 and list(aut.states) == [0, 1]
    assert aut.to_generalized().marks == (frozenset(), frozenset({0}))


@pytest.mark.parametrize(
    ("kw", "match"),
    [
        (dict(initial={2}), "initial state 2 is outside 0..1"),
        (dict(accepting={-1}), "accepting state -1"),
        (dict(edges=[Edge(0, Guard.true(A), 5)]), "edge 0 0->5"),
        (dict(atoms=("a", "a")), "duplicate"),
        (dict(names=["x"]), "names has 1 entries for 2 states"),
        (dict(num_states=-1), "non-negative"),
        (dict(edges=["junk"]), "must be an Edge"),
    ],
)
def test_validation(kw, match):
    with pytest.raises(AutomatonError, match=match):
        make(**kw)


def test_keyword_only_and_guard_reexpression():
    with pytest.raises(TypeError):
        BuchiAutomaton(2, {0}, [], {1}, A)  # type: ignore[misc]
    aut = make(edges=[Edge(0, Guard.parse("b", ("b",)), 1)])
    assert aut.edges[0].guard.atoms == A


def test_generalized_validation():
    with pytest.raises(AutomatonError, match="mark 3"):
        GeneralizedBuchiAutomaton(
            num_states=1,
            initial={0},
            atoms=A,
            num_sets=2,
            edges=[Edge(0, Guard.true(A), 0)],
            marks=[{3}],
        )
    with pytest.raises(AutomatonError, match="marks has 0 entries for 1 edges"):
        GeneralizedBuchiAutomaton(
            num_states=1,
            initial={0},
            atoms=A,
            num_sets=2,
            edges=[Edge(0, Guard.true(A), 0)],
            marks=[],
        )


def test_with_metadata_is_replace_without_validation(shortcut_corpus):
    # the pipeline's last copy: the same automaton as replace(metadata=..., names=None),
    # metadata frozen and copied (a later change to the dict changes nothing), the same
    # successors
    import types

    from ltlcomm.omega.degeneralize import degeneralize

    corpus = [a if isinstance(a, BuchiAutomaton) else degeneralize(a) for a in shortcut_corpus]
    named = 0
    for k, aut in enumerate(corpus):
        if aut.num_states:
            aut.successors_mask(0, 0)  # its successors' table built before the copy
        meta = {"backend": "tableau", "k": k}
        copy = aut._with_metadata(meta)
        expected = aut.replace(metadata=meta, names=None)
        assert copy == expected and copy.names is None, k
        assert dict(copy.metadata) == meta and isinstance(copy.metadata, types.MappingProxyType)
        meta["k"] = -1
        assert copy.metadata["k"] == k
        for q in range(aut.num_states):
            for mask in range(1 << len(aut.atoms)):
                assert copy.successors_mask(q, mask) == expected.successors_mask(q, mask)
        named += aut.names is not None
    assert named >= 100, named


def test_trusted_freezes_a_copy_of_the_metadata():
    import types

    atoms = ("p",)
    meta = {"backend": "tableau"}
    edges = (Edge(0, Guard.true(atoms), 0),)
    aut = BuchiAutomaton._trusted(1, frozenset({0}), edges, frozenset({0}), atoms, None, meta)
    meta["backend"] = "other"
    assert isinstance(aut.metadata, types.MappingProxyType)
    assert dict(aut.metadata) == {"backend": "tableau"}
    assert aut == BuchiAutomaton(
        num_states=1, initial={0}, edges=edges, accepting={0}, atoms=atoms
    ) and aut.successors(0, set()) == {0}
