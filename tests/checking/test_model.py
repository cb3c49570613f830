"""model_check: hand cases, the deadlock modes, errors, and random systems against Spot and
against brute-force lasso enumeration."""

from __future__ import annotations

from itertools import pairwise

import networkx as nx
import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from ltlcomm.checking import CheckResult, model_check
from ltlcomm.errors import (
    DeadlockError,
    LtlSyntaxError,
    ModelCheckError,
    NotSupportedError,
    ParameterTypeError,
    TransitionSystemError,
)
from ltlcomm.graphs import TransitionSystem
from ltlcomm.logic import holds, parse, random_formula
from ltlcomm.omega import BuchiAutomaton, Edge, Guard, translate

from .conftest import (
    PAPER,
    check_counterexample,
    lasso_violation,
    needs_spot,
    random_system,
    spot_negation_size,
    spot_violated,
)


def graph(edges, labels, nodes=()):
    G = nx.DiGraph()
    G.add_nodes_from(nodes)
    G.add_edges_from(edges)
    for s, lab in labels.items():
        G.nodes[s]["labels"] = lab
    return G


def mutex():
    """Two processes, each idle (n), trying (t) or critical (c); a turn bit decides."""
    G = nx.DiGraph()
    for turn in (1, 2):
        for a in "ntc":
            for b in "ntc":
                if a == b == "c":
                    continue
                G.add_node((a, b, turn), labels=[f"{x}{i}" for i, x in ((1, a), (2, b))])
    for a, b, turn in list(G):
        # process 1 moves
        if a == "n":
            G.add_edge((a, b, turn), ("t", b, turn))
        elif a == "t" and (b != "c") and (turn == 1 or b == "n"):
            G.add_edge((a, b, turn), ("c", b, turn))
        elif a == "c":
            G.add_edge((a, b, turn), ("n", b, 2))
        # process 2 moves
        if b == "n":
            G.add_edge((a, b, turn), (a, "t", turn))
        elif b == "t" and (a != "c") and (turn == 2 or a == "n"):
            G.add_edge((a, b, turn), (a, "c", turn))
        elif b == "c":
            G.add_edge((a, b, turn), (a, "n", 1))
    return G


# --- hand cases ------------------------------------------------------------------------


def test_traffic_light_by_eye():
    G = graph([("r", "g"), ("g", "y"), ("y", "r"), ("r", "r")], {s: [s] for s in "rgy"})
    assert model_check(G, "G (g -> F r)", initial="r")
    r = model_check(G, "G F g", initial="r")
    assert isinstance(r, CheckResult) and not r and not r.holds
    assert (r.counterexample.prefix, r.counterexample.cycle) == ((), ("r",))
    assert str(r.trace()) == "cycle{r}"
    r = model_check(G, "G (r -> F g)", initial="r")  # the same r-loop violates it
    assert r.counterexample.cycle == ("r",)
    r = model_check(G, "F y", initial="g")  # g, y: satisfied at once
    assert r.holds and r.counterexample is None and r.trace() is None


def test_mutual_exclusion():
    G = mutex()
    init = ("n", "n", 1)
    assert model_check(G, "G !(c1 & c2)", initial=init)
    assert model_check(G, "G (t1 -> F c1) & G (t2 -> F c2)", initial=init)
    r = model_check(G, "G F c1", initial=init)  # process 1 may stay idle forever
    assert not r
    check_counterexample(G, [init], "G F c1", r.counterexample)
    assert all("c1" not in x for x in r.trace().cycle)


def test_counterexample_is_short():
    # a ring 0 -> 1 -> ... -> 9 -> 0; p only at 5; G !p fails, the shortest lasso reaches
    # 5 after 5 steps and the only cycle is the whole ring
    G = graph([(i, (i + 1) % 10) for i in range(10)], {5: ["p"]})
    r = model_check(G, "G !p", initial=0)
    # the prefix is a shortest path to an accepting product state, the cycle a shortest
    # cycle through it: the automaton of F p accepts from the first p on
    assert len(r.counterexample.prefix) + len(r.counterexample.cycle) == 15
    check_counterexample(G, [0], "G !p", r.counterexample)
    # with a shortcut 0 -> 5 the prefix shrinks to 1 state
    G.add_edge(0, 5)
    r = model_check(G, "G !p", initial=0)
    assert r.counterexample.prefix == (0,)
    check_counterexample(G, [0], "G !p", r.counterexample)


