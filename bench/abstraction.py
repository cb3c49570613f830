"""Benchmarks of building the transition system T (issue 6, the paper's Section 6 and Fig. 6).

Part 1, "paper": the paper-like example examples/paper.toml (the double integrator of
Section 6 with the deviations documented there): the wall time to build T for all 12
ordered pairs with 2 worker processes, using ltlcomm's lazy uncertain sets (support
functions, one LP or closed form per facet), against the same build with explicit uncertain
sets (vertex enumeration of every Minkowski sum, as MPT/TuLiP-style tools do) as the
baseline, in the same run. The paper reports 4398 s in MATLAB; the targets are < 10 s and
a ratio >= 20. The explicit baseline is too slow for the file's N_max = 500 (one pair ran
past 900 s), so the comparison runs both representations on all 12 pairs at a smaller
N_max (--baseline-n-max, default 10; the ratio then understates the one at N_max = 500, as
explicit sets grow with the depth of the tree), each build in a child process with
checkpoints and a wall-clock limit (--baseline-limit, default 300 s): if the explicit build
hits the limit, the pairs it finished are compared one by one and the whole-build ratio is
reported as a lower bound.

Part 2, "sweep": the paper's Fig. 6 setting. For n = 5, 10, 15, 20 and N_I = 2, 4, 6
regions: m = 5 inputs, A and B with entries drawn uniformly from [0, 1], X = {||x||_inf <=
15}, regions full-dimensional simplices (n + 1 vertices) in X, T built for all N_I (N_I - 1)
ordered pairs (2 workers), each pair starting from the WHOLE source region (X_0 = R_i, as in
the paper). The time to build T is measured per setting, with the number of pairs found and
the tree nodes grown, saved as a table and as a plot like Fig. 6. Target: the whole sweep
under 10 minutes.

Taken literally, the setting finds no transition at all (an earlier version of this sweep
found 0 in every setting), for reasons measured on n = 5, N_I = 2 and n = 10, 20:

- Simplices drawn at random have tiny inradius (Chebyshev radii 0.33 and 0.016 at n = 5,
  the earlier draw), smaller than the uncertain set can ever become (W alone adds
  sum_l A^l W), so FindTraj (18) (last set INSIDE R_j) cannot hold.
- A random positive A has a Perron eigenvalue about n/2 and its other eigenvalues about
  sqrt(n/12); scaled to spectral radius 1 it is close to the rank-one v w^T (other
  eigenvalues ~0.26 at n = 5, ~0.13 at n = 20). With m = 5 inputs the held dynamics then
  steer the nominal state only near a (m + 1)-dimensional subspace: reaching the centre
  of a region placed at random in X takes least-squares inputs of norm ~100 or more, and
  the trees never came near the targets (minimal distance 13-29 at n = 10, 20).
- Goal-biased sampling (RRTParams.goal_bias) draws by rejection from the target's
  bounding box; a simplex fills ~2% of it at n = 5 but ~5e-6 at n = 10 (measured: 7 of 11
  goal draws failed with 200000 tries each), so for n >= 10 the draws fail ("no free
  sample") and cost max_sample_tries = 1000 tries each.

The choices that make the sweep meaningful (all deviations from the paper's words):

- A is rescaled to spectral radius 1 (a raw positive A blows any set up within a step;
  radius 1 is the neutral open loop of the paper's double integrator).
- K = held_dlqr(A, B, 3, I, I), the LQR gain of the 3-step held system; the held closed
  loops A^L + Gamma_L K contract for L = 1..L_max = 5 (the table reports max_L of their
  spectral radii). A larger state weight (Q = 100) changed nothing measurable.
- Regions are REGULAR simplices of inradius r = min(1.5, 15 / n) (circumradius n r <= 15),
  randomly rotated, instead of arbitrary random simplices: a guaranteed inradius, so the
  contracted set can fit inside. (r = 1 vs 1.5 at n = 10, N_I = 6: 4 vs 10 of 30 found.)
- The regions are placed where the system can go: their centres lie in U = range(Gamma_3)
  intersected with the orthogonal complement of the left Perron vector w (A^3 nearly
  annihilates w^perp, so one 3-step hold steers from any point of U to any other with a
  moderate input). The first simplex gets a random centre in U and a random rotation that
  maps the normals of 4 of its facets into U; every further region is the mirror image of
  an earlier region across one of those facets, pushed out by a gap of 2 along the normal,
  kept when it lies in X and meets no earlier region (one LP per pair). Regular simplices
  drawn independently must be ~0.8 n r apart to be disjoint (measured), which put the
  targets out of the trees' reach; mirror images are 2 r + gap apart.
- W = {||w||_inf <= 0.01}; RRT: L_max = 5, N_max = 500, sampling "near" with sample_radius
  2 (uniform far samples make IfClose pick L_max, and such long holds are mostly
  infeasible).
- RRT settings "direct" (--rrt direct, the default since issue 12): goal_bias 0.2 at
  every n with goal_sampling "direct" (the goal samples drawn uniformly in the target
  simplex by Dirichlet weights over its vertices, so goal bias works at any n);
  prune_unreachable (an extension whose root path already fails IfReachable (24) is
  rejected: with X_0 = R_i as large as the target and only a gap of 2 between them,
  early sets meet both regions, and without pruning those dead nodes attracted
  FindNearest until every candidate failed (24) — measured at n = 10, N_I = 2: 80 of 80
  candidates failed (24) for r1 -> r2 without pruning, found with it); stop_when_found
  (each pair stops at its first certified trajectory, instead of the paper's full N_max
  run and least-M/k_M choice).
- RRT settings "baseline" (--rrt baseline, the previous sweep): goal_bias 0.2 at n = 5
  only (rejection sampling of the target's bounding box works there; at n = 5, N_I = 6,
  r = 2: 26 of 30 found with it, 1 of 30 without) and 0 above, stop_when_found False,
  no pruning: 74 of 176 pairs found, 338 s.

The literal generator (--regions-kind literal or both): random simplices, n + 1 vertices
uniform in a box of side 6 placed at random in X, kept when full-dimensional and disjoint
from the earlier ones; the misses are reported per category (initial set infeasible;
target inradius below W's, so FindTraj (18) cannot hold; no node reached the target set;
candidates failed (24) or the re-check) with the rejection counts summed over the pairs.

Run:  .venv/bin/python bench/abstraction.py [--part paper|sweep|all] [--jobs 2] [--seed 0]
      [--rrt direct|baseline] [--regions-kind layout|literal|both] [--limit 600]
Results: bench/results/abstraction.json, bench/results/abstraction_sweep.csv (layout,
direct), abstraction_sweep_<regions>_<rrt>.csv (the others), abstraction_fig6.png.
"""

