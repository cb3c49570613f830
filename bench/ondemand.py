"""Benchmark of the on-demand abstraction against the full build (issue 12, item 2).

A 2-D map like the paper's Section 6 (the double integrator with dt = 0.5, W = {||w||_inf
<= 0.004}, X = [-10, 10]^2 x [-2, 2]^2, the centre obstacle [-3, 3] x [-7, 2], the held LQR
gain of examples/paper.toml) with N_I = 6, 10, 20 regions: 1x1 boxes on a grid of cells
3 apart outside the obstacle, chosen at random (seeded), velocity sets of radius 0.2. The
specification is the paper's formula over the first four regions p1..p4 (the others are
places a run may pass through), from p4, with rho_bar = 1/8.

For each N_I, in the same process and with the same per-pair seeds and the same N_max
(``--n-max``, default 100; Algorithm 1 with stop_when_found, so every pair stops at its
first certified trajectory):

- ``full``: T over all N_I (N_I - 1) ordered pairs (2 workers), timed;
- ``feasible``: on demand, stopping at the first plan with rate < rho_bar, timed, cold
  (its own empty checkpoint directory);
- ``time``: on demand, objective "time" (least total time subject to rate < rho_bar),
  exact, timed, cold;
- ``optimal``: on demand, stopping at the least rate. It is run on the full build's
  checkpoints (so its wall time is not a build's: it is about the full build's time
  times pairs_computed / pairs), which gives the same answer for every pair it asks for.

Reported: pairs computed, pairs skipped by the step lower bound (no transition possible
within N_max L_max steps; none on these maps, which have no input bound), wall time and
CPU time (this process plus its finished worker processes), the plan's rate, infimum and
least time (synthesis on each T), and whether the exact modes reach the full build's
optimum (``same_optimum``).

Why "optimal" saves little: a pair not yet computed must be given the best rate it could
possibly have for the stopping rule to be exact, and that is 1/L_max at the longest
trajectory a tree can grow (N_max L_max steps), see ltlcomm.abstraction.ondemand. Every
accepting cycle through an uncomputed pair then looks better than any computed cycle whose
rate is above 1/L_max, so it is computed. Why "time" saves little here: the step lower
bounds (the least steps the dynamics allow, 3-17 on these maps) are far below the
trajectories' k_M that the trees find, so most lassos through uncomputed pairs still look
shorter than the optimum; and each of its rounds runs the exact least-time program, whose
cost grows with the optimum and the number of regions (at N_I = 20, seconds per round and
growing).

Run:  .venv/bin/python bench/ondemand.py [--regions 6 10 20] [--jobs 2] [--seed 0]
      [--modes full feasible optimal] [--tag NAME]
Results: bench/results/ondemand[_NAME].json, bench/results/ondemand[_NAME].csv.
"""

from __future__ import annotations

import argparse
import copy
import csv
import json
import os
import platform
import resource
import sys
import tempfile
import time
import tomllib
from fractions import Fraction
from pathlib import Path
from typing import Any

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
RESULTS = ROOT / "bench" / "results"
sys.path.insert(0, str(ROOT))

from ltlcomm.abstraction import build_transition_system  # noqa: E402
from ltlcomm.problem import Problem, preflight  # noqa: E402
from ltlcomm.synthesis import Plan, synthesize  # noqa: E402

FORMULA = "(F p1 & F p2 & F p3 & F p4) & ((G F p1 & G F p2) | (G F p1 & G F p2 & G F p3))"
RHO_BAR = "1/8"


def machine() -> dict[str, Any]:
    import scipy

    import ltlcomm

    return {
        "platform": platform.platform(),
        "processor": platform.processor() or platform.machine(),
        "cpu_count": os.cpu_count(),
        "load_average": os.getloadavg(),
        "python": sys.version.split()[0],
        "numpy": np.__version__,
        "scipy": scipy.__version__,
        "ltlcomm": ltlcomm.__version__,
    }


