"""Benchmarks of the logic layer (issue 2): parsing and the semantics on lassos.

Three measurements, each against a baseline run in the same process:

1. parse 10,000 random formulas of 10-30 nodes (their text, from ``str``); baseline: Spot's
   C++ parser (``spot.formula``) on the same texts, when Spot is installed;
2. parse one formula of at least 100,000 characters (random formulas of 25 nodes joined by
   ``&``), plus two extreme shapes of the same length (10,000-deep parentheses, a flat
   chain); target: under 0.5 s; baseline: Spot again;
3. evaluate ``holds`` on 1,000 random (formula, word) pairs, formulas of 10-30 nodes, words
   of length 100 (prefix 50, cycle 50); baseline: the definitional semantics by bounded
   unrolling (quantifiers over i .. i + n, memoised), which is quadratic in the word length.

Times are the best of ``--repeat`` runs (wall clock, ``time.perf_counter``); the CPU time
of that run (``time.process_time``) is reported alongside, because on a shared machine the
wall clock also counts the time other processes hold the CPU.

Run:  .venv/bin/python bench/logic.py [--seed 0] [--repeat 3]
Results: bench/results/logic.json
"""

from __future__ import annotations

import argparse
import functools
import json
import os
import platform
import sys
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
RESULTS = ROOT / "bench" / "results"
sys.path.insert(0, str(ROOT))

import lark  # noqa: E402

from ltlcomm.logic import (  # noqa: E402
    And,
    Atom,
    Constant,
    Equiv,
    Finally,
    Formula,
    Globally,
    Implies,
    Not,
    Or,
    Release,
    StrongRelease,
    Until,
    WeakUntil,
    Xor,
    holds,
    parse,
    random_formula,
    random_word,
)

ATOMS = ["p1", "p2", "p3", "p4"]


def machine() -> dict[str, Any]:
    import ltlcomm

    info: dict[str, Any] = {
        "platform": platform.platform(),
        "processor": platform.processor() or platform.machine(),
        "cpu_count": os.cpu_count(),
        "python": platform.python_version(),
        "ltlcomm": ltlcomm.__version__,
        "lark": lark.__version__,
        "numpy": np.__version__,
        "load_average": os.getloadavg() if hasattr(os, "getloadavg") else None,
    }
    spot = _spot()
    info["spot"] = spot.version() if spot is not None else None
    return info


def _spot() -> Any:
    try:
        import spot
    except ImportError:
        return None
    return spot


def best_of(repeat: int, fn: Callable[[], Any]) -> tuple[float, float, Any]:
    """(best wall time, CPU time of that run, result)."""
    best = (float("inf"), 0.0, None)
    for _ in range(repeat):
        wall0, cpu0 = time.perf_counter(), time.process_time()
        result = fn()
        wall, cpu = time.perf_counter() - wall0, time.process_time() - cpu0
        if wall < best[0]:
            best = (wall, cpu, result)
    return best


def definitional(f: Formula, prefix, cycle) -> bool:
    """The textbook semantics by bounded unrolling (the baseline of measurement 3)."""
    word = [*prefix, *cycle]
    p, n = len(prefix), len(word)

    def fold(i: int) -> int:
        return i if i < n else p + (i - p) % (n - p)

    @functools.cache
    def sat(g: Formula, i: int) -> bool:
        i = fold(i)
        future = range(i, i + n + 1)
        if isinstance(g, Constant):
            return g.value
        if isinstance(g, Atom):
            return g.name in word[i]
        if isinstance(g, Not):
            return not sat(g.operand, i)
        if isinstance(g, And):
            return sat(g.left, i) and sat(g.right, i)
        if isinstance(g, Or):
            return sat(g.left, i) or sat(g.right, i)
        if isinstance(g, Implies):
            return (not sat(g.left, i)) or sat(g.right, i)
        if isinstance(g, Equiv):
            return sat(g.left, i) == sat(g.right, i)
        if isinstance(g, Xor):
            return sat(g.left, i) != sat(g.right, i)
        if isinstance(g, Finally):
            return any(sat(g.operand, j) for j in future)
        if isinstance(g, Globally):
            return all(sat(g.operand, j) for j in future)
        if isinstance(g, Until):
            for j in future:
                if sat(g.right, fold(j)):
                    return True
                if not sat(g.left, fold(j)):
                    return False
            return False
        if isinstance(g, Release):
            for j in future:
                if not sat(g.right, fold(j)):
                    return False
                if sat(g.left, fold(j)):
                    return True
            return True
        if isinstance(g, WeakUntil):
            return sat(Until(g.left, g.right), i) or sat(Globally(g.left), i)
        if isinstance(g, StrongRelease):
            return sat(Release(g.left, g.right), i) and sat(Finally(g.left), i)
        raise TypeError(type(g))

    return sat(f, 0)


