"""Simple cycles of T usable as a satisfying suffix (Fig. 5), listed on the lasso enumeration."""

from __future__ import annotations

import itertools
from fractions import Fraction

import networkx as nx
from hypothesis import given, settings
from hypothesis import strategies as st

from ltlcomm.graphs import TransitionSystem
from ltlcomm.logic import holds, parse
from ltlcomm.synthesis import cycle_options, simple_cycles, synthesize


def _ts() -> TransitionSystem:
    return TransitionSystem(
        ["a", "b", "c"],
        "a",
        {s: {s} for s in "abc"},
        [("a", "b", 1, 10), ("b", "a", 1, 10), ("b", "c", 1, 20), ("c", "b", 1, 20)],
    )


def test_hand_case():
    # G F b: both 2-cycles contain b; from a the cycle b c needs the prefix a
    opts = cycle_options(_ts(), "G F b")
    assert [(o.prefix, o.cycle, o.rate) for o in opts] == [
        (("a",), ("b", "c"), Fraction(1, 20)),
        ((), ("a", "b"), Fraction(1, 10)),
    ]
    assert [(o.cycle_steps, o.cycle_communications) for o in opts] == [(40, 2), (20, 2)]
    # G F c: only the cycle through c
    assert [o.cycle for o in cycle_options(_ts(), "G F c")] == [("b", "c")]
    # F G a: no simple cycle stays in a
    assert cycle_options(_ts(), "F G a") == ()


def test_chosen_marks_the_plan_cycle_up_to_rotation():
    ts = _ts()
    plan = synthesize(ts, "G F b", rho_bar=0.2)
    opts = cycle_options(ts, "G F b", plan)
    assert [o.chosen for o in opts] == [True, False]
    assert sorted(plan.cycle) == sorted(opts[0].cycle)


def test_limit_skips_large_systems():
    assert cycle_options(_ts(), "G F b", limit=2) == ()


def test_simple_cycles_are_every_rotation_once():
    G = nx.DiGraph([(0, 1), (1, 2), (2, 0), (1, 0), (2, 2)])
    got = sorted(simple_cycles(G))
    assert got == sorted([(0, 1, 2), (1, 2, 0), (2, 0, 1), (0, 1), (1, 0), (2,)])


def _oracle(ts, formula):
    """Brute force: networkx's simple cycles, every rotation, every simple path from the
    initial state; the satisfying lasso with the fewest prefix steps per cycle."""
    G, f = ts.graph, parse(formula)

    def steps(p):
        return sum(G.edges[a, b]["w2"] for a, b in itertools.pairwise(p))

    best = {}
    for cyc in nx.simple_cycles(G):
        i = cyc.index(min(cyc))
        key = tuple(cyc[i:] + cyc[:i])  # the cycle up to rotation
        for r in range(len(cyc)):
            rot = tuple(cyc[r:] + cyc[:r])
            paths = (
                [[ts.initial]]
                if rot[0] == ts.initial
                else nx.all_simple_paths(G, ts.initial, rot[0])
            )
            for p in paths:
                if holds(f, [ts.label(s) for s in p[:-1]], [ts.label(s) for s in rot]):
                    walk = [*rot, rot[0]]
                    rate = Fraction(
                        sum(G.edges[a, b]["w1"] for a, b in itertools.pairwise(walk)), steps(walk)
                    )
                    if key not in best or steps(p) < best[key][0]:
                        best[key] = (steps(p), rate)
    return sorted(r for _, r in best.values())


@settings(max_examples=60, deadline=None)
@given(
    n=st.integers(2, 5),
    data=st.data(),
    formula=st.sampled_from(
        ["G F s1", "F s2 & G F s0", "G F s1 & G F s2", "F G s1", "s0 U s1", "G (s1 -> F s2)"]
    ),
)
def test_against_brute_force(n, data, formula):
    states = [f"s{i}" for i in range(n)]
    pairs = [(u, v) for u in states for v in states if u != v]
    chosen = data.draw(st.lists(st.sampled_from(pairs), unique=True, min_size=1))
    edges = [(u, v, data.draw(st.integers(0, 3)), data.draw(st.integers(1, 9))) for u, v in chosen]
    ts = TransitionSystem(states, "s0", {s: {s} for s in states}, edges)
    opts = cycle_options(ts, formula)
    assert sorted(o.rate for o in opts) == _oracle(ts, formula)
    for o in opts:
        assert holds(
            parse(formula), [ts.label(s) for s in o.prefix], [ts.label(s) for s in o.cycle]
        )
        assert o.prefix[:1] in ((ts.initial,), ()) and (o.prefix or o.cycle[0] == ts.initial)
