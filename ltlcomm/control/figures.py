"""Matplotlib helpers for runs, rates and trees, and the paper's Fig. 3-5 of a run.

Each ``plot_*`` function takes ``ax=None`` (a new figure) and returns the Axes, like the
rest of :mod:`ltlcomm.plot`. :func:`draw_paper_figures` draws the paper's figures from a
:class:`FigureData` (computed by :func:`ltlcomm.pipeline.figure_data`) into files. They draw
data that the control and reach layers compute; nothing here computes anything the tests
rely on.

Examples
--------
>>> import numpy as np
>>> from ltlcomm.control.figures import plot_rate
>>> ax = plot_rate({"run": np.array([1.0, 0.5, 0.2, 0.12, 0.11])}, rho_bar=0.1)
>>> [line.get_label() for line in ax.get_lines()]
['run', 'rho_bar = 0.1']
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any, Literal

import numpy as np
from numpy.typing import NDArray

if TYPE_CHECKING:  # pragma: no cover
    from matplotlib.figure import Figure

    from ltlcomm.control.highlevel import Segment
    from ltlcomm.control.simulation import SimulationResult
    from ltlcomm.dynamics import LinearSystem
    from ltlcomm.geometry import Workspace
    from ltlcomm.reach import RRTTree, Trajectory

__all__ = [
    "FIGURE_FORMATS",
    "FigureData",
    "draw_paper_figures",
    "paper_figures",
    "plot_inputs",
    "plot_map",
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


COMM_COLOR = "red"
#: Style of the communication instants everywhere (red open circles, as in the paper).
COMM_STYLE: dict[str, Any] = {
    "marker": "o",
    "linestyle": "none",
    "markerfacecolor": "none",
    "markeredgecolor": COMM_COLOR,
    "color": COMM_COLOR,
}


def plot_run(
    sim: Any,
    ax: Any = None,
    dims: tuple[int, int] = (0, 1),
    *,
    comm: bool = True,
    color: str = "tab:blue",
    label: str | None = None,
    **style: Any,
) -> Any:
    """Draw a simulated state trajectory; communication instants as red circles (Fig. 4(a))."""
    ax = _axes(ax)
    X = np.asarray(sim.states)
    ax.plot(X[:, dims[0]], X[:, dims[1]], color=color, label=label, **{"linewidth": 1.0, **style})
    if comm:
        k = np.asarray(sim.comm_times, dtype=int)
        ax.plot(
            X[k, dims[0]],
            X[k, dims[1]],
            markersize=3,
            label="communication instants",
            **COMM_STYLE,
        )
    return ax


def plot_nominal(
    seg: Any,
    ax: Any = None,
    dims: tuple[int, int] = (0, 1),
    *,
    label: str | None = "nominal trajectory",
) -> Any:
    """Draw a nominal trajectory ``x̂_0..x̂_{k_M}``; red circles at ``x̂_{k_0..k_{M-1}}``
    (Fig. 3(b))."""
    ax = _axes(ax)
    X = np.asarray(seg.states)
    ax.plot(X[:, dims[0]], X[:, dims[1]], color="black", linewidth=1.5, label=label, zorder=4)
    k = np.asarray(seg.comm_times[:-1], dtype=int)
    ax.plot(
        X[k, dims[0]],
        X[k, dims[1]],
        markersize=6,
        label="communication instants",
        zorder=5,
        **COMM_STYLE,
    )
    return ax


def plot_tree(
    tree: Any,
    system: Any,
    ax: Any = None,
    dims: tuple[int, int] = (0, 1),
    *,
    label: str | None = "RRT tree (Algorithm 1)",
) -> Any:
    """Draw the edges of an RRT tree of Algorithm 1 (the nominal state along each hold)."""
    ax = _axes(ax)
    for i in range(1, int(tree.size)):
        xs = np.asarray(tree.segment(i, system))
        ax.plot(
            xs[:, dims[0]],
            xs[:, dims[1]],
            color="0.6",
            linewidth=0.4,
            label=label if i == 1 else None,
        )
    return ax


def plot_uncertain_sets(
    traj: Any,
    ax: Any = None,
    dims: tuple[int, int] = (0, 1),
    *,
    steps: Sequence[int] | None = None,
    label: str | None = None,
    **style: Any,
) -> Any:
    """Draw the uncertain sets ``X_k`` of a trajectory (projected), at ``steps`` (all by
    default); ``label`` goes on the first one (for a legend)."""
    ax = _axes(ax)
    sets = traj.uncertain_sets() if hasattr(traj, "uncertain_sets") else traj.sets
    chosen = range(len(sets)) if steps is None else steps
    from matplotlib.patches import Polygon

    for n, k in enumerate(chosen):
        S = sets[int(k)]
        kw = {"alpha": 0.25, "color": "tab:orange", **style}
        if n == 0 and label is not None:
            kw["label"] = label
        if hasattr(S, "project_polygon"):
            poly = np.asarray(S.project_polygon(dims))
            ax.add_patch(Polygon(poly, closed=True, **kw))
        else:
            S.plot(ax=ax, dims=dims, **kw)
    return ax


def plot_inputs(sim: Any, ax: Any = None, *, window: int | None = None) -> Any:
    """Draw the inputs ``u_k`` (held between communications) and the communication instants,
    over the first ``window`` steps (all by default)."""
    ax = _axes(ax)
    U = np.asarray(sim.inputs)
    n = U.shape[0] if window is None else min(int(window), U.shape[0])
    k = np.arange(n)
    for j in range(U.shape[1]):
        ax.step(k, U[:n, j], where="post", linewidth=1.0, label=f"u{j + 1}")
    comm = np.asarray([c for c in sim.comm_times if c < n], dtype=int)
    low = float(np.min(U[:n])) if n else 0.0
    ax.plot(
        comm,
        np.full(comm.shape, low, dtype=float),
        "|",
        color=COMM_COLOR,
        markersize=8,
        label="communication instants",
    )
    ax.set_xlabel("time step k")
    ax.set_ylabel("input u_k")
    ax.legend(loc="upper right", fontsize="small")
    return ax


def plot_rate(
    curves: Mapping[str, NDArray[np.float64]],
    *,
    rho_bar: float | None = None,
    limit: Any = None,
    ax: Any = None,
    highlight: str | None = None,
) -> Any:
    """Draw ``m / k_m`` against m for each curve, with the bound rho_bar (Fig. 4(b), Fig. 5);
    the curve ``highlight`` (the chosen cycle) is drawn thicker, on top of the others."""
    ax = _axes(ax)
    for label, seq in curves.items():
        seq = np.asarray(seq, dtype=float)
        chosen = label == highlight
        ax.plot(
            np.arange(1, seq.size + 1),
            seq,
            label=label,
            linewidth=2.4 if chosen else 1.2,
            zorder=5 if chosen else 2,
            **({"color": "black"} if chosen else {}),
        )
    if rho_bar is not None:
        ax.axhline(rho_bar, color="red", linestyle="--", label=f"rho_bar = {rho_bar}")
    if limit is not None:
        ax.axhline(float(limit), color="0.3", linestyle=":", label=f"M_suf / K_suf = {limit}")
    ax.set_xlabel("m (communications so far)")
    ax.set_ylabel("m / k_m")
    top = max([0.3] + [float(np.max(s[len(s) // 4 :])) * 1.3 for s in curves.values() if len(s)])
    ax.set_ylim(0, min(1.05, top))
    ax.legend(fontsize="small")
    return ax


def plot_map(workspace: Workspace, ax: Any = None, dims: tuple[int, int] = (0, 1)) -> Any:
    """Draw the map: bounds, obstacles (grey) and regions (coloured), with the region names
    in boxes above the regions (so markers do not hide them), axis labels and legend
    entries for "obstacle" and "regions"."""
    from matplotlib.patches import Polygon

    from ltlcomm.geometry.plotting import polygon_2d

    ax = _axes(ax)
    bounds = workspace.bounds
    outline = np.asarray(polygon_2d(bounds, dims), dtype=float)
    closed = np.vstack([outline, outline[:1]])
    ax.plot(closed[:, 0], closed[:, 1], color="black", linewidth=1)
    for n, O in enumerate(workspace.obstacles):
        poly = np.asarray(polygon_2d(O.intersection(bounds), dims), dtype=float)
        ax.add_patch(
            Polygon(
                poly, closed=True, color="0.45", alpha=0.8, label="obstacle" if n == 0 else None
            )
        )
    span = float(np.ptp(outline[:, 1])) or 1.0
    for n, (name, R) in enumerate(workspace.regions.items()):
        poly = np.asarray(polygon_2d(R.intersection(bounds), dims), dtype=float)
        ax.add_patch(
            Polygon(
                poly,
                closed=True,
                facecolor="tab:green",
                edgecolor="darkgreen",
                alpha=0.35,
                label="regions" if n == 0 else None,
            )
        )
        ax.annotate(
            name,
            (float(poly[:, 0].mean()), float(poly[:, 1].max()) + 0.02 * span),
            ha="center",
            va="bottom",
            fontsize="small",
            fontweight="bold",
            zorder=10,
            bbox={"boxstyle": "round,pad=0.15", "facecolor": "white", "alpha": 0.85, "lw": 0},
        )
    ax.set_xlabel(f"position x{dims[0] + 1}")
    ax.set_ylabel(f"position x{dims[1] + 1}")
    ax.set_aspect("equal", adjustable="datalim")
    return ax


# --- the paper's figures of one run --------------------------------------------------------

#: File formats :func:`draw_paper_figures` writes.
FIGURE_FORMATS = ("png", "pdf", "svg")
FigureFormat = Literal["png", "pdf", "svg"]


@dataclass(frozen=True, eq=False)
class FigureData:
    """What the paper's Fig. 3-5 of one run draw (see :func:`ltlcomm.pipeline.figure_data`)."""

    workspace: Workspace
    """The map: bounds, obstacles, regions."""
    system: LinearSystem
    """The plant (to draw the tree's edges as trajectories)."""
    rho_bar: float | None
    """The rate bound."""
    pair: tuple[str, str] | None = None
    """The transition that Fig. 3 draws, as (source, target); None when T has no edge."""
    segment: Segment | None = None
    """Its nominal trajectory as the controller executes it."""
    trajectory: Trajectory | None = None
    """Its trajectory with the uncertain sets."""
    tree: RRTTree | None = None
    """The RRT tree of Algorithm 1 that found it."""
    transition_runs: tuple[SimulationResult, ...] = ()
    """Closed-loop runs of the transition from random initial states (Fig. 3(c))."""
    run: SimulationResult | None = None
    """The closed-loop run of the plan (Fig. 4); None without a plan."""
    cycle_curves: Mapping[str, NDArray[np.float64]] = field(default_factory=dict)
    """``m / k_m`` per satisfying cycle of T (Fig. 5), by label."""
    chosen_curve: str | None = None
    """The label of the plan's cycle among `cycle_curves`."""


