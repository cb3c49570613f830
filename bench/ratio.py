"""Benchmark of the exact minimum cycle ratio (issue 4).

`ltlcomm.graphs.min_cycle_ratio` (float Howard policy iteration, then an exact integer
certificate) on random strongly connected graphs with integer weights (w1 in 0..19, w2 in
1..99), against two baselines in the same run:

- simple-cycle enumeration (networkx's Johnson algorithm, the ratio summed per cycle): the
  definition itself, exact; run only while it ends within a minute (it is stopped after
  60 s and the cycles seen so far are reported);
- a float LP (scipy HiGHS): max lambda s.t. w1 - lambda w2 + x(v) - x(u) >= 0 on every
  edge, with a 120 s time limit.

Two graph families: "sparse" (a Hamiltonian ring plus random chords, about 1.25 edges per
node), where enumeration can finish on small graphs, and "deg5" (ring plus random edges,
about 5 edges per node) for 10^3 .. 10^6 edges. Every exact answer is compared with the
enumeration (equal) and the LP (within 1e-6 relative).

Targets: 10^5 edges exact in under 1 s; at least 100x faster than enumeration at the
largest size where enumeration finishes; 10^6 edges under 15 s and within memory.

Run:  .venv/bin/python bench/ratio.py [--seed 0] [--max-edges 1000000] [--enum-limit 60]
Results: bench/results/ratio.json (table, machine, versions, seed).
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import resource
import sys
import time
from fractions import Fraction
from pathlib import Path
from typing import Any

import networkx as nx
import numpy as np
import scipy
from scipy.optimize import linprog
from scipy.sparse import coo_matrix

ROOT = Path(__file__).resolve().parents[1]
RESULTS = ROOT / "bench" / "results"
sys.path.insert(0, str(ROOT))

from ltlcomm.graphs import min_cycle_ratio  # noqa: E402


def machine() -> dict[str, Any]:
    import ltlcomm

    return {
        "platform": platform.platform(),
        "processor": platform.processor() or platform.machine(),
        "cpu_count": os.cpu_count(),
        "python": sys.version.split()[0],
        "numpy": np.__version__,
        "scipy": scipy.__version__,
        "networkx": nx.__version__,
        "ltlcomm": ltlcomm.__version__,
    }


def random_graph(rng: np.random.Generator, m: int, per_node: float) -> nx.DiGraph:
    """A ring over n = m / per_node nodes (strong connectivity) plus m - n random edges."""
    n = max(3, int(m / per_node))
    extra = m - n
    src = np.r_[np.arange(n), rng.integers(0, n, extra)]
    dst = np.r_[(np.arange(n) + 1) % n, rng.integers(0, n, extra)]
    w1 = rng.integers(0, 20, src.size)
    w2 = rng.integers(1, 100, src.size)
    G = nx.DiGraph()
    G.add_nodes_from(range(n))
    G.add_edges_from(
        (u, v, {"w1": a, "w2": b})
        for u, v, a, b in zip(src.tolist(), dst.tolist(), w1.tolist(), w2.tolist(), strict=True)
    )
    return G


def by_enumeration(G: nx.DiGraph, limit: float) -> tuple[Fraction | None, int, float, bool]:
    t0 = time.perf_counter()
    best: Fraction | None = None
    count = 0
    done = True
    for cyc in nx.simple_cycles(G):
        count += 1
        a = b = 0
        for u, v in zip(cyc, [*cyc[1:], cyc[0]], strict=True):
            d = G.edges[u, v]
            a += d["w1"]
            b += d["w2"]
        r = Fraction(a, b)
        if best is None or r < best:
            best = r
        if count % 256 == 0 and time.perf_counter() - t0 > limit:
            done = False
            break
    return best, count, time.perf_counter() - t0, done


def by_lp(G: nx.DiGraph, limit: float) -> tuple[float | None, float, str]:
    t0 = time.perf_counter()
    n = G.number_of_nodes()
    m = G.number_of_edges()
    index = {v: i + 1 for i, v in enumerate(G)}
    src = np.empty(m, dtype=np.int64)
    dst = np.empty(m, dtype=np.int64)
    w1 = np.empty(m)
    w2 = np.empty(m)
    for k, (u, v, d) in enumerate(G.edges(data=True)):
        src[k], dst[k], w1[k], w2[k] = index[u], index[v], d["w1"], d["w2"]
    rows = np.r_[np.arange(m), np.arange(m), np.arange(m)]
    cols = np.r_[np.zeros(m, dtype=np.int64), src, dst]
    vals = np.r_[w2, np.ones(m), -np.ones(m)]
    # self-loops: +1 and -1 on the same entry sum to 0 in the sparse matrix
    A = coo_matrix((vals, (rows, cols)), shape=(m, n + 1)).tocsr()
    c = np.zeros(n + 1)
    c[0] = -1.0
    res = linprog(
        c,
        A_ub=A,
        b_ub=w1,
        bounds=[(None, None)] * (n + 1),
        method="highs",
        options={"time_limit": limit},
    )
    elapsed = time.perf_counter() - t0
    if res.status != 0:
        return None, elapsed, str(res.message)
    return float(res.x[0]), elapsed, "optimal"


def timed(G: nx.DiGraph, repeats: int) -> tuple[Fraction, list, float]:
    best_t = float("inf")
    out: Any = None
    for _ in range(repeats):
        t0 = time.perf_counter()
        out = min_cycle_ratio(G)
        best_t = min(best_t, time.perf_counter() - t0)
    return out[0], out[1], best_t


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--max-edges", type=int, default=10**6)
    ap.add_argument("--enum-limit", type=float, default=60.0, help="seconds for enumeration")
    ap.add_argument("--lp-limit", type=float, default=120.0, help="seconds for the LP")
    args = ap.parse_args()
    rng = np.random.default_rng(args.seed)
    plan = [("sparse", m, 1.25) for m in (50, 100, 150, 200, 250, 300, 1000)]
    plan += [("deg5", m, 5.0) for m in (10**3, 10**4, 10**5, 10**6) if m <= args.max_edges]
    rows = []
    enum_dead: set[str] = set()
    header = (
        f"{'family':7} {'edges':>8} {'nodes':>7} {'exact s':>8} {'ratio':>10} "
        f"{'enum s':>9} {'cycles':>9} {'x enum':>8} {'LP s':>7} {'x LP':>6} {'LP err':>8}"
    )
    print(header)
    print("-" * len(header))
    for family, m, per_node in plan:
        G = random_graph(rng, m, per_node)
        edges = G.number_of_edges()
        repeats = 5 if edges <= 10**4 else 3 if edges <= 10**5 else 1
        ratio, cycle, t_exact = timed(G, repeats)
        row: dict[str, Any] = {
            "family": family,
            "size": m,  # nominal; duplicate random edges merge, so `edges` can be a bit less
            "edges": edges,
            "nodes": G.number_of_nodes(),
            "exact_seconds": t_exact,
            "ratio": f"{ratio.numerator}/{ratio.denominator}",
            "cycle_length": len(cycle),
        }
        if family not in enum_dead:
            e_ratio, count, t_enum, done = by_enumeration(G, args.enum_limit)
            row.update(enum_seconds=t_enum, enum_cycles=count, enum_finished=done)
            if done:
                assert e_ratio == ratio, (family, m, e_ratio, ratio)
                row["speedup_vs_enum"] = t_enum / t_exact
            else:
                # the minimum over the cycles seen so far can only be above the true one
                assert e_ratio is None or e_ratio >= ratio
                enum_dead.add(family)
        lp_value, t_lp, status = by_lp(G, args.lp_limit)
        row.update(lp_seconds=t_lp, lp_status=status)
        if lp_value is not None:
            err = abs(lp_value - float(ratio)) / max(1.0, abs(float(ratio)))
            assert err < 1e-6, (family, m, lp_value, ratio)
            row.update(lp_value=lp_value, lp_rel_error=err, speedup_vs_lp=t_lp / t_exact)
        rows.append(row)
        enum_s = (f"{row['enum_seconds']:9.3f}" if "enum_seconds" in row else f"{'-':>9}") + (
            "" if row.get("enum_finished", True) else "+"
        )
        print(
            f"{family:7} {edges:8d} {row['nodes']:7d} {t_exact:8.4f} {row['ratio']:>10} "
            f"{enum_s:>9} {row.get('enum_cycles', '-'):>9} "
            f"{row.get('speedup_vs_enum', float('nan')):8.1f} {t_lp:7.2f} "
            f"{row.get('speedup_vs_lp', float('nan')):6.1f} "
            f"{row.get('lp_rel_error', float('nan')):8.1e}",
            flush=True,
        )
    print("(enum s with '+': stopped at the limit, not finished; x = baseline time / exact time)")
    finished = [r for r in rows if r.get("enum_finished")]
    largest = max(finished, key=lambda r: r["edges"]) if finished else None
    t5 = [r["exact_seconds"] for r in rows if r["family"] == "deg5" and r["size"] == 10**5]
    t6 = [r["exact_seconds"] for r in rows if r["family"] == "deg5" and r["size"] == 10**6]
    peak_mb = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    targets = {
        "1e5 edges exact < 1 s": (t5[0] < 1.0) if t5 else None,
        ">= 100x faster than enumeration at its largest finished size": (
            largest["speedup_vs_enum"] >= 100 if largest else None
        ),
        "largest finished enumeration (edges)": largest["edges"] if largest else None,
        "1e6 edges exact < 15 s": (t6[0] < 15.0) if t6 else None,
        "peak memory (MB)": round(peak_mb),
    }
    for k, v in targets.items():
        print(f"{k}: {v}")
    RESULTS.mkdir(parents=True, exist_ok=True)
    out = RESULTS / "ratio.json"
    out.write_text(
        json.dumps(
            {
                "benchmark": "min_cycle_ratio",
                "seed": args.seed,
                "enum_limit_seconds": args.enum_limit,
                "lp_limit_seconds": args.lp_limit,
                "machine": machine(),
                "rows": rows,
                "targets": targets,
            },
            indent=1,
        )
        + "\n"
    )
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
