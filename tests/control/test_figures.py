"""The plot helpers draw what they are given (counts of lines, markers, patches)."""

from __future__ import annotations

from types import SimpleNamespace

import matplotlib.pyplot as plt
import numpy as np

from ltlcomm.control.figures import (
    plot_inputs,
    plot_nominal,
    plot_rate,
    plot_run,
    plot_tree,
    plot_uncertain_sets,
)
from ltlcomm.control.highlevel import Segment


def teardown_function():
    plt.close("all")


def test_run_marks_every_communication():
    sim = SimpleNamespace(states=np.arange(20.0).reshape(10, 2), comm_times=(0, 3, 7))
    ax = plot_run(sim)
    line, marks = ax.get_lines()
    assert len(line.get_xdata()) == 10
    assert marks.get_xdata().tolist() == [0.0, 6.0, 14.0]  # x of states 0, 3, 7


def test_nominal_marks_k0_to_kM_minus_1():
    seg = Segment("a", "b", np.arange(10.0).reshape(5, 2), np.zeros((4, 1)), (0, 2, 4))
    _, marks = plot_nominal(seg).get_lines()
    assert marks.get_xdata().tolist() == [0.0, 4.0]


def test_tree_draws_one_line_per_edge():
    tree = SimpleNamespace(
        size=4, segment=lambda i, system: np.array([[0.0, 0.0], [float(i), 1.0]])
    )
    assert len(plot_tree(tree, None).get_lines()) == 3


def test_uncertain_sets_one_patch_per_step():
    square = np.array([[0, 0], [1, 0], [1, 1], [0, 1]], dtype=float)
    S = SimpleNamespace(project_polygon=lambda dims: square)
    traj = SimpleNamespace(uncertain_sets=lambda: [S] * 5)
    assert len(plot_uncertain_sets(traj, steps=(0, 2, 4)).patches) == 3
    assert len(plot_uncertain_sets(traj).patches) == 5


def test_inputs_and_rates():
    sim = SimpleNamespace(inputs=np.ones((6, 2)), comm_times=(0, 4))
    ax = plot_inputs(sim)
    assert [ln.get_label() for ln in ax.get_lines()] == ["u1", "u2", "communication instants"]
    assert ax.get_xlabel() and ax.get_ylabel()
    # a window keeps the first steps only, and the communications in them
    ax = plot_inputs(sim, window=3)
    assert len(ax.get_lines()[0].get_xdata()) == 3
    assert ax.get_lines()[-1].get_xdata().tolist() == [0]
    ax = plot_rate({"a": np.array([1.0, 0.5]), "b": np.array([0.2])}, rho_bar=0.1, limit=0.09)
    assert len(ax.get_lines()) == 4
