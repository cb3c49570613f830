"""Why the paper's Section 6 numbers cannot work as printed, and what can (paper.md, errata 1, 6-8).

Per axis, the ZOH double integrator (dt = 0.5) is A = [[1, 0.5], [0, 1]], B = [[0.125],
[0.5]]; the 4-D problem is two copies of it, and every set below is a box per axis, so the
numbers are exact (support functions of boxes under linear maps).

Tables:

1. the disturbance part of (14), sum_{l'<l} A^l' W, position half-width after a hold of l
   steps, for the printed W (0.1) and the W that ltlcomm's example uses;
2. spectral radii of A^L + Gamma_L K for hold lengths L, for the printed K (53), -K53,
   one-step LQR gains and the held LQR gain of ltlcomm's example;
3. a transition like the paper's (M = 10 communications, k_M = 78 steps: holds 8,8,8,8,8,
   8,8,8,7,7) from a whole region R_i x {|v| <= v0}: the half-widths of the uncertain set
   at arrival and the largest one along the way, for each gain and W. Arrival needs
   position half-width <= 0.5 (a 1x1 region) and velocity half-width <= v0 (the next
   transition's initial set); the corridors need the largest position half-width below
   their clearance.
4. the same for holds of one length L repeated (about 80 steps): which hold lengths a gain
   can use at all. Rates below rho_bar = 0.1 need mean holds above 10 (M / k_M >= 1 / L_max).

Run: .venv/bin/python bench/paper_feasibility.py   (about a second; deterministic, no seed)
"""

from __future__ import annotations

import json
import platform
import sys
import time
from pathlib import Path

import numpy as np

from ltlcomm.dynamics import LinearSystem, dlqr, held_dlqr, held_spectral_radii

DT = 0.5
W_PAPER = 0.1
W_OURS = 0.004
V0 = 0.2  # velocity half-width of the initial sets R_i x {|v| <= V0}
HOLDS = (8, 8, 8, 8, 8, 8, 8, 8, 7, 7)  # M = 10, k_M = 78 as in Fig. 3(b)


def axis_system() -> tuple[np.ndarray, np.ndarray]:
    sys4 = LinearSystem.from_continuous(
        np.block([[np.zeros((2, 2)), np.eye(2)], [np.zeros((2, 2)), np.zeros((2, 2))]]),
        np.vstack([np.zeros((2, 2)), np.eye(2)]),
        dt=DT,
    )
    idx = [0, 2]  # x_pos1, x_vel1
    return sys4.A[np.ix_(idx, idx)], sys4.B[np.ix_(idx, [0])]


def gains(A: np.ndarray, B: np.ndarray) -> dict[str, np.ndarray]:
    k53 = np.array([[0.004, 0.139]])  # (53), per axis
    return {
        "K (53) as printed": k53,
        "-K (53)": -k53,
        "LQR Q=I, R=1": dlqr(A, B, np.eye(2), [[1.0]]),
        "LQR Q=I, R=0.1": dlqr(A, B, np.eye(2), [[0.1]]),
        "held LQR L=8": held_dlqr(A, B, 8, np.eye(2), [[1.0]]),
        "held LQR L=13 (ours)": held_dlqr(A, B, 13, np.diag([1.0, 10.0]), [[1.0]]),
        "held LQR L=20": held_dlqr(A, B, 20, np.eye(2), [[1.0]]),
    }


def disturbance_halfwidth(A: np.ndarray, l: int, w: float) -> float:
    """Position half-width of sum_{l'=0}^{l-1} A^l' W, W = [-w, w]^2 per axis."""
    return float(sum(np.abs(np.linalg.matrix_power(A, j)[0]).sum() * w for j in range(l)))


def transition_widths(
    A: np.ndarray, B: np.ndarray, K: np.ndarray, w: float, holds=HOLDS, r0=(0.5, V0)
) -> tuple[np.ndarray, np.ndarray]:
    """(arrival half-widths, largest half-widths along the way), per coordinate (pos, vel).

    The set is c + Phi (X0 - c) + sum_j G_j W (generator form); its half-width in
    coordinate i is sum |Phi[i]| r0 + sum_j |G_j[i]| w.
    """
    Phi = np.eye(2)
    Gs: list[np.ndarray] = []
    largest = np.abs(Phi) @ np.asarray(r0)
    for L in holds:
        start = Phi.copy()
        starts_G = [G.copy() for G in Gs]
        for l in range(1, L + 1):
            Al = np.linalg.matrix_power(A, l)
            Gam = sum(np.linalg.matrix_power(A, j) for j in range(l)) @ B
            M = Al + Gam @ K
            Phi = M @ start
            Gs = [M @ G for G in starts_G] + [np.linalg.matrix_power(A, j) for j in range(l)]
            width = np.abs(Phi) @ np.asarray(r0) + sum(np.abs(G).sum(axis=1) for G in Gs) * w
            largest = np.maximum(largest, width)
    final = np.abs(Phi) @ np.asarray(r0) + sum(np.abs(G).sum(axis=1) for G in Gs) * w
    return final, largest


