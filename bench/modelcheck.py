"""Benchmark: LTL model checking of random systems, ltlcomm against Spot on the same graph.

Systems: random networkx DiGraphs with out-degree 5 (10^3 .. 10^6 edges), each state
labelled by one of p1..p4, in two families:

* ``uniform``: each edge goes to a uniformly random state. The formulas below are violated
  (some run avoids some region), so an on-the-fly check stops at the first counterexample.
* ``ring``: state i is labelled p(i mod 4 + 1) and its edges go to random states of the next
  label, so every run cycles p1 p2 p3 p4 and every formula below holds: the whole reachable
  product is explored.

Formulas: the paper's, plus three response/fairness formulas. For each (family, size,
formula): ltlcomm's ``model_check`` (wall and CPU time, verdict, product states explored
against the bound |S| x |B|, counterexample length), and Spot on the same graph: building
its Kripke structure from the networkx graph and translating the negation (counted, as a
user would pay them), then its on-the-fly product + emptiness check alone. Verdicts are
compared. Each size runs in a child process (peak RSS per size) under a wall-clock limit.

The machine is shared: wall times include waiting for a core; CPU times (process_time) are
the work done. The load average is recorded.

Usage: .venv/bin/python bench/modelcheck.py [--sizes 1000 10000 100000 1000000]
       [--seed S] [--timeout SECONDS]
Saves bench/results/modelcheck.json and modelcheck.csv.
"""

from __future__ import annotations

import argparse
import csv
import json
import os
import platform
import resource
import subprocess
import sys
import time
from pathlib import Path

import networkx as nx
import numpy as np

PAPER = "(F p1 & F p2 & F p3 & F p4) & ((G F p1 & G F p2) | (G F p1 & G F p2 & G F p3))"
FORMULAS = {
    "paper": PAPER,
    "response": "G (p1 -> F p2)",
    "fairness": "G F p1 -> G F p2",
    "responses": "G (p1 -> F p3) & G (p2 -> F p4)",
}
DEGREE = 5
OUT = Path(__file__).resolve().parent / "results"