def test_on_the_fly_stops_early():
    # a long chain whose first state already violates G !p, with a cycle on it (the search
    # follows the successors in the graph's order: the loop first)
    n = 5000
    G = graph([(0, 0)] + [(i, i + 1) for i in range(n - 1)] + [(n - 1, 0)], {0: ["p"]})
    r = model_check(G, "G !p", initial=0)
    assert not r and r.counterexample.cycle == (0,)
    assert r.stats.product_states < 10 and r.stats.system_states < 10
    full = model_check(G, "G F (p | !p)", initial=0)
    assert full.holds


def test_multiple_initial_states():
    G = graph([("a", "a"), ("b", "b")], {"a": ["p"]})
    assert model_check(G, "G p", initial="a")
    r = model_check(G, "G p", initial=["a", "b"])
    assert r.counterexample.cycle == ("b",) and r.counterexample.prefix == ()
    r = model_check(G, "G p", initial=("a", "b"))  # a tuple that is not a node: states
    assert not r
    # a node that is itself a tuple is one state
    H = graph([(("x", 1), ("x", 1))], {("x", 1): ["p"]})
    assert model_check(H, "G p", initial=("x", 1))


def test_deadlock_modes():
    # a -> b, b has no successor; a -> a is the only infinite behaviour
    G = graph([("a", "b"), ("a", "a")], {"b": ["p"]})
    r = model_check(G, "G !p", initial="a")  # ignore: only a^omega counts
    assert r.holds and r.deadlocks == ("b",)
    r = model_check(G, "G !p", initial="a", deadlocks="stutter")  # a b b b ... violates
    assert not r and r.counterexample.prefix == ("a",) and r.counterexample.cycle == ("b",)
    check_counterexample(G, ["a"], "G !p", r.counterexample, stutter=True)
    with pytest.raises(DeadlockError, match="'b'") as info:
        model_check(G, "G !p", initial="a", deadlocks="error")
    assert info.value.states == ("b",)
    # an unreachable deadlock is no deadlock of the system from a
    H = graph([("a", "a")], {}, nodes=["z"])
    assert model_check(H, "G !p", initial="a", deadlocks="error")
    assert model_check(H, "G !p", initial="a").deadlocks == ()
    assert model_check(H, "G !p", initial=["a", "z"]).deadlocks == ("z",)


def test_only_deadlocks_means_no_behaviour():
    G = graph([("a", "b")], {})
    assert model_check(G, "false", initial="a").holds  # no infinite path at all
    r = model_check(G, "false", initial="a", deadlocks="stutter")
    assert (r.counterexample.prefix, r.counterexample.cycle) == (("a",), ("b",))


def test_atoms_no_state_carries_are_false():
    G = graph([("a", "b"), ("b", "a")], {"a": ["p"]})
    assert model_check(G, "G !q", initial="a")
    assert model_check(G, "G F p & G !q & !F q", initial="a")
    r = model_check(G, "F q", initial="a")
    assert not r and all("q" not in x for x in [*r.trace().prefix, *r.trace().cycle])
    r = model_check(G, "G F p -> G F q", initial="a")
    assert not r
    check_counterexample(G, ["a"], "G F p -> G F q", r.counterexample)
    assert model_check(G, "G (q -> F p)", initial="a")  # vacuous


def tutorial_ts():
    regions = ["p1", "p2", "p3", "p4"]
    edges = [
        ("p4", "p1", 6, 60), ("p1", "p2", 5, 70), ("p2", "p1", 6, 80), ("p2", "p3", 9, 60),
        ("p3", "p1", 8, 70), ("p1", "p3", 10, 78), ("p3", "p2", 7, 75), ("p2", "p4", 4, 50),
        ("p4", "p2", 7, 60), ("p3", "p4", 5, 45), ("p4", "p3", 6, 55),
    ]  # fmt: skip
    return TransitionSystem(regions, "p4", {r: {r} for r in regions}, edges)


