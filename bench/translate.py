"""Benchmark: LTL to Büchi translation on the literature's pattern families, tableau vs Spot.

Families (each generated here, k = 1..6 unless said otherwise):

* ``E``  ``F p1 & ... & F pk``;  ``S``  ``G p1 & ... & G pk``  (Geldenhuys-Hansen);
* ``U-left`` ``(((p1 U p2) U p3) ... U pk)``, ``U-right`` ``p1 U (p2 U (... U pk))``;
* ``Q``  ``(F p1 | G p2) & (F p2 | G p3) & ... & (F pk | G p(k+1))``;
* ``R``  ``(G F p1 | F G p2) & ... & (G F pk | F G p(k+1))`` (Rozier-Vardi / Cichoń);
* ``C1`` ``G F p1 | ... | G F pk``, ``C2`` ``G F p1 & ... & G F pk``;
* ``fair`` ``(G F a1 | F G b1) & ... & (G F ak | F G bk)`` (strong fairness);
* ``FG&GF-or`` ``(F G a1 & G F b1) | ... | (F G ak & G F bk)`` (nested disjunctions);
* ``response`` ``G(a1 -> F b1) & ... & G(ak -> F bk)``;
* ``dwyer`` the next-free formulas of Dwyer et al.'s specification patterns, and
  ``eh`` / ``sb`` / ``p`` the next-free ones of Etessami-Holzmann, Somenzi-Bloem and
  Pelánek's lists (as Spot's genltl spells them: ``spot.gen``);
* ``random`` random next-free formulas of size 10..40 over 4..6 atoms (seeded).

For every formula: the built-in tableau (``translate(f, "tableau")``) runs in a worker
process with a hard time limit (the worker is killed and restarted when it runs past it,
so even a translator that ignores its budget is bounded), and its automaton is checked
against ``holds`` on random lasso words (the products with Spot's automata of the
negation are in the test suite). Spot (the options of the ``spot`` backend) is the
baseline, in a second worker with the same limit (Spot too is exponential on some
families). Per family: count, median/max states and ratio to Spot, median/max
milliseconds and ratio to Spot, timeouts, and the paper's formula with exclusive letters.
Saves ``bench/results/translate.json`` (or ``--out``).

Usage: .venv/bin/python bench/translate.py [--timeout T] [--random N] [--kmax K]
       [--families f1,f2] [--repeat R] [--quick] [--out PATH]
The table's times are CPU times of the worker processes (``time.process_time``; the JSON
also has wall times); ratios are from the same run. Each formula runs ``--repeat`` times
(default 3) in each worker, the two workers alternating, and the least time is kept. A
repeat translates the formula with fresh atom names (``p1`` -> ``p1_r1``): neither
translator finds its own results again (the tableau remembers rewritten formulas and
guards; Spot's BDD caches are keyed by variables), while both run warm, as in a
long-lived process (Spot's first run of a formula, renamed or not, took 1.2-3x its later
ones here). On this project's 2-core machine, one run per formula moved a family's ratio
by up to 1.9x between two runs of the same code.
"""

from __future__ import annotations

import argparse
import gc
import json
import multiprocessing as mp
import platform
import re
import statistics
import time
from pathlib import Path

import numpy as np

import ltlcomm
from ltlcomm.logic import holds, parse, random_formula, random_word

PAPER = "(F p1 & F p2 & F p3 & F p4) & ((G F p1 & G F p2) | (G F p1 & G F p2 & G F p3))"
OUT = Path(__file__).resolve().parent / "results" / "translate.json"
WORDS = 30


def _chain(op: str, parts: list[str]) -> str:
    return f" {op} ".join(parts)