def random_graph(family: str, edges: int, seed: int) -> nx.DiGraph:
    rng = np.random.default_rng(seed)
    n = max(8, edges // DEGREE)
    n -= n % 4
    src = np.repeat(np.arange(n), DEGREE)
    if family == "uniform":
        dst = rng.integers(0, n, size=n * DEGREE)
        lab = rng.integers(0, 4, size=n)
    else:
        dst = rng.integers(0, n // 4, size=n * DEGREE) * 4 + (src + 1) % 4
        lab = np.arange(n) % 4
    G = nx.DiGraph()
    names = [("p1",), ("p2",), ("p3",), ("p4",)]
    G.add_nodes_from((i, {"labels": names[lab[i]]}) for i in range(n))
    G.add_edges_from(zip(src.tolist(), dst.tolist(), strict=True))
    return G


def spot_kripke(G: nx.DiGraph, initial: int) -> object:
    import buddy
    import spot

    k = spot.make_kripke_graph(spot._bdd_dict)
    aps = {a: buddy.bdd_ithvar(k.register_ap(a)) for a in ("p1", "p2", "p3", "p4")}
    minterms: dict[tuple[str, ...], object] = {}
    ids = {}
    for s, label in G.nodes(data="labels"):
        m = minterms.get(label)
        if m is None:
            m = buddy.bddtrue
            for a, v in aps.items():
                m &= v if a in label else -v
            minterms[label] = m
        ids[s] = k.new_state(m)
    for u, v in G.edges():
        k.new_edge(ids[u], ids[v])
    k.set_init_state(ids[initial])
    return k


def child(edges: int, seed: int) -> list[dict[str, object]]:
    import spot

    from ltlcomm.checking import model_check

    rows = []
    for family in ("uniform", "ring"):
        G = random_graph(family, edges, seed)
        for name, f in FORMULAS.items():
            model_check(G, f, initial=0, backend="tableau")  # warm the translation cache
            w0, c0 = time.perf_counter(), time.process_time()
            r = model_check(G, f, initial=0)
            wall, cpu = time.perf_counter() - w0, time.process_time() - c0
            st = r.stats
            # Spot: Kripke structure from the same graph, translation, product + emptiness
            w0, c0 = time.perf_counter(), time.process_time()
            k = spot_kripke(G, 0)
            neg = spot.translate(f"!({f})")
            w1, c1 = time.perf_counter(), time.process_time()
            spot_holds = spot.otf_product(k, neg).is_empty()
            w2, c2 = time.perf_counter(), time.process_time()
            cex = r.counterexample
            rows.append(
                {
                    "family": family,
                    "edges": G.number_of_edges(),
                    "states": G.number_of_nodes(),
                    "formula": name,
                    "holds": r.holds,
                    "spot_holds": bool(spot_holds),
                    "agree": r.holds == bool(spot_holds),
                    "automaton_states": st.automaton_states,
                    "product_states": st.product_states,
                    "product_bound": st.automaton_states * G.number_of_nodes(),
                    "system_states_read": st.system_states,
                    "counterexample_search_states": st.counterexample_states,
                    "counterexample_length": None
                    if cex is None
                    else len(cex.prefix) + len(cex.cycle),
                    "wall_s": wall,
                    "cpu_s": cpu,
                    "spot_total_wall_s": w2 - w0,
                    "spot_total_cpu_s": c2 - c0,
                    "spot_emptiness_wall_s": w2 - w1,
                    "spot_emptiness_cpu_s": c2 - c1,
                }
            )
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024  # KiB -> MiB
    for row in rows:
        row["peak_rss_mib"] = peak
    return rows


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--sizes", type=int, nargs="+", default=[1000, 10_000, 100_000, 1_000_000])
    ap.add_argument("--seed", type=int, default=2026)
    ap.add_argument("--timeout", type=float, default=900.0, help="seconds per size")
    ap.add_argument("--child", type=int, help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.child is not None:
        print(json.dumps(child(args.child, args.seed)))
        return
    import spot

    import ltlcomm

    rows: list[dict[str, object]] = []
    skipped = []
    print(
        f"model checking, out-degree {DEGREE}, seed {args.seed}, {args.timeout:.0f} s per size; "
        f"load average {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores"
    )
    for edges in args.sizes:
        try:
            proc = subprocess.run(
                [sys.executable, __file__, "--child", str(edges), "--seed", str(args.seed)],
                capture_output=True,
                text=True,
                timeout=args.timeout,
                check=True,
            )
        except subprocess.TimeoutExpired:
            print(f"  {edges} edges: over the {args.timeout:.0f} s limit, skipped")
            skipped.append(edges)
            continue
        rows += json.loads(proc.stdout)
    header = (
        f"{'family':8} {'edges':>8} {'formula':9} {'verdict':8} {'|B|':>3} "
        f"{'explored':>9} {'bound':>9} {'cex':>4} {'bfs':>7} {'wall s':>7} {'cpu s':>6} "
        f"{'spot s':>7} {'spot e s':>8} {'cpu/spot':>8} {'RSS MiB':>7} {'agree':>5}"
    )
    print(header)
    print("-" * len(header))
    for r in rows:
        ratio = float(r["cpu_s"]) / max(float(r["spot_total_cpu_s"]), 1e-9)
        r["cpu_ratio_vs_spot_total"] = ratio
        r["cpu_ratio_vs_spot_emptiness"] = float(r["cpu_s"]) / max(
            float(r["spot_emptiness_cpu_s"]), 1e-9
        )
        print(
            f"{r['family']:8} {r['edges']:8d} {r['formula']:9} "
            f"{'holds' if r['holds'] else 'violated':8} {r['automaton_states']:3d} "
            f"{r['product_states']:9d} {r['product_bound']:9d} "
            f"{r['counterexample_length'] if r['counterexample_length'] is not None else '-':>4} "
            f"{r['counterexample_search_states']:7d} "
            f"{r['wall_s']:7.3f} {r['cpu_s']:6.3f} {r['spot_total_cpu_s']:7.3f} "
            f"{r['spot_emptiness_cpu_s']:8.4f} {ratio:8.2f} {r['peak_rss_mib']:7.0f} "
            f"{'yes' if r['agree'] else 'NO':>5}"
        )
    agree = sum(1 for r in rows if r["agree"])
    print(f"verdicts agree with Spot: {agree}/{len(rows)}")
    print(
        "explored = product states ltlcomm visited; bound = |S| x |B|; cex = counterexample "
        "states (prefix + cycle); bfs = product states the two searches for a short "
        "counterexample visited; spot s = Spot's CPU time for Kripke + translation + product "
        "+ emptiness; spot e s = Spot's product + emptiness alone; cpu/spot = ltlcomm's CPU "
        "time over Spot's total; RSS = peak of the child process for that size (graph, "
        "ltlcomm and Spot together)"
    )
    meta = {
        "machine": platform.platform(),
        "processor": platform.processor() or platform.machine(),
        "cpus": os.cpu_count(),
        "load_average_at_start": os.getloadavg()[0],
        "python": platform.python_version(),
        "ltlcomm": ltlcomm.__version__,
        "spot": spot.version(),
        "networkx": nx.__version__,
        "seed": args.seed,
        "degree": DEGREE,
        "sizes": args.sizes,
        "skipped_sizes": skipped,
        "timeout_s": args.timeout,
        "formulas": FORMULAS,
    }
    OUT.mkdir(exist_ok=True)
    (OUT / "modelcheck.json").write_text(json.dumps({"meta": meta, "rows": rows}, indent=1))
    if rows:
        with (OUT / "modelcheck.csv").open("w", newline="") as fh:
            writer = csv.DictWriter(fh, fieldnames=list(rows[0]))
            writer.writeheader()
            writer.writerows(rows)
    print(f"saved {OUT / 'modelcheck.json'} and {OUT / 'modelcheck.csv'}")


if __name__ == "__main__":
    main()
