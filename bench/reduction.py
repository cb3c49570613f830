"""Benchmark: the reductions after the tableau, old vs new stages side by side, against Spot.

For every formula of bench/translate.py's families (imported from it), the built-in
tableau's generalized Büchi automaton is built once, then both pipelines run on it:

* old: ``reduce`` (forward direct simulation and trimming) on the GBA, the degeneralization
  of a baseline revision (default ``main``, read with ``git show``; it enters every
  accepting SCC at the accepting level), ``reduce`` on the Büchi automaton;
* new: ``reduce`` on the GBA (as before: the backward quotient there changes no final
  count on these families and costs a third more time), ``degeneralize`` with the
  per-SCC choice of entry levels and set order, ``reduce_iterated`` (forward simulation,
  trimming and the backward-simulation quotient, alternated) on the Büchi automaton;
* and, measured beside them: the delayed-simulation quotient (``reduce_delayed``, then
  ``reduce_iterated``) on the new automaton (column ``+dly``).

Per stage: states, edges and CPU milliseconds (``time.process_time``; wall time beside it,
as the machine is shared). Spot's state count (the ``spot`` backend's options) is the
baseline, and every new automaton is checked equivalent to Spot's with
``spot.are_equivalent`` (column ``bad``). A formula whose tableau or pipeline runs past
``--timeout`` seconds counts as a timeout for both; Spot runs in a child process that is
killed past ``--timeout`` + 10 s (translation and equivalence check). Saves
``bench/results/reduction.json`` and ``reduction.txt`` (or ``--out``) with the machine,
versions, seed and baseline.

Usage: .venv/bin/python bench/reduction.py [--timeout T] [--random N] [--kmax K]
       [--families f1,f2] [--baseline REV] [--out PATH]
"""

from __future__ import annotations

import argparse
import json
import multiprocessing as mp
import platform
import statistics
import subprocess
import sys
import time
import types
from collections.abc import Callable
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))

import translate as translate_bench  # noqa: E402  (bench/translate.py: the families)

import ltlcomm  # noqa: E402
from ltlcomm.errors import BackendTimeout  # noqa: E402
from ltlcomm.omega.backends import SPOT_OPTIONS  # noqa: E402
from ltlcomm.omega.cosimulation import reduce_iterated  # noqa: E402
from ltlcomm.omega.degeneralize import degeneralize  # noqa: E402
from ltlcomm.omega.delayed import reduce_delayed  # noqa: E402
from ltlcomm.omega.tableau import Budget, tableau  # noqa: E402
from ltlcomm.omega.translate import reduce  # noqa: E402

OUT = HERE / "results" / "reduction.json"


def baseline_degeneralize(rev: str) -> tuple[Callable[..., object], str]:
    """``degeneralize`` as it is at git revision ``rev`` (and that revision's hash)."""
    root = HERE.parent
    commit = subprocess.run(
        ["git", "rev-parse", rev], cwd=root, capture_output=True, text=True, check=True
    ).stdout.strip()
    text = subprocess.run(
        ["git", "show", f"{commit}:ltlcomm/omega/degeneralize.py"],
        cwd=root,
        capture_output=True,
        text=True,
        check=True,
    ).stdout
    mod = types.ModuleType("baseline_degeneralize")
    exec(compile(text, f"{rev}:ltlcomm/omega/degeneralize.py", "exec"), mod.__dict__)
    return mod.degeneralize, commit


def _timed(fn: Callable[[], object]) -> tuple[object, float, float]:
    c0, w0 = time.process_time(), time.perf_counter()
    out = fn()
    return out, 1e3 * (time.process_time() - c0), 1e3 * (time.perf_counter() - w0)


def run_pipeline(gba, budget: Budget, stages) -> dict[str, object]:
    """Run ``stages`` (name, function) in turn; states, edges, CPU and wall ms of each."""
    out: dict[str, object] = {}
    aut = gba
    cpu = wall = 0.0
    for name, fn in stages:
        aut, c, w = _timed(lambda fn=fn, aut=aut: fn(aut, budget))
        out[name] = {"states": aut.num_states, "edges": len(aut.edges), "cpu_ms": c, "ms": w}
        cpu += c
        wall += w
    out["states"], out["edges"], out["cpu_ms"], out["ms"] = (
        aut.num_states,
        len(aut.edges),
        cpu,
        wall,
    )
    out["automaton"] = aut
    return out


