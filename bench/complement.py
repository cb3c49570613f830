"""Benchmark: Büchi complementation, ltlcomm's built-in construction against Spot's.

Corpus: random Büchi automata in HOA (2-4 states, 1-2 atoms, random guards, acceptance
marks on states or on edges, seeded). For each, ltlcomm's ``complement`` (built-in:
rank-based on the transition-based input as read, or two-copy when the reduced input
is deterministic) and Spot's
``complement`` followed by ``postprocess(..., "Buchi", "SBAcc")`` (the baseline, same
process, same input with unreachable states purged); states, edges and wall time of both,
and the languages are checked equal with ``spot.are_equivalent``. Prints a table per
input size, the median and maximum state ratios, the refusals for size (with the numbers)
and saves bench/results/complement.json and complement.csv.

Usage: .venv/bin/python bench/complement.py [--count N] [--seed S] [--max-states M]
       [--sizes LO HI] (input states, default 2 4; other sizes save complement-LO-HI.*)
"""

from __future__ import annotations

import argparse
import csv
import json
import platform
import random
import statistics
import time
from pathlib import Path

import spot

import ltlcomm
from ltlcomm.errors import NotSupportedError
from ltlcomm.omega import complement, read_hoa_all
from ltlcomm.omega.translate import reduce

OUT = Path(__file__).resolve().parent / "results"


def random_guard(rng: random.Random, k: int) -> str:
    x = rng.random()
    if x < 0.1:
        return "t"
    cubes = []
    for _ in range(rng.randint(1, 2)):
        lits = []
        for i in range(k):
            y = rng.random()
            if y < 0.35:
                lits.append(str(i))
            elif y < 0.7:
                lits.append(f"!{i}")
        cubes.append("&".join(lits) or "t")
    return " | ".join(f"({c})" for c in cubes)


def random_hoa(rng: random.Random, n: int, k: int, trans: bool) -> str:
    lines = ["HOA: v1", f"States: {n}", "Start: 0"]
    lines.append(f"AP: {k} " + " ".join(f'"{a}"' for a in "ab"[:k]))
    lines += ["Acceptance: 1 Inf(0)", "--BODY--"]
    for q in range(n):
        marked = rng.random() < 0.4
        lines.append(f"State: {q} {{0}}" if marked and not trans else f"State: {q}")
        for _ in range(rng.randint(1, 3)):
            mark = " {0}" if trans and rng.random() < 0.4 else ""
            lines.append(f"[{random_guard(rng, k)}] {rng.randrange(n)}{mark}")
    lines.append("--END--")
    return "\n".join(lines) + "\n"


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--count", type=int, default=200)
    ap.add_argument("--seed", type=int, default=2026)
    ap.add_argument("--max-states", type=int, default=20_000)
    ap.add_argument("--sizes", type=int, nargs=2, default=[2, 4], metavar=("LO", "HI"))
    args = ap.parse_args()
    lo, hi = args.sizes
    stem = "complement" if (lo, hi) == (2, 4) else f"complement-{lo}-{hi}"
    rng = random.Random(args.seed)
    rows: list[dict[str, object]] = []
    for idx in range(args.count):
        n, k, trans = rng.randint(lo, hi), rng.randint(1, 2), rng.random() < 0.5
        text = random_hoa(rng, n, k, trans)
        ours_in = read_hoa_all(text, generalized=True)[0]  # marks as written
        row: dict[str, object] = {
            "id": idx,
            "states_in": n,
            "atoms": k,
            "marks": "edges" if trans else "states",
            "states_read": ours_in.num_states,
            "reduced_states": reduce(ours_in).num_states,
        }
        t0 = time.perf_counter()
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
        sa = spot.automaton(text)
        sa.purge_unreachable_states()
        t0 = time.perf_counter()
        theirs = spot.postprocess(spot.complement(sa), "Buchi", "SBAcc")
        row["spot_ms"] = 1000 * (time.perf_counter() - t0)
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
    groups: list[tuple[str, list[dict[str, object]]]] = [
        (f"{s} states in", [r for r in rows if r["states_in"] == s]) for s in range(lo, hi + 1)
    ]
    groups += [
        (f"{c}", [r for r in rows if r["construction"] == c])
        for c in ("trivial", "deterministic", "rank")
    ]
    groups.append(("all", rows))
    for name, group in groups:
        ok = [r for r in group if r["construction"] != "refused"]
        ratios = [float(r["state_ratio"]) for r in ok]  # type: ignore[arg-type]
        line = {
            "group": name,
            "count": len(group),
            "refused": len(group) - len(ok),
            "median_ours_states": med([float(r["ours_states"]) for r in ok]),  # type: ignore[arg-type]
            "median_spot_states": med([float(r["spot_states"]) for r in ok]),  # type: ignore[arg-type]
            "max_ours_states": max((int(r["ours_states"]) for r in ok), default=0),  # type: ignore[call-overload]
            "max_spot_states": max((int(r["spot_states"]) for r in ok), default=0),  # type: ignore[call-overload]
            "median_state_ratio": med(ratios),
            "geomean_state_ratio": statistics.geometric_mean(ratios) if ratios else float("nan"),
            "max_state_ratio": max(ratios, default=float("nan")),
            "median_ours_ms": med([float(r["ours_ms"]) for r in ok]),  # type: ignore[arg-type]
            "median_spot_ms": med([float(r["spot_ms"]) for r in ok]),  # type: ignore[arg-type]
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
    time_ratios = [float(r["ours_ms"]) / float(r["spot_ms"]) for r in done]  # type: ignore[arg-type]
    total_ours = sum(float(r["ours_ms"]) for r in rows)  # type: ignore[arg-type]
    total_spot = sum(float(r["spot_ms"]) for r in rows)  # type: ignore[arg-type]
    print(
        f"\ntime ours/spot: median {med(time_ratios):.1f}x, max {max(time_ratios):.1f}x; "
        f"total {total_ours / 1000:.2f} s vs {total_spot / 1000:.2f} s"
    )
    print(f"languages equal to Spot's complement: {len(done) - len(wrong)}/{len(done)}")
    worst = sorted(done, key=lambda r: -float(r["state_ratio"]))[:5]  # type: ignore[arg-type]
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
        "refusals": [{"id": r["id"], "message": r["refusal"]} for r in refused],
        "mismatches": [r["id"] for r in wrong],
        "rows": rows,
    }
    OUT.mkdir(exist_ok=True)
    (OUT / f"{stem}.json").write_text(json.dumps(result, indent=1) + "\n")
    fields = [
        "id", "states_in", "atoms", "marks", "states_read", "reduced_states", "construction",
        "ours_states", "ours_edges", "ours_ms", "spot_states", "spot_edges", "spot_ms",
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
