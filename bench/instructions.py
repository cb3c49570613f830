"""Benchmark: instructions executed by the tableau pipeline per family, this tree against a
baseline tree, counted by valgrind (deterministic where CPU times are not).

On the 2-core machines this project runs on, one family's median CPU time moved by up to
1.9x between two runs of the same code, which hides every change smaller than that. The
number of instructions a process executes does not depend on the load: each selection of
formulas is translated in a fresh ``python`` under ``valgrind --tool=callgrind`` (with
``PYTHONHASHSEED=0``), once with the imports and the warm-up only and once with the
translations too; the difference is the selection's count. Two counts of the same code
differ by a few million instructions (memory allocation, the garbage collector): read
differences under ~10 % of a count below 50M as noise.

Selections are ``family`` (every formula of it), ``family:a-b`` (the formulas ``a`` to
``b - 1``, counted from 0: ``Q:0-5`` is k = 1..5) or ``family:k1,k2`` (the parametrised
families' k values, from 1); the families
are those of ``bench/translate.py`` (``parametrised(5)``, ``pattern_lists()``,
``random_family(150, 2026)``). Prints millions of instructions per selection and tree and
their ratio, and saves ``bench/results/instructions.json`` and ``.txt`` (or ``--out``).

Usage: .venv/bin/python bench/instructions.py [--baseline /path/to/main]
       [--select E:1-5,Q:1-5,...] [--out PATH]
Needs valgrind (Debian: ``apt-get install valgrind``).
"""

from __future__ import annotations

import argparse
import gc
import importlib.util
import json
import os
import platform
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

HERE = Path(__file__).resolve().parent
TREE = HERE.parent
OUT = HERE / "results" / "instructions.json"
# k = 1..5 (1..4 for R and fair, whose k = 5 takes minutes under valgrind); the first 50
# random formulas
DEFAULT = (
    "E:0-5,S:0-5,U-left:0-5,U-right:0-5,Q:0-5,R:0-4,C1:0-5,C2:0-5,fair:0-4,"
    "FG&GF-or:0-5,response:0-5,dwyer,eh,sb,p,random:0-50"
)


def _bench_translate():  # type: ignore[no-untyped-def]
    spec = importlib.util.spec_from_file_location("bench_translate", HERE / "translate.py")
    assert spec is not None and spec.loader is not None
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def selection(text: str) -> list[str]:
    """The formulas of one selection (see the module docstring)."""
    bt = _bench_translate()
    families = {**bt.parametrised(5), **bt.pattern_lists()}
    families["random"] = bt.random_family(150, 2026)
    name, _, part = text.partition(":")
    if name not in families:
        raise SystemExit(f"unknown family {name!r}; one of {', '.join(families)}")
    fs = families[name]
    if not part:
        return fs
    if "-" in part:
        lo, hi = (int(x) for x in part.split("-"))
        return fs[lo:hi]
    return [fs[int(k) - 1] for k in part.split(",")]


def worker(path: str) -> None:
    """Warm up, then translate the formulas of the JSON file ``path`` (none for ``-``)."""
    import scipy.sparse  # noqa: F401  (as bench/translate.py's worker: not charged)

    from ltlcomm.omega import translate

    translate("G F a & F b", "tableau")
    translate("F a & F b & F c & (G F d | F G e)", "tableau")
    gc.freeze()
    if path != "-":
        for f in json.loads(Path(path).read_text()):
            translate(f, "tableau")


def count(tree: Path, formulas: list[str] | None) -> int:
    """Instructions of one worker process on ``tree`` (callgrind's total)."""
    with tempfile.TemporaryDirectory() as tmp:
        arg = "-"
        if formulas is not None:
            arg = str(Path(tmp) / "formulas.json")
            Path(arg).write_text(json.dumps(formulas))
        env = {**os.environ, "PYTHONPATH": str(tree), "PYTHONHASHSEED": "0"}
        env["OPENBLAS_NUM_THREADS"] = env["OMP_NUM_THREADS"] = "1"
        out = subprocess.run(
            [
                *("valgrind", "--tool=callgrind", f"--callgrind-out-file={tmp}/out"),
                *(sys.executable, str(Path(__file__).resolve()), "--worker", arg),
            ],
            env=env,
            capture_output=True,
            text=True,
            check=False,
        )
    for line in out.stderr.splitlines():
        if "Collected :" in line:
            return int(line.rsplit(":", 1)[1].split()[0])
    raise SystemExit(f"valgrind gave no count for {tree}:\n{out.stderr[-2000:]}")


def _commit(tree: Path) -> str | None:
    try:
        out = subprocess.run(
            ["git", "rev-parse", "--short", "HEAD"],
            cwd=tree,
            capture_output=True,
            text=True,
            timeout=10,
            check=False,
        )
    except OSError:
        return None
    return out.stdout.strip() or None


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--baseline", type=Path, help="another code tree (e.g. main's)")
    ap.add_argument("--select", default=DEFAULT, help="comma-separated selections")
    ap.add_argument("--out", default=str(OUT))
    ap.add_argument("--worker", help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.worker:
        worker(args.worker)
        return
    if shutil.which("valgrind") is None:
        raise SystemExit("bench/instructions.py needs valgrind: apt-get install valgrind")
    # "family:k1,k2" holds commas too: a new selection starts at each family name
    picks: list[str] = []
    for piece in args.select.split(","):
        if picks and ":" not in piece and piece.isdigit():
            picks[-1] += "," + piece
        else:
            picks.append(piece)
    trees = {"this": TREE}
    if args.baseline is not None:
        trees = {"baseline": args.baseline.resolve(), **trees}
    base = {name: count(tree, None) for name, tree in trees.items()}
    rows = []
    head = f"{'selection':16} {'n':>4} " + " ".join(f"{name + ' M':>11}" for name in trees)
    head += "   ratio" if len(trees) == 2 else ""
    print(f"instructions (millions) per selection, imports and warm-up subtracted\n{head}")
    lines = [head]
    for pick in picks:
        fs = selection(pick)
        got = {name: (count(tree, fs) - base[name]) / 1e6 for name, tree in trees.items()}
        row = {"selection": pick, "formulas": len(fs), "millions": got}
        line = f"{pick:16} {len(fs):4d} " + " ".join(f"{got[n]:11.0f}" for n in trees)
        if len(trees) == 2:
            row["ratio"] = got["this"] / got["baseline"] if got["baseline"] > 0 else None
            line += f"  {row['ratio']:6.2f}" if row["ratio"] is not None else "     n/a"
        print(line, flush=True)
        lines.append(line)
        rows.append(row)
    out = Path(args.out)
    out.parent.mkdir(exist_ok=True)
    result = {
        "benchmark": "instructions",
        "trees": {name: {"path": str(t), "commit": _commit(t)} for name, t in trees.items()},
        "machine": {"platform": platform.platform(), "python": platform.python_version()},
        "rows": rows,
    }
    out.write_text(json.dumps(result, indent=1) + "\n")
    commits = ", ".join(f"{n} {result['trees'][n]['commit']}" for n in trees)  # type: ignore[index]
    out.with_suffix(".txt").write_text(f"{commits}\n" + "\n".join(lines) + "\n")
    print(f"saved {out}")


if __name__ == "__main__":
    main()