from __future__ import annotations

import argparse
import copy
import csv
import json
import os
import platform
import sys
import time
import tomllib
from pathlib import Path
from typing import Any

import numpy as np

LOAD_START = round(os.getloadavg()[0], 2)
ROOT = Path(__file__).resolve().parents[1]
RESULTS = ROOT / "bench" / "results"
sys.path.insert(0, str(ROOT))

from ltlcomm.abstraction import build_transition_system  # noqa: E402
from ltlcomm.dynamics import held_spectral_radii  # noqa: E402
from ltlcomm.problem import Problem  # noqa: E402


def machine() -> dict[str, Any]:
    import scipy

    import ltlcomm

    return {
        "platform": platform.platform(),
        "processor": platform.processor() or platform.machine(),
        "cpu_count": os.cpu_count(),
        "python": sys.version.split()[0],
        "numpy": np.__version__,
        "scipy": scipy.__version__,
        "ltlcomm": ltlcomm.__version__,
    }


def table(rows: list[dict[str, Any]], columns: list[str]) -> str:
    cells = [[str(r[c]) for c in columns] for r in rows]
    widths = [max(len(c), *(len(row[i]) for row in cells)) for i, c in enumerate(columns)]
    lines = ["  ".join(c.rjust(w) for c, w in zip(columns, widths, strict=True))]
    lines += ["  ".join(v.rjust(w) for v, w in zip(row, widths, strict=True)) for row in cells]
    return "\n".join(lines)


def timed_build(problem: Problem, jobs: int, seed: int) -> tuple[float, Any, Any]:
    start = time.perf_counter()
    ts, report = build_transition_system(problem, jobs=jobs, seed=seed)
    return time.perf_counter() - start, ts, report


# --- part 1 ----------------------------------------------------------------------------


