"""Benchmark of the lazy uncertain sets (14) against explicit Minkowski sums (issue 5).

For each system and each hold length l = 1..20 the set

    X_l = x̂_l + Phi_l (X_0 - x̂_0) ⊕ sum_{l'<l} A^{l'} W,   Phi_l = A^l + sum A^{l'-1} B K,

is checked five ways: containment in the state box X (``subset_of``: one support
evaluation per facet) and disjointness (``disjoint_from(O, interior=True)``) from four
obstacles placed so that each decision path of ``disjoint_from`` is taken once: a box far
away (a facet of the box separates: support prefilter), a box around the nominal state (a
witness point), a thin simplex just beyond the set (Gilbert's separating-hyperplane
search) and the same simplex touching the set (distance 0: the LP). The path taken is
recorded per step. Lazy = ``ltlcomm.geometry.uncertain_set`` + ``DisturbanceSums`` (built
incrementally); explicit = what vertex-based tools (MPT, TuLiP) do: vertices of
Phi_l X_0, Minkowski sums with every A^{l'} W by pairwise vertex sums and a hull after each
summand (the disturbance sum kept incrementally from l-1 to l), the facets of the result,
then the same three checks on the explicit polytope. The explicit baseline runs in a
subprocess that is killed after ``--timeout`` seconds (60 by default); the steps it did not
finish are reported as such.

Systems: the paper's double integrator (n = 4: ZOH of x'' = u per axis with dt = 0.5,
scipy.signal.cont2discrete; K from scipy.linalg.solve_discrete_are with Q = I, R = I;
W = {||w||_inf <= 0.1}, X_0 = [0, 1]^2 x [-0.2, 0.2]^2), and random systems with n = 10
and 20 (A = 0.98 Q with Q a random orthogonal matrix, B Gaussian n x n/2, K from the DARE,
W = {||w||_inf <= 0.01}, X_0 = [-0.5, 0.5]^n).

Targets (issue 5): lazy at least 20x faster than explicit at n = 4, l = 20; lazy under
5 ms per check at n = 20, l = 20, where explicit does not finish in a minute.

Run:  .venv/bin/python bench/geometry.py [--timeout 60] [--repeats 15] [--seed 0]
Results: bench/results/geometry.json and bench/results/geometry.csv
"""

from __future__ import annotations

import argparse
import csv
import json
import os
import platform
import subprocess
import sys
import time
from pathlib import Path
from typing import Any

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
RESULTS = ROOT / "bench" / "results"
sys.path.insert(0, str(ROOT))

from ltlcomm.geometry import (  # noqa: E402
    DisturbanceSums,
    HPolytope,
    VPolytope,
    box,
    uncertain_set,
)
from ltlcomm.geometry.lp import solve_lp  # noqa: E402

L_MAX = 20


# --- the systems ---------------------------------------------------------------------


def dare_gain(A: np.ndarray, B: np.ndarray) -> np.ndarray:
    from scipy.linalg import solve_discrete_are

    n, m = B.shape
    P = solve_discrete_are(A, B, np.eye(n), np.eye(m))
    return -np.linalg.solve(np.eye(m) + B.T @ P @ B, B.T @ P @ A)  # u = K x