def _spot_worker(conn) -> None:
    """Spot in a child process: translate a formula (the spot backend's options) and,
    when given our automaton's HOA text, check the two equivalent."""
    import spot

    args, xargs = SPOT_OPTIONS
    spot.translate("G F a & F b", *args, xargs=xargs)  # warm up
    while True:
        msg = conn.recv()
        if msg is None:
            return
        f, hoa = msg
        theirs, c, w = _timed(lambda f=f: spot.translate(f, *args, xargs=xargs))
        out: dict[str, object] = {
            "states": theirs.num_states(),
            "edges": theirs.num_edges(),
            "cpu_ms": c,
            "ms": w,
        }
        if hoa is not None:
            mine = spot.automaton(hoa)
            try:
                out["equivalent"] = bool(spot.are_equivalent(mine, theirs))
            except RuntimeError:  # Spot's limit of 32 acceptance sets in a complement
                # one direction only: no word of ours satisfies the negation
                neg = spot.translate(spot.formula.Not(spot.formula(f)))
                out["equivalent"] = None if mine.intersects(neg) is False else False
        conn.send(out)


class SpotWorker:
    """Spot in a child process, killed and restarted when it runs past the limit (Spot
    too is exponential on some families)."""

    def __init__(self) -> None:
        self.ctx = mp.get_context("fork")
        self._start()

    def _start(self) -> None:
        self.conn, child = self.ctx.Pipe()
        self.proc = self.ctx.Process(target=_spot_worker, args=(child,), daemon=True)
        self.proc.start()

    def run(self, f: str, hoa: str | None, timeout: float) -> dict[str, object] | None:
        self.conn.send((f, hoa))
        if self.conn.poll(timeout):
            try:
                return self.conn.recv()
            except EOFError:  # the child failed: counted as Spot not answering
                pass
        self.proc.kill()
        self.proc.join()
        self._start()
        return None

    def close(self) -> None:
        self.conn.send(None)
        self.proc.join(5)


def _delayed_then_iterated(ba, budget: Budget):
    more = reduce_delayed(ba, budget=budget)
    return more if more is ba else reduce_iterated(more, budget=budget)


def one_formula(f: str, timeout: float, old_degen, spot: SpotWorker) -> dict[str, object]:
    row: dict[str, object] = {"formula": f}
    try:
        budget = Budget(timeout)
        gba, c, w = _timed(lambda: tableau(f, budget=budget))
        row["tableau"] = {"states": gba.num_states, "edges": len(gba.edges), "cpu_ms": c, "ms": w}
        old = run_pipeline(
            gba,
            Budget(timeout),
            [
                ("reduce_gba", lambda a, b: reduce(a, budget=b)),
                ("degeneralize", lambda a, b: old_degen(a, budget=b)),
                ("reduce_ba", lambda a, b: reduce(a, budget=b)),
            ],
        )
        new = run_pipeline(
            gba,
            Budget(timeout),
            [
                ("reduce_gba", lambda a, b: reduce(a, budget=b)),
                ("degeneralize", lambda a, b: degeneralize(a, budget=b)),
                ("reduce_ba", lambda a, b: reduce_iterated(a, budget=b)),
            ],
        )
    except BackendTimeout as exc:
        row["timeout"] = str(exc)
        return row
    ba = new.pop("automaton")
    try:  # the delayed-simulation quotient after the new pipeline: does it pay?
        budget = Budget(timeout)
        more, c, w = _timed(lambda: _delayed_then_iterated(ba, budget))
        row["delayed"] = {"states": more.num_states, "edges": len(more.edges), "cpu_ms": c}
    except BackendTimeout:
        row["delayed"] = {"states": ba.num_states, "edges": len(ba.edges), "timeout": True}
    hoa = ba.to_hoa()
    old.pop("automaton")
    row["old"], row["new"] = old, new
    theirs = spot.run(f, hoa, timeout + 10.0)  # translation and equivalence check
    if theirs is None:
        row["spot_timeout"] = True
        return row
    same = theirs.pop("equivalent")
    row["bad"] = same is False
    row["one_sided"] = same is None
    row["spot"] = theirs
    return row


