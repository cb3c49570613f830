"""Matplotlib helpers; each takes ``ax=None`` (a new figure) and returns the Axes.

* :func:`plot_tree` -- the RRT tree of Algorithm 1 with the chosen path and its
  communication instants as red circles (the paper's Fig. 3(b));
* :func:`plot_trajectory` -- a nominal trajectory with its uncertain sets and communication
  instants (Fig. 3(c));
* :func:`plot_runs` -- closed-loop (e.g. Monte-Carlo) runs over either of them.

Projections onto two state coordinates are chosen with ``dims`` (default: the first two,
the position of a ``[position; velocity]`` state).

Examples
--------
>>> import numpy as np
>>> from ltlcomm.plot import plot_runs
>>> ax = plot_runs([np.array([[0.0, 0.0], [1.0, 0.5], [2.0, 0.0]])])
>>> len(ax.lines)
1
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

import numpy as np

if TYPE_CHECKING:  # pragma: no cover
    from matplotlib.axes import Axes

    from ltlcomm.dynamics import LinearSystem
    from ltlcomm.reach import Trajectory, TransitionResult

__all__ = ["plot_runs", "plot_trajectory", "plot_tree"]

COMM_STYLE: dict[str, Any] = {
    "marker": "o",
    "markersize": 6,
    "markerfacecolor": "none",
    "markeredgecolor": "red",
    "linestyle": "none",
}


def _axes(ax: Axes | None) -> Axes:
    if ax is None:
        import matplotlib.pyplot as plt

        _, ax = plt.subplots()
    return ax


def _workspace(ax: Axes, workspace: Any, dims: tuple[int, int]) -> None:
    """Draw bounds, obstacles and labelled regions, each clipped to the bounds.

    Regions of a ``[position; velocity]`` state are usually cylinders (any velocity), so
    they are intersected with the bounds before they are projected.
    """
    if workspace is None:
        return
    from ltlcomm.geometry.plotting import polygon_2d

    bounds = workspace.bounds
    outline = polygon_2d(bounds, dims)
    closed = np.vstack([outline, outline[:1]])
    ax.plot(closed[:, 0], closed[:, 1], color="black", linewidth=1)
    for O in workspace.obstacles:
        O.intersection(bounds).plot(ax=ax, dims=dims, color="0.4", alpha=0.8)
    for name, R in workspace.regions.items():
        clipped = R.intersection(bounds)
        clipped.plot(ax=ax, dims=dims, alpha=0.5)
        cx, cy = np.asarray(polygon_2d(clipped, dims), dtype=float).mean(axis=0)
        ax.annotate(name, (cx, cy), ha="center", va="center")
    ax.set_aspect("equal", adjustable="datalim")


def plot_tree(
    result: TransitionResult,
    system: LinearSystem,
    ax: Axes | None = None,
    dims: tuple[int, int] = (0, 1),
    *,
    workspace: Any = None,
    path: bool = True,
) -> Axes:
    """Draw the tree of :func:`~ltlcomm.reach.find_transition` (Fig. 3(b)).

    Parameters
    ----------
    result : TransitionResult
        The search's answer (its ``tree`` and, if found, ``trajectory``).
    system : LinearSystem
        The plant, to draw each edge's nominal states between its end nodes.
    ax : matplotlib Axes, optional
    dims : (int, int)
        The two state coordinates to draw.
    workspace : Workspace, optional
        Drawn underneath (bounds, obstacles, regions).
    path : bool
        Draw the chosen trajectory on top, with the communication instants
        ``x_hat_{k_0}, ..., x_hat_{k_{M-1}}`` as red circles.

    Returns
    -------
    matplotlib.axes.Axes
    """
    ax = _axes(ax)
    _workspace(ax, workspace, dims)
    i, j = dims
    tree = result.tree
    for node in range(1, tree.size):
        seg = tree.segment(node, system)
        ax.plot(seg[:, i], seg[:, j], color="0.55", linewidth=0.6)
    ax.plot(tree.states[:, i], tree.states[:, j], ".", color="0.3", markersize=2)
    if path and result.trajectory is not None:
        t = result.trajectory
        ax.plot(
            t.states[:, i],
            t.states[:, j],
            color="tab:blue",
            linewidth=1.6,
            label=f"{t.source} -> {t.target}: M = {t.M}, k_M = {t.k_M}",
        )
        cs = t.comm_states
        ax.plot(cs[:, i], cs[:, j], label="communication", **COMM_STYLE)
        ax.legend(loc="best", fontsize="small")
    ax.set_title(f"RRT tree: {tree.size} nodes")
    return ax


def plot_trajectory(
    traj: Trajectory,
    ax: Axes | None = None,
    dims: tuple[int, int] = (0, 1),
    *,
    workspace: Any = None,
    sets: bool = True,
    every: int = 1,
    set_style: dict[str, Any] | None = None,
) -> Axes:
    """Draw a nominal trajectory, its uncertain sets and communication instants (Fig. 3(c)).

    Parameters
    ----------
    traj : Trajectory
    ax : matplotlib Axes, optional
    dims : (int, int)
    workspace : Workspace, optional
        Drawn underneath.
    sets : bool
        Draw the projections of the uncertain sets ``X_k``.
    every : int
        Draw every ``every``-th set (communication instants and the last set always).
    set_style : dict, optional
        Passed to :meth:`matplotlib.axes.Axes.fill` (default: light blue, translucent).

    Returns
    -------
    matplotlib.axes.Axes
    """
    if every < 1:
        from ltlcomm.errors import ParameterError

        raise ParameterError(f"plot_trajectory: every must be >= 1, got {every}")
    ax = _axes(ax)
    _workspace(ax, workspace, dims)
    i, j = dims
    if sets:
        style = {"color": "tab:blue", "alpha": 0.15, "linewidth": 0.5, **(set_style or {})}
        comm = set(traj.comm_times)
        for k, S in enumerate(traj.sets):
            if k % every and k not in comm:
                continue
            poly = S.project_polygon(dims)
            if poly.shape[0] >= 3:
                ax.fill(poly[:, 0], poly[:, 1], **style)
            else:
                ax.plot(poly[:, 0], poly[:, 1], color=style["color"])
    ax.plot(traj.states[:, i], traj.states[:, j], color="tab:blue", linewidth=1.4, label="nominal")
    cs = traj.comm_states
    ax.plot(cs[:, i], cs[:, j], label="communication", **COMM_STYLE)
    ax.set_title(f"{traj.source} -> {traj.target}: M = {traj.M}, k_M = {traj.k_M}")
    ax.legend(loc="best", fontsize="small")
    return ax


def plot_runs(
    runs: Sequence[Any], ax: Axes | None = None, dims: tuple[int, int] = (0, 1), **style: Any
) -> Axes:
    """Draw state trajectories (each an array of states, one per row), e.g. Monte-Carlo runs.

    ``style`` goes to :meth:`matplotlib.axes.Axes.plot` (default: thin black lines).
    """
    ax = _axes(ax)
    i, j = dims
    style = {"color": "black", "linewidth": 0.5, "alpha": 0.6, **style}
    for run in runs:
        xs = np.asarray(run, dtype=float)
        ax.plot(xs[:, i], xs[:, j], **style)
    return ax
