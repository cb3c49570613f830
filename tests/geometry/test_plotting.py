import matplotlib.pyplot as plt
import numpy as np
import pytest

from ltlcomm.errors import DimensionError
from ltlcomm.geometry import DisturbanceSums, ReachSet, Zonotope, box, polygon_2d
from ltlcomm.geometry.plotting import _zonotope_polygon, hull_2d


def test_hull_2d_handles_degenerate_input():
    assert hull_2d([[0, 0], [1, 1], [2, 2]]).tolist() == [[0, 0], [2, 2]]
    assert hull_2d([[1, 1]]).tolist() == [[1, 1]]
    sq = hull_2d([[0, 0], [1, 0], [1, 1], [0, 1], [0.5, 0]])
    assert len(sq) == 4


def test_zonotope_polygon_matches_vertices():
    rng = np.random.default_rng(3)
    for _ in range(10):
        G = rng.normal(size=(2, 6))
        c = rng.normal(size=2)
        P = _zonotope_polygon(c, G)
        V = Zonotope(c, G).vertices()
        assert len(P) == len(V) == 12
        assert all(np.min(np.abs(V - p).max(axis=1)) < 1e-9 for p in P)


def test_projection_of_a_4d_reachset():
    A = np.eye(4)
    A[0, 2] = A[1, 3] = 0.5
    sums = DisturbanceSums(A, box(-0.1 * np.ones(4), 0.1 * np.ones(4)))
    X = ReachSet.from_set(box([0, 0, -1, -1], [1, 1, 1, 1])).affine_map(A).minkowski_sum(sums[3])
    poly = polygon_2d(X, (0, 1))
    lo, hi = X.bounding_box()
    assert poly[:, 0].min() == pytest.approx(lo[0]) and poly[:, 1].max() == pytest.approx(hi[1])
    with pytest.raises(DimensionError):
        polygon_2d(X, (0, 0))


def test_plot_returns_axes():
    ax = box([0, 0], [1, 1]).plot(color="C1")
    assert ax is not None and len(ax.patches) == 1
    _, ax2 = plt.subplots()
    assert box([0, 0, 0], [1, 2, 3]).plot(ax=ax2, dims=(2, 0)) is ax2
    box([0, 0], [1, 0]).plot(ax=ax2)  # a segment draws as a line
    plt.close("all")
