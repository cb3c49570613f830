"""Benchmark: the tableau's states, edges and CPU time per formula, this tree against a
baseline tree (for a change to the rewriting or the reductions: which formulas move).

The formulas are those of ``bench/translate.py``: ``parametrised(K)`` (default K = 5),
``pattern_lists()`` and ``random_family(150, 2026)``. Each code tree translates all of
them (``translate(f, "tableau", timeout=T)``) in a fresh worker process whose
``PYTHONPATH`` is that tree; the two trees alternate for ``--repeat`` rounds and each
formula keeps its smallest CPU time per tree (``time.process_time`` in the worker; the
machine is shared, so the minimum is the least noisy figure). Prints the formulas whose
state or edge count differs, the totals and the CPU time per family, and saves
``bench/results/rewrite_sizes.json`` and ``.txt`` (or ``--out``).

Usage: .venv/bin/python bench/rewrite_sizes.py --baseline /path/to/main [--repeat 3]
       [--kmax 5] [--random 150] [--timeout 20] [--out PATH]
"""

from __future__ import annotations

import argparse
import gc
import importlib.util
import json
import os
import platform
import subprocess
import sys
import tempfile
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
TREE = HERE.parent
OUT = HERE / "results" / "rewrite_sizes.json"


def _bench_translate():  # type: ignore[no-untyped-def]
    spec = importlib.util.spec_from_file_location("bench_translate", HERE / "translate.py")
    assert spec is not None and spec.loader is not None
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def formulas(kmax: int, count: int, seed: int) -> list[tuple[str, str]]:
    """(family, formula) pairs: the families of bench/translate.py."""
    bt = _bench_translate()
    out: list[tuple[str, str]] = []
    for fam, fs in {**bt.parametrised(kmax), **bt.pattern_lists()}.items():
        out += [(fam, f) for f in fs]
    out += [("random", f) for f in bt.random_family(count, seed)]
    return out


def worker(path_in: str, path_out: str, timeout: float) -> None:
    """Translate every formula of ``path_in`` with the ltlcomm on ``sys.path``."""
    from ltlcomm.errors import BackendTimeout
    from ltlcomm.omega import translate

    items = json.loads(Path(path_in).read_text())
    for _, f in items[:5]:  # warm-up: imports, caches of the parser and the guards
        translate(f, "tableau", timeout=timeout)
    gc.collect()
    gc.freeze()
    rows = []
    for _, f in items:
        t0 = time.process_time()
        try:
            aut = translate(f, "tableau", timeout=timeout)
            got = [aut.num_states, len(aut.edges)]
        except BackendTimeout:
            got = [None, None]
        rows.append([*got, time.process_time() - t0])
    Path(path_out).write_text(json.dumps(rows))


def _run(tree: Path, path_in: str, timeout: float) -> list[list[float | None]]:
    with tempfile.NamedTemporaryFile(suffix=".json", delete=False) as tmp:
        out = tmp.name
    env = {**os.environ, "PYTHONPATH": str(tree), "OPENBLAS_NUM_THREADS": "1"}
    cmd = [sys.executable, __file__, "--worker", path_in, out, "--timeout", str(timeout)]
    subprocess.run(cmd, env=env, check=True)
    rows = json.loads(Path(out).read_text())
    os.unlink(out)
    return rows


def _commit(tree: Path) -> str | None:
    got = subprocess.run(
        ["git", "-C", str(tree), "rev-parse", "--short", "HEAD"],
        capture_output=True,
        text=True,
        check=False,
    )
    return got.stdout.strip() or None


def _families(items: list[tuple[str, str]], best: dict[str, list[list[float | None]]]) -> list[str]:
    """Per family: the CPU seconds (sums of the per-formula minima), baseline and this."""
    sums: dict[str, list[float]] = {}
    for (fam, _), b, a in zip(items, best["baseline"], best["this"], strict=True):
        acc = sums.setdefault(fam, [0.0, 0.0])
        acc[0] += b[2]  # type: ignore[operator]
        acc[1] += a[2]  # type: ignore[operator]
    out = [f"{'family':9} {'CPU ms b':>9} {'CPU ms a':>9} {'a/b':>5}"]
    for fam, (b, a) in sums.items():
        out.append(f"{fam:9} {1000 * b:9.1f} {1000 * a:9.1f} {a / b:5.2f}")
    return out