def paper_figures(data: FigureData) -> dict[str, Figure]:
    """The paper's figures of a run, as matplotlib Figures by name (see
    :func:`draw_paper_figures`, which saves them).

    ``fig3b_tree`` (the tree of Algorithm 1 and the nominal trajectory of the pair R1 -> R3,
    communication instants as red circles), ``fig3c_runs`` (closed-loop runs of that
    transition from random initial states, with the uncertain sets at the communication
    instants), ``fig4a_run`` (the closed-loop run of the plan over the map), ``fig4b_rate``
    (its inputs and communication instants over the prefix and two suffix periods, and
    m / k_m against rho_bar over the whole run), ``fig5_cycles`` (m / k_m for the
    satisfying cycles of T, the chosen one drawn on top). Figures whose data is missing are
    left out. Every axis is labelled; every figure with more than one kind of mark has a
    legend.
    """
    import matplotlib

    matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt

    ws = data.workspace
    dims = (0, 1)
    figs: dict[str, Figure] = {}

    def save(fig: Figure, name: str) -> None:
        figs[name] = fig

    def legend(ax: Any) -> None:
        ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize="small", frameon=False)

    pair, seg = data.pair, data.segment
    if pair is not None and seg is not None:
        fig, ax = plt.subplots(figsize=(7.5, 6))
        plot_map(ws, ax=ax, dims=dims)
        if data.tree is not None:
            plot_tree(data.tree, data.system, ax=ax, dims=dims)
        plot_nominal(seg, ax=ax, dims=dims, label=f"nominal trajectory {pair[0]} -> {pair[1]}")
        ax.set_title(
            f"Fig. 3(b): {pair[0]} -> {pair[1]}, M = {seg.communications}, k_M = {seg.steps}"
        )
        legend(ax)
        save(fig, "fig3b_tree")

        fig, ax = plt.subplots(figsize=(7.5, 6))
        plot_map(ws, ax=ax, dims=dims)
        if data.trajectory is not None:
            plot_uncertain_sets(
                data.trajectory,
                ax=ax,
                dims=dims,
                steps=seg.comm_times,
                label="uncertain sets X_k at the communication instants",
            )
        for n, sim in enumerate(data.transition_runs):
            label = f"closed-loop runs ({len(data.transition_runs)})" if n == 0 else None
            plot_run(sim, ax=ax, dims=dims, comm=False, linewidth=0.5, alpha=0.5, label=label)
        bad = sum(len(s.violations) for s in data.transition_runs)
        ax.set_title(
            f"Fig. 3(c): {len(data.transition_runs)} runs {pair[0]} -> {pair[1]}, {bad} violations"
        )
        legend(ax)
        save(fig, "fig3c_runs")

    if data.run is not None:
        sim = data.run
        fig, ax = plt.subplots(figsize=(7.5, 6))
        plot_map(ws, ax=ax, dims=dims)
        plot_run(sim, ax=ax, dims=dims, label="closed-loop run of the plan")
        ax.set_title(f"Fig. 4(a): closed loop, trace {' '.join(sim.trace[:8])} ...")
        legend(ax)
        save(fig, "fig4a_run")

        fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(8, 6.5))
        window = int(sim.prefix_steps + 2 * sim.cycle_steps) or None
        plot_inputs(sim, ax=ax1, window=window)
        plot_rate(
            {"this run": sim.rate_sequence()},
            rho_bar=data.rho_bar,
            limit=sim.plan_rate,
            ax=ax2,
        )
        ax1.set_title(
            "Fig. 4(b): inputs (held between communications), prefix and two suffix periods"
        )
        ax2.set_title(f"m / k_m over the whole run ({sim.steps} steps)")
        fig.tight_layout()
        save(fig, "fig4b_rate")

    if data.cycle_curves:
        fig, ax = plt.subplots(figsize=(8, 4.5))
        plot_rate(data.cycle_curves, rho_bar=data.rho_bar, ax=ax, highlight=data.chosen_curve)
        ax.set_title("Fig. 5: m / k_m for the suffix cycles of T that satisfy the formula")
        save(fig, "fig5_cycles")
    return figs