def paper(jobs: int, seed: int, baseline_n_max: int | None, limit: float) -> dict[str, Any]:
    path = ROOT / "examples" / "paper.toml"
    data = tomllib.loads(path.read_text())
    n_max = int(data.get("rrt", {}).get("N_max", 500))
    full = Problem.from_dict(data, source=str(path))
    t_full, _, rep_full = timed_build(full, jobs, seed)
    print(f"Part 1: {path.relative_to(ROOT)}, {jobs} workers, seed {seed}, N_max = {n_max}")
    print(rep_full.table())
    print(f"build of T with lazy sets: {t_full:.2f} s (target < 10 s; the paper: 4398 s)")
    print()

    # The baseline: the same build with explicit sets. At the file's N_max one pair alone
    # ran past 900 s (measured), so by default both representations are compared at a
    # smaller N_max, all 12 pairs, same workers and seeds. Explicit sets get more vertices
    # deeper in the tree while lazy sets cost the same per node, so the ratio at a small
    # N_max understates the ratio at the file's N_max.
    b_n_max = n_max if baseline_n_max is None else baseline_n_max
    rows = []
    results = {}
    for sets in ("lazy", "explicit"):
        d = copy.deepcopy(data)
        d.setdefault("rrt", {}).update({"sets": sets, "N_max": b_n_max})
        results[sets] = limited_build(d, jobs, seed, limit)
        t, pairs, complete = results[sets]
        rows.append(
            {
                "uncertain sets": sets,
                "N_max": b_n_max,
                "pairs done": f"{len(pairs)}/12",
                "found": sum(p["found"] for p in pairs),
                "nodes": sum(p["stats"].get("nodes", 0) for p in pairs),
                "time [s]": f"{t:.2f}" if complete else f"> {t:.0f} (stopped)",
                "sum of pair times [s]": f"{sum(p['seconds'] for p in pairs):.2f}",
            }
        )
    (t_lazy, p_lazy, _), (t_expl, p_expl, expl_complete) = results["lazy"], results["explicit"]
    by_pair = {(p["source"], p["target"]): p for p in p_lazy}
    per_pair = [
        {
            "pair": f"{p['source']}->{p['target']}",
            "lazy [s]": round(by_pair[(p["source"], p["target"])]["seconds"], 3),
            "explicit [s]": round(p["seconds"], 3),
            "ratio": round(p["seconds"] / by_pair[(p["source"], p["target"])]["seconds"], 1),
            "same answer": (p["found"], p["communications"], p["steps"], p["stats"]["nodes"])
            == (
                by_pair[(p["source"], p["target"])]["found"],
                by_pair[(p["source"], p["target"])]["communications"],
                by_pair[(p["source"], p["target"])]["steps"],
                by_pair[(p["source"], p["target"])]["stats"]["nodes"],
            ),
        }
        for p in p_expl
    ]
    ratio = t_expl / t_lazy
    print(
        f"baseline: the same build with explicit (vertex-enumerated) uncertain sets, "
        f"N_max = {b_n_max}, {jobs} workers, wall-clock limit {limit:.0f} s"
    )
    print(table(rows, list(rows[0])))
    if per_pair:
        print("pairs the explicit build finished (worker time per pair):")
        print(table(per_pair, list(per_pair[0])))
    bound = "" if expl_complete else "at least "
    print(f"ratio explicit / lazy (whole build): {bound}{ratio:.1f}x (target >= 20x)")
    return {
        "problem": str(path.relative_to(ROOT)),
        "jobs": jobs,
        "seed": seed,
        "N_max": n_max,
        "lazy_full_seconds": t_full,
        "lazy_full_pairs": rep_full.to_dict()["pairs"],
        "baseline_N_max": b_n_max,
        "baseline_limit_seconds": limit,
        "baseline_lazy_seconds": t_lazy,
        "baseline_explicit_seconds": t_expl,
        "baseline_explicit_complete": expl_complete,
        "ratio": ratio,
        "ratio_is_lower_bound": not expl_complete,
        "rows": rows,
        "per_pair": per_pair,
    }


_WORKER = """
import json, sys
from ltlcomm.abstraction import build_transition_system
from ltlcomm.problem import Problem
data, jobs, seed, ck = json.loads(sys.stdin.read())
build_transition_system(Problem.from_dict(data), jobs=jobs, seed=seed, checkpoint_dir=ck)
"""