def _versions() -> dict[str, str | None]:
    try:
        import spot

        spot_version: str | None = spot.version()
    except ImportError:
        spot_version = None
    return {"python": platform.python_version(), "spot": spot_version}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--baseline", type=Path, required=False)
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--kmax", type=int, default=5)
    ap.add_argument("--random", type=int, default=150)
    ap.add_argument("--seed", type=int, default=2026)
    ap.add_argument("--timeout", type=float, default=20.0)
    ap.add_argument("--out", type=Path, default=OUT)
    ap.add_argument("--worker", nargs=2, metavar=("IN", "OUT"))
    args = ap.parse_args()
    if args.worker:
        worker(args.worker[0], args.worker[1], args.timeout)
        return
    if args.baseline is None:
        ap.error("--baseline is required")
    items = formulas(args.kmax, args.random, args.seed)
    with tempfile.NamedTemporaryFile("w", suffix=".json", delete=False) as tmp:
        json.dump(items, tmp)
        path_in = tmp.name
    trees = {"baseline": args.baseline.resolve(), "this": TREE}
    best: dict[str, list[list[float | None]]] = {}
    totals: dict[str, list[float]] = {"baseline": [], "this": []}
    for _ in range(args.repeat):
        for name, tree in trees.items():
            rows = _run(tree, path_in, args.timeout)
            totals[name].append(sum(r[2] for r in rows))  # type: ignore[misc]
            if name not in best:
                best[name] = rows
            else:
                for old, new in zip(best[name], rows, strict=True):
                    old[2] = min(old[2], new[2])  # type: ignore[type-var]
    os.unlink(path_in)
    changed = []
    lines = [
        f"baseline {trees['baseline']} ({_commit(trees['baseline'])}), this {TREE} "
        f"({_commit(TREE)}); states edges, and CPU ms (min of {args.repeat} runs each)",
        f"{'family':9} {'before':>11} {'after':>11} {'ms b':>8} {'ms a':>8}  formula",
    ]
    for (fam, f), b, a in zip(items, best["baseline"], best["this"], strict=True):
        if b[:2] != a[:2]:
            changed.append({"family": fam, "formula": f, "before": b, "after": a})
            lines.append(
                f"{fam:9} {b[0]!s:>4} {b[1]!s:>6} {a[0]!s:>4} {a[1]!s:>6}"
                f" {1000 * b[2]:8.1f} {1000 * a[2]:8.1f}  {f}"  # type: ignore[operator]
            )
    states = {k: sum(r[0] or 0 for r in v) for k, v in best.items()}
    edges = {k: sum(r[1] or 0 for r in v) for k, v in best.items()}
    cpu = {k: sum(r[2] for r in v) for k, v in best.items()}  # type: ignore[misc]
    lines.append(f"{len(items)} formulas, {len(changed)} changed")
    for k in trees:
        runs = " ".join(f"{t:.2f}" for t in totals[k])
        lines.append(
            f"{k:9} states {states[k]} edges {edges[k]} CPU s: sum of per-formula minima "
            f"{cpu[k]:.2f}, per run {runs}"
        )
    lines += _families(items, best)
    print("\n".join(lines))
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.with_suffix(".txt").write_text("\n".join(lines) + "\n")
    result = {
        "machine": platform.platform(),
        "versions": _versions(),
        "commits": {k: _commit(t) for k, t in trees.items()},
        "kmax": args.kmax,
        "random": args.random,
        "seed": args.seed,
        "timeout": args.timeout,
        "repeat": args.repeat,
        "states": states,
        "edges": edges,
        "cpu_min_sum": cpu,
        "cpu_runs": totals,
        "changed": changed,
        "rows": {"formulas": items, **best},
    }
    args.out.write_text(json.dumps(result, indent=1))
    print(f"saved {args.out}")


if __name__ == "__main__":
    main()