def main() -> dict:
    t0 = time.perf_counter()
    A, B = axis_system()
    out: dict = {
        "machine": platform.platform(),
        "python": sys.version.split()[0],
        "numpy": np.__version__,
        "seed": None,
        "A": A.tolist(),
        "B": B.ravel().tolist(),
    }
    print("1. disturbance part of (14): position half-width after a hold of l steps")
    print(
        f"{'l':>3} {'W=0.1 (paper)':>14} {'W=0.004 (ours)':>15}  closed form 0.1 l + 0.025 l (l-1)"
    )
    rows = []
    for l in (1, 2, 4, 8, 10, 16, 20):
        a, b = disturbance_halfwidth(A, l, W_PAPER), disturbance_halfwidth(A, l, W_OURS)
        rows.append({"l": l, "paper": a, "ours": b})
        print(f"{l:>3} {a:>14.4f} {b:>15.4f}  {0.1 * l + 0.025 * l * (l - 1):.4f}")
    out["disturbance_halfwidth"] = rows

    Ls = (1, 2, 3, 4, 6, 8, 10, 12, 16, 20)
    print("\n2. spectral radius of A^L + Gamma_L K (stable < 1)")
    print(f"{'gain':<22} {'K per axis':<20}" + "".join(f"{'L=' + str(L):>7}" for L in Ls))
    out["spectral_radii"] = {}
    G = gains(A, B)
    for name, K in G.items():
        radii = held_spectral_radii(A, B, K, 20)
        out["spectral_radii"][name] = {"K": K.ravel().tolist(), "radii": radii.tolist()}
        ks = f"[{K[0, 0]:.4f}, {K[0, 1]:.4f}]"
        print(f"{name:<22} {ks:<20}" + "".join(f"{radii[L - 1]:>7.3f}" for L in Ls))

    print(
        f"\n3. a transition with holds {HOLDS} (M = 10, k_M = {sum(HOLDS)}) from R_i x "
        f"{{|v| <= {V0}}}: half-widths (position, velocity)"
    )
    print(
        f"{'gain':<22} {'W':>6} {'arrival pos':>12} {'arrival vel':>12} {'max pos':>9}  feasible?"
    )
    out["transition"] = []
    for name in ("-K (53)", "LQR Q=I, R=1", "held LQR L=8", "held LQR L=13 (ours)"):
        for w in (0.1, 0.02, 0.01, 0.004, 0.001, 0.0):
            final, largest = transition_widths(A, B, G[name], w)
            ok = final[0] <= 0.5 and final[1] <= V0 and largest[0] < 1.0
            out["transition"].append(
                {
                    "gain": name,
                    "W": w,
                    "arrival": final.tolist(),
                    "largest": largest.tolist(),
                    "feasible": bool(ok),
                }
            )
            print(
                f"{name:<22} {w:>6} {final[0]:>12.3f} {final[1]:>12.3f} {largest[0]:>9.3f}  "
                f"{'yes' if ok else 'no'}"
            )
    print(
        "\n4. holds of one length L repeated for about 80 steps: arrival half-widths relative "
        f"to the initial set (0.5, {V0}), max(pos / 0.5, vel / {V0}); below 1 = the set "
        "shrinks into a region-sized target. A rate below rho_bar = 0.1 needs mean holds > 10."
    )
    Ls4 = (1, 4, 8, 10, 11, 12, 13, 14, 16, 20)
    print(f"{'gain':<22}" + "".join(f"{'L=' + str(L):>7}" for L in Ls4))
    out["contraction"] = {}
    for name in ("-K (53)", "held LQR L=8", "held LQR L=13 (ours)", "held LQR L=20"):
        row = []
        for L in Ls4:
            final, _ = transition_widths(A, B, G[name], W_OURS, holds=(L,) * max(1, 80 // L))
            row.append(float(max(final[0] / 0.5, final[1] / V0)))
        out["contraction"][name] = dict(zip(map(str, Ls4), row, strict=True))
        print(f"{name:<22}" + "".join(f"{v:>7.2f}" if v < 100 else f"{v:>7.0e}" for v in row))
    out["seconds"] = time.perf_counter() - t0
    path = Path(__file__).parent / "results" / "paper_feasibility.json"
    path.parent.mkdir(exist_ok=True)
    path.write_text(json.dumps(out, indent=1))
    print(f"\nsaved {path} ({out['seconds']:.2f} s)")
    return out


if __name__ == "__main__":
    main()
