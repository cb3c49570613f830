"""Benchmarks of building the transition system T (issue 6, the paper's Section 6 and Fig. 6).

Part 1, "paper": the paper-like example examples/paper.toml (the double integrator of
Section 6 with the deviations documented there): the wall time to build T for all 12
ordered pairs with 2 worker processes, using ltlcomm's lazy uncertain sets (support
functions, one LP or closed form per facet), against the same build with explicit uncertain
sets (vertex enumeration of every Minkowski sum, as MPT/TuLiP-style tools do) as the
baseline, in the same run. The paper reports 4398 s in MATLAB; the targets are < 10 s and
a ratio >= 20. The explicit baseline is too slow for the file's N_max = 500 (one pair ran
past 900 s), so the comparison runs both representations on all 12 pairs at a smaller
N_max (--baseline-n-max, default 10; the ratio then understates the one at N_max = 500, as
explicit sets grow with the depth of the tree), each build in a child process with
checkpoints and a wall-clock limit (--baseline-limit, default 300 s): if the explicit build
hits the limit, the pairs it finished are compared one by one and the whole-build ratio is
reported as a lower bound.

Part 2, "sweep": the paper's Fig. 6 setting. For n = 5, 10, 15, 20 and N_I = 2, 4, 6
regions: m = 5 inputs, A and B with entries drawn uniformly from [0, 1], X = {||x||_inf <=
15}, regions random full-dimensional simplices (n + 1 vertices) drawn in X. To keep the
problem meaningful, A is rescaled to spectral radius 1 (a random positive matrix has a
Perron eigenvalue of about n/2, so the raw A would blow any set up within a step or two;
radius 1 is the double integrator's neutral open loop), K is the LQR gain of the 3-step held
system (held_dlqr(A, B, 3, I, I); the one-step dlqr gain makes A^L + Gamma_L K unstable for
holds L >= 3, so every long hold would be rejected and the tree would not grow), L_max = 5
(all held closed loops contract; the table reports max_L rho(A^L + Gamma_L K)), sampling
"near" (PAPER_NOTES point 8), N_max = 200, W = {||w||_inf <= 0.01}, and each simplex lies in
its own box of half-width 2 around a center, centers at least 5 apart in the inf-norm (so the
regions are disjoint). The time to build T (all N_I (N_I - 1) ordered pairs, 2 workers) is
measured per setting, with the number of pairs found and the tree nodes grown, saved as a
table and as a plot like Fig. 6.
Target: the whole sweep under 10 minutes.

Run:  .venv/bin/python bench/abstraction.py [--part paper|sweep|all] [--jobs 2] [--seed 0]
Results: bench/results/abstraction.json, bench/results/abstraction_sweep.csv,
bench/results/abstraction_fig6.png.
"""

from __future__ import annotations

import argparse
import copy
import csv
import json
import os
import platform
import sys
import time
import tomllib
from pathlib import Path
from typing import Any

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
RESULTS = ROOT / "bench" / "results"
sys.path.insert(0, str(ROOT))

from ltlcomm.abstraction import build_transition_system  # noqa: E402
from ltlcomm.dynamics import held_spectral_radii  # noqa: E402
from ltlcomm.problem import Problem  # noqa: E402


def machine() -> dict[str, Any]:
    import scipy

    import ltlcomm

    return {
        "platform": platform.platform(),
        "processor": platform.processor() or platform.machine(),
        "cpu_count": os.cpu_count(),
        "python": sys.version.split()[0],
        "numpy": np.__version__,
        "scipy": scipy.__version__,
        "ltlcomm": ltlcomm.__version__,
    }


def table(rows: list[dict[str, Any]], columns: list[str]) -> str:
    cells = [[str(r[c]) for c in columns] for r in rows]
    widths = [max(len(c), *(len(row[i]) for row in cells)) for i, c in enumerate(columns)]
    lines = ["  ".join(c.rjust(w) for c, w in zip(columns, widths, strict=True))]
    lines += ["  ".join(v.rjust(w) for v, w in zip(row, widths, strict=True)) for row in cells]
    return "\n".join(lines)