def long_formula(rng: np.random.Generator, length: int) -> str:
    parts: list[str] = []
    total = 0
    while total < length:
        part = f"({random_formula(rng, 25, ATOMS)})"
        parts.append(part)
        total += len(part) + 3
    return " & ".join(parts)


def main() -> None:
    cli = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    cli.add_argument("--seed", type=int, default=0)
    cli.add_argument("--repeat", type=int, default=3)
    args = cli.parse_args()
    rng = np.random.default_rng(args.seed)
    spot = _spot()
    rows: list[dict[str, Any]] = []

    def row(name: str, wall: float, cpu: float, base_name: str, base: float | None, **extra):
        ratio = None if base is None else base / wall
        rows.append(
            {
                "measurement": name,
                "seconds": round(wall, 4),
                "cpu_seconds": round(cpu, 4),
                "baseline": base_name,
                "baseline_seconds": None if base is None else round(base, 4),
                "baseline_over_ltlcomm": None if ratio is None else round(ratio, 3),
                **extra,
            }
        )

    # 1. 10,000 random formulas of 10-30 nodes
    texts = [str(random_formula(rng, int(rng.integers(10, 31)), ATOMS)) for _ in range(10_000)]
    chars = sum(map(len, texts))
    parse("a")  # build the parser outside the timing
    wall, cpu, parsed = best_of(args.repeat, lambda: [parse(t) for t in texts])
    assert all(parse(str(f)) == f for f in parsed[:500])
    base = None
    if spot is not None:
        base, _, _ = best_of(args.repeat, lambda: [spot.formula(t) for t in texts])
    row(
        "parse 10,000 formulas (10-30 nodes)",
        wall,
        cpu,
        "spot.formula",
        base,
        characters=chars,
        per_formula_us=round(1e6 * wall / len(texts), 1),
    )

    # 2. one formula of >= 100,000 characters, and two extreme shapes
    shapes = {
        "random conjunction": long_formula(rng, 100_000),
        "10,000-deep parentheses": "(" * 10_000 + "p1" + " U p2 & p3)" * 10_000,
        "flat chain of &": " & ".join(f"p{i % 97}" for i in range(20_000)),
    }
    for label, text in shapes.items():
        wall, cpu, f = best_of(args.repeat, lambda text=text: parse(text))
        base = None
        if spot is not None:
            base, _, _ = best_of(args.repeat, lambda text=text: spot.formula(text))
        row(
            f"parse one formula: {label}",
            wall,
            cpu,
            "spot.formula",
            base,
            characters=len(text),
            nodes=f.size,
            depth=f.depth,
            target_seconds=0.5,
            meets_target_wall=wall < 0.5,
            meets_target_cpu=cpu < 0.5,
        )

    # 3. holds on 1,000 (formula, word) pairs, words of length 100
    pairs = []
    for _ in range(1000):
        f = random_formula(rng, int(rng.integers(10, 31)), ATOMS)
        prefix, cycle = random_word(rng, ATOMS, 50, 50)
        pairs.append((f, prefix, cycle))
    wall, cpu, answers = best_of(args.repeat, lambda: [holds(*p) for p in pairs])
    base, _, expected = best_of(1, lambda: [definitional(*p) for p in pairs])
    assert answers == expected, "holds disagrees with the definitional semantics"
    row(
        "holds on 1,000 pairs (10-30 nodes, |word| = 100)",
        wall,
        cpu,
        "definitional (bounded unrolling)",
        base,
        satisfied=sum(answers),
        per_pair_ms=round(1e3 * wall / len(pairs), 3),
    )

    header = f"{'measurement':<52} {'seconds':>9} {'cpu':>8} {'baseline':>10} {'ratio':>7}"
    print(header)
    print("-" * len(header))
    for r in rows:
        b = "-" if r["baseline_seconds"] is None else f"{r['baseline_seconds']:.4f}"
        q = "-" if r["baseline_over_ltlcomm"] is None else f"{r['baseline_over_ltlcomm']:.3f}"
        print(
            f"{r['measurement']:<52} {r['seconds']:>9.4f} {r['cpu_seconds']:>8.4f} {b:>10} {q:>7}"
        )
    print("ratio = baseline seconds / ltlcomm seconds (baselines: Spot's C++ parser; the")
    print("definitional evaluator for holds). Best of", args.repeat, "runs; seed", args.seed)
    RESULTS.mkdir(parents=True, exist_ok=True)
    out = RESULTS / "logic.json"
    out.write_text(
        json.dumps(
            {
                "benchmark": "logic",
                "seed": args.seed,
                "repeat": args.repeat,
                "machine": machine(),
                "rows": rows,
            },
            indent=2,
        )
        + "\n"
    )
    print(f"load average at the end: {os.getloadavg()[0]:.2f} on {os.cpu_count()} cores")
    print(f"saved {out.relative_to(ROOT)}")


if __name__ == "__main__":
    main()
