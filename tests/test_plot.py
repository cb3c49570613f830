"""The plotting helpers draw what they say, on a given or a new Axes."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt
import numpy as np
import pytest

from ltlcomm.dynamics import LinearSystem
from ltlcomm.geometry import Workspace, box
from ltlcomm.plot import plot_runs, plot_trajectory, plot_tree
from ltlcomm.reach import RRTParams, find_transition


@pytest.fixture(scope="module")
def found():
    sys = LinearSystem(np.eye(2), np.eye(2), W=box([-0.02, -0.02], [0.02, 0.02]))
    ws = Workspace(
        box([0, 0], [6, 4]),
        [box([2.5, 0], [3.5, 1.8])],
        {"a": box([0.5, 0.5], [1.5, 1.5]), "b": box([4.5, 0.5], [5.5, 1.5])},
    )
    params = RRTParams(L_max=3, N_max=200, epsilon=0.25, sampling="near", sample_radius=1.5)
    res = find_transition(sys, ws, "a", "b", -0.5 * np.eye(2), params, seed=0)
    assert res.found
    yield sys, ws, res
    plt.close("all")


def test_tree_has_one_line_per_edge_and_red_communication_circles(found):
    sys, _ws, res = found
    ax = plot_tree(res, sys)
    # edges + the node markers + the path + the communication markers
    assert len(ax.lines) == (res.tree.size - 1) + 3
    comm = [ln for ln in ax.lines if ln.get_markeredgecolor() == "red"]
    assert len(comm) == 1
    np.testing.assert_allclose(np.asarray(comm[0].get_xydata()), res.trajectory.comm_states)
    assert "M = " in ax.get_legend().get_texts()[0].get_text()


def test_trajectory_draws_every_set_and_reuses_the_axes(found):
    _sys, ws, res = found
    _fig, ax = plt.subplots()
    out = plot_trajectory(res.trajectory, ax=ax, workspace=ws)
    assert out is ax
    n_sets = res.trajectory.k_M + 1
    assert len(ax.patches) >= n_sets  # the sets plus the workspace's polygons
    ax2 = plot_trajectory(res.trajectory, sets=False)
    assert len(ax2.patches) == 0
    with pytest.raises(ValueError, match="every must be >= 1"):
        plot_trajectory(res.trajectory, every=0)


def test_every_thins_the_sets_but_keeps_communication_instants(found):
    _, _, res = found
    t = res.trajectory
    ax = plot_trajectory(t, every=1000)
    assert len(ax.patches) == len(set(t.comm_times))


def test_runs_draw_one_line_each_in_the_chosen_dims():
    runs = [np.array([[0, 1, 2, 3], [1, 2, 3, 4.0]]), np.array([[5, 6, 7, 8], [0, 0, 0, 0.0]])]
    ax = plot_runs(runs, dims=(2, 3), color="green")
    assert len(ax.lines) == 2
    np.testing.assert_array_equal(ax.lines[0].get_xydata(), [[2, 3], [3, 4]])
    assert ax.lines[1].get_color() == "green"


def test_cylinder_regions_of_a_4d_state_are_clipped_to_the_bounds():
    from ltlcomm.geometry import HPolytope

    A = np.zeros((4, 4))
    A[0, 0], A[1, 0], A[2, 1], A[3, 1] = 1, -1, 1, -1
    region = HPolytope(A, [2, -1, 2, -1])  # 1 <= x0, x1 <= 2, any velocity
    ws = Workspace(
        box([0, 0, -1, -1], [4, 4, 1, 1]), [box([3, 0, -1, -1], [4, 1, 1, 1])], {"r": region}
    )
    from ltlcomm.plot import _workspace

    _, ax = plt.subplots()
    _workspace(ax, ws, (0, 1))
    assert len(ax.patches) == 2  # the obstacle and the clipped region
    assert [t.get_text() for t in ax.texts] == ["r"]
    np.testing.assert_allclose(ax.texts[0].xy, (1.5, 1.5))