def system(name: str, seed: int) -> dict[str, Any]:
    """A, B, K, W, X0, x0_hat, the input u_hat, the state box X."""
    if name == "double-integrator":
        from scipy.signal import cont2discrete

        Ac = np.zeros((4, 4))
        Ac[0, 2] = Ac[1, 3] = 1.0
        Bc = np.zeros((4, 2))
        Bc[2, 0] = Bc[3, 1] = 1.0
        A, B, *_ = cont2discrete((Ac, Bc, np.eye(4), np.zeros((4, 2))), 0.5, method="zoh")
        n = 4
        W = box(-0.1 * np.ones(n), 0.1 * np.ones(n))
        X0 = box([0, 0, -0.2, -0.2], [1, 1, 0.2, 0.2])
        u = np.array([0.1, 0.05])
        X = box([-10, -10, -20, -20], [10, 10, 20, 20])
    else:
        n = int(name.split("-")[1])
        rng = np.random.default_rng(seed + n)
        Q, _ = np.linalg.qr(rng.normal(size=(n, n)))
        A = 0.98 * Q
        B = rng.normal(size=(n, n // 2))
        W = box(-0.01 * np.ones(n), 0.01 * np.ones(n))
        X0 = box(-0.5 * np.ones(n), 0.5 * np.ones(n))
        u = 0.1 * rng.normal(size=n // 2)
        X = box(-50 * np.ones(n), 50 * np.ones(n))
    K = dare_gain(A, B)
    lo, hi = X0.bounding_box()
    x0 = (lo + hi) / 2  # the nominal start: the centre of the initial set
    return {"A": A, "B": B, "K": K, "W": W, "X0": X0, "x0": x0, "u": u, "X": X, "n": n}


def nominal_and_phis(S: dict[str, Any]) -> tuple[list[np.ndarray], list[np.ndarray]]:
    A, B, K, x0, u = S["A"], S["B"], S["K"], S["x0"], S["u"]
    n = S["n"]
    xs = [x0]
    phis = [np.eye(n)]
    Apow = np.eye(n)
    gamma = np.zeros_like(B)  # sum_{l'=1}^{l} A^{l'-1} B
    for _ in range(L_MAX):
        gamma = gamma + Apow @ B
        Apow = A @ Apow
        phis.append(Apow + gamma @ K)
        xs.append(A @ xs[-1] + B @ u)
    return xs, phis


def obstacles(
    S: dict[str, Any], x_hat: np.ndarray, Xl: Any
) -> tuple[HPolytope, HPolytope, HPolytope, HPolytope]:
    """Four obstacles, one per decision path of ``disjoint_from``: a box far from the set
    (first coordinate +30: a facet of the box separates, found by the support prefilter),
    a box around the nominal state (overlapping: the centre of the set is a witness), and a
    thin simplex pointing away from the set along a diagonal direction d, once a little
    beyond it (disjoint, no facet of the simplex separates: the separating-hyperplane
    search decides) and once with its apex on the set's support point (touching, distance
    0: only the LP decides)."""
    n = S["n"]
    far_lo = x_hat - 1.0
    far_lo[0] += 30.0
    far = box(far_lo, far_lo + 2.0)
    near = box(x_hat - 0.05, x_hat + 0.05)
    d = np.ones(n) / np.sqrt(n)
    top = np.asarray(Xl.support_vector(d), dtype=float)
    rng = np.random.default_rng(12345)
    U = rng.normal(size=(n, n))
    U -= np.outer(U @ d, d)  # perturbations orthogonal to d
    spikes = 0.1 * (d + 0.2 * U / np.linalg.norm(U, axis=1, keepdims=True))

    def simplex_at(apex: np.ndarray) -> HPolytope:
        return VPolytope(np.vstack([apex, apex + spikes])).to_h()

    return far, near, simplex_at(top + 0.05 * d), simplex_at(top)


def decision_path(X: Any, O: HPolytope, tol: float = 1e-9) -> str:
    """Which test of ``disjoint_from(O, interior=True)`` decides (replicates its order):
    P = a facet of O separates (support prefilter), W = a witness point of X lies in
    int(O), G = Gilbert's separation search finds a hyperplane, L = the LP."""
    from ltlcomm.geometry.lazyset import _gilbert_separation

    A = np.asarray(O.A, float)
    nr = np.linalg.norm(A, axis=1)
    A, b = A / nr[:, None], np.asarray(O.b, float) / nr
    low = -np.asarray(X.support_many(-A), float)
    if np.any(low - b >= -tol):
        return "P"
    w = X._witness(False)
    if w is not None and np.all(b - A @ w > tol):
        return "W"
    if _gilbert_separation(X, O, interior=True, tol=tol):
        return "G"
    return "L"


def forced_lp(X: Any, O: HPolytope, tol: float = 1e-9) -> bool:
    """The LP of ``disjoint_from(O, interior=True)`` alone, skipping the cheap tests."""
    A = np.asarray(O.A, float)
    nr = np.linalg.norm(A, axis=1)
    A, b = A / nr[:, None], np.asarray(O.b, float) / nr
    E = np.zeros((0, X.dim))
    return X._disjoint_lp(A, b, E, np.zeros(0), interior=True, mode=False, tol=tol)


def _median_time(fn: Any, repeats: int) -> tuple[float, Any]:
    times = []
    out = None
    for _ in range(repeats):
        t = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t)
    return float(np.median(times)), out


def run_lazy(name: str, seed: int, repeats: int) -> list[dict[str, Any]]:
    S = system(name, seed)
    xs, phis = nominal_and_phis(S)
    rows = []
    t0 = time.perf_counter()
    sums = DisturbanceSums(S["A"], S["W"])
    build_total = time.perf_counter() - t0
    for l in range(1, L_MAX + 1):
        t = time.perf_counter()
        Xl = uncertain_set(S["X0"], S["x0"], xs[l], phis[l], sums[l])
        build = time.perf_counter() - t
        build_total += build
        far, near, hard, touch = obstacles(S, xs[l], Xl)
        t_sub, sub = _median_time(lambda Xl=Xl: Xl.subset_of(S["X"]), repeats)
        t_far, dfar = _median_time(
            lambda Xl=Xl, far=far: Xl.disjoint_from(far, interior=True), repeats
        )
        t_near, dnear = _median_time(
            lambda Xl=Xl, near=near: Xl.disjoint_from(near, interior=True), repeats
        )
        t_hard, dhard = _median_time(
            lambda Xl=Xl, hard=hard: Xl.disjoint_from(hard, interior=True), repeats
        )
        t_touch, dtouch = _median_time(
            lambda Xl=Xl, touch=touch: Xl.disjoint_from(touch, interior=True), repeats
        )
        t_lp, dlp = _median_time(lambda Xl=Xl, touch=touch: forced_lp(Xl, touch), repeats)
        if dlp != dtouch:
            raise SystemExit(f"the LP alone disagrees with disjoint_from for {name}, l={l}")
        paths = "".join(decision_path(Xl, O) for O in (far, near, hard, touch))
        rows.append(
            {
                "system": name,
                "paths": paths,
                "n": S["n"],
                "l": l,
                "generators": int(Xl.generators.shape[1]),
                "lazy_build_s": build,
                "lazy_subset_s": t_sub,
                "lazy_disjoint_far_s": t_far,
                "lazy_disjoint_near_s": t_near,
                "lazy_disjoint_sep_s": t_hard,
                "lazy_disjoint_touch_s": t_touch,
                "lazy_disjoint_lp_s": t_lp,
                "subset": bool(sub),
                "disjoint_far": bool(dfar),
                "disjoint_near": bool(dnear),
                "disjoint_sep": bool(dhard),
                "disjoint_touch": bool(dtouch),
            }
        )
    return rows


# --- explicit (runs in a subprocess) ------------------------------------------------------


def explicit_misses_interior(H: HPolytope, O: HPolytope) -> bool:
    """One LP on the explicit H-representation: max tau with A_H x <= b_H and
    A_O x + tau |a_i| <= b_O; the set misses int(O) iff tau* <= 0 (up to 1e-9)."""
    n = H.dim
    A_O, b_O = np.asarray(O.A, float), np.asarray(O.b, float)
    norms = np.linalg.norm(A_O, axis=1)
    A_ub = np.block(
        [
            [np.asarray(H.A, float), np.zeros((H.A.shape[0], 1))],
            [A_O, norms[:, None]],
        ]
    )
    b_ub = np.concatenate([np.asarray(H.b, float), b_O])
    c = np.zeros(n + 1)
    c[-1] = 1.0
    upper = np.append(np.full(n, np.inf), 1.0)
    res = solve_lp(c, A_ub, b_ub, upper=upper, maximize=True)
    return res.status == "infeasible" or float(res.value) <= 1e-9


def run_explicit_worker(name: str, seed: int) -> None:
    """Print one JSON line per finished step l (the parent enforces the timeout)."""
    S = system(name, seed)
    xs, phis = nominal_and_phis(S)
    A, n = S["A"], S["n"]
    Wv = S["W"].vertices()
    X0v = S["X0"].vertices()
    lazy_sums = DisturbanceSums(A, S["W"])  # only to place the obstacles identically
    D = VPolytope(np.zeros((1, n)))  # explicit sum_{l'<l} A^{l'} W, kept incrementally
    Apow = np.eye(n)
    for l in range(1, L_MAX + 1):
        t = time.perf_counter()
        D = D.minkowski_sum(VPolytope(Wv @ Apow.T))  # hull after each summand
        D = VPolytope(D.vertices())
        Apow = A @ Apow
        img = VPolytope((X0v - S["x0"]) @ phis[l].T + xs[l])
        Xl = img.minkowski_sum(D)
        V = Xl.vertices()
        H = Xl.to_h()
        build = time.perf_counter() - t
        Xlazy = uncertain_set(S["X0"], S["x0"], xs[l], phis[l], lazy_sums[l])
        far, near, hard, touch = obstacles(S, xs[l], Xlazy)  # as in the lazy run
        t = time.perf_counter()
        Xa, Xb = np.asarray(S["X"].A), np.asarray(S["X"].b)
        sub = bool(np.all(Xb + 1e-9 >= V @ Xa.T))
        t_sub = time.perf_counter() - t
        t = time.perf_counter()
        dfar = explicit_misses_interior(H, far)
        t_far = time.perf_counter() - t
        t = time.perf_counter()
        dnear = explicit_misses_interior(H, near)
        t_near = time.perf_counter() - t
        t = time.perf_counter()
        dhard = explicit_misses_interior(H, hard)
        t_hard = time.perf_counter() - t
        t = time.perf_counter()
        dtouch = explicit_misses_interior(H, touch)
        t_touch = time.perf_counter() - t
        print(
            json.dumps(
                {
                    "l": l,
                    "vertices": int(V.shape[0]),
                    "facets": int(H.A.shape[0]),
                    "explicit_build_s": build,
                    "explicit_subset_s": t_sub,
                    "explicit_disjoint_far_s": t_far,
                    "explicit_disjoint_near_s": t_near,
                    "explicit_disjoint_sep_s": t_hard,
                    "explicit_disjoint_touch_s": t_touch,
                    "subset": sub,
                    "disjoint_far": bool(dfar),
                    "disjoint_near": bool(dnear),
                    "disjoint_sep": bool(dhard),
                    "disjoint_touch": bool(dtouch),
                }
            ),
            flush=True,
        )


def run_explicit(name: str, seed: int, timeout: float) -> tuple[dict[int, dict[str, Any]], bool]:
    cmd = [sys.executable, __file__, "--explicit-worker", name, "--seed", str(seed)]
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, text=True, cwd=ROOT)
    timed_out = False
    try:
        out, _ = proc.communicate(timeout=timeout)
    except subprocess.TimeoutExpired:
        proc.kill()
        out, _ = proc.communicate()
        timed_out = True
    rows = {}
    for line in out.splitlines():
        if line.strip():
            d = json.loads(line)
            rows[d["l"]] = d
    return rows, timed_out


# --- main ---------------------------------------------------------------------------------


def machine() -> dict[str, Any]:
    from importlib.metadata import version

    import cdd  # noqa: F401  (version below)
    import scipy

    return {
        "platform": platform.platform(),
        "processor": platform.processor() or platform.machine(),
        "cpu_count": os.cpu_count(),
        "python": platform.python_version(),
        "numpy": np.__version__,
        "scipy": scipy.__version__,
        "pycddlib": version("pycddlib"),
    }


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--timeout", type=float, default=60.0)
    ap.add_argument("--repeats", type=int, default=15)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--systems", default="double-integrator,random-10,random-20")
    ap.add_argument("--explicit-worker", default=None, help=argparse.SUPPRESS)
    args = ap.parse_args(argv)
    if args.explicit_worker:
        run_explicit_worker(args.explicit_worker, args.seed)
        return 0
    table = []
    notes = {}
    for name in args.systems.split(","):
        lazy = run_lazy(name, args.seed, args.repeats)
        t = time.perf_counter()
        explicit, timed_out = run_explicit(name, args.seed, args.timeout)
        wall = time.perf_counter() - t
        notes[name] = {
            "explicit_steps_finished": len(explicit),
            "explicit_timed_out": timed_out,
            "explicit_wall_s": wall,
        }
        for row in lazy:
            e = explicit.get(row["l"])
            row = dict(row)
            if e is not None:
                for key in (
                    "subset",
                    "disjoint_far",
                    "disjoint_near",
                    "disjoint_sep",
                    "disjoint_touch",
                ):
                    if e[key] != row[key]:
                        raise SystemExit(
                            f"lazy and explicit disagree on {key} for {name}, l={row['l']}"
                        )
                row.update({k: v for k, v in e.items() if k not in ("l",)})
                lazy_total = row["lazy_build_s"] + row["lazy_subset_s"] + row["lazy_disjoint_lp_s"]
                expl_total = (
                    e["explicit_build_s"] + e["explicit_subset_s"] + e["explicit_disjoint_touch_s"]
                )
                row["ratio_total"] = expl_total / lazy_total
                row["ratio_checks"] = (e["explicit_subset_s"] + e["explicit_disjoint_touch_s"]) / (
                    row["lazy_subset_s"] + row["lazy_disjoint_lp_s"]
                )
            else:
                row["explicit"] = f"not finished within {args.timeout:.0f} s"
            table.append(row)
    print_table(table, notes, args.timeout)
    RESULTS.mkdir(parents=True, exist_ok=True)
    payload = {
        "benchmark": "geometry",
        "seed": args.seed,
        "timeout_s": args.timeout,
        "repeats": args.repeats,
        "machine": machine(),
        "notes": notes,
        "rows": table,
        "targets": targets(table, args.timeout),
    }
    (RESULTS / "geometry.json").write_text(json.dumps(payload, indent=2))
    keys = sorted({k for r in table for k in r})
    with open(RESULTS / "geometry.csv", "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=keys)
        w.writeheader()
        w.writerows(table)
    print(json.dumps(payload["targets"], indent=2))
    return 0


def targets(table: list[dict[str, Any]], timeout: float) -> dict[str, Any]:
    out: dict[str, Any] = {}
    di = [r for r in table if r["n"] == 4 and r["l"] == L_MAX]
    if di:
        r = di[0]
        out["n4_l20_ratio_total"] = r.get("ratio_total")
        out["n4_l20_ratio_checks_only"] = r.get("ratio_checks")
        out["n4_l20_target_ratio_ge_20"] = (
            r.get("ratio_total") is not None and r["ratio_total"] >= 20
        ) or "explicit" in r
    big = [r for r in table if r["n"] == 20 and r["l"] == L_MAX]
    if big:
        r = big[0]
        cheap = max(
            r["lazy_subset_s"],
            r["lazy_disjoint_far_s"],
            r["lazy_disjoint_near_s"],
            r["lazy_disjoint_sep_s"],
            r["lazy_disjoint_touch_s"],
        )
        out["n20_l20_worst_check_ms"] = 1e3 * cheap
        out["n20_l20_forced_lp_ms"] = 1e3 * r["lazy_disjoint_lp_s"]
        out["n20_l20_paths"] = r["paths"]
        out["n20_l20_target_under_5ms_every_check"] = cheap < 5e-3
        out["n20_l20_target_under_5ms_forced_lp"] = r["lazy_disjoint_lp_s"] < 5e-3
        out["n20_l20_explicit_finished"] = "explicit" not in r
    return out


def print_table(table: list[dict[str, Any]], notes: dict[str, Any], timeout: float) -> None:
    head = (
        f"{'system':17} {'l':>2} {'gens':>4} | {'build':>6} {'subset':>6} {'far':>6} "
        f"{'near':>6} {'sep':>6} {'touch':>6} {'LP*':>6} | {'build':>9} {'subset':>6} "
        f"{'far':>6} {'near':>6} {'sep':>6} {'touch':>6} "
        f"{'verts':>6} | {'ratio':>6} {'checks':>6} path"
    )
    print(head)
    print("-" * len(head))
    ms = lambda v: f"{1e3 * v:6.3f}" if v < 0.1 else f"{1e3 * v:6.0f}"  # noqa: E731
    for r in table:
        if r["l"] not in (1, 2, 5, 10, 15, 20):
            continue
        lazy = (
            f"{r['system']:17} {r['l']:>2} {r['generators']:>4} | {ms(r['lazy_build_s'])} "
            f"{ms(r['lazy_subset_s'])} {ms(r['lazy_disjoint_far_s'])} "
            f"{ms(r['lazy_disjoint_near_s'])} {ms(r['lazy_disjoint_sep_s'])} "
            f"{ms(r['lazy_disjoint_touch_s'])} {ms(r['lazy_disjoint_lp_s'])}"
        )
        if "explicit_build_s" in r:
            expl = (
                f"{1e3 * r['explicit_build_s']:9.1f} {ms(r['explicit_subset_s'])} "
                f"{ms(r['explicit_disjoint_far_s'])} {ms(r['explicit_disjoint_near_s'])} "
                f"{ms(r['explicit_disjoint_sep_s'])} {ms(r['explicit_disjoint_touch_s'])} "
                f"{r['vertices']:>6} | "
                f"{r['ratio_total']:6.0f} {r['ratio_checks']:6.1f}"
            )
        else:
            expl = f"{'(not finished in ' + str(int(timeout)) + ' s)':>56} | {'-':>6} {'-':>6}"
        print(f"{lazy} | {expl} {r['paths']}")
    print(
        "times in ms (medians of --repeats runs); lazy | explicit. far / near / sep / touch: "
        "disjointness from an obstacle:\na box far away / a box around the nominal state / a "
        "thin simplex just beyond the set / the simplex touching it. LP*: the\ntouching check "
        "by the LP alone (cheap tests skipped: the worst case). path: the test that decided "
        "far/near/sep/touch\n(P = facet prefilter, W = witness point, G = separation search, "
        "L = LP). ratio = explicit / lazy for build + subset + LP*;\nchecks = the same for "
        "subset + LP* only (the explicit set already built; explicit disjointness is one LP)."
    )
    for name, note in notes.items():
        print(
            f"{name}: explicit finished {note['explicit_steps_finished']} of {L_MAX} steps"
            + (f" (killed after {timeout:.0f} s)" if note["explicit_timed_out"] else "")
        )


if __name__ == "__main__":
    raise SystemExit(main())