def parametrised(kmax: int) -> dict[str, list[str]]:
    ks = range(1, kmax + 1)
    fam: dict[str, list[str]] = {}
    fam["E"] = [_chain("&", [f"F p{i}" for i in range(1, k + 1)]) for k in ks]
    fam["S"] = [_chain("&", [f"G p{i}" for i in range(1, k + 1)]) for k in ks]

    def u_left(k: int) -> str:
        f = "p1"
        for i in range(2, k + 2):
            f = f"({f} U p{i})"
        return f

    def u_right(k: int) -> str:
        f = f"p{k + 1}"
        for i in range(k, 0, -1):
            f = f"(p{i} U {f})"
        return f

    fam["U-left"] = [u_left(k) for k in ks]
    fam["U-right"] = [u_right(k) for k in ks]
    fam["Q"] = [_chain("&", [f"(F p{i} | G p{i + 1})" for i in range(1, k + 1)]) for k in ks]
    fam["R"] = [_chain("&", [f"(G F p{i} | F G p{i + 1})" for i in range(1, k + 1)]) for k in ks]
    fam["C1"] = [_chain("|", [f"G F p{i}" for i in range(1, k + 1)]) for k in ks]
    fam["C2"] = [_chain("&", [f"G F p{i}" for i in range(1, k + 1)]) for k in ks]
    fam["fair"] = [_chain("&", [f"(G F a{i} | F G b{i})" for i in range(1, k + 1)]) for k in ks]
    fam["FG&GF-or"] = [_chain("|", [f"(F G a{i} & G F b{i})" for i in range(1, k + 1)]) for k in ks]
    fam["response"] = [_chain("&", [f"G(a{i} -> F b{i})" for i in range(1, k + 1)]) for k in ks]
    return fam


def pattern_lists() -> dict[str, list[str]]:
    import spot.gen as sg

    out: dict[str, list[str]] = {}
    for name, code in (
        ("dwyer", sg.LTL_DAC_PATTERNS),
        ("eh", sg.LTL_EH_PATTERNS),
        ("sb", sg.LTL_SB_PATTERNS),
        ("p", sg.LTL_P_PATTERNS),
    ):
        fs = []
        for f in sg.ltl_patterns(code):
            text = f.to_str()
            try:
                parse(text)  # next-free formulas only (the parser rejects X)
            except ltlcomm.LtlcommError:
                continue
            fs.append(text)
        out[name] = fs
    return out


def random_family(count: int, seed: int) -> list[str]:
    rng = np.random.default_rng(seed)
    out = []
    for k in range(count):
        atoms = ["a", "b", "c", "d", "e", "f"][: 4 + k % 3]
        out.append(str(random_formula(rng, 10 + k % 31, atoms)))
    return out


# --- translators, in worker processes ------------------------------------------------


def spot_options() -> tuple[tuple[str, ...], str | None]:
    try:
        from ltlcomm.omega.backends import SPOT_OPTIONS

        return SPOT_OPTIONS
    except ImportError:  # an older ltlcomm (the "before" run): the fixed options
        return ("Buchi", "state-based", "small", "high"), "ba-simul=0"


def _worker(conn, backend: str) -> None:  # type: ignore[no-untyped-def]
    from ltlcomm.errors import BackendTimeout
    from ltlcomm.omega import translate

    rng = np.random.default_rng(0)
    if backend == "spot":
        import spot

        args, xargs = spot_options()
    # warm up (imports, parser tables, caches) so that the first formula is not charged;
    # scipy.sparse is imported by the first simulation that uses sparse products
    import scipy.sparse  # noqa: F401

    translate("G F a & F b", "tableau")
    translate("F a & F b & F c & (G F d | F G e)", "tableau")
    if backend == "spot":
        spot.translate("G F a & F b", *args, xargs=xargs)
    # the objects of the imports and the warm-up are not scanned again by every full
    # garbage collection (one such collection, ~35 ms with numpy/scipy/Spot loaded,
    # otherwise lands on whichever formula triggers it); both workers do the same
    gc.freeze()
    while True:
        msg = conn.recv()
        if msg is None:
            return
        f, budget, check = msg
        t0, c0 = time.perf_counter(), time.process_time()
        if backend == "spot":
            aut = spot.translate(f, *args, xargs=xargs)
            conn.send(
                {
                    "states": aut.num_states(),
                    "edges": aut.num_edges(),
                    "seconds": time.perf_counter() - t0,
                    "cpu_seconds": time.process_time() - c0,
                }
            )
            continue
        try:
            aut = translate(f, "tableau", timeout=budget)
        except BackendTimeout:
            conn.send(
                {
                    "timeout": True,
                    "seconds": time.perf_counter() - t0,
                    "cpu_seconds": time.process_time() - c0,
                }
            )
            continue
        dt, cpu = time.perf_counter() - t0, time.process_time() - c0
        g = parse(f)
        atoms = sorted(g.atoms)
        bad_words = 0
        for _ in range(WORDS if check else 0):
            u, v = random_word(rng, atoms, int(rng.integers(0, 4)), int(rng.integers(1, 4)))
            if aut.accepts(u, v) != holds(g, u, v):
                bad_words += 1
        conn.send(
            {
                "states": aut.num_states,
                "edges": len(aut.edges),
                "seconds": dt,
                "cpu_seconds": cpu,
                "bad_words": bad_words,
            }
        )


