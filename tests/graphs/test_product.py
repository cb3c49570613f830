"""T x B by the standard construction (the first letter is read: docs/paper.md, erratum 3)."""

from __future__ import annotations

import numpy as np
import pytest

from ltlcomm.errors import NotSupportedError
from ltlcomm.graphs import TransitionSystem, accepting_lassos, product


def test_first_letter_is_read(make_automaton) -> None:
    # phi = p2: the first letter must contain p2. s_init is labelled p1, so no run of T
    # satisfies phi; Definition 6 as printed would start in (q0, s_init) and accept.
    aut = make_automaton(["p1", "p2"], [(0, "p2", 1), (1, "true", 1)], [0], [1])
    ts = TransitionSystem(
        ["a", "b"], "a", {"a": {"p1"}, "b": {"p2"}}, [("a", "b", 1, 4), ("b", "a", 1, 4)]
    )
    P = product(ts, aut)
    assert P.initial == frozenset()
    assert list(accepting_lassos(P)) == []
    # with s_init labelled p2 the same formula holds
    ts2 = TransitionSystem(
        ["a", "b"], "b", {"a": {"p1"}, "b": {"p2"}}, [("a", "b", 1, 4), ("b", "a", 1, 4)]
    )
    P2 = product(ts2, aut)
    assert P2.initial == {("b", 1)}
    assert next(accepting_lassos(P2)).cycle in {(("b", 1), ("a", 1)), (("a", 1), ("b", 1))}


def test_hand_checked_product(make_automaton) -> None:
    # G F p2 as a two-state automaton: state 1 = "just read p2" (accepting)
    atoms = ["p1", "p2"]
    aut = make_automaton(
        atoms, [(0, "!p2", 0), (0, "p2", 1), (1, "!p2", 0), (1, "p2", 1)], [0], [1]
    )
    ts = TransitionSystem(
        ["a", "b", "c"],
        "a",
        {"a": {"p1"}, "b": {"p2"}, "c": set()},
        [("a", "b", 2, 10), ("b", "c", 1, 5), ("c", "a", 0, 3)],
    )
    P = product(ts, aut)
    assert P.initial == {("a", 0)}
    assert set(P.graph.edges) == {(("a", 0), ("b", 1)), (("b", 1), ("c", 0)), (("c", 0), ("a", 0))}
    assert P.accepting == {("b", 1)}
    assert P.graph.edges[("a", 0), ("b", 1)] == {"w1": 2, "w2": 10}
    assert P.graph.nodes[("b", 1)] == {"state": "b", "q": 1, "accepting": True}
    assert P.trace((("a", 0), ("b", 1))) == (frozenset({"p1"}), frozenset({"p2"}))


def test_exclusive_automaton_on_non_exclusive_labels(make_automaton) -> None:
    aut = make_automaton(["p", "q"], [(0, "p", 0)], [0], [0], exclusive=True)
    ts = TransitionSystem(["a"], "a", {"a": {"p", "q"}}, [])
    with pytest.raises(NotSupportedError, match="'a' satisfies"):
        product(ts, aut)


def test_product_runs_are_the_accepted_traces(make_automaton, random_ts) -> None:
    # Every simple accepting lasso of the product projects to a T run whose trace the
    # automaton accepts (its own acceptance check, independent of the product).
    rng = np.random.default_rng(5)
    atoms = ["p1", "p2"]
    aut = make_automaton(
        atoms,
        [(0, "true", 0), (0, "p1", 1), (1, "p1", 1), (1, "p2", 2), (2, "true", 2), (2, "p1", 1)],
        [0],
        [1],
    )
    seen = 0
    for _ in range(40):
        ts = random_ts(rng, int(rng.integers(2, 6)), atoms)
        P = product(ts, aut)
        for lasso in accepting_lassos(P, limit=50):
            assert aut.accepts(P.trace(lasso.prefix), P.trace(lasso.cycle))
            # and it is a run of T from s_init
            run = [s for s, _ in (*lasso.prefix, *lasso.cycle)]
            assert run[0] == ts.initial
            for u, v in zip(run, [*run[1:], lasso.cycle[0][0]], strict=True):
                assert ts.graph.has_edge(u, v)
            seen += 1
    assert seen > 50
