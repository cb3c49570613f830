from __future__ import annotations

import numpy as np

from ltlcomm.logic import holds, random_word, subformulas
from ltlcomm.omega import tableau
from ltlcomm.omega.tableau import rewritten


def test_hand_checked_until():
    gba = tableau("a U b")
    # {a U b} --b--> {} (true, a U b fulfilled), {a U b} --a & !b--> {a U b} promising
    # a U b (on b, fulfilling it is better: the guards are sharpened)
    assert gba.names == ("a U b", "true")
    assert gba.num_sets == 1
    edges = {(e.src, str(e.guard), e.dst, m) for e, m in zip(gba.edges, gba.marks, strict=True)}
    assert edges == {
        (0, "b", 1, frozenset({0})),
        (0, "a & !b", 0, frozenset()),
        (1, "true", 1, frozenset({0})),
    }


def test_g_f_conjunctions_stay_one_state():
    for k in range(1, 7):
        gba = tableau(" & ".join(f"G F p{i}" for i in range(k)))
        assert gba.num_states == 1


def test_unreduced_tableau_against_holds(corpus):
    # the generalized automaton straight from the construction (no reduction), read with
    # its own marks, against the semantics
    rng = np.random.default_rng(8)
    for f, atoms in corpus[:300]:
        gba = tableau(f)
        for _ in range(20):
            u, v = random_word(rng, atoms, int(rng.integers(0, 4)), int(rng.integers(1, 4)))
            assert gba.accepts(u, v) == holds(f, u, v), str(f)


# --- the time budget ------------------------------------------------------------------

FAIR6 = " & ".join(f"(G F a{i} | F G b{i})" for i in range(1, 7))


def test_budget_stops_the_tableau_and_returns_nothing_partial():
    import pytest

    from ltlcomm.errors import BackendTimeout
    from ltlcomm.omega import translate

    with pytest.raises(BackendTimeout, match=r"backend 'tableau'.*longer than 0\.2 s"):
        tableau(FAIR6, timeout=0.2)
    with pytest.raises(BackendTimeout, match=r"longer than 0\.2 s.*raise timeout="):
        translate(FAIR6, "tableau", timeout=0.2)


def test_a_generous_budget_changes_nothing():
    from ltlcomm.omega import translate

    for f in ("G F p1 & F p2", "p1 U (p2 U p3)", "(G F a | F G b) & G(c -> F d)"):
        a, b = tableau(f), tableau(f, timeout=60.0)
        assert (a.num_states, a.edges, a.marks) == (b.num_states, b.edges, b.marks)
        t1, t2 = translate(f, "tableau"), translate(f, "tableau", timeout=60.0)
        assert (t1.num_states, t1.edges, t1.accepting) == (t2.num_states, t2.edges, t2.accepting)


def test_budget_rejects_bad_timeouts():
    import pytest

    from ltlcomm.errors import ParameterError
    from ltlcomm.omega import translate
    from ltlcomm.omega.tableau import Budget

    for bad in (-1, 0, -0.5, float("nan"), "3", True):
        with pytest.raises(ParameterError, match="timeout must be"):
            Budget(bad)
        for backend in ("tableau", "spin"):
            with pytest.raises(ParameterError, match="timeout must be"):
                translate("G F p", backend, timeout=bad)
    assert Budget(None).remaining() == float("inf")


def test_the_rewritten_formula_is_equivalent_and_in_nnf(corpus):
    from ltlcomm.logic.normal import is_nnf

    rng = np.random.default_rng(9)
    for f, atoms in corpus[:200]:
        g = rewritten(f)
        assert is_nnf(g), str(f)
        for _ in range(10):
            u, v = random_word(rng, atoms, int(rng.integers(0, 4)), int(rng.integers(1, 4)))
            assert holds(g, u, v) == holds(f, u, v), (str(f), str(g))


def test_acceptance_sets_are_distinct_and_none_is_trivial(corpus):
    # a set with every edge, or a copy of another set, is dropped (the language is the
    # same: test_unreduced_tableau_against_holds); "a U b" keeps its one set
    dropped = 0
    for f, _ in corpus[:300]:
        gba = tableau(f)
        columns = [
            frozenset(k for k, m in enumerate(gba.marks) if j in m) for j in range(gba.num_sets)
        ]
        assert len(set(columns)) == len(columns), str(f)
        assert all(len(c) < len(gba.edges) for c in columns), str(f)
        events = {g for g in subformulas(rewritten(f)) if type(g).__name__ in EVENTUALITIES}
        dropped += len(events) - gba.num_sets
    assert dropped > 0  # the corpus has such formulas
    assert tableau("a U b").num_sets == 1


EVENTUALITIES = ("Until", "Finally", "StrongRelease")


def test_the_unvalidated_automaton_is_valid(corpus):
    # built without validation (GeneralizedBuchiAutomaton._trusted) unless atoms are
    # given: the validating constructor gives the same automaton (fields' types, the
    # edges' order by source, states, marks and guards in range), named or not
    import types

    from ltlcomm.omega import Edge, GeneralizedBuchiAutomaton

    for f, _ in corpus[:200]:
        for names in (True, False):
            gba = tableau(f, names=names)
            again = GeneralizedBuchiAutomaton(
                num_states=gba.num_states,
                initial=gba.initial,
                edges=gba.edges,
                marks=gba.marks,
                num_sets=gba.num_sets,
                atoms=gba.atoms,
                names=gba.names,
                metadata=gba.metadata,
            )
            assert gba == again and gba.names == again.names, f
            assert gba.edges == again.edges and gba.marks == again.marks
            assert type(gba.initial) is frozenset and type(gba.edges) is tuple
            assert type(gba.marks) is tuple and all(type(m) is frozenset for m in gba.marks)
            assert type(gba.atoms) is tuple and gba.atoms == tuple(sorted(f.atoms))
            assert gba.names is None or type(gba.names) is tuple
            assert isinstance(gba.metadata, types.MappingProxyType)
            for e, m in zip(gba.edges, gba.marks, strict=True):
                assert type(e) is Edge and e.guard.atoms == gba.atoms
                assert 0 <= e.src < gba.num_states and 0 <= e.dst < gba.num_states
                assert all(0 <= x < gba.num_sets for x in m)