class Worker:
    """One translator in a child process, killed and restarted when it overruns."""

    def __init__(self, backend: str) -> None:
        self.backend = backend
        self.ctx = mp.get_context("fork")
        self._start()

    def _start(self) -> None:
        self.conn, child = self.ctx.Pipe()
        self.proc = self.ctx.Process(target=_worker, args=(child, self.backend), daemon=True)
        self.proc.start()

    def run(self, f: str, timeout: float, check: bool = True) -> dict[str, object]:
        self.conn.send((f, timeout, check))
        # the translation gets `timeout`; the word checks after it a small margin
        if self.conn.poll(timeout + 5.0):
            out = self.conn.recv()
            if out.get("seconds", 0) > timeout:
                out["timeout"] = True
            return out
        self.proc.kill()
        self.proc.join()
        self._start()
        return {"timeout": True, "killed": True, "seconds": timeout, "cpu_seconds": timeout}

    def close(self) -> None:
        self.conn.send(None)
        self.proc.join(5)


def _commit() -> str | None:
    import subprocess

    try:
        out = subprocess.run(
            ["git", "rev-parse", "--short", "HEAD"],
            cwd=Path(ltlcomm.__file__).parent,
            capture_output=True,
            text=True,
            timeout=10,
        )
    except OSError:
        return None
    return out.stdout.strip() or None


# an atom: lower-case letters, digits and _ (Spot glues operators to it: "GFp0")
_ATOM = re.compile(r"(?<![a-z0-9_])(?!(?:true|false|xor)(?![a-z0-9_]))([a-z][a-z0-9_]*)")


def renamed(f: str, suffix: str) -> str:
    """``f`` with ``suffix`` appended to every atom (atoms are lower-case identifiers
    here; ``true``, ``false`` and ``xor`` are words of the syntax).

    >>> renamed("G(a1 -> F b) & p xor true | GFp0", "_r1")
    'G(a1_r1 -> F b_r1) & p_r1 xor true | GFp0_r1'
    """
    return _ATOM.sub(lambda m: m.group(1) + suffix, f)


def _fastest(first: dict[str, object], again: dict[str, object]) -> dict[str, object]:
    """``first`` (with its word checks) with the smaller times of the two runs; a repeat
    that timed out keeps ``first``'s times."""
    if again.get("timeout"):
        return first
    out = dict(first)
    out.setdefault("first_cpu_seconds", first["cpu_seconds"])
    for key in ("seconds", "cpu_seconds"):
        out[key] = min(first[key], again[key])  # type: ignore[type-var]
    out["runs"] = int(first.get("runs", 1)) + 1  # type: ignore[call-overload]
    return out


