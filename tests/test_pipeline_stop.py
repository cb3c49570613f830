"""pipeline.run with an on-demand build: `stop` reaches the build, and the plans keep what
each mode promises against the full build's plan (the oracle)."""

from __future__ import annotations

from pathlib import Path

from ltlcomm.pipeline import run
from ltlcomm.synthesis import Plan

SMALL = Path(__file__).resolve().parents[1] / "examples" / "small.toml"


def test_on_demand_run_feasible_and_optimal_against_the_full_build():
    full = run(SMALL, jobs=1)
    feasible = run(SMALL, jobs=1, transitions="on-demand", stop="feasible")
    optimal = run(SMALL, jobs=1, transitions="on-demand", stop="optimal")
    assert isinstance(full.plan, Plan)
    assert isinstance(feasible.plan, Plan) and isinstance(optimal.plan, Plan)
    rho_bar = full.problem.rho_bar
    assert rho_bar is not None and feasible.plan.rate < rho_bar
    assert feasible.plan.rate >= full.plan.rate  # the optimum is over all of T
    assert optimal.plan.rate == full.plan.rate
    for r in (feasible, optimal):
        assert r.build.transitions == "on-demand"
        assert r.build.pairs_computed <= full.build.pairs_computed
        # every computed pair has the full build's answer (same per-pair seeds)
        whole = {(p.source, p.target): p for p in full.build.pairs}
        for p in r.build.pairs:
            q = whole[(p.source, p.target)]
            assert (p.found, p.communications, p.steps) == (q.found, q.communications, q.steps)
        assert all(s.ok for s in r.simulations)
