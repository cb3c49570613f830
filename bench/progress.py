"""What progress costs: the paper example's T built with and without progress (issue 12,
item 4).

For each executor (serial: ``jobs = 1``; a local process pool: ``jobs = 2``), the build of
examples/paper.toml (seed 0) runs ``--repeat`` times without a progress callback and as
often with the CLI's plain-line reporter (:class:`ltlcomm.cli._progress.Reporter`, log mode,
one status line per second into a buffer), alternating, in this process. Reported: the
median CPU time (this process plus the finished worker processes, ``os.times``) and wall
time of each, their ratio (with / without), and the tree events received. Because the
load of a shared machine makes those ratios noisy, the script also times what progress
adds per iteration of Algorithm 1 (an RRTProgress and the throttle, ``--calls`` times in a
loop) and multiplies it by the build's iterations: a bound of its CPU cost that the load
hardly moves. Every build's
ts.json must be byte-identical to the first one's (progress never changes T); the script
fails otherwise.

Run:  nice .venv/bin/python bench/progress.py [--repeat 3] [--jobs 1 2]
Results: bench/results/progress.json, bench/results/progress.csv.
"""

from __future__ import annotations

import argparse
import csv
import hashlib
import io
import json
import os
import platform
import statistics
import sys
import time
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[1]
RESULTS = ROOT / "bench" / "results"
sys.path.insert(0, str(ROOT))

from ltlcomm.abstraction import BuildProgress, build_transition_system  # noqa: E402
from ltlcomm.cli._progress import Reporter  # noqa: E402
from ltlcomm.problem import Problem  # noqa: E402

PAPER = ROOT / "examples" / "paper.toml"


def _cpu() -> float:
    t = os.times()
    return t.user + t.system + t.children_user + t.children_system


def one_build(jobs: int, with_progress: bool) -> dict[str, Any]:
    spec = Problem.from_toml(PAPER).abstraction_spec()
    sink = io.StringIO()
    reporter = Reporter(mode="log", file=sink, interval=1.0)
    trees = 0

    def progress(event: BuildProgress) -> None:
        nonlocal trees
        trees += event.kind == "tree"
        reporter.build(event)

    cpu0, wall0 = _cpu(), time.perf_counter()
    ts, report = build_transition_system(
        spec, jobs=jobs, seed=0, progress=progress if with_progress else None
    )
    cpu, wall = _cpu() - cpu0, time.perf_counter() - wall0
    sha = hashlib.sha256(ts.to_json().encode()).hexdigest()
    iterations = sum(int(p.stats.get("iterations", 0)) for p in report.pairs)
    return {"cpu": cpu, "wall": wall, "sha256": sha, "tree_events": trees,
            "iterations": iterations,
            "lines": len(sink.getvalue().splitlines())}  # fmt: skip


def per_iteration_cost(calls: int) -> float:
    """CPU seconds that progress adds to one iteration of Algorithm 1 (median of 5)."""
    from ltlcomm.abstraction.progress import tree_events, tree_reporter
    from ltlcomm.reach import RRTProgress

    samples = []
    with tree_events(lambda event: None):
        for _ in range(5):
            report = tree_reporter()
            assert report is not None
            t0 = time.process_time()
            for k in range(calls):
                report(RRTProgress("p1", "p2", k, calls, k, 0))
            samples.append((time.process_time() - t0) / calls)
    return statistics.median(samples)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--jobs", type=int, nargs="+", default=[1, 2])
    ap.add_argument("--calls", type=int, default=200_000)
    args = ap.parse_args()
    per_call = per_iteration_cost(args.calls)
    rows, shas = [], set()
    for jobs in args.jobs:
        runs: dict[bool, list[dict[str, Any]]] = {False: [], True: []}
        for _ in range(args.repeat):
            for flag in (False, True):  # alternate, so that load drifts hit both alike
                r = one_build(jobs, flag)
                runs[flag].append(r)
                shas.add(r["sha256"])
        off, on = runs[False], runs[True]
        row = {
            "jobs": jobs,
            "repeat": args.repeat,
            "cpu_without": statistics.median(r["cpu"] for r in off),
            "cpu_with": statistics.median(r["cpu"] for r in on),
            "wall_without": statistics.median(r["wall"] for r in off),
            "wall_with": statistics.median(r["wall"] for r in on),
            "tree_events": statistics.median(r["tree_events"] for r in on),
            "log_lines": statistics.median(r["lines"] for r in on),
            "iterations": on[0]["iterations"],
            "per_iteration_us": per_call * 1e6,
        }
        row["bound_cpu_ratio"] = 1 + row["iterations"] * per_call / row["cpu_without"]
        row["cpu_ratio"] = row["cpu_with"] / row["cpu_without"]
        row["wall_ratio"] = row["wall_with"] / row["wall_without"]
        rows.append(row)
    if len(shas) != 1:
        print(f"ts.json differs between builds: {sorted(shas)}", file=sys.stderr)
        return 1
    head = ("jobs", "cpu_without", "cpu_with", "cpu_ratio", "wall_without", "wall_with",
            "wall_ratio", "tree_events", "iterations", "per_iteration_us",
            "bound_cpu_ratio")  # fmt: skip
    print("  ".join(f"{h:>12}" for h in head))
    for row in rows:
        print("  ".join(f"{row[h]:>12.3f}" if isinstance(row[h], float) else f"{row[h]:>12}"
                        for h in head))  # fmt: skip
    print(f"ts.json sha256 (all builds): {shas.pop()}")
    import numpy
    import scipy

    from ltlcomm import __version__

    machine = {"platform": platform.platform(), "cpu_count": os.cpu_count(),
               "python": platform.python_version(), "numpy": numpy.__version__,
               "scipy": scipy.__version__, "ltlcomm": __version__,
               "load": os.getloadavg()[0]}  # fmt: skip
    RESULTS.mkdir(parents=True, exist_ok=True)
    (RESULTS / "progress.json").write_text(
        json.dumps(
            {"machine": machine, "problem": "examples/paper.toml", "seed": 0, "rows": rows},
            indent=1,
        )
        + "\n"
    )
    with (RESULTS / "progress.csv").open("w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    return 0


if __name__ == "__main__":
    sys.exit(main())