def limited_build(
    data: dict[str, Any], jobs: int, seed: int, limit: float
) -> tuple[float, list[dict[str, Any]], bool]:
    """Build T in a child process (own process group) with checkpoints; stop it after
    ``limit`` seconds. Returns (wall time, the finished pairs' results, finished?)."""
    import signal
    import subprocess
    import tempfile

    with tempfile.TemporaryDirectory() as ck:
        start = time.perf_counter()
        proc = subprocess.Popen(
            [sys.executable, "-c", _WORKER],
            stdin=subprocess.PIPE,
            start_new_session=True,
            text=True,
        )
        assert proc.stdin is not None
        proc.stdin.write(json.dumps([data, jobs, seed, ck]))
        proc.stdin.close()
        try:
            proc.wait(timeout=limit)
            complete = proc.returncode == 0
            if not complete:
                raise RuntimeError(f"the baseline build failed (exit code {proc.returncode})")
        except subprocess.TimeoutExpired:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.wait()
            complete = False
        elapsed = time.perf_counter() - start
        pairs = [json.loads(p.read_text())["result"] for p in sorted(Path(ck).glob("pair-*"))]
    return elapsed, pairs, complete


# --- part 2 ----------------------------------------------------------------------------

HOLD = 3  # the hold length the gain is designed for (held_dlqr) and the layout uses
MAX_INRADIUS = 1.5  # the simplices' inradius: r = min(MAX_INRADIUS, 15 / n) (circumradius n r)
GAP = 2.0  # the gap between a region and its mirror image (closed-disjoint regions)
SAMPLE_RADIUS = 2.0  # RRTParams.sample_radius ("near" sampling)
GOAL_BIAS_MAX_N = 5  # goal_bias = GOAL_BIAS for n <= this, else 0 (see the docstring)
GOAL_BIAS = 0.2
W_RADIUS = 0.01  # W = {||w||_inf <= W_RADIUS}
LITERAL_SIDE = 6.0  # the literal generator: vertices uniform in a random box of this side

#: RRT settings of the sweep (problem-file [rrt] keys). "direct" (default): goal-biased
#: samples drawn directly in the target simplex (Dirichlet weights over its vertices) at
#: every n, extensions that already fail IfReachable (24) pruned, and each pair stops at
#: its first certified trajectory. "baseline": the previous sweep's settings (rejection
#: sampling of the target's bounding box, so goal bias only at n <= 5; every pair runs
#: the full N_max; nothing pruned).
RRT_CONFIGS: dict[str, dict[str, Any]] = {
    "direct": {
        "sampling": "near",
        "sample_radius": SAMPLE_RADIUS,
        "goal_bias": GOAL_BIAS,
        "goal_sampling": "direct",
        "prune_unreachable": True,
        "stop_when_found": True,
    },
    "baseline": {
        "sampling": "near",
        "sample_radius": SAMPLE_RADIUS,
        "goal_sampling": "box",
        "prune_unreachable": False,
        "stop_when_found": False,
    },
}


def inradius(n: int) -> float:
    """The regions' inradius: the largest up to MAX_INRADIUS whose circumradius fits X."""
    return min(MAX_INRADIUS, 15.0 / n)


def goal_bias(n: int, config: str = "baseline") -> float:
    if "goal_bias" in RRT_CONFIGS[config]:
        return float(RRT_CONFIGS[config]["goal_bias"])
    return GOAL_BIAS if n <= GOAL_BIAS_MAX_N else 0.0


def regular_simplex(n: int, r: float) -> np.ndarray:
    """The n + 1 vertices (rows) of a regular simplex of inradius ``r`` centred at 0."""
    E = np.eye(n + 1) - 1.0 / (n + 1)
    S = E @ np.linalg.svd(E)[0][:, :n]  # the centred standard simplex in its hyperplane
    return S * (r * n / np.linalg.norm(S[0]))  # circumradius n r <=> inradius r


