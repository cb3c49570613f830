"""Benchmark: LTL to Büchi translation, per backend (states, edges, time).

Corpus: random next-free formulas (sizes 1..15, 3-5 atoms, seeded) plus the paper's formula.
For each backend available here (tableau, Spot, spin, lbt) the script records states,
edges and wall time per formula, then prints medians and the median per-formula ratios
against Spot (the baseline, run in the same process), and the paper's formula with
exclusive letters. Saves bench/results/translate.json.

Usage: .venv/bin/python bench/translate.py [--count N] [--seed S] [--timeout T]
"""

from __future__ import annotations

import argparse
import json
import platform
import statistics
import subprocess
import time
from pathlib import Path

import numpy as np

import ltlcomm
from ltlcomm.errors import BackendTimeout
from ltlcomm.logic import random_formula
from ltlcomm.omega import available_backends, translate

PAPER = "(F p1 & F p2 & F p3 & F p4) & ((G F p1 & G F p2) | (G F p1 & G F p2 & G F p3))"
OUT = Path(__file__).resolve().parent / "results" / "translate.json"


def tool_version(cmd: list[str]) -> str:
    try:
        out = subprocess.run(cmd, capture_output=True, text=True, timeout=10)
        return (out.stdout or out.stderr).strip().splitlines()[0]
    except (OSError, IndexError, subprocess.TimeoutExpired):
        return "unknown"


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--count", type=int, default=300)
    ap.add_argument("--seed", type=int, default=2026)
    ap.add_argument("--timeout", type=float, default=5.0)
    args = ap.parse_args()
    rng = np.random.default_rng(args.seed)
    formulas = []
    for k in range(args.count):
        atoms = ["a", "b", "c", "d", "e"][: 3 + k % 3]
        formulas.append(str(random_formula(rng, 1 + k % 15, atoms)))
    backends = [b for b in ("tableau", "spot", "spin", "lbt") if b in available_backends()]
    rows: dict[str, list[dict[str, object]]] = {b: [] for b in backends}
    for f in formulas:
        for b in backends:
            t0 = time.perf_counter()
            try:
                aut = translate(f, b, timeout=args.timeout)
            except BackendTimeout:
                rows[b].append({"formula": f, "timeout": True})
                continue
            dt = time.perf_counter() - t0
            rows[b].append(
                {"formula": f, "states": aut.num_states, "edges": len(aut.edges), "seconds": dt}
            )
    base = "spot" if "spot" in backends else None
    summary = []
    print(f"{len(formulas)} random formulas (sizes 1-15, 3-5 atoms, seed {args.seed})")
    header = (
        f"{'backend':10} {'done':>5} {'t/o':>4} {'med states':>10} {'mean states':>11} "
        f"{'med edges':>9} {'med ms':>8} {'states/spot':>11} {'ms/spot':>8}"
    )
    print(header)
    print("-" * len(header))
    for b in backends:
        ok = [r for r in rows[b] if not r.get("timeout")]
        ratios_s, ratios_t = [], []
        if base:
            for r, s in zip(rows[b], rows[base], strict=True):
                if r.get("timeout") or s.get("timeout"):
                    continue
                ratios_s.append(r["states"] / s["states"])  # type: ignore[operator]
                ratios_t.append(r["seconds"] / s["seconds"])  # type: ignore[operator]
        line = {
            "backend": b,
            "translated": len(ok),
            "timeouts": len(rows[b]) - len(ok),
            "median_states": statistics.median(r["states"] for r in ok),
            "mean_states": statistics.fmean(r["states"] for r in ok),
            "median_edges": statistics.median(r["edges"] for r in ok),
            "median_ms": 1000 * statistics.median(r["seconds"] for r in ok),
            "median_state_ratio_vs_spot": statistics.median(ratios_s) if ratios_s else None,
            "median_time_ratio_vs_spot": statistics.median(ratios_t) if ratios_t else None,
        }
        summary.append(line)
        print(
            f"{b:10} {line['translated']:5d} {line['timeouts']:4d} {line['median_states']:10.1f} "
            f"{line['mean_states']:11.2f} {line['median_edges']:9.1f} {line['median_ms']:8.2f} "
            f"{line['median_state_ratio_vs_spot'] or float('nan'):11.2f} "
            f"{line['median_time_ratio_vs_spot'] or float('nan'):8.2f}"
        )
    # size <= 15 is the whole corpus; report the tableau's median time explicitly
    paper = {}
    print("\npaper formula, exclusive letters:")
    for b in backends:
        t0 = time.perf_counter()
        try:
            aut = translate(PAPER, b, exclusive=True, timeout=max(args.timeout, 30.0))
            paper[b] = {
                "states": aut.num_states,
                "edges": len(aut.edges),
                "seconds": time.perf_counter() - t0,
            }
            print(
                f"  {b:10} {aut.num_states:3d} states {len(aut.edges):3d} edges "
                f"{1000 * paper[b]['seconds']:9.1f} ms"
            )
        except BackendTimeout:
            paper[b] = {"timeout": True}
            print(f"  {b:10} timeout ({max(args.timeout, 30.0)} s)")
    import spot

    # Spot's own treatment of exclusive propositions (what ltl2tgba --exclusive-ap does):
    # conjoin G(at most one proposition) to the formula before translating
    pairs = [f"!(p{i} & p{j})" for i in range(1, 5) for j in range(i + 1, 5)]
    constrained = f"({PAPER}) & G({' & '.join(pairs)})"
    t0 = time.perf_counter()
    native = spot.translate(constrained, "Buchi", "state-based", "small", "high")
    paper["spot-exclusive-ap"] = {
        "states": native.num_states(),
        "edges": native.num_edges(),
        "seconds": time.perf_counter() - t0,
    }
    print(
        f"  {'spot, G(at most one) conjoined':30} {native.num_states():3d} states "
        f"{native.num_edges():3d} edges"
    )

    result = {
        "benchmark": "translate",
        "seed": args.seed,
        "count": len(formulas),
        "timeout_s": args.timeout,
        "machine": {
            "platform": platform.platform(),
            "python": platform.python_version(),
            "processor": platform.processor() or platform.machine(),
        },
        "versions": {
            "ltlcomm": ltlcomm.__version__,
            "spot": spot.version(),
            "spin": tool_version(["spin", "-V"]),
            "lbt": "Debian lbt",
        },
        "summary": summary,
        "paper_exclusive": paper,
        "rows": rows,
    }
    OUT.parent.mkdir(exist_ok=True)
    OUT.write_text(json.dumps(result, indent=1) + "\n")
    print(f"\nsaved {OUT}")


if __name__ == "__main__":
    main()
