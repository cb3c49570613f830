from fractions import Fraction

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.spatial import ConvexHull

from ltlcomm.errors import DimensionError, EmptySetError
from ltlcomm.geometry import HPolytope, VPolytope, box
from ltlcomm.geometry.generate import random_vpolytope

seeds = st.integers(0, 2**32 - 1)


def test_square_by_hand():
    V = VPolytope([[0, 0], [2, 0], [2, 2], [0, 2], [1, 1], [2, 1]])
    assert sorted(map(tuple, V.vertices().tolist())) == [(0, 0), (0, 2), (2, 0), (2, 2)]
    assert V.to_h().equals(box([0, 0], [2, 2]))
    assert V.support([1, 2]) == 6.0 and V.support_vector([1, 2]).tolist() == [2, 2]
    assert V.contains([1, 2]) and not V.contains([1, 2.1])
    assert V.volume() == pytest.approx(4.0)
    assert V.affine_map([[1, 0], [0, 0.5]], [1, 1]).to_h().equals(box([1, 1], [3, 2]))
    assert V.translate([1, 0]).support([1, 0]) == 3.0
    assert V.minkowski_sum(VPolytope([[0, 0], [1, 0]])).to_h().equals(box([0, 0], [3, 2]))
    assert V.convex_hull(VPolytope([[4, 1]])).support([1, 0]) == 4.0
    assert V.bounding_box()[1].tolist() == [2, 2]
    assert V.equals(box([0, 0], [2, 2]))


def test_lower_dimensional_and_exact():
    seg = VPolytope([[0, 0], [1, 1], [0.5, 0.5]])
    H = seg.to_h()
    assert H.Aeq.shape[0] == 1 and H.contains([0.25, 0.25]) and not H.contains([0.25, 0.3])
    assert seg.volume() == 0.0
    Ve = VPolytope([["1/3", 0], [0, "1/3"], [0, 0]], exact=True)
    assert Ve.volume() == Fraction(1, 18)
    assert Ve.contains(["1/6", "1/6"]) and not Ve.contains(["1/6", "1/5"])
    assert Ve.support([1, 1]) == Fraction(1, 3)


def test_errors():
    with pytest.raises(DimensionError, match="points must be a 2-D array"):
        VPolytope([1, 2, 3])
    with pytest.raises(EmptySetError):
        VPolytope(np.zeros((0, 2))).support_vector([1, 0])
    with pytest.raises(DimensionError, match="Q has dimension 3"):
        VPolytope([[0, 0]]).minkowski_sum(box([0, 0, 0], [1, 1, 1]))


@settings(max_examples=25)
@given(seeds, st.integers(2, 4))
def test_vertices_h_rep_and_volume_match_qhull(oracle, seed, n):
    rng = np.random.default_rng(seed)
    V = random_vpolytope(rng, n, npoints=2 * n + 4)
    assert oracle.same_points(V.vertices(), oracle.hull_vertices(V.points))
    H = V.to_h()
    hull = ConvexHull(V.points)
    X = rng.uniform(-2.5, 2.5, size=(40, n))
    d = (X @ hull.equations[:, :-1].T + hull.equations[:, -1]).max(axis=1)
    for x, di in zip(X, d, strict=True):
        if abs(di) > 1e-7:
            assert H.contains(x) == (di < 0) == V.contains(x)
    assert V.volume() == pytest.approx(hull.volume, rel=1e-9)
    Ve = VPolytope(V.points, exact=True)
    assert float(Ve.volume()) == pytest.approx(hull.volume, rel=1e-9)
    He = Ve.to_h()
    assert He.exact
    # exact answers compare without tolerance, so compare the float copy of the exact facets
    Hf = HPolytope(np.asarray(He.A, float), np.asarray(He.b, float))
    assert Hf.equals(H, tol=1e-7)