def _med(xs: list[float]) -> float:
    return statistics.median(xs) if xs else float("nan")


def summarize(name: str, rows: list[dict[str, object]]) -> dict[str, object]:
    done = [r for r in rows if "timeout" not in r and "spot_timeout" not in r]
    sp = [r["spot"]["states"] for r in done]
    old = [r["old"]["states"] for r in done]
    new = [r["new"]["states"] for r in done]
    dly = [r["delayed"]["states"] for r in done]

    def stage(which: str, key: str, what: str = "cpu_ms") -> float:
        return _med([r[which][key][what] for r in done])

    return {
        "family": name,
        "n": len(rows),
        "timeouts": sum("timeout" in r for r in rows),
        "spot_timeouts": sum("spot_timeout" in r for r in rows),
        "bad": sum(bool(r["bad"]) for r in done),
        "one_sided": sum(bool(r["one_sided"]) for r in done),
        "median_states": {
            "old": _med(old),
            "new": _med(new),
            "spot": _med(sp),
            "new_delayed": _med(dly),
        },
        "max_ratio": {
            "old": max((o / s for o, s in zip(old, sp, strict=True) if s), default=0.0),
            "new": max((o / s for o, s in zip(new, sp, strict=True) if s), default=0.0),
        },
        "above_spot": {
            "old": sum(o > s for o, s in zip(old, sp, strict=True)),
            "new": sum(o > s for o, s in zip(new, sp, strict=True)),
            "new_delayed": sum(o > s for o, s in zip(dly, sp, strict=True)),
        },
        "median_cpu_ms": {
            "tableau": _med([r["tableau"]["cpu_ms"] for r in done]),
            "old": _med([r["old"]["cpu_ms"] for r in done]),
            "new": _med([r["new"]["cpu_ms"] for r in done]),
            "new_reduce_gba": stage("new", "reduce_gba"),
            "new_degeneralize": stage("new", "degeneralize"),
            "new_reduce_ba": stage("new", "reduce_ba"),
            "delayed": _med([r["delayed"].get("cpu_ms", 0.0) for r in done]),
        },
        "total_cpu_ms": {
            "tableau": sum(r["tableau"]["cpu_ms"] for r in done),
            "old": sum(r["old"]["cpu_ms"] for r in done),
            "new": sum(r["new"]["cpu_ms"] for r in done),
            "new_wall": sum(r["new"]["ms"] for r in done),
        },
    }


HEADER = (
    f"{'family':10} {'n':>3} {'t/o':>3} {'s/o':>3} {'bad':>3} | "
    f"{'old':>5} {'new':>5} {'spot':>5} | "
    f"{'maxr old':>8} {'new':>5} | {'>spot old':>9} {'new':>4} | "
    f"{'cpu tab':>8} {'old':>7} {'new':>7} {'gba':>6} {'degen':>6} {'ba':>6} | "
    f"{'tot old':>8} {'new':>8} {'wall':>8} | {'+dly':>5} {'>sp':>3} {'cpu':>5}"
)


def line(s: dict[str, object]) -> str:
    m, r, a = s["median_states"], s["max_ratio"], s["above_spot"]
    c, t = s["median_cpu_ms"], s["total_cpu_ms"]
    return (
        f"{s['family']:10} {s['n']:3} {s['timeouts']:3} {s['spot_timeouts']:3} {s['bad']:3} | "
        f"{m['old']:5.1f} {m['new']:5.1f} {m['spot']:5.1f} | "
        f"{r['old']:8.2f} {r['new']:5.2f} | {a['old']:9} {a['new']:4} | "
        f"{c['tableau']:8.1f} {c['old']:7.1f} {c['new']:7.1f} "
        f"{c['new_reduce_gba']:6.1f} {c['new_degeneralize']:6.1f} {c['new_reduce_ba']:6.1f} | "
        f"{t['old']:8.0f} {t['new']:8.0f} {t['new_wall']:8.0f} | "
        f"{m['new_delayed']:5.1f} {a['new_delayed']:3} {c['delayed']:5.1f}"
    )