def draw_paper_figures(
    data: FigureData,
    out: str | Path,
    *,
    fmt: FigureFormat = "png",
    dpi: int = 200,
    progress: Callable[[int, int, Path], None] | None = None,
) -> dict[str, Path]:
    """Draw the paper's figures of a run into the directory ``out``; return ``{name: path}``.

    ``fig3b_tree`` (the tree of Algorithm 1 and the nominal trajectory of the pair R1 -> R3,
    communication instants as red circles), ``fig3c_runs`` (closed-loop runs of that
    transition from random initial states, with the uncertain sets at the communication
    instants), ``fig4a_run`` (the closed-loop run of the plan over the map), ``fig4b_rate``
    (its inputs and communication instants over the prefix and two suffix periods, and
    m / k_m against rho_bar over the whole run), ``fig5_cycles`` (m / k_m for the
    satisfying cycles of T, the chosen one drawn on top), as ``fmt`` files (PNG at ``dpi``).
    ``progress(done, total, path)`` is called after each file is written.
    """
    import io

    import matplotlib.pyplot as plt

    from ltlcomm._write import atomic_write_bytes

    out = Path(out)
    paths: dict[str, Path] = {}
    figs = paper_figures(data)
    for name, fig in figs.items():
        path = out / f"{name}.{fmt}"
        buffer = io.BytesIO()  # drawn in memory, then written atomically
        fig.savefig(buffer, format=fmt, dpi=dpi, bbox_inches="tight")
        plt.close(fig)
        atomic_write_bytes(path, buffer.getvalue())
        paths[name] = path
        if progress is not None:
            progress(len(paths), len(figs), path)
    return paths
