"""Benchmark: Büchi complementation, ltlcomm's built-in construction against Spot's.

Corpus: random Büchi automata (``ltlcomm.omega.generate.random_automaton``: 2-4 states,
1-2 atoms, 2 edges per state on average, random guards, acceptance marks on states or on
edges, seeded), written as HOA. For each, ltlcomm's ``complement`` (built-in:
rank-based on the transition-based input as read, or two-copy when the reduced input
is deterministic) and Spot's
``complement`` followed by ``postprocess(..., "Buchi", "SBAcc")`` (the baseline, same
process, same input with unreachable states purged); states, edges and wall time of both,
and the languages are checked equal with ``spot.are_equivalent``. Prints a table per
input size, the median and maximum state ratios, the refusals for size (with the numbers)
and saves bench/results/complement.json and complement.csv.

With ``--formulas N`` the corpus is instead N random next-free formulas (sizes 1-15,
3-5 atoms, seeded), translated by the built-in tableau; the baselines are Spot's
complement of the same automaton and Spot's translation of the negated formula.

Usage: .venv/bin/python bench/complement.py [--count N] [--seed S] [--max-states M]
       [--sizes LO HI] (input states, default 2 4; other sizes save complement-LO-HI.*)
       [--formulas N] (saves complement-formulas.*)
"""

from __future__ import annotations

import argparse
import csv
import json
import os
import platform
import statistics
import time
from pathlib import Path
from typing import Any, Literal, cast

import numpy as np
import spot

import ltlcomm
from ltlcomm.errors import NotSupportedError
from ltlcomm.omega import complement, read_hoa_all
from ltlcomm.omega.generate import random_automaton
from ltlcomm.omega.translate import reduce

OUT = Path(__file__).resolve().parent / "results"