def labelled_graph(ts):
    G = nx.DiGraph(ts.graph)
    for s in G:
        G.nodes[s]["labels"] = ts.label(s)
        del G.nodes[s]["label"]
    return G


def test_transition_system_of_the_paper_shape():
    ts = tutorial_ts()
    r = model_check(ts, PAPER)  # T may stay in p1 <-> p3 forever, never seeing p2 again
    assert not r
    assert r.automaton.metadata.get("exclusive") is True
    check_counterexample(labelled_graph(ts), [ts.initial], PAPER, r.counterexample)
    assert model_check(ts, "G (p1 | p2 | p3 | p4)")
    assert model_check(ts, "G (p1 -> !p2)")  # exclusive labels
    r = model_check(ts, "G F p4")
    assert not r and "p4" not in set().union(*r.trace().cycle)
    # the same question on T's graph with a 'labels' attribute
    G = labelled_graph(ts)
    assert model_check(G, "G F p4", initial="p4").holds is False
    assert model_check(G, "G (p1 | p2 | p3 | p4)", initial=["p1", "p4"]).holds


def test_never_claim_automaton():
    # the bad behaviours: eventually p forever (F G p), as a Büchi automaton
    atoms = ("p",)
    bad = BuchiAutomaton(
        num_states=2,
        initial={0},
        accepting={1},
        atoms=atoms,
        edges=[
            Edge(0, Guard.true(atoms), 0),
            Edge(0, Guard.parse("p", atoms), 1),
            Edge(1, Guard.parse("p", atoms), 1),
        ],
    )
    G = graph([("a", "b"), ("b", "a"), ("b", "b")], {"b": ["p"]})
    r = model_check(G, bad, initial="a")
    assert not r and r.formula is None and r.automaton is bad
    assert bad.accepts(*r.trace())
    assert r.counterexample.cycle == ("b",)
    G.remove_edge("b", "b")
    assert model_check(G, bad, initial="a").holds
    # a generalized automaton works too
    assert model_check(G, bad.to_generalized(), initial="a").holds


def test_exclusive_automaton_on_overlapping_labels():
    G = graph([("x", "x")], {"x": ["a", "b"]})
    assert model_check(G, translate("!G F a", "tableau"), initial="x").holds
    aut = translate("!G F (a | b)", "tableau", exclusive=True)
    with pytest.raises(NotSupportedError, match="exclusive"):
        model_check(G, aut, initial="x")


def test_labels_beyond_the_formula_are_ignored_and_exclusive_is_per_formula():
    # every state carries the atom "init" too: still exclusive over the formula's atoms
    G = graph([(0, 1), (1, 0)], {0: ["p1", "init"], 1: ["p2", "init"]})
    r = model_check(G, "G F p1 & G F p2", initial=0)
    assert r.holds and r.automaton.metadata.get("exclusive") is True
    r = model_check(G, "G F p1 & G F init", initial=0)
    assert r.holds and r.automaton.metadata.get("exclusive") is False


