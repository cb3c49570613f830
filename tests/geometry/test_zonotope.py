import itertools
from fractions import Fraction

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from ltlcomm.errors import GeometryError
from ltlcomm.geometry import HPolytope, Zonotope, box
from ltlcomm.geometry.generate import random_zonotope

seeds = st.integers(0, 2**32 - 1)


def test_by_hand():
    Z = Zonotope([1, 0], [[1, 1], [0, 1]])  # generators (1, 0), (1, 1), centre (1, 0)
    assert Z.support([1, 0]) == 3.0 and Z.support([-1, 0]) == 1.0
    assert Z.support([0, 1]) == 1.0
    assert Z.support_vector([1, 1]).tolist() == [3, 1]
    assert sorted(map(tuple, Z.vertices().tolist())) == [(-1, -1), (1, -1), (1, 1), (3, 1)]
    assert Z.order == 2 and Z.dim == 2
    assert Z.to_h().volume() == pytest.approx(4.0)  # |det[(2,0),(2,2)]| = 4
    assert Z.contains([2, 0.5]) and not Z.contains([-0.5, 0.5])
    W = Z.affine_map([[2, 0], [0, 1]], [0, 1])
    assert W.support([1, 0]) == 6.0 and W.support([0, 1]) == 2.0
    S = Z.minkowski_sum(Zonotope([0, 0], [[0], [1]]))
    assert S.order == 3 and S.support([0, 1]) == 2.0
    assert Z.translate([1, 1]).center.tolist() == [2, 1]


def test_from_box_and_exact():
    Z = Zonotope.from_box(box([0, 1], [2, 1]))  # degenerate in y: one generator
    assert Z.order == 1 and Z.center.tolist() == [1, 1]
    assert Zonotope.from_box(([0, 0], [1, 3])).support([0, 1]) == 3.0
    with pytest.raises(GeometryError, match="axis-aligned"):
        Zonotope.from_box(HPolytope([[1, 1], [-1, 0], [0, -1]], [1, 0, 0]))
    Ze = Zonotope(["1/3", 0], [["1/3"], ["1/7"]], exact=True)
    assert Ze.support([1, 1]) == Fraction(1, 3) + Fraction(1, 3) + Fraction(1, 7)
    assert Ze.contains(["2/3", "1/7"]) and not Ze.contains(["2/3", "1/8"])


@settings(max_examples=50)
@given(seeds, st.integers(1, 4), st.integers(0, 5))
def test_support_matches_brute_force_over_sign_vectors(seed, n, g):
    rng = np.random.default_rng(seed)
    Z = random_zonotope(rng, n, g)
    corners = np.array(
        [Z.center + Z.generators @ np.array(s) for s in itertools.product([-1, 1], repeat=g)]
    ).reshape(-1, n)
    D = rng.normal(size=(10, n))
    assert np.allclose(Z.support_many(D), (D @ corners.T).max(axis=1))
    for d in D[:3]:
        assert Z.support_vector(d) @ d == pytest.approx((corners @ d).max())
    if n >= 2 and g >= n:
        V = Z.vertices()
        assert np.allclose((D @ V.T).max(axis=1), (D @ corners.T).max(axis=1))
        assert all(any(np.allclose(v, c) for c in corners) for v in V)