def _fmt_ratio(x: float | None) -> str:
    return f"{x:6.2f}" if x is not None else "   n/a"


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--timeout", type=float, default=5.0, help="seconds per tableau run")
    ap.add_argument("--random", type=int, default=150, help="random formulas")
    ap.add_argument("--seed", type=int, default=2026)
    ap.add_argument("--kmax", type=int, default=6)
    ap.add_argument("--families", default="", help="comma-separated subset")
    ap.add_argument(
        "--repeat",
        type=int,
        default=3,
        help="runs per formula and translator, alternating, the minimum time kept "
        "(each repeat with fresh atom names)",
    )
    ap.add_argument("--out", default=str(OUT))
    ap.add_argument(
        "--quick",
        action="store_true",
        help="a quick subset: k <= 5, 40 random formulas (combine with --families)",
    )
    args = ap.parse_args()
    if args.quick:
        args.kmax, args.random = min(args.kmax, 5), min(args.random, 40)
    import spot

    families = {**parametrised(args.kmax), **pattern_lists()}
    families["random"] = random_family(args.random, args.seed)
    if args.families:
        keep = args.families.split(",")
        families = {k: v for k, v in families.items() if k in keep}
    tab = Worker("tableau")
    spot_worker = Worker("spot")
    rows: dict[str, list[dict[str, object]]] = {}
    summary = []
    print(
        f"tableau vs Spot (the spot backend's options), each in a worker with a {args.timeout:g} s "
        f"budget; {WORDS} words per tableau automaton (bad = disagreements with holds);\n"
        "t/o, s/o = timeouts of the tableau, of Spot; states and ms over the formulas both "
        "finished;\nms = CPU milliseconds (time.process_time in the worker; wall times in the "
        f"JSON), the least of {args.repeat} runs each (the repeats with fresh atom names), "
        "alternating the translators; >2s = tableau runs over 2 s of CPU;\n1st = the ratio "
        "of the medians of the first runs alone (one run per formula, as before --repeat)"
    )
    header = (
        f"{'family':10} {'n':>3} {'t/o':>3} {'s/o':>3} {'bad':>3} | "
        f"{'st med':>6} {'spot':>5} {'max':>5} {'spot':>5} {'max/s':>6} | "
        f"{'ms med':>8} {'spot':>7} {'ratio':>6} {'ms max':>8} "
        f"{'spot':>7} {'>2s':>3} | {'1st':>6}"
    )
    print(header)
    print("-" * len(header))
    for name, fs in families.items():
        fam_rows = []
        for f in fs:
            s = spot_worker.run(f, args.timeout)
            t = tab.run(f, args.timeout)
            # repeats on the formula with fresh atom names, alternating the two workers;
            # the minimum CPU and wall times are kept (noise only adds)
            for r in range(1, args.repeat):
                if t.get("timeout") or s.get("timeout"):
                    break
                g = renamed(f, f"_r{r}")
                s = _fastest(s, spot_worker.run(g, args.timeout, check=False))
                t = _fastest(t, tab.run(g, args.timeout, check=False))
            fam_rows.append({"formula": f, "tableau": t, "spot": s})
        rows[name] = fam_rows
        done = [r for r in fam_rows if not r["tableau"].get("timeout")]  # type: ignore[union-attr]
        ok = [r for r in done if not r["spot"].get("timeout")]  # type: ignore[union-attr]
        bad = sum(1 for r in done if r["tableau"]["bad_words"])  # type: ignore[index]
        st = [r["tableau"]["states"] for r in ok]  # type: ignore[index]
        ss = [r["spot"]["states"] for r in ok]  # type: ignore[index]
        tt = [1000 * r["tableau"]["cpu_seconds"] for r in ok]  # type: ignore[index]
        ts = [1000 * r["spot"]["cpu_seconds"] for r in ok]  # type: ignore[index]
        # the first runs alone (the protocol of one run per formula)
        t1 = [1000 * r["tableau"].get("first_cpu_seconds", r["tableau"]["cpu_seconds"]) for r in ok]  # type: ignore[union-attr]
        s1 = [1000 * r["spot"].get("first_cpu_seconds", r["spot"]["cpu_seconds"]) for r in ok]  # type: ignore[union-attr]
        wt = [1000 * r["tableau"]["seconds"] for r in ok]  # type: ignore[index]
        ws = [1000 * r["spot"]["seconds"] for r in ok]  # type: ignore[index]
        over = sum(1 for r in fam_rows if r["tableau"]["cpu_seconds"] > 2.0)  # type: ignore[index,operator]
        spot_to = sum(1 for r in fam_rows if r["spot"].get("timeout"))  # type: ignore[union-attr]
        line = {
            "family": name,
            "count": len(fs),
            "timeouts": len(fs) - len(done),
            "spot_timeouts": spot_to,
            "compared": len(ok),
            "wrong": bad,
            "median_states": statistics.median(st) if st else None,
            "median_states_spot": statistics.median(ss) if ss else None,
            "max_states": max(st) if st else None,
            "max_states_spot": max(ss) if ss else None,
            "max_state_ratio": max(a / b for a, b in zip(st, ss, strict=True)) if st else None,
            "median_ms": statistics.median(tt) if tt else None,
            "timeout_formulas": [
                r["formula"]
                for r in fam_rows
                if r["tableau"].get("timeout")  # type: ignore[union-attr]
            ],
            "median_ms_spot": statistics.median(ts) if ts else None,
            "max_ms": max(tt) if tt else None,
            "max_ms_spot": max(ts) if ts else None,
            "over_2s": over,
            "median_wall_ms": statistics.median(wt) if wt else None,
            "median_wall_ms_spot": statistics.median(ws) if ws else None,
        }
        line["median_time_ratio"] = (
            line["median_ms"] / line["median_ms_spot"] if tt else None  # type: ignore[operator]
        )
        line["median_ms_first"] = statistics.median(t1) if t1 else None
        line["median_ms_spot_first"] = statistics.median(s1) if s1 else None
        line["median_time_ratio_first"] = (
            line["median_ms_first"] / line["median_ms_spot_first"] if t1 else None  # type: ignore[operator]
        )
        summary.append(line)
        if not st:
            print(f"{name:10} {len(fs):3d} {line['timeouts']:3d} {spot_to:3d}   nothing to compare")
            continue
        print(
            f"{name:10} {len(fs):3d} {line['timeouts']:3d} {spot_to:3d} {bad:3d} | "
            f"{line['median_states']:6.1f} {line['median_states_spot']:5.1f} "
            f"{line['max_states']:5d} {line['max_states_spot']:5d} "
            f"{_fmt_ratio(line['max_state_ratio'])} | "  # type: ignore[arg-type]
            f"{line['median_ms']:8.1f} {line['median_ms_spot']:7.1f} "
            f"{_fmt_ratio(line['median_time_ratio'])} {line['max_ms']:8.1f} "  # type: ignore[arg-type]
            f"{line['max_ms_spot']:7.1f} {over:3d} | "
            f"{_fmt_ratio(line['median_time_ratio_first'])}"  # type: ignore[arg-type]
        )
    # the paper's formula with exclusive letters (the pipeline's call)
    from ltlcomm.omega import translate

    paper = {}
    for b in ("tableau", "spot"):
        t0 = time.perf_counter()
        aut = translate(PAPER, b, exclusive=True)
        paper[b] = {
            "states": aut.num_states,
            "edges": len(aut.edges),
            "seconds": time.perf_counter() - t0,
        }
    print(
        "\npaper formula, exclusive letters: "
        + ", ".join(f"{b} {v['states']} states {v['edges']} edges" for b, v in paper.items())
    )
    tab.close()
    spot_worker.close()
    result = {
        "benchmark": "translate-families",
        "seed": args.seed,
        "timeout_s": args.timeout,
        "repeat": args.repeat,
        "words_per_automaton": WORDS,
        "machine": {
            "platform": platform.platform(),
            "python": platform.python_version(),
            "processor": platform.processor() or platform.machine(),
            "cpus": mp.cpu_count(),
        },
        "versions": {
            "ltlcomm": ltlcomm.__version__,
            "ltlcomm_commit": _commit(),
            "spot": spot.version(),
        },
        "summary": summary,
        "paper_exclusive": paper,
        "rows": rows,
    }
    out = Path(args.out)
    out.parent.mkdir(exist_ok=True)
    out.write_text(json.dumps(result, indent=1) + "\n")
    print(f"saved {out}")


if __name__ == "__main__":
    main()