def facets(V: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Outward unit normals ``a_k`` and offsets ``b_k`` of a simplex; facet k is opposite
    vertex k."""
    rows, offs = [], []
    for k in range(V.shape[0]):
        P = np.delete(V, k, axis=0)
        a = np.linalg.svd(P[1:] - P[0])[2][-1]
        if a @ (V[k] - P[0]) > 0:
            a = -a
        rows.append(a)
        offs.append(a @ P[0])
    return np.array(rows), np.array(offs)


def intersect(V1: np.ndarray, V2: np.ndarray) -> bool:
    """Whether two simplices (vertex rows) meet (closed), by one linear program."""
    from scipy.optimize import linprog

    (A1, b1), (A2, b2) = facets(V1), facets(V2)
    n = V1.shape[1]
    res = linprog(
        np.zeros(n),
        A_ub=np.vstack([A1, A2]),
        b_ub=np.concatenate([b1, b2]),
        bounds=[(None, None)] * n,
        method="highs",
    )
    return bool(res.status == 0)


def steerable_subspace(A: np.ndarray, B: np.ndarray) -> np.ndarray:
    """An orthonormal basis (columns) of U = range(Gamma_3) intersected with w^perp.

    ``w`` is the left Perron vector of A. A random positive A scaled to spectral radius 1
    is close to the rank-one ``v w^T`` (its other eigenvalues are about sqrt(n/12) / (n/2)
    of the Perron one, 0.13 at n = 20), so ``A^3`` nearly annihilates ``w^perp`` and one
    3-step hold ``x+ = A^3 x + Gamma_3 u`` reaches any point of U from any point of U
    with a moderate input; a generic point of X, by contrast, needs inputs of size ~100.
    """
    from ltlcomm.dynamics import held_matrices

    _, G = held_matrices(A, B, HOLD)
    ev, evec = np.linalg.eig(A.T)
    w = np.real(evec[:, int(np.argmax(np.abs(ev)))])
    Ub = np.linalg.svd(G, full_matrices=False)[0]  # range(Gamma_3), m = 5 columns
    wp = Ub.T @ w
    proj = np.eye(Ub.shape[1]) - np.outer(wp, wp) / (wp @ wp)
    return Ub @ np.linalg.svd(proj)[0][:, : Ub.shape[1] - 1]


def simplex_layout(
    n: int, n_regions: int, A: np.ndarray, B: np.ndarray, rng: np.random.Generator
) -> list[np.ndarray]:
    """Regular simplices of inradius r, closed-disjoint, inside X, centres in U.

    The first simplex gets a random rotation that puts the normals of its facets
    1..4 into U (the other n - 4 directions random) and a random centre in U; every
    further region is the mirror image of an earlier one across one of those facets
    (whose normals stay in U under the reflections), pushed out by GAP along the normal,
    accepted when it lies in X and meets no earlier region (checked by LP).
    """
    r = inradius(n)
    Ub = steerable_subspace(A, B)
    k_u = Ub.shape[1]  # 4
    S0 = regular_simplex(n, r)
    normals = -S0[1 : k_u + 1] / np.linalg.norm(S0[1 : k_u + 1], axis=1, keepdims=True)
    Nb = np.linalg.svd(normals.T, full_matrices=True)[0]  # first k_u columns span them
    frame = Ub @ np.linalg.qr(rng.standard_normal((k_u, k_u)))[0]
    Q = np.linalg.qr(np.column_stack([frame, rng.standard_normal((n, n - k_u))]))[0]
    rotation = Q @ Nb.T  # maps span(normals) onto U
    center = Ub @ rng.uniform(-1.0, 1.0, k_u)
    regions = [center + S0 @ rotation.T]
    for _ in range(10000):
        if len(regions) == n_regions:
            return regions
        parent = regions[int(rng.integers(len(regions)))]
        k = 1 + int(rng.integers(k_u))  # one of the facets whose normal lies in U
        a, b = facets(parent)
        R = parent - 2 * np.outer(parent @ a[k] - b[k], a[k]) + GAP * a[k]
        if np.max(np.abs(R)) <= 15.0 and not any(intersect(R, P) for P in regions):
            regions.append(R)
    raise RuntimeError(f"no layout of {n_regions} disjoint simplices found for n = {n}")


def literal_simplices(n: int, n_regions: int, rng: np.random.Generator) -> list[np.ndarray]:
    """The paper's words taken literally: random full-dimensional simplices in X.

    Each simplex has n + 1 vertices drawn uniformly in a box of side LITERAL_SIDE placed
    uniformly at random in X = [-15, 15]^n; it is kept when it is full-dimensional
    (inradius > 1e-6) and meets no earlier region (one LP per pair).
    """
    regions: list[np.ndarray] = []
    for _ in range(10000):
        if len(regions) == n_regions:
            return regions
        lo = rng.uniform(-15.0, 15.0 - LITERAL_SIDE, n)
        V = lo + rng.uniform(0.0, LITERAL_SIDE, (n + 1, n))
        if abs(np.linalg.det(V[1:] - V[0])) < 1e-9:
            continue
        if not any(intersect(V, P) for P in regions):
            regions.append(V)
    raise RuntimeError(f"no {n_regions} disjoint random simplices found for n = {n}")


def simplex_inradius(V: np.ndarray) -> float:
    """The inradius of the simplex with vertex rows V (n + 1 facets, Chebyshev radius)."""
    from scipy.optimize import linprog

    A, b = facets(V)
    n = V.shape[1]
    c = np.zeros(n + 1)
    c[-1] = -1.0
    res = linprog(
        c,
        A_ub=np.hstack([A, np.ones((n + 1, 1))]),
        b_ub=b,
        bounds=[(None, None)] * n + [(0, None)],
        method="highs",
    )
    return float(res.x[-1])


def random_problem_data(
    n: int,
    n_regions: int,
    rng: np.random.Generator,
    *,
    m: int = 5,
    n_max: int,
    l_max: int,
    regions_kind: str = "layout",
    config: str = "baseline",
) -> dict[str, Any]:
    """The Fig. 6 setting for one (n, N_I), as problem-file data."""
    A0 = rng.uniform(0, 1, size=(n, n))
    A = A0 / max(abs(np.linalg.eigvals(A0)))
    B = rng.uniform(0, 1, size=(n, m))
    if regions_kind == "literal":
        vertices = literal_simplices(n, n_regions, rng)
    else:
        vertices = simplex_layout(n, n_regions, A, B, rng)
    regions = [{"name": f"r{i + 1}", "vertices": V.tolist()} for i, V in enumerate(vertices)]
    return {
        "name": f"fig6-n{n}-N{n_regions}",
        "system": {"time": "discrete", "A": A.tolist(), "B": B.tolist()},
        "disturbance": {"radius": W_RADIUS},
        "constraints": {"state": {"radius": 15.0}},
        "regions": regions,
        "initial": {"region": "r1", "x0": vertices[0].mean(axis=0).tolist()},
        "gain": {"method": "held_dlqr", "hold": HOLD, "Q": 1.0, "R": 1.0},
        "rrt": {
            "L_max": l_max,
            "N_max": n_max,
            **RRT_CONFIGS[config],
            "goal_bias": goal_bias(n, config),
            "seed": 0,
        },
    }


def load_problem(data: dict[str, Any]) -> Problem:
    """``Problem.from_dict(data)`` (its [rrt] keys are RRTParams' fields)."""
    return Problem.from_dict(data)


def miss_category(pair: Any, inradii: dict[str, float]) -> str:
    """Why a pair found no transition, from its statistics (and the target's size: a
    target whose inradius is below W's cannot hold any uncertain set, FindTraj (18))."""
    st = pair.stats
    if not st.get("iterations"):
        return "initial set infeasible"
    if inradii[pair.target] <= W_RADIUS:
        return "target inradius <= W's (FindTraj (18) impossible)"
    if not st.get("candidates"):
        return "no node reached the target set"
    return "candidates failed IfReachable (24) or the re-check"


def sweep(
    jobs: int,
    seed: int,
    dims: list[int],
    counts: list[int],
    n_max: int,
    l_max: int,
    *,
    regions_kind: str = "layout",
    config: str = "direct",
    limit: float = 600.0,
) -> dict[str, Any]:
    rrt = RRT_CONFIGS[config]
    if regions_kind == "literal":
        layout = (
            "regions LITERAL: random simplices, vertices uniform in a random box of side "
            f"{LITERAL_SIDE} in X, disjoint"
        )
    else:
        layout = (
            f"regions regular simplices of inradius min({MAX_INRADIUS}, 15/n), randomly "
            "rotated, centred in U = range(Gamma_3) and w^perp (the states one 3-step hold "
            f"steers between), laid out as mirror images across facets with normals in U, gap {GAP}"
        )
    if "goal_bias" in rrt:
        bias = f"goal_bias {rrt['goal_bias']:g} at every n"
    else:
        bias = f"goal_bias {GOAL_BIAS:g} for n <= {GOAL_BIAS_MAX_N} else 0"
    options = ", ".join(f"{k} = {v}" for k, v in rrt.items() if k != "goal_bias")
    print(
        "Part 2: the Fig. 6 setting (m = 5, A, B entries in [0, 1], X = {||x||_inf <= 15}, "
        "regions full-dimensional simplices).\n"
        "Deviations (see the module docstring): A scaled to spectral radius 1; "
        f"K = held_dlqr(A, B, 3, I, I); {layout}; X_0 = the whole source region; "
        f"W = {{||w||_inf <= {W_RADIUS}}}; RRT ({config!r}): L_max = {l_max}, "
        f"N_max = {n_max}, {options}, {bias}; no new setting starts after {limit:.0f} s.",
        flush=True,
    )
    rows: list[dict[str, Any]] = []
    misses: dict[str, dict[str, int]] = {}
    miss_pairs: dict[str, int] = {}
    total_start = time.perf_counter()
    for n in dims:
        for n_regions in counts:
            if time.perf_counter() - total_start > limit:
                print(f"time limit {limit:.0f} s reached: n = {n}, N_I = {n_regions} not run")
                continue
            rng = np.random.default_rng([seed, n, n_regions])
            data = random_problem_data(
                n,
                n_regions,
                rng,
                n_max=n_max,
                l_max=l_max,
                regions_kind=regions_kind,
                config=config,
            )
            problem = load_problem(data)
            t, _, rep = timed_build(problem, jobs, seed)
            radii = held_spectral_radii(problem.system.A, problem.system.B, problem.K, l_max)
            inradii = {
                r["name"]: simplex_inradius(np.array(r["vertices"])) for r in data["regions"]
            }
            radius = min(inradii.values())
            for pr in rep.pairs:
                if pr.found:
                    continue
                cat = miss_category(pr, inradii)
                miss_pairs[cat] = miss_pairs.get(cat, 0) + 1
                counts_ = misses.setdefault(cat, {})
                for reason, k in pr.stats.get("rejections", {}).items():
                    counts_[reason] = counts_.get(reason, 0) + int(k)
            rows.append(
                {
                    "n": n,
                    "N_I": n_regions,
                    "min inradius": round(radius, 3),
                    "goal_bias": goal_bias(n, config),
                    "max held radius": round(float(radii.max()), 3),
                    "pairs": len(rep.pairs),
                    "found": len(rep.found),
                    "found [%]": round(100.0 * len(rep.found) / len(rep.pairs), 1),
                    "nodes": rep.nodes,
                    "time [s]": round(t, 2),
                }
            )
            print(
                table(rows[-1:], list(rows[-1])).splitlines()[-1]
                if len(rows) > 1
                else table(rows, list(rows[0])),
                flush=True,
            )
    total = time.perf_counter() - total_start
    print(table(rows, list(rows[0])))
    per_n = {
        n: (
            sum(r["found"] for r in rows if r["n"] == n),
            sum(r["pairs"] for r in rows if r["n"] == n),
        )
        for n in dims
    }
    print(
        "found per n: "
        + ", ".join(
            f"n = {n}: {f}/{p} ({100.0 * f / max(p, 1):.0f} %)" for n, (f, p) in per_n.items()
        )
    )
    print(
        f"whole sweep: {total:.1f} s (target < 600 s), N_max = {n_max}, L_max = {l_max}, "
        f"{jobs} workers, seed {seed}, load average before/after: {LOAD_START} / "
        f"{os.getloadavg()[0]:.1f}"
    )
    for cat, reasons in misses.items():
        top = ", ".join(f"{k}: {v}" for k, v in sorted(reasons.items(), key=lambda kv: -kv[1]))
        print(f"missed pairs, {cat}: {miss_pairs[cat]} pairs; rejections summed: {top or 'none'}")
    tag = "" if (regions_kind, config) == ("layout", "direct") else f"_{regions_kind}_{config}"
    if n_max != 500 or dims != [5, 10, 15, 20]:
        tag += f"_nmax{n_max}_n{'-'.join(map(str, dims))}"
    RESULTS.mkdir(parents=True, exist_ok=True)
    with (RESULTS / f"abstraction_sweep{tag}.csv").open("w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    if not tag:
        plot(rows, RESULTS / "abstraction_fig6.png", n_max)
    return {
        "rows": rows,
        "seconds": total,
        "misses": {c: {"pairs": miss_pairs[c], "rejections": r} for c, r in misses.items()},
        "regions": regions_kind,
        "config": config,
        "rrt": rrt,
        "N_max": n_max,
        "L_max": l_max,
        "jobs": jobs,
        "seed": seed,
        "load_average_start": LOAD_START,
        "load_average_end": round(os.getloadavg()[0], 2),
        "W_radius": W_RADIUS,
        "A_spectral_radius": 1.0,
        "m": 5,
        "hold": HOLD,
        "inradius": {str(n): inradius(n) for n in dims},
        "goal_bias": {str(n): goal_bias(n, config) for n in dims},
        "gap": GAP,
        "literal_side": LITERAL_SIDE,
    }


def plot(rows: list[dict[str, Any]], path: Path, n_max: int) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(5, 3.5))
    for n_regions, marker in zip(sorted({r["N_I"] for r in rows}), "os^D", strict=False):
        pts = sorted((r["n"], r["time [s]"]) for r in rows if r["N_I"] == n_regions)
        ax.plot(
            [p[0] for p in pts], [p[1] for p in pts], marker=marker, label=f"$N_I = {n_regions}$"
        )
    ax.set_xlabel("state dimension $n$")
    ax.set_ylabel("time to build T [s]")
    ax.set_title(f"Fig. 6 setting (m = 5, N_max = {n_max}, 2 workers)")
    ax.grid(True, alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--part", choices=["paper", "sweep", "all"], default="all")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--dims", type=int, nargs="+", default=[5, 10, 15, 20])
    ap.add_argument("--regions", type=int, nargs="+", default=[2, 4, 6])
    ap.add_argument("--n-max", type=int, default=500, help="N_max of the sweep")
    ap.add_argument("--l-max", type=int, default=5, help="L_max of the sweep")
    ap.add_argument(
        "--regions-kind",
        choices=["layout", "literal", "both"],
        default="layout",
        help="the sweep's regions: the steerable layout, the literal random simplices, or both",
    )
    ap.add_argument("--rrt", choices=sorted(RRT_CONFIGS), default="direct", help="RRT settings")
    ap.add_argument(
        "--limit", type=float, default=600.0, help="start no new sweep setting after this [s]"
    )
    ap.add_argument(
        "--baseline-limit",
        type=float,
        default=300.0,
        help="stop the explicit baseline build after this many seconds",
    )
    ap.add_argument(
        "--baseline-n-max",
        type=int,
        default=10,
        help="N_max of the lazy-vs-explicit comparison (0: the file's N_max)",
    )
    args = ap.parse_args()
    out_path = RESULTS / "abstraction.json"
    results: dict[str, Any] = json.loads(out_path.read_text()) if out_path.exists() else {}
    results["machine"] = machine()
    if args.part in ("paper", "all"):
        results["paper"] = paper(
            args.jobs, args.seed, args.baseline_n_max or None, args.baseline_limit
        )
        print()
    if args.part in ("sweep", "all"):
        kinds = ["layout", "literal"] if args.regions_kind == "both" else [args.regions_kind]
        for kind in kinds:
            key = (
                "sweep" if (kind, args.rrt) == ("layout", "direct") else f"sweep_{kind}_{args.rrt}"
            )
            if args.n_max != 500 or args.dims != [5, 10, 15, 20]:
                key += f"_nmax{args.n_max}_n{'-'.join(map(str, args.dims))}"
            results[key] = sweep(
                args.jobs,
                args.seed,
                args.dims,
                args.regions,
                args.n_max,
                args.l_max,
                regions_kind=kind,
                config=args.rrt,
                limit=args.limit,
            )
            print()
    RESULTS.mkdir(parents=True, exist_ok=True)
    out_path.write_text(json.dumps(results, indent=1) + "\n")
    print(f"saved {out_path.relative_to(ROOT)}")


if __name__ == "__main__":
    main()