def formulas(count: int, seed: int, max_states: int) -> None:
    from ltlcomm.logic import random_formula
    from ltlcomm.omega import translate

    rng = np.random.default_rng(seed)
    rows: list[dict[str, Any]] = []
    for k in range(count):
        atoms = ["a", "b", "c", "d", "e"][: 3 + k % 3]
        f = str(random_formula(rng, 1 + k % 15, atoms))
        aut = translate(f, "tableau")
        row: dict[str, Any] = {"formula": f, "states_in": aut.num_states}
        t0 = time.perf_counter()
        try:
            ours = complement(aut, max_states=max_states)
            row.update(ours_states=ours.num_states, construction=ours.metadata["construction"])
        except NotSupportedError as exc:
            ours = None
            row.update(ours_states=None, construction="refused", refusal=str(exc))
        row["ours_ms"] = 1000 * (time.perf_counter() - t0)
        t0 = time.perf_counter()
        theirs = spot.postprocess(spot.complement(spot.automaton(aut.to_hoa())), "Buchi", "SBAcc")
        row["spot_ms"] = 1000 * (time.perf_counter() - t0)
        neg = spot.translate(f"!({f})", "Buchi", "state-based")
        row.update(spot_states=theirs.num_states(), spot_negation_states=neg.num_states())
        if ours is not None:
            row["equivalent"] = spot.are_equivalent(spot.automaton(ours.to_hoa()), neg)
        rows.append(row)
    done = [r for r in rows if r["construction"] != "refused"]
    refused = [r for r in rows if r["construction"] == "refused"]
    ratio = [float(r["ours_states"]) / float(r["spot_states"]) for r in done]
    ratio_neg = [float(r["ours_states"]) / float(r["spot_negation_states"]) for r in done]
    kinds = {c: sum(r["construction"] == c for r in rows) for c in
             ("trivial", "deterministic", "rank", "refused")}  # fmt: skip
    print(f"{count} random formulas (sizes 1-15, 3-5 atoms, seed {seed}), tableau automata")
    print(f"constructions: {kinds}")
    print(f"languages equal to Spot's !f: {sum(bool(r['equivalent']) for r in done)}/{len(done)}")
    for name, rs in (("Spot's complement", ratio), ("Spot's translation of !f", ratio_neg)):
        print(
            f"states ours / {name}: median {statistics.median(rs):.2f}, geo-mean "
            f"{statistics.geometric_mean(rs):.2f}, max {max(rs):.2f}"
        )
    ms = [float(r["ours_ms"]) for r in done]
    print(f"ms ours: median {statistics.median(ms):.1f}, max {max(ms):.0f}")
    print(f"refused for size: {len(refused)}")
    for r in refused:
        print(f"  {r['formula']} ({r['states_in']} states, {float(r['ours_ms']):.0f} ms):")
        print(f"    {r['refusal']}")
    result = {
        "benchmark": "complement-formulas",
        "seed": seed,
        "count": count,
        "max_states": max_states,
        "machine": {"platform": platform.platform(), "python": platform.python_version()},
        "versions": {"ltlcomm": ltlcomm.__version__, "spot": spot.version()},
        "constructions": kinds,
        "refusals": [{"formula": r["formula"], "message": r["refusal"]} for r in refused],
        "rows": rows,
    }
    OUT.mkdir(exist_ok=True)
    (OUT / "complement-formulas.json").write_text(json.dumps(result, indent=1) + "\n")
    fields = ["formula", "states_in", "construction", "ours_states", "ours_ms", "spot_states",
              "spot_ms", "spot_negation_states", "equivalent", "refusal"]  # fmt: skip
    with (OUT / "complement-formulas.csv").open("w", newline="") as fh:
        writer = csv.DictWriter(fh, fieldnames=fields)
        writer.writeheader()
        for r in rows:
            writer.writerow({f: r.get(f, "") for f in fields})
    print(f"\nsaved {OUT / 'complement-formulas.json'} and .csv")


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--count", type=int, default=200)
    ap.add_argument("--seed", type=int, default=2026)
    ap.add_argument("--max-states", type=int, default=20_000)
    ap.add_argument("--sizes", type=int, nargs=2, default=[2, 4], metavar=("LO", "HI"))
    ap.add_argument("--formulas", type=int, default=0, metavar="N")
    args = ap.parse_args()
    if args.formulas:
        formulas(args.formulas, args.seed, args.max_states)
        return
    lo, hi = args.sizes
    stem = "complement" if (lo, hi) == (2, 4) else f"complement-{lo}-{hi}"
    rng = np.random.default_rng(args.seed)
    rows: list[dict[str, Any]] = []
    for idx in range(args.count):
        n, k, trans = int(rng.integers(lo, hi + 1)), int(rng.integers(1, 3)), rng.random() < 0.5
        acceptance: Literal["states", "edges"] = "edges" if trans else "states"
        # 2 edges per state on average, each state or edge marked with probability 0.4
        aut = random_automaton(n, k, density=2 / n, acceptance=acceptance, marks=0.4, seed=rng)
        text = aut.to_hoa()
        ours_in = read_hoa_all(text, generalized=True)[0]  # marks as written
        row: dict[str, Any] = {
            "id": idx,
            "states_in": n,
            "atoms": k,
            "marks": "edges" if trans else "states",
            "states_read": ours_in.num_states,
            "reduced_states": reduce(cast(Any, ours_in)).num_states,
        }
        t0, c0 = time.perf_counter(), time.process_time()
        try:
            ours = complement(ours_in, max_states=args.max_states)
            row.update(
                ours_states=ours.num_states,
                ours_edges=ours.num_edges,
                construction=ours.metadata["construction"],
            )
        except NotSupportedError as exc:
            ours = None
            row.update(ours_states=None, ours_edges=None, construction="refused", refusal=str(exc))
        row["ours_ms"] = 1000 * (time.perf_counter() - t0)
        row["ours_cpu_ms"] = 1000 * (time.process_time() - c0)  # the load inflates wall time
        sa = spot.automaton(text)
        sa.purge_unreachable_states()
        t0 = time.perf_counter()
        c0 = time.process_time()
        theirs = spot.postprocess(spot.complement(sa), "Buchi", "SBAcc")
        row["spot_ms"] = 1000 * (time.perf_counter() - t0)
        row["spot_cpu_ms"] = 1000 * (time.process_time() - c0)
        row["spot_states"] = theirs.num_states()
        row["spot_edges"] = theirs.num_edges()
        if ours is not None:
            row["equivalent"] = spot.are_equivalent(spot.automaton(ours.to_hoa()), theirs)
            row["state_ratio"] = ours.num_states / theirs.num_states()
        rows.append(row)
    done = [r for r in rows if r["construction"] != "refused"]
    refused = [r for r in rows if r["construction"] == "refused"]
    wrong = [r for r in done if not r["equivalent"]]

    def med(xs: list[float]) -> float:
        return statistics.median(xs) if xs else float("nan")

    print(
        f"{len(rows)} random Büchi automata ({lo}-{hi} states, 1-2 atoms, marks on states or "
        f"edges, seed {args.seed}); max_states={args.max_states}"
    )
    header = (
        f"{'group':14} {'n':>4} {'refused':>7} {'med ours':>8} {'med spot':>8} {'max ours':>8} "
        f"{'max spot':>8} {'med ratio':>9} {'geo ratio':>9} {'max ratio':>9} {'med ms ours':>11} "
        f"{'med ms spot':>11}"
    )
    print(header)
    print("-" * len(header))
    summary = []
    groups: list[tuple[str, list[dict[str, Any]]]] = [
        (f"{s} states in", [r for r in rows if r["states_in"] == s]) for s in range(lo, hi + 1)
    ]
    groups += [
        (f"{c}", [r for r in rows if r["construction"] == c])
        for c in ("trivial", "deterministic", "rank")
    ]
    groups.append(("all", rows))
    for name, group in groups:
        ok = [r for r in group if r["construction"] != "refused"]
        ratios = [float(r["state_ratio"]) for r in ok]
        line = {
            "group": name,
            "count": len(group),
            "refused": len(group) - len(ok),
            "median_ours_states": med([float(r["ours_states"]) for r in ok]),
            "median_spot_states": med([float(r["spot_states"]) for r in ok]),
            "max_ours_states": max((int(r["ours_states"]) for r in ok), default=0),
            "max_spot_states": max((int(r["spot_states"]) for r in ok), default=0),
            "median_state_ratio": med(ratios),
            "geomean_state_ratio": statistics.geometric_mean(ratios) if ratios else float("nan"),
            "max_state_ratio": max(ratios, default=float("nan")),
            "median_ours_ms": med([float(r["ours_ms"]) for r in ok]),
            "median_spot_ms": med([float(r["spot_ms"]) for r in ok]),
        }
        summary.append(line)
        print(
            f"{name:14} {line['count']:4d} {line['refused']:7d} "
            f"{line['median_ours_states']:8.1f} {line['median_spot_states']:8.1f} "
            f"{line['max_ours_states']:8d} {line['max_spot_states']:8d} "
            f"{line['median_state_ratio']:9.2f} {line['geomean_state_ratio']:9.2f} "
            f"{line['max_state_ratio']:9.2f} "
            f"{line['median_ours_ms']:11.2f} {line['median_spot_ms']:11.2f}"
        )
    time_ratios = [float(r["ours_ms"]) / float(r["spot_ms"]) for r in done]
    total_ours = sum(float(r["ours_ms"]) for r in rows)
    total_spot = sum(float(r["spot_ms"]) for r in rows)
    cpu_ours = sum(float(r["ours_cpu_ms"]) for r in rows)
    cpu_spot = sum(float(r["spot_cpu_ms"]) for r in rows)
    print(
        f"\ntime ours/spot: median {med(time_ratios):.1f}x, max {max(time_ratios):.1f}x; "
        f"total {total_ours / 1000:.2f} s vs {total_spot / 1000:.2f} s wall, "
        f"{cpu_ours / 1000:.2f} s vs {cpu_spot / 1000:.2f} s CPU"
    )
    print(f"languages equal to Spot's complement: {len(done) - len(wrong)}/{len(done)}")
    worst = sorted(done, key=lambda r: -float(r["state_ratio"]))[:5]
    print("largest ratios: " + ", ".join(
        f"#{r['id']} ({r['reduced_states']} reduced states) {r['ours_states']} vs "
        f"{r['spot_states']}" for r in worst
    ))  # fmt: skip
    print(f"refused for size: {len(refused)}")
    for r in refused:
        print(f"  #{r['id']}: {r['states_read']} states as read, {r['reduced_states']} reduced:")
        print(f"    {r['refusal']}")
    result = {
        "benchmark": "complement",
        "seed": args.seed,
        "count": len(rows),
        "input_states": [lo, hi],
        "max_states": args.max_states,
        "machine": {
            "platform": platform.platform(),
            "python": platform.python_version(),
            "processor": platform.processor() or platform.machine(),
        },
        "versions": {"ltlcomm": ltlcomm.__version__, "spot": spot.version()},
        "summary": summary,
        "time_ratio_median": med(time_ratios),
        "time_ratio_max": max(time_ratios),
        "cpu_seconds": {"ours": cpu_ours / 1000, "spot": cpu_spot / 1000},
        "load_average_1min": os.getloadavg()[0],
        "refusals": [{"id": r["id"], "message": r["refusal"]} for r in refused],
        "mismatches": [r["id"] for r in wrong],
        "rows": rows,
    }
    OUT.mkdir(exist_ok=True)
    (OUT / f"{stem}.json").write_text(json.dumps(result, indent=1) + "\n")
    fields = [
        "id", "states_in", "atoms", "marks", "states_read", "reduced_states", "construction",
        "ours_states", "ours_edges", "ours_ms", "ours_cpu_ms", "spot_states", "spot_edges",
        "spot_ms", "spot_cpu_ms",
        "state_ratio", "equivalent", "refusal",
    ]  # fmt: skip
    with (OUT / f"{stem}.csv").open("w", newline="") as fh:
        writer = csv.DictWriter(fh, fieldnames=fields)
        writer.writeheader()
        for r in rows:
            writer.writerow({f: r.get(f, "") for f in fields})
    print(f"\nsaved {OUT / (stem + '.json')} and {OUT / (stem + '.csv')}")


if __name__ == "__main__":
    main()
