"""Benchmark: the three refinements of the direct simulation, and the cost model that picks one.

``direct_simulation`` computes the same relation three ways (``ltlcomm/omega/simulation.py``):
the plain iteration over pairs and letters (tiny automata), the *cover* refinement (letter
sets as bitsets, covers of each target kept until it shrinks, rounds over the rows that may
shrink) and the *sparse* refinement (sparse products over stacked letter classes and mark
values). For every automaton of a corpus — the tableau's generalized automaton, its
degeneralization and the latter reversed (as the backward simulation sees it), for the
parametrised families of bench/translate.py (k = 2..5) and random formulas — the cover and
sparse refinements run in this process, their relations are compared (they must be equal),
and the CPU times (``time.process_time``) are printed beside the size figures the cost model
reads: states ``n``, stacked letters ``J`` (letter classes x mark values) and edge groups
``E`` (edges merged per source, target and marks).

Per family: the summed CPU of the cover and sparse refinements, of the one the model picks,
and of the best per automaton (the model's loss), and the largest ratio picked/best. Saves
``bench/results/simulation.json`` (or ``--out``) with the machine, versions and seed.

Usage: .venv/bin/python bench/simulation.py [--random N] [--seed S] [--max-states M] [--out PATH]
"""

from __future__ import annotations

import argparse
import json
import platform
import sys
import time
from pathlib import Path

import numpy as np

import ltlcomm
from ltlcomm.logic import as_formula
from ltlcomm.omega import BuchiAutomaton, GeneralizedBuchiAutomaton
from ltlcomm.omega import simulation as S
from ltlcomm.omega.cosimulation import _reversed
from ltlcomm.omega.degeneralize import degeneralize
from ltlcomm.omega.tableau import tableau
from ltlcomm.omega.trim import trim

sys.path.insert(0, str(Path(__file__).resolve().parent))
import translate as families

OUT = Path(__file__).resolve().parent / "results" / "simulation.json"
PLAIN_LIMIT = 20_000  # the plain iteration is timed up to this n^2 x letter classes
FAMILIES = ("E", "U-left", "U-right", "Q", "R", "C1", "fair", "FG&GF-or", "response")


def corpus(n_random: int, seed: int) -> list[tuple[str, str]]:
    fam = families.parametrised(5)
    out = [(name, f) for name in FAMILIES for f in fam[name][1:]]
    out += [("random", f) for f in families.random_family(n_random, seed)]
    return out


def measure(aut: BuchiAutomaton | GeneralizedBuchiAutomaton) -> dict[str, object]:
    marks = S._marked(aut)
    guards = list(dict.fromkeys(e.guard for e in aut.edges))
    letters = S.letter_classes(guards, aut.atoms)
    got: dict[str, list[int]] = {}
    ms: dict[str, float] = {}
    n = aut.num_states
    for name, run in (("cover", S._cover_simulation), ("sparse", S._sparse_simulation)):
        t = time.process_time()
        got[name] = run(aut, marks, letters, None, None)
        ms[name] = 1000 * (time.process_time() - t)
    if n * n * len(letters) <= PLAIN_LIMIT:
        t = time.process_time()
        got["plain"] = S._small_simulation(aut, marks, letters)
        ms["plain"] = 1000 * (time.process_time() - t)
    if any(rel != got["cover"] for rel in got.values()):
        raise SystemExit("the refinements disagree")
    return {
        "n": n,
        "J": len(letters) * len(set(marks)),
        "E": len({(e.src, e.dst, m) for e, m in zip(aut.edges, marks, strict=True)}),
        **{f"{name}_ms": v for name, v in ms.items()},
        "picked": S._method(aut, marks, len(letters)),
    }


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--random", type=int, default=60)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--max-states", type=int, default=400)
    ap.add_argument("--out", type=Path, default=OUT)
    args = ap.parse_args()
    import scipy.sparse  # noqa: F401  (imported before the first timing)

    rows = []
    for family, f in corpus(args.random, args.seed):
        gba = trim(tableau(as_formula(f), names=False))
        if gba.num_states > args.max_states:
            continue
        ba = trim(degeneralize(gba))
        for kind, aut in (("gba", gba), ("ba", ba), ("reversed ba", _reversed(ba))):
            if not 4 <= aut.num_states <= args.max_states:
                continue  # below 4 states the plain iteration is used
            if aut.num_states**2 * len(aut.edges) > 5e8:
                continue
            rows.append({"family": family, "formula": f, "kind": kind, **measure(aut)})
    print(
        f"{'family':10s} {'count':>5s} {'cover ms':>9s} {'sparse ms':>9s} {'picked':>9s}"
        f" {'best':>9s} {'worst picked/best':>17s}"
    )
    summary = {}
    for family in [*FAMILIES, "random", "all"]:
        sel = [r for r in rows if family in ("all", r["family"])]
        if not sel:
            continue
        cover = sum(r["cover_ms"] for r in sel)
        sparse = sum(r["sparse_ms"] for r in sel)
        picked = [r[f"{r['picked']}_ms"] for r in sel]
        best = [
            min(r[f"{m}_ms"] for m in ("plain", "cover", "sparse") if f"{m}_ms" in r) for r in sel
        ]
        worst = max(p / b for p, b in zip(picked, best, strict=True) if b > 0)
        summary[family] = {
            "count": len(sel),
            "cover_ms": cover,
            "sparse_ms": sparse,
            "picked_ms": sum(picked),
            "best_ms": sum(best),
            "worst_ratio": worst,
        }
        print(
            f"{family:10s} {len(sel):5d} {cover:9.1f} {sparse:9.1f} {sum(picked):9.1f}"
            f" {sum(best):9.1f} {worst:17.2f}"
        )
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(
        json.dumps(
            {
                "command": " ".join(["bench/simulation.py", *sys.argv[1:]]),
                "machine": {
                    "platform": platform.platform(),
                    "python": platform.python_version(),
                    "processor": platform.processor() or platform.machine(),
                },
                "versions": {"ltlcomm": ltlcomm.__version__, "numpy": np.__version__},
                "seed": args.seed,
                "summary": summary,
                "rows": rows,
            },
            indent=1,
        )
    )
    print(f"saved {args.out}")


if __name__ == "__main__":
    main()