def cells() -> list[tuple[float, float]]:
    """Centres of candidate 1x1 regions: a grid 3 apart, clear of the obstacle."""
    out = []
    for x in np.arange(-8.5, 9.0, 3.0):
        for y in np.arange(-8.5, 9.0, 3.0):
            if -4.0 <= x <= 4.0 and -8.0 <= y <= 3.0:  # the obstacle plus a margin
                continue
            out.append((float(x), float(y)))
    return out


def problem(n_regions: int, seed: int, n_max: int = 200, objective: str = "rate") -> Problem:
    data = tomllib.loads((ROOT / "examples" / "paper.toml").read_text())
    rng = np.random.default_rng(seed)
    grid = cells()
    chosen = rng.choice(len(grid), size=n_regions, replace=False)
    data["regions"] = [
        {
            "name": f"p{i + 1}",
            "lo": [grid[c][0] - 0.5, grid[c][1] - 0.5],
            "hi": [grid[c][0] + 0.5, grid[c][1] + 0.5],
        }
        for i, c in enumerate(chosen)
    ]
    x, y = grid[chosen[3]]
    data["initial"] = {"region": "p4", "x0": [x, y, 0.0, 0.0]}
    data["rrt"] |= {"N_max": n_max, "stop_when_found": True, "seed": seed}
    data["specification"] = {
        "formula": FORMULA,
        "rho_bar": float(Fraction(RHO_BAR)),
        "objective": objective,
    }
    data.pop("simulation", None)
    return Problem.from_dict(copy.deepcopy(data))


def rate(ts: Any) -> str:
    plan = synthesize(ts, FORMULA, rho_bar=Fraction(RHO_BAR))
    return str(plan.rate) if isinstance(plan, Plan) else f"no plan ({plan.kind})"


def infimum(ts: Any) -> str:
    plan = synthesize(ts, FORMULA)
    return str(plan.infimum) if isinstance(plan, Plan) else "no plan"


def least_time(ts: Any) -> str:
    plan = synthesize(ts, FORMULA, rho_bar=Fraction(RHO_BAR), objective="time")
    return str(plan.total_steps) if isinstance(plan, Plan) else "no plan"


def children_cpu() -> float:
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def timed_build(p: Problem, **kw: Any) -> tuple[Any, Any, float, float]:
    """Build, returning T, the report, wall seconds and CPU seconds (this process plus
    its finished worker processes)."""
    start, cpu0, child0 = time.perf_counter(), time.process_time(), children_cpu()
    ts, rep = build_transition_system(p, **kw)
    wall = time.perf_counter() - start
    cpu = time.process_time() - cpu0 + children_cpu() - child0
    return ts, rep, wall, cpu


