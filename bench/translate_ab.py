"""Benchmark: ``bench/translate.py`` on this tree and a baseline tree, several runs each,
alternating, and the spread of every family's ratio to Spot over the runs.

One run of ``bench/translate.py`` gives each family the ratio of its median CPU time to
Spot's. On this project's 2-core machines that ratio moves from run to run by up to
1.3x, mostly with Spot's own times on the families of 1 ms formulas (Spot's median of
S(1..6) was 0.19 ms in one run, 0.26 ms in the next). So a family's ratio is reported
over ``--runs`` runs of each tree, the trees alternating (run 1 of the baseline, run 1
of this tree, run 2 of the baseline, ...): the least, the median and the largest ratio,
and how many runs stayed under ``--limit`` (default 3, the translation issue's target).

Each run is ``bench/translate.py`` in a fresh process with ``PYTHONPATH`` set to its
tree and the same options (``--timeout``, ``--repeat``); the script of this tree runs in
both, so both are measured the same way. Prints a table per family and saves
``bench/results/translate_ab.json`` and ``.txt`` (or ``--out``) with every run's summary.

Usage: .venv/bin/python bench/translate_ab.py --baseline /path/to/main [--runs 4]
       [--repeat 3] [--timeout 5] [--limit 3] [--families f1,f2] [--out PATH]
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

HERE = Path(__file__).resolve().parent
TREE = HERE.parent
OUT = HERE / "results" / "translate_ab.json"


def _commit(tree: Path) -> str | None:
    try:
        out = subprocess.run(
            ["git", "-C", str(tree), "rev-parse", "--short", "HEAD"],
            capture_output=True,
            text=True,
            check=True,
        )
    except (OSError, subprocess.CalledProcessError):
        return None
    return out.stdout.strip() or None


def one_run(tree: Path, args: argparse.Namespace) -> list[dict[str, object]]:
    """The per-family summary of one ``bench/translate.py`` run on ``tree``."""
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "run.json"
        cmd = [
            sys.executable,
            str(HERE / "translate.py"),
            "--timeout",
            str(args.timeout),
            "--repeat",
            str(args.repeat),
            "--out",
            str(out),
        ]
        if args.families:
            cmd += ["--families", args.families]
        env = {**os.environ, "PYTHONPATH": str(tree), "OPENBLAS_NUM_THREADS": "1"}
        subprocess.run(cmd, env=env, check=True, stdout=subprocess.DEVNULL)
        summary: list[dict[str, object]] = json.loads(out.read_text())["summary"]
        return summary


def spread(values: list[float]) -> tuple[float, float, float]:
    """The least, the median and the largest value.

    >>> spread([3.0, 1.0, 2.0, 10.0])
    (1.0, 2.5, 10.0)
    """
    return min(values), statistics.median(values), max(values)


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--baseline", required=True, help="the other code tree (e.g. main)")
    ap.add_argument("--runs", type=int, default=4, help="runs of each tree, alternating")
    ap.add_argument("--repeat", type=int, default=3, help="bench/translate.py --repeat")
    ap.add_argument("--timeout", type=float, default=5.0, help="bench/translate.py --timeout")
    ap.add_argument("--limit", type=float, default=3.0, help="the ratio to stay under")
    ap.add_argument("--families", default="", help="comma-separated subset")
    ap.add_argument("--out", default=str(OUT))
    args = ap.parse_args()
    trees = {"baseline": Path(args.baseline).resolve(), "this": TREE}
    runs: dict[str, list[list[dict[str, object]]]] = {"baseline": [], "this": []}
    for k in range(args.runs):
        for name, tree in trees.items():
            print(f"run {k + 1}/{args.runs}: {name} ({tree})", flush=True)
            runs[name].append(one_run(tree, args))
    families = [str(line["family"]) for line in runs["this"][0]]
    lines = [
        f"bench/translate.py --repeat {args.repeat} --timeout {args.timeout:g}, {args.runs} "
        "runs per tree, alternating; per family the median CPU time's ratio to Spot's "
        f"(least / median / largest over the runs), runs under {args.limit:g}, and the "
        "median of our median times (ms)",
        f"{'family':10} | {'baseline: min':>13} {'med':>5} {'max':>5} {'<lim':>4} {'ms':>7} | "
        f"{'this: min':>9} {'med':>5} {'max':>5} {'<lim':>4} {'ms':>7}",
    ]
    table = []
    for fam in families:
        row: dict[str, object] = {"family": fam}
        cells = []
        for name in trees:
            per_run = [next(x for x in run if x["family"] == fam) for run in runs[name]]
            ratios = [float(x["median_time_ratio"]) for x in per_run if x["median_time_ratio"]]  # type: ignore[arg-type]
            ms = [float(x["median_ms"]) for x in per_run if x["median_ms"] is not None]  # type: ignore[arg-type]
            if not ratios:
                cells.append(f"{'nothing to compare':>37}")
                continue
            lo, mid, hi = spread(ratios)
            under = sum(1 for r in ratios if r < args.limit)
            row[name] = {
                "ratios": ratios,
                "min": lo,
                "median": mid,
                "max": hi,
                "runs_under_limit": under,
                "median_ms": statistics.median(ms),
            }
            cells.append(
                f"{lo:13.2f} {mid:5.2f} {hi:5.2f} {under:2d}/{len(ratios)} "
                f"{statistics.median(ms):7.1f}"
            )
        table.append(row)
        lines.append(f"{fam:10} | {cells[0]} | {cells[1]}")
    text = "\n".join(lines)
    print(text)
    out = Path(args.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    result = {
        "benchmark": "translate-ab",
        "runs": args.runs,
        "repeat": args.repeat,
        "timeout_s": args.timeout,
        "limit": args.limit,
        "machine": {
            "platform": platform.platform(),
            "python": platform.python_version(),
            "cpus": os.cpu_count(),
        },
        "commits": {name: _commit(tree) for name, tree in trees.items()},
        "table": table,
        "summaries": runs,
    }
    out.write_text(json.dumps(result, indent=1))
    out.with_suffix(".txt").write_text(text + "\n")
    print(f"saved {out}")


if __name__ == "__main__":
    main()
