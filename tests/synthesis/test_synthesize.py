"""synthesize against brute force on random systems and random formulas.

The oracles: every simple cycle of the product (networkx's enumeration) for the infimum and
for attainment, simple lassos of T checked with the formula semantics (ltlcomm.logic.holds,
independent of automata) for soundness and for the existence of runs, and the semantics of
the returned run itself.
"""

from __future__ import annotations

import itertools
from fractions import Fraction

import networkx as nx
import numpy as np

from ltlcomm.graphs import accepting_lassos, product
from ltlcomm.logic import holds, parse, random_formula
from ltlcomm.omega import translate
from ltlcomm.synthesis import NoPlan, Plan, synthesize

ATOMS = ["a", "b", "c"]


def _oracle(P, walk_rate, cycle_cap=4000):
    """(infimum, attained) over accepting runs of the product, from all simple cycles."""
    G = P.graph
    sccs = list(nx.strongly_connected_components(G))
    comp_of = {v: i for i, c in enumerate(sccs) for v in c}
    accepting_comps = {comp_of[f] for f in P.accepting}
    inf = None
    through = None
    for k, cyc in enumerate(nx.simple_cycles(G)):
        if k > cycle_cap:
            return "too many"
        if comp_of[cyc[0]] not in accepting_comps:
            continue
        r = walk_rate(G, cyc)
        inf = r if inf is None or r < inf else inf
        if set(cyc) & P.accepting:
            through = r if through is None or r < through else through
    if inf is None:
        return None
    return inf, through == inf


def _check_run(ts, f, plan: Plan, walk_rate) -> None:
    run = [*plan.prefix, *plan.cycle]
    assert run[0] == ts.initial
    for u, v in itertools.pairwise([*plan.prefix, *plan.cycle, plan.cycle[0]]):
        assert ts.graph.has_edge(u, v)
    edges = [*plan.prefix_edges, *plan.cycle_edges]
    assert [(e.src, e.dst) for e in edges] == list(
        itertools.pairwise([*plan.prefix, *plan.cycle, plan.cycle[0]])
    )
    assert all(e.payload == ts.graph.edges[e.src, e.dst]["payload"] for e in edges)
    assert plan.prefix_labels == tuple(ts.label(s) for s in plan.prefix)
    assert plan.cycle_labels == tuple(ts.label(s) for s in plan.cycle)
    # the trace of the run (first letter included) satisfies the formula
    assert holds(f, plan.prefix_labels, plan.cycle_labels)
    assert plan.rate == walk_rate(ts.graph, list(plan.cycle))


def test_rate_objective_against_brute_force(random_ts, walk_rate, t_lassos) -> None:
    rng = np.random.default_rng(2026)
    counts = {"plan": 0, "not attained": 0, "rate-too-high": 0, "no-accepting-run": 0}
    for _trial in range(160):
        ts = random_ts(rng, int(rng.integers(3, 6)), ATOMS, p=0.7)
        f = random_formula(rng, int(rng.integers(2, 6)), ATOMS)
        if rng.random() < 0.8:
            # recurrence makes accepting runs (and unattained infima) common
            f = parse(f"G F {ATOMS[int(rng.integers(3))]} & ({f})")
        aut = translate(f, exclusive=True)
        rho = [None, Fraction(1, 10), Fraction(1, 3), Fraction(1, 2), Fraction(1)][
            int(rng.integers(5))
        ]
        P = product(ts, aut)
        oracle = _oracle(P, walk_rate)
        if oracle == "too many":
            continue
        res = synthesize(ts, aut, rho_bar=rho)
        satisfying = [
            (p, c)
            for p, c in t_lassos(ts)
            if holds(f, [ts.label(s) for s in p], [ts.label(s) for s in c])
        ]
        if oracle is None:
            assert next(accepting_lassos(P), None) is None
            assert isinstance(res, NoPlan) and res.kind == "no-accepting-run", (str(f), res)
            assert not satisfying  # no run of T satisfies f, by the semantics alone
            counts["no-accepting-run"] += 1
            continue
        inf, attained = oracle
        # the simple accepting lassos of the product (the graph layer's generator): their
        # best cycle rate is the infimum exactly when it is attained
        lassos = list(accepting_lassos(P, limit=20000))
        if len(lassos) < 20000:
            best_lasso = min(lasso.ratio(P.graph) for lasso in lassos)
            assert best_lasso >= inf and (best_lasso == inf) == attained
        # the infimum is a lower bound on every satisfying simple lasso of T
        for _, c in satisfying:
            assert walk_rate(ts.graph, list(c)) >= inf
        if rho is not None and inf >= rho:
            assert isinstance(res, NoPlan) and res.kind == "rate-too-high"
            assert res.best_rate == inf and res.attained == attained
            counts["rate-too-high"] += 1
            continue
        assert isinstance(res, Plan), (str(f), res)
        assert res.infimum == inf and res.attained == attained, str(f)
        _check_run(ts, f, res, walk_rate)
        if attained:
            assert res.rate == inf and res.repetitions == 1
        else:
            assert res.rate > inf
            counts["not attained"] += 1
        if rho is not None:
            assert res.rate < rho
        counts["plan"] += 1
    # the random cases cover every kind of answer
    assert all(v >= 3 for v in counts.values()), counts


def _split(G, walk, k, infimum, walk_rate):
    """Find a rotation of `walk` that starts with a cycle Z (ratio = infimum) k times."""
    n = len(walk)
    for r in range(n):
        rot = walk[r:] + walk[:r]
        for length in range(1, n // max(k, 1) + 1):
            z = rot[:length]
            if (
                rot[: length * k] == z * k
                and G.has_edge(z[-1], z[0])
                and walk_rate(G, z) == infimum
            ):
                return z, rot[length * k :]
    return None


def test_not_attained_k_is_least(random_ts, walk_rate) -> None:
    # G F a where the cheapest cycle often avoids a: the suffix must be Z^k + detour with
    # the least k, i.e. one copy of Z fewer breaks the bound
    rng = np.random.default_rng(99)
    rho = Fraction(1, 2)
    seen = 0
    for _ in range(300):
        ts = random_ts(rng, 4, ATOMS, p=0.6)
        res = synthesize(ts, "G F a", rho_bar=rho)
        if not isinstance(res, Plan) or res.attained:
            continue
        P = product(ts, translate("G F a", exclusive=True))
        walk = list(res.product_cycle)
        k = res.repetitions
        assert res.rate < rho and res.rate > res.infimum
        if k == 0:
            # the detour alone is below the bound already
            assert set(walk) & P.accepting
        else:
            split = _split(P.graph, walk, k, res.infimum, walk_rate)
            assert split is not None, (walk, k)
            z, detour = split
            assert detour and set(detour) & P.accepting and not set(z) & P.accepting
            assert walk_rate(P.graph, z * (k - 1) + detour) >= rho
        assert holds("G F a", res.prefix_labels, res.cycle_labels)
        seen += 1
    assert seen >= 5
