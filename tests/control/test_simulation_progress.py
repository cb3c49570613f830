"""simulate_runs(progress=...): one call per run checked, in order, and the same runs."""

from __future__ import annotations

import numpy as np

from ltlcomm.control import simulate_runs

from .test_simulation import simple_plan


def test_progress_counts_every_run_and_changes_nothing(integrator, make_plan):
    sys, centers, regions, plan = simple_plan(integrator, make_plan)
    x0s = centers["R1"] + np.random.default_rng(1).uniform(-0.05, 0.05, size=(7, 2))
    calls: list[tuple[int, int]] = []
    kw = {"periods": 2, "seed": 3, "regions": regions}
    seen = simulate_runs(plan, sys, sys.K, x0s, progress=lambda d, t: calls.append((d, t)), **kw)
    plain = simulate_runs(plan, sys, sys.K, x0s, **kw)
    assert calls == [(k, 7) for k in range(1, 8)]
    assert len(seen) == len(plain) == 7
    for a, b in zip(seen, plain, strict=True):
        np.testing.assert_array_equal(a.states, b.states)
        assert (a.trace, a.violations, a.measured_rate) == (b.trace, b.violations, b.measured_rate)