def _rounded(x: object) -> object:
    """``x`` with every float rounded to 0.01 (milliseconds, ratios): a smaller file."""
    if isinstance(x, float):
        return round(x, 2)
    if isinstance(x, dict):
        return {k: _rounded(v) for k, v in x.items()}
    if isinstance(x, list):
        return [_rounded(v) for v in x]
    return x


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--timeout", type=float, default=5.0, help="seconds per formula")
    ap.add_argument("--random", type=int, default=150, help="random formulas")
    ap.add_argument("--seed", type=int, default=2026)
    ap.add_argument("--kmax", type=int, default=5)
    ap.add_argument("--families", default="", help="comma-separated subset")
    ap.add_argument("--baseline", default="main", help="git revision of the old degeneralize")
    ap.add_argument("--out", default=str(OUT))
    args = ap.parse_args()
    import spot

    worker = SpotWorker()
    old_degen, commit = baseline_degeneralize(args.baseline)
    families = {**translate_bench.parametrised(args.kmax), **translate_bench.pattern_lists()}
    families["random"] = translate_bench.random_family(args.random, args.seed)
    if args.families:
        keep = args.families.split(",")
        families = {k: v for k, v in families.items() if k in keep}
    lines = [
        f"reductions after the tableau: old (reduce, degeneralize of {args.baseline} "
        f"{commit[:7]}, reduce) vs new (reduce, degeneralize, reduce_iterated); "
        f"{args.timeout:g} s per formula;",
        "t/o: the tableau or a pipeline ran past the limit; s/o: Spot did (limit + 10 s, with "
        "the equivalence check);\n"
        "bad: new automaton not equivalent to Spot's (where Spot's complement is past its 32 "
        "sets, only the inclusion in the formula's language is checked: see one_sided in the "
        "JSON);\n"
        "states: medians over the formulas that finished; maxr = max states / Spot's; "
        ">spot = formulas above Spot's count;",
        "cpu: median CPU ms per formula (tableau; old and new reduction pipelines; new stages),"
        " tot = total CPU ms, wall = total wall ms of the new pipeline;\n"
        "+dly: median states after the delayed-simulation quotient (then reduce_iterated) on "
        "the new automaton, >sp its formulas above Spot, cpu its median CPU ms",
        HEADER,
        "-" * len(HEADER),
    ]
    print("\n".join(lines), flush=True)
    one_formula("(G F a | F G b) & F c", args.timeout, old_degen, worker)  # warm up
    summary, rows_out = [], {}
    for name, fs in families.items():
        rows = [one_formula(f, args.timeout, old_degen, worker) for f in fs]
        s = summarize(name, rows)
        summary.append(s)
        rows_out[name] = rows
        lines.append(line(s))
        print(lines[-1], flush=True)
    worker.close()
    out = Path(args.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    meta = {
        "machine": platform.machine(),
        "processor": platform.processor(),
        "python": platform.python_version(),
        "ltlcomm": ltlcomm.__version__,
        "spot": spot.version(),
        "spot_options": [*SPOT_OPTIONS[0], SPOT_OPTIONS[1]],
        "seed": args.seed,
        "random": args.random,
        "kmax": args.kmax,
        "timeout": args.timeout,
        "baseline": {"rev": args.baseline, "commit": commit},
        "date": time.strftime("%Y-%m-%d %H:%M:%S UTC", time.gmtime()),
    }
    data = _rounded({"meta": meta, "summary": summary, "rows": rows_out})
    out.write_text(json.dumps(data, separators=(",", ":")) + "\n")
    out.with_suffix(".txt").write_text("\n".join(lines) + "\n")
    print(f"saved {out} and {out.with_suffix('.txt')}")


if __name__ == "__main__":
    main()
