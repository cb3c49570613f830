"""Matplotlib helpers for runs, rates and trees (the paper's Fig. 3-5).

Each function takes ``ax=None`` (a new figure) and returns the Axes, like the rest of
:mod:`ltlcomm.plot`. They draw data that the control and reach layers compute; nothing here
computes anything the tests rely on.

Examples
--------
>>> import numpy as np
>>> from ltlcomm.control.figures import plot_rate
>>> ax = plot_rate({"run": np.array([1.0, 0.5, 0.2, 0.12, 0.11])}, rho_bar=0.1)
>>> [line.get_label() for line in ax.get_lines()]
['run', 'rho_bar = 0.1']
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
from numpy.typing import NDArray

__all__ = [
    "plot_inputs",
    "plot_nominal",
    "plot_rate",
    "plot_run",
    "plot_tree",
    "plot_uncertain_sets",
]


def _axes(ax: Any) -> Any:
    if ax is None:
        import matplotlib.pyplot as plt

        _, ax = plt.subplots()
    return ax


def plot_run(
    sim: Any,
    ax: Any = None,
    dims: tuple[int, int] = (0, 1),
    *,
    comm: bool = True,
    color: str = "tab:blue",
    **style: Any,
) -> Any:
    """Draw a simulated state trajectory; communication instants as red circles (Fig. 4(a))."""
    ax = _axes(ax)
    X = np.asarray(sim.states)
    ax.plot(X[:, dims[0]], X[:, dims[1]], color=color, **{"linewidth": 1.0, **style})
    if comm:
        k = np.asarray(sim.comm_times, dtype=int)
        ax.plot(
            X[k, dims[0]],
            X[k, dims[1]],
            "o",
            markersize=3,
            markerfacecolor="none",
            color="red",
            label="communication",
        )
    return ax


def plot_nominal(seg: Any, ax: Any = None, dims: tuple[int, int] = (0, 1)) -> Any:
    """Draw a nominal trajectory ``x̂_0..x̂_{k_M}``; red circles at ``x̂_{k_0..k_{M-1}}``
    (Fig. 3(b))."""
    ax = _axes(ax)
    X = np.asarray(seg.states)
    ax.plot(X[:, dims[0]], X[:, dims[1]], color="black", linewidth=1.5)
    k = np.asarray(seg.comm_times[:-1], dtype=int)
    ax.plot(X[k, dims[0]], X[k, dims[1]], "o", color="red", markerfacecolor="none")
    return ax


def plot_tree(tree: Any, system: Any, ax: Any = None, dims: tuple[int, int] = (0, 1)) -> Any:
    """Draw the edges of an RRT tree of Algorithm 1 (the nominal state along each hold)."""
    ax = _axes(ax)
    for i in range(1, int(tree.size)):
        xs = np.asarray(tree.segment(i, system))
        ax.plot(xs[:, dims[0]], xs[:, dims[1]], color="0.6", linewidth=0.4)
    return ax


def plot_uncertain_sets(
    traj: Any,
    ax: Any = None,
    dims: tuple[int, int] = (0, 1),
    *,
    steps: Sequence[int] | None = None,
    **style: Any,
) -> Any:
    """Draw the uncertain sets ``X_k`` of a trajectory (projected), at ``steps`` (all by
    default)."""
    ax = _axes(ax)
    sets = traj.uncertain_sets() if hasattr(traj, "uncertain_sets") else traj.sets
    chosen = range(len(sets)) if steps is None else steps
    from matplotlib.patches import Polygon

    for k in chosen:
        S = sets[int(k)]
        if hasattr(S, "project_polygon"):
            poly = np.asarray(S.project_polygon(dims))
            ax.add_patch(
                Polygon(poly, closed=True, **{"alpha": 0.25, "color": "tab:orange", **style})
            )
        else:
            S.plot(ax=ax, dims=dims, **{"alpha": 0.25, "color": "tab:orange", **style})
    return ax


def plot_inputs(sim: Any, ax: Any = None) -> Any:
    """Draw the inputs ``u_k`` (held between communications) and the communication instants."""
    ax = _axes(ax)
    U = np.asarray(sim.inputs)
    k = np.arange(U.shape[0])
    for j in range(U.shape[1]):
        ax.step(k, U[:, j], where="post", linewidth=1.0, label=f"u{j + 1}")
    comm = np.asarray(sim.comm_times, dtype=int)
    ax.plot(comm, np.zeros_like(comm, dtype=float), "|", color="red", markersize=8, label="comm")
    ax.set_xlabel("k")
    ax.legend(loc="upper right", fontsize="small")
    return ax


def plot_rate(
    curves: Mapping[str, NDArray[np.float64]],
    *,
    rho_bar: float | None = None,
    limit: Any = None,
    ax: Any = None,
) -> Any:
    """Draw ``m / k_m`` against m for each curve, with the bound rho_bar (Fig. 4(b), Fig. 5)."""
    ax = _axes(ax)
    for label, seq in curves.items():
        seq = np.asarray(seq, dtype=float)
        ax.plot(np.arange(1, seq.size + 1), seq, label=label, linewidth=1.2)
    if rho_bar is not None:
        ax.axhline(rho_bar, color="red", linestyle="--", label=f"rho_bar = {rho_bar}")
    if limit is not None:
        ax.axhline(float(limit), color="0.3", linestyle=":", label=f"M_suf / K_suf = {limit}")
    ax.set_xlabel("m")
    ax.set_ylabel("m / k_m")
    top = max([0.3] + [float(np.max(s[len(s) // 4 :])) * 1.3 for s in curves.values() if len(s)])
    ax.set_ylim(0, min(1.05, top))
    ax.legend(fontsize="small")
    return ax
