"""Closed-loop control: time per control input (Table 1) and simulation throughput.

1. Time to compute one control input at a communication instant: ltlcomm's (46),
   ``u = K (x - x̂) + û`` (Algorithm 2), against a baseline that solves an optimization
   problem at every communication, in the spirit of the previous approach the paper's
   Table 1 compares with (Hashimoto et al. 2018 compute and send an input *sequence* per
   communication): a bounded least-squares problem (scipy's ``lsq_linear``) for the L inputs
   of the coming hold that bring the predicted state back to the nominal one at the next
   communication. It is a stand-in of the same kind, not that paper's exact formulation.
2. Simulation throughput: one vectorized batch of R runs (``simulate_runs``) against R
   separate ``simulate`` calls, same disturbance draws per run not required.

The plan is the one ``ltlcomm.run`` finds for examples/small.toml (built here, ~5 s).
Run: .venv/bin/python bench/control.py   -> bench/results/control.json
"""

from __future__ import annotations

import json
import platform
import sys
import time
from pathlib import Path

import numpy as np
import scipy
from scipy.optimize import lsq_linear

from ltlcomm.control import LowLevelController, schedule, simulate, simulate_runs
from ltlcomm.pipeline import run

ROOT = Path(__file__).resolve().parents[1]
SEED = 1
RUNS = 50


def baseline_times(sch, A, B, K, x, periods, rng, W):
    """Per communication: solve for the hold's input sequence by bounded least squares."""
    n, _m = B.shape
    times = []
    ctl = LowLevelController(sch, K, periods=periods)
    while not ctl.done:
        seg = ctl.segments[ctl._seg][1]
        local = ctl._local
        if seg.comm_times[ctl._comm] == local:
            L = seg.comm_times[ctl._comm + 1] - local
            target = seg.states[local + L]
            t0 = time.perf_counter()
            # x_{k+L} = A^L x + sum_j A^{L-1-j} B u_j ; unknowns u_0..u_{L-1}
            G = np.hstack([np.linalg.matrix_power(A, L - 1 - j) @ B for j in range(L)])
            free = np.linalg.matrix_power(A, L) @ x
            lsq_linear(G, target - free, bounds=(-10.0, 10.0))
            times.append(time.perf_counter() - t0)
        u, _ = ctl.step(x)
        x = A @ x + B @ u + rng.uniform(-W, W, size=n)
    return times


def main() -> dict:
    result = run(ROOT / "examples" / "small.toml", jobs=2)
    prob, plan = result.problem, result.plan
    sch = schedule(plan)
    A, B, K = prob.system.A, prob.system.B, prob.K
    periods = 5
    kw = dict(regions=prob.workspace, formula=prob.formula)

    sim = simulate(plan, prob.system, K, prob.x0, periods=periods, seed=SEED, **kw)
    ours = np.array(sim.compute_times)
    base = np.array(
        baseline_times(sch, A, B, K, prob.x0.copy(), periods, np.random.default_rng(SEED), 0.004)
    )

    t0 = time.perf_counter()
    simulate_runs(plan, prob.system, K, prob.x0, runs=RUNS, periods=periods, seed=SEED, **kw)
    batch = time.perf_counter() - t0
    t0 = time.perf_counter()
    for r in range(RUNS):
        simulate(plan, prob.system, K, prob.x0, periods=periods, seed=SEED + r, **kw)
    loop = time.perf_counter() - t0

    rows = [
        ("control input (46), mean [s]", float(ours.mean()), float(base.mean())),
        ("control input (46), median [s]", float(np.median(ours)), float(np.median(base))),
        (f"{RUNS} runs x {sim.steps} steps [s]", batch, loop),
    ]
    print(f"plan {' '.join(plan.prefix)} | {' '.join(plan.cycle)}, {len(ours)} communications")
    print(f"{'quantity':<34} {'ltlcomm':>12} {'baseline':>12} {'baseline / ltlcomm':>19}")
    for name, a, b in rows:
        print(f"{name:<34} {a:>12.3e} {b:>12.3e} {b / a:>19.1f}")
    print(
        "baselines: row 1-2 a bounded least-squares solve per communication (lsq_linear);"
        " row 3 separate simulate() calls instead of one batch"
    )
    print("paper's Table 1: 5.0e-4 s (this paper) against 0.25 s (previous approach)")
    out = {
        "machine": platform.platform(),
        "python": sys.version.split()[0],
        "numpy": np.__version__,
        "scipy": scipy.__version__,
        "seed": SEED,
        "rows": [{"quantity": n, "ltlcomm": a, "baseline": b, "ratio": b / a} for n, a, b in rows],
    }
    path = ROOT / "bench" / "results" / "control.json"
    path.write_text(json.dumps(out, indent=1) + "\n")
    print(f"saved {path}")
    return out


if __name__ == "__main__":
    main()
