"""Reading time of the HOA, never-claim and LBT readers on Spot's output, against tokenizing.

For ``G F (p0 xor ... xor p{n-1})`` Spot prints labels of 2^(n-1) cubes; n = 8..11 doubles
the text each step. The baseline, in the same process, is the reader's own tokenizer on the
same text: a reader that is linear in its input keeps the ratio read/tokenize flat as n
grows (before the readers were rewritten, n = 10 took 13-23 s and n = 11 raised
RecursionError). Needs Spot; each measurement is the best of 3 runs; about a minute in all.

Run: ``.venv/bin/python bench/readers.py`` (writes bench/results/readers.json).
"""

from __future__ import annotations

import json
import os
import platform
import sys
import time
from pathlib import Path

from ltlcomm.omega import boolexpr as bx
from ltlcomm.omega import hoa, lbt, never, read_hoa, read_lbt, read_never

SIZES = (8, 9, 10, 11)
REPEAT = 3


def best(fn, text: str) -> float:
    times = []
    for _ in range(REPEAT):
        start = time.perf_counter()
        fn(text)
        times.append(time.perf_counter() - start)
    return min(times)


def main() -> int:
    try:
        import spot
    except ImportError:
        print("bench/readers.py needs Spot's Python bindings")
        return 1
    readers = {
        "hoa": (lambda t: read_hoa(t), hoa._tokenize),
        "spin": (lambda t: read_never(t), lambda t: bx.tokenize(t, never._TOKEN, never._fail)),
        "lbtt": (lambda t: read_lbt(t), lambda t: bx.tokenize(t, lbt._TOKEN, lbt._fail)),
    }
    rows = []
    print(f"{'format':6} {'n':>3} {'kB':>7} {'read s':>8} {'tokenize s':>11} {'ratio':>6}")
    for n in SIZES:
        f = "G F (" + " xor ".join(f"p{i}" for i in range(n)) + ")"
        aut = spot.translate(f, "Buchi", "state-based", "small", "high")
        for fmt, (read, tokenize) in readers.items():
            text = aut.to_str(fmt)
            t_read, t_tok = best(read, text), best(tokenize, text)
            row = {
                "format": fmt,
                "n": n,
                "bytes": len(text),
                "read_s": round(t_read, 4),
                "tokenize_s": round(t_tok, 4),
                "ratio": round(t_read / t_tok, 2),
            }
            rows.append(row)
            print(
                f"{fmt:6} {n:>3} {len(text) / 1000:>7.1f} {t_read:>8.3f} {t_tok:>11.3f} "
                f"{t_read / t_tok:>6.2f}"
            )
    out = Path(__file__).parent / "results" / "readers.json"
    out.parent.mkdir(exist_ok=True)
    meta = {
        "machine": platform.machine(),
        "processor": platform.processor(),
        "python": sys.version.split()[0],
        "spot": spot.version(),
        "seed": None,  # deterministic inputs: no randomness
        "repeat": REPEAT,
        "load_average_1min": os.getloadavg()[0],  # a shared machine inflates wall times
    }
    out.write_text(json.dumps({"meta": meta, "rows": rows}, indent=1) + "\n")
    print(f"saved {out}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
