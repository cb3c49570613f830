"""How much the paper's example depends on the build's seed (Fig. 5's claim across seeds).

For each seed, build T for examples/paper.toml, synthesize the plan for rho_bar = 0.1 and
list the rates of the satisfying simple cycles R1 R2 (p1 p2) and R1 R2 R3 (p1 p2 p3, either
orientation, the lower rate). The paper's Fig. 5 says the first is below rho_bar and the
second above. Baseline in the same run: the rate of the plan actually chosen.

Run: .venv/bin/python bench/paper_seeds.py [first_seed] [last_seed] [problem.toml]
(~15 s per seed on 2 cores); writes bench/results/paper_seeds.json.
"""

from __future__ import annotations

import json
import platform
import sys
import time
from pathlib import Path

import numpy as np

from ltlcomm.abstraction import build_transition_system
from ltlcomm.problem import Problem
from ltlcomm.synthesis import Plan, cycle_options, synthesize

ROOT = Path(__file__).resolve().parents[1]


def best_rate(options, regions):
    rates = [o for o in options if set(o.cycle) == set(regions) and len(o.cycle) == len(regions)]
    return min(rates, key=lambda o: o.rate) if rates else None


def main(first: int = 0, last: int = 9) -> list[dict]:
    problem = Problem.from_toml(
        sys.argv[3] if len(sys.argv) > 3 else ROOT / "examples" / "paper.toml"
    )
    rows = []
    print(
        f"{'seed':>4} {'edges':>5} {'build s':>7} {'plan cycle':<22} {'plan rate':>9} "
        f"{'R1R2':>7} {'R1R2R3':>7}  paper's Fig. 5 order?"
    )
    for seed in range(first, last + 1):
        t0 = time.perf_counter()
        ts, _rep = build_transition_system(problem, seed=seed, jobs=2)
        secs = time.perf_counter() - t0
        plan = synthesize(ts, problem.formula, rho_bar=problem.rho_bar)
        opts = cycle_options(ts, problem.formula, plan)
        r12 = best_rate(opts, ("p1", "p2"))
        r123 = best_rate(opts, ("p1", "p2", "p3"))
        found = isinstance(plan, Plan)
        order = r12 is not None and r123 is not None and r12.rate < 0.1 < r123.rate
        row = {
            "seed": seed,
            "edges": ts.graph.number_of_edges(),
            "build_seconds": secs,
            "plan_cycle": list(plan.cycle) if found else None,
            "plan_rate": str(plan.rate) if found else None,
            "rate_R1R2": None if r12 is None else str(r12.rate),
            "rate_R1R2R3": None if r123 is None else str(r123.rate),
            "fig5_order": order,
        }
        rows.append(row)

        def f(o):
            return "-" if o is None else f"{float(o.rate):.4f}"

        print(
            f"{seed:>4} {row['edges']:>5} {secs:>7.1f} "
            f"{' '.join(plan.cycle) if found else '(no plan)':<22} "
            f"{float(plan.rate) if found else float('nan'):>9.4f} {f(r12):>7} {f(r123):>7}  "
            f"{'yes' if order else 'no'}"
        )
    print(
        f"plans meeting rho_bar: {sum(r['plan_rate'] is not None for r in rows)} / {len(rows)};"
        f" Fig. 5 order (R1R2 < 0.1 < R1R2R3): {sum(r['fig5_order'] for r in rows)} / "
        f"{len(rows)}"
    )
    out = {
        "machine": platform.platform(),
        "python": sys.version.split()[0],
        "numpy": np.__version__,
        "seeds": [first, last],
        "rows": rows,
    }
    path = ROOT / "bench" / "results" / "paper_seeds.json"
    path.write_text(json.dumps(out, indent=1) + "\n")
    print(f"saved {path}")
    return rows


if __name__ == "__main__":
    args = [int(a) for a in sys.argv[1:3]]  # optional third argument: another problem file
    main(*args)