def test_large_system_is_explored_iteratively():
    # 10^5 states in one cycle: the depth-first search goes 10^5 deep
    n = 100_000
    G = nx.DiGraph()
    G.add_edges_from((i, (i + 1) % n) for i in range(n))
    G.nodes[n - 1]["labels"] = ("p",)
    r = model_check(G, "G F p", initial=0)
    assert r.holds and r.stats.product_states >= n
    # a long counterexample: the cycle is the whole ring
    G.nodes[n // 2]["labels"] = ("q",)
    r = model_check(G, "G (p -> F !q)", initial=0)
    assert r.holds
    r = model_check(G, "G F q -> F G !p", initial=0)
    assert not r and len(r.counterexample.cycle) == n
    path = [*r.counterexample.prefix, *r.counterexample.cycle]
    assert all(G.has_edge(a, b) for a, b in pairwise(path))
    assert G.has_edge(r.counterexample.cycle[-1], r.counterexample.cycle[0])
    assert not holds("G F q -> F G !p", *r.trace())


def test_stats():
    G = graph([("a", "b"), ("b", "a")], {"a": ["p"]})
    r = model_check(G, "G F p", initial="a")
    s = r.stats
    assert s.product_states >= 2 and s.system_states == 2 and s.system_edges == 2
    assert s.automaton_states == r.automaton.num_states
    assert s.seconds >= s.translation_seconds >= 0
    assert s.counterexample_states == 0


def test_backends_agree():
    G = mutex()
    init = ("n", "n", 1)
    for f in ["G !(c1 & c2)", "G F c1", "G (t1 -> F c1)", "F G n2"]:
        ours = model_check(G, f, initial=init).holds
        assert ours == model_check(G, f, initial=init, backend="auto").holds


# --- errors ----------------------------------------------------------------------------


def test_errors():
    G = graph([("a", "a")], {"a": ["p"]})
    with pytest.raises(ModelCheckError, match="unknown backend 'nope'"):
        model_check(G, "p", initial="a", backend="nope")
    with pytest.raises(ModelCheckError, match="unknown deadlock mode 'panic'"):
        model_check(G, "p", initial="a", deadlocks="panic")
    with pytest.raises(ModelCheckError, match="initial states"):
        model_check(G, "p")
    with pytest.raises(ModelCheckError, match="'zz' is not a state"):
        model_check(G, "p", initial="zz")
    with pytest.raises(ModelCheckError, match="'zz' is not a state"):
        model_check(G, "p", initial=["a", "zz"])
    with pytest.raises(ModelCheckError, match="empty"):
        model_check(G, "p", initial=[])
    with pytest.raises(ParameterTypeError, match="undirected"):
        model_check(nx.Graph(G), "p", initial="a")
    with pytest.raises(ParameterTypeError, match="formula must be"):
        model_check(G, 42, initial="a")  # type: ignore[arg-type]
    with pytest.raises(LtlSyntaxError):
        model_check(G, "G (", initial="a")
    H = graph([("a", "a")], {"a": "p"})
    with pytest.raises(TransitionSystemError, match="a string"):
        model_check(H, "p", initial="a")
    H = graph([("a", "a")], {"a": 3})
    with pytest.raises(TransitionSystemError, match="not an iterable"):
        model_check(H, "p", initial="a")
    H = graph([("a", "a")], {"a": [1]})
    with pytest.raises(TransitionSystemError, match="atom names"):
        model_check(H, "p", initial="a")
    H = nx.DiGraph([("a", "a")])
    H.nodes["a"]["label"] = {"p"}
    with pytest.raises(TransitionSystemError, match="'labels'"):
        model_check(H, "p", initial="a")
    with pytest.raises(ParameterTypeError, match=r"TransitionSystem or a networkx\.DiGraph"):
        model_check([("a", "a")], "p", initial="a")  # type: ignore[arg-type]
    with pytest.raises(ModelCheckError, match="not a state"):
        model_check(tutorial_ts(), "p1", initial="p9")


# --- random systems against the oracles ------------------------------------------------


def _case(seed: int):
    rng = np.random.default_rng(seed)
    atoms = ["a", "b"] if seed % 3 else ["a", "b", "c"]
    n = 1 + seed % 4
    G = random_system(rng, n, atoms[:2], density=0.45, deadlock_free=seed % 5 != 0)
    f = random_formula(rng, 1 + seed % 9, atoms)
    initial = [0] if seed % 2 else sorted({0, int(rng.integers(n))})
    stutter = seed % 7 == 0
    return G, f, initial, stutter


@needs_spot
@pytest.mark.parametrize("chunk", range(6))
def test_random_systems_against_spot_and_brute_force(chunk):
    exact = agree = 0
    for seed in range(chunk * 50, chunk * 50 + 50):
        G, f, initial, stutter = _case(seed)
        mode = "stutter" if stutter else "ignore"
        r = model_check(G, f, initial=initial, deadlocks=mode)
        assert r.holds == (not spot_violated(G, initial, f, stutter=stutter)), (seed, str(f))
        agree += 1
        if not r.holds:
            check_counterexample(G, initial, f, r.counterexample, stutter=stutter)
        bound = len(G) * spot_negation_size(f)
        brute = lasso_violation(G, initial, f, min(bound, 9), stutter=stutter)
        if brute is not None:
            assert not r.holds, (seed, str(f), brute)
        elif bound <= 9:  # the enumeration was exhaustive
            assert r.holds, (seed, str(f))
            exact += 1
    assert agree == 50 and exact > 0


@needs_spot
@pytest.mark.parametrize("chunk", range(2))
def test_random_systems_spot_backend(chunk):
    for seed in range(1000 + chunk * 40, 1000 + chunk * 40 + 40):
        G, f, initial, stutter = _case(seed)
        mode = "stutter" if stutter else "ignore"
        r = model_check(G, f, initial=initial, deadlocks=mode, backend="spot")
        assert r.holds == (not spot_violated(G, initial, f, stutter=stutter)), (seed, str(f))
        if not r.holds:
            check_counterexample(G, initial, f, r.counterexample, stutter=stutter)


@needs_spot
def test_random_exclusive_systems_against_spot():
    # every state in at most one region, as in the paper's T: the exclusive automaton
    rng = np.random.default_rng(7)
    atoms = ["p1", "p2", "p3"]
    for k in range(60):
        n = 2 + k % 5
        G = random_system(rng, n, [], density=0.35)
        for s in G:
            j = int(rng.integers(len(atoms) + 1))
            G.nodes[s]["labels"] = [atoms[j]] if j < len(atoms) else []
        f = random_formula(rng, 2 + k % 10, atoms)
        r = model_check(G, f, initial=0)
        assert r.automaton.metadata.get("exclusive") is True
        assert r.holds == (not spot_violated(G, [0], f)), (k, str(f))
        if not r.holds:
            check_counterexample(G, [0], f, r.counterexample)
    ts_f = parse(PAPER)
    for k in range(20):
        G = random_system(rng, 4, [], density=0.5)
        for s in G:
            G.nodes[s]["labels"] = [f"p{s + 1}"]
        s0 = int(rng.integers(4))
        r = model_check(G, ts_f, initial=s0)
        assert r.holds == (not spot_violated(G, [s0], ts_f)), k
        if not r.holds:
            check_counterexample(G, [s0], ts_f, r.counterexample)


@st.composite
def systems(draw):
    n = draw(st.integers(1, 5))
    edges = draw(st.lists(st.tuples(st.integers(0, n - 1), st.integers(0, n - 1)), max_size=12))
    labels = draw(st.lists(st.sets(st.sampled_from(["a", "b"])), min_size=n, max_size=n))
    G = nx.DiGraph()
    for i in range(n):
        G.add_node(i, labels=sorted(labels[i]))
    G.add_edges_from(edges)
    initial = draw(st.sets(st.integers(0, n - 1), min_size=1, max_size=2))
    return G, sorted(initial)


@needs_spot
@given(systems(), st.integers(0, 10_000), st.sampled_from(["ignore", "stutter"]))
def test_property_against_spot(system, seed, mode):
    G, initial = system
    f = random_formula(np.random.default_rng(seed), 1 + seed % 8, ["a", "b"])
    r = model_check(G, f, initial=initial, deadlocks=mode)
    assert r.holds == (not spot_violated(G, initial, f, stutter=mode == "stutter"))
    if not r.holds:
        check_counterexample(G, initial, f, r.counterexample, stutter=mode == "stutter")
    reach = set(initial).union(*(nx.descendants(G, s) for s in initial))
    dead = {s for s in reach if G.out_degree(s) == 0}
    assert set(r.deadlocks) == dead


def test_garbage_collector_state_is_restored():
    import gc

    G = graph([("a", "a")], {"a": ["p"]})
    assert gc.isenabled()
    model_check(G, "G p", initial="a")
    assert gc.isenabled()
    gc.disable()
    try:
        model_check(G, "F !p", initial="a")
        assert not gc.isenabled()
    finally:
        gc.enable()