def timed_build(problem: Problem, jobs: int, seed: int) -> tuple[float, Any, Any]:
    start = time.perf_counter()
    ts, report = build_transition_system(problem, jobs=jobs, seed=seed)
    return time.perf_counter() - start, ts, report


# --- part 1 ----------------------------------------------------------------------------


def paper(jobs: int, seed: int, baseline_n_max: int | None, limit: float) -> dict[str, Any]:
    path = ROOT / "examples" / "paper.toml"
    data = tomllib.loads(path.read_text())
    n_max = int(data.get("rrt", {}).get("N_max", 500))
    full = Problem.from_dict(data, source=str(path))
    t_full, _, rep_full = timed_build(full, jobs, seed)
    print(f"Part 1: {path.relative_to(ROOT)}, {jobs} workers, seed {seed}, N_max = {n_max}")
    print(rep_full.table())
    print(f"build of T with lazy sets: {t_full:.2f} s (target < 10 s; the paper: 4398 s)")
    print()

    # The baseline: the same build with explicit sets. At the file's N_max one pair alone
    # ran past 900 s (measured), so by default both representations are compared at a
    # smaller N_max, all 12 pairs, same workers and seeds. Explicit sets get more vertices
    # deeper in the tree while lazy sets cost the same per node, so the ratio at a small
    # N_max understates the ratio at the file's N_max.
    b_n_max = n_max if baseline_n_max is None else baseline_n_max
    rows = []
    results = {}
    for sets in ("lazy", "explicit"):
        d = copy.deepcopy(data)
        d.setdefault("rrt", {}).update({"sets": sets, "N_max": b_n_max})
        results[sets] = limited_build(d, jobs, seed, limit)
        t, pairs, complete = results[sets]
        rows.append(
            {
                "uncertain sets": sets,
                "N_max": b_n_max,
                "pairs done": f"{len(pairs)}/12",
                "found": sum(p["found"] for p in pairs),
                "nodes": sum(p["stats"].get("nodes", 0) for p in pairs),
                "time [s]": f"{t:.2f}" if complete else f"> {t:.0f} (stopped)",
                "sum of pair times [s]": f"{sum(p['seconds'] for p in pairs):.2f}",
            }
        )
    (t_lazy, p_lazy, _), (t_expl, p_expl, expl_complete) = results["lazy"], results["explicit"]
    by_pair = {(p["source"], p["target"]): p for p in p_lazy}
    per_pair = [
        {
            "pair": f"{p['source']}->{p['target']}",
            "lazy [s]": round(by_pair[(p["source"], p["target"])]["seconds"], 3),
            "explicit [s]": round(p["seconds"], 3),
            "ratio": round(p["seconds"] / by_pair[(p["source"], p["target"])]["seconds"], 1),
            "same answer": (p["found"], p["communications"], p["steps"], p["stats"]["nodes"])
            == (
                by_pair[(p["source"], p["target"])]["found"],
                by_pair[(p["source"], p["target"])]["communications"],
                by_pair[(p["source"], p["target"])]["steps"],
                by_pair[(p["source"], p["target"])]["stats"]["nodes"],
            ),
        }
        for p in p_expl
    ]
    ratio = t_expl / t_lazy
    print(
        f"baseline: the same build with explicit (vertex-enumerated) uncertain sets, "
        f"N_max = {b_n_max}, {jobs} workers, wall-clock limit {limit:.0f} s"
    )
    print(table(rows, list(rows[0])))
    if per_pair:
        print("pairs the explicit build finished (worker time per pair):")
        print(table(per_pair, list(per_pair[0])))
    bound = "" if expl_complete else "at least "
    print(f"ratio explicit / lazy (whole build): {bound}{ratio:.1f}x (target >= 20x)")
    return {
        "problem": str(path.relative_to(ROOT)),
        "jobs": jobs,
        "seed": seed,
        "N_max": n_max,
        "lazy_full_seconds": t_full,
        "lazy_full_pairs": rep_full.to_dict()["pairs"],
        "baseline_N_max": b_n_max,
        "baseline_limit_seconds": limit,
        "baseline_lazy_seconds": t_lazy,
        "baseline_explicit_seconds": t_expl,
        "baseline_explicit_complete": expl_complete,
        "ratio": ratio,
        "ratio_is_lower_bound": not expl_complete,
        "rows": rows,
        "per_pair": per_pair,
    }