def one(n_regions: int, jobs: int, seed: int, modes: list[str], n_max: int) -> list[dict[str, Any]]:
    p = problem(n_regions, seed, n_max)
    p_time = problem(n_regions, seed, n_max, objective="time")
    warnings = preflight(p)
    runs = []
    with tempfile.TemporaryDirectory() as tmp:
        if "feasible" in modes:
            kw = {"transitions": "on-demand", "stop": "feasible", "checkpoint_dir": Path(tmp, "a")}
            runs.append(("feasible", *timed_build(p, jobs=jobs, **kw), "cold"))
        if "time" in modes:
            kw = {"transitions": "on-demand", "stop": "optimal", "checkpoint_dir": Path(tmp, "c")}
            runs.append(("time", *timed_build(p_time, jobs=jobs, **kw), "cold"))
        if "full" in modes:
            runs.insert(
                0, ("full", *timed_build(p, jobs=jobs, checkpoint_dir=Path(tmp, "b")), "cold")
            )
            if "optimal" in modes:
                kw = {
                    "transitions": "on-demand",
                    "stop": "optimal",
                    "checkpoint_dir": Path(tmp, "b"),
                }
                runs.append(("optimal", *timed_build(p, jobs=jobs, **kw), "on full's checkpoints"))
    total = n_regions * (n_regions - 1)
    full = next((r for r in runs if r[0] == "full"), None)
    ref = None if full is None else {"infimum": infimum(full[1]), "time": least_time(full[1])}
    rows = []
    for mode, t, r, wall, cpu, how in runs:
        row = {
            "N_I": n_regions,
            "mode": mode,
            "N_max": n_max,
            "pairs": total,
            "pairs_computed": r.pairs_computed,
            "skipped_by_bound": sum("skipped" in q.stats for q in r.pairs),
            "found": len(r.found),
            "ratio": f"{total / max(1, r.pairs_computed):.1f}",
            "wall_s": f"{wall:.1f}",
            "cpu_s": f"{cpu:.1f}",
            "timing": how,
            "rate": rate(t),
            "infimum": infimum(t),
            "least_time": least_time(t),
            "same_optimum": "-",
            "preflight_warnings": len(warnings),
        }
        if ref is not None and mode == "optimal":
            row["same_optimum"] = "yes" if row["infimum"] == ref["infimum"] else "NO"
        if ref is not None and mode == "time":
            row["same_optimum"] = "yes" if row["least_time"] == ref["time"] else "NO"
        if ref is not None and mode == "feasible":
            feasible_full = ref["time"] != "no plan"
            feasible_here = not row["rate"].startswith("no plan")
            row["same_optimum"] = "feasible" if feasible_full == feasible_here else "NO"
        rows.append(row)
    return rows


def table(rows: list[dict[str, Any]], columns: list[str]) -> str:
    cells_ = [[str(r[c]) for c in columns] for r in rows]
    widths = [max(len(c), *(len(row[i]) for row in cells_)) for i, c in enumerate(columns)]
    lines = ["  ".join(c.rjust(w) for c, w in zip(columns, widths, strict=True))]
    lines += ["  ".join(v.rjust(w) for v, w in zip(row, widths, strict=True)) for row in cells_]
    return "\n".join(lines)


def save(rows: list[dict[str, Any]], args: argparse.Namespace, argv: list[str] | None) -> str:
    """Write the table so far (after each N_I, so a run cut short keeps what it did)."""
    columns = list(rows[0])
    text = table(rows, columns)
    RESULTS.mkdir(parents=True, exist_ok=True)
    record = {
        "benchmark": "ondemand",
        "command": "python bench/ondemand.py " + " ".join(argv or sys.argv[1:]),
        "machine": machine(),
        "seed": args.seed,
        "jobs": args.jobs,
        "N_max": args.n_max,
        "formula": FORMULA,
        "rho_bar": RHO_BAR,
        "rows": rows,
        "table": text,
    }
    name = "ondemand" + (f"_{args.tag}" if args.tag else "")
    (RESULTS / f"{name}.json").write_text(json.dumps(record, indent=1) + "\n")
    with (RESULTS / f"{name}.csv").open("w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=columns)
        w.writeheader()
        w.writerows(rows)
    return text


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--regions", type=int, nargs="+", default=[6, 10, 20])
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--n-max", type=int, default=100, help="N_max of Algorithm 1 (every mode)")
    ap.add_argument(
        "--modes",
        nargs="+",
        default=["full", "feasible", "optimal", "time"],
        choices=["full", "feasible", "optimal", "time"],
        help="optimal needs full (it runs on the full build's checkpoints)",
    )
    ap.add_argument("--tag", default="", help="suffix of the result files' names")
    args = ap.parse_args(argv)
    print(
        f"on-demand vs full build, N_I = {args.regions}, {args.jobs} workers, seed "
        f"{args.seed}; N_max = {args.n_max} with stop_when_found in every mode",
        flush=True,
    )
    rows: list[dict[str, Any]] = []
    for n in args.regions:
        new = one(n, args.jobs, args.seed, args.modes, args.n_max)
        rows.extend(new)
        print(table(new, list(new[-1])), flush=True)
        text = save(rows, args, argv)
    print(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