_WORKER = """
import json, sys
from ltlcomm.abstraction import build_transition_system
from ltlcomm.problem import Problem
data, jobs, seed, ck = json.loads(sys.stdin.read())
build_transition_system(Problem.from_dict(data), jobs=jobs, seed=seed, checkpoint_dir=ck)
"""


def limited_build(
    data: dict[str, Any], jobs: int, seed: int, limit: float
) -> tuple[float, list[dict[str, Any]], bool]:
    """Build T in a child process (own process group) with checkpoints; stop it after
    ``limit`` seconds. Returns (wall time, the finished pairs' results, finished?)."""
    import signal
    import subprocess
    import tempfile

    with tempfile.TemporaryDirectory() as ck:
        start = time.perf_counter()
        proc = subprocess.Popen(
            [sys.executable, "-c", _WORKER],
            stdin=subprocess.PIPE,
            start_new_session=True,
            text=True,
        )
        assert proc.stdin is not None
        proc.stdin.write(json.dumps([data, jobs, seed, ck]))
        proc.stdin.close()
        try:
            proc.wait(timeout=limit)
            complete = proc.returncode == 0
            if not complete:
                raise RuntimeError(f"the baseline build failed (exit code {proc.returncode})")
        except subprocess.TimeoutExpired:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.wait()
            complete = False
        elapsed = time.perf_counter() - start
        pairs = [json.loads(p.read_text())["result"] for p in sorted(Path(ck).glob("pair-*"))]
    return elapsed, pairs, complete


# --- part 2 ----------------------------------------------------------------------------

HOLD = 3  # the hold length the gain is designed for (held_dlqr)
RADIUS = 2.0  # half-width of the box each random simplex lies in
SPACING = 5.0  # least inf-norm distance between the centers of two regions


def random_problem_data(
    n: int, n_regions: int, rng: np.random.Generator, *, m: int = 5, n_max: int, l_max: int
) -> dict[str, Any]:
    """The Fig. 6 setting for one (n, N_I), as problem-file data."""
    A0 = rng.uniform(0, 1, size=(n, n))
    A = A0 / max(abs(np.linalg.eigvals(A0)))
    B = rng.uniform(0, 1, size=(n, m))
    centers: list[np.ndarray] = []
    while len(centers) < n_regions:
        c = rng.uniform(-15 + RADIUS, 15 - RADIUS, size=n)
        if all(np.max(np.abs(c - d)) >= SPACING for d in centers):
            centers.append(c)
    regions = []
    for i, c in enumerate(centers):
        vertices = c + rng.uniform(-RADIUS, RADIUS, size=(n + 1, n))
        regions.append({"name": f"r{i + 1}", "vertices": vertices.tolist()})
    x0 = np.mean(regions[0]["vertices"], axis=0)
    return {
        "name": f"fig6-n{n}-N{n_regions}",
        "system": {"time": "discrete", "A": A.tolist(), "B": B.tolist()},
        "disturbance": {"radius": 0.01},
        "constraints": {"state": {"radius": 15.0}},
        "regions": regions,
        "initial": {"region": "r1", "x0": x0.tolist()},
        "gain": {"method": "held_dlqr", "hold": HOLD, "Q": 1.0, "R": 1.0},
        "rrt": {"L_max": l_max, "N_max": n_max, "sampling": "near", "seed": 0},
    }


def sweep(
    jobs: int, seed: int, dims: list[int], counts: list[int], n_max: int, l_max: int
) -> dict[str, Any]:
    rows = []
    total_start = time.perf_counter()
    for n in dims:
        for n_regions in counts:
            rng = np.random.default_rng([seed, n, n_regions])
            problem = Problem.from_dict(
                random_problem_data(n, n_regions, rng, n_max=n_max, l_max=l_max)
            )
            t, _, rep = timed_build(problem, jobs, seed)
            radii = held_spectral_radii(problem.system.A, problem.system.B, problem.K, l_max)
            rows.append(
                {
                    "n": n,
                    "N_I": n_regions,
                    "max held radius": round(float(radii.max()), 3),
                    "pairs": len(rep.pairs),
                    "found": len(rep.found),
                    "nodes": rep.nodes,
                    "time [s]": round(t, 2),
                }
            )
            print(
                table(rows[-1:], list(rows[-1])).splitlines()[-1]
                if len(rows) > 1
                else table(rows, list(rows[0])),
                flush=True,
            )
    total = time.perf_counter() - total_start
    print(
        f"whole sweep: {total:.1f} s (target < 600 s), N_max = {n_max}, L_max = {l_max}, "
        f"{jobs} workers, seed {seed}"
    )
    RESULTS.mkdir(parents=True, exist_ok=True)
    with (RESULTS / "abstraction_sweep.csv").open("w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    plot(rows, RESULTS / "abstraction_fig6.png", n_max)
    return {
        "rows": rows,
        "seconds": total,
        "N_max": n_max,
        "L_max": l_max,
        "jobs": jobs,
        "seed": seed,
        "W_radius": 0.01,
        "A_spectral_radius": 1.0,
        "m": 5,
        "region_box_half_width": RADIUS,
        "center_spacing": SPACING,
    }


def plot(rows: list[dict[str, Any]], path: Path, n_max: int) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(5, 3.5))
    for n_regions, marker in zip(sorted({r["N_I"] for r in rows}), "os^D", strict=False):
        pts = sorted((r["n"], r["time [s]"]) for r in rows if r["N_I"] == n_regions)
        ax.plot(
            [p[0] for p in pts], [p[1] for p in pts], marker=marker, label=f"$N_I = {n_regions}$"
        )
    ax.set_xlabel("state dimension $n$")
    ax.set_ylabel("time to build T [s]")
    ax.set_title(f"Fig. 6 setting (m = 5, N_max = {n_max}, 2 workers)")
    ax.grid(True, alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--part", choices=["paper", "sweep", "all"], default="all")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--dims", type=int, nargs="+", default=[5, 10, 15, 20])
    ap.add_argument("--regions", type=int, nargs="+", default=[2, 4, 6])
    ap.add_argument("--n-max", type=int, default=200, help="N_max of the sweep")
    ap.add_argument("--l-max", type=int, default=5, help="L_max of the sweep")
    ap.add_argument(
        "--baseline-limit",
        type=float,
        default=300.0,
        help="stop the explicit baseline build after this many seconds",
    )
    ap.add_argument(
        "--baseline-n-max",
        type=int,
        default=10,
        help="N_max of the lazy-vs-explicit comparison (0: the file's N_max)",
    )
    args = ap.parse_args()
    out_path = RESULTS / "abstraction.json"
    results: dict[str, Any] = json.loads(out_path.read_text()) if out_path.exists() else {}
    results["machine"] = machine()
    if args.part in ("paper", "all"):
        results["paper"] = paper(
            args.jobs, args.seed, args.baseline_n_max or None, args.baseline_limit
        )
        print()
    if args.part in ("sweep", "all"):
        results["sweep"] = sweep(
            args.jobs, args.seed, args.dims, args.regions, args.n_max, args.l_max
        )
    RESULTS.mkdir(parents=True, exist_ok=True)
    out_path.write_text(json.dumps(results, indent=1) + "\n")
    print(f"saved {out_path.relative_to(ROOT)}")


if __name__ == "__main__":
    main()
