"""Lazy reachable sets against explicit Minkowski sums (vertex enumeration plus hull)."""

from fractions import Fraction

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.optimize import linprog
from scipy.spatial import ConvexHull

from ltlcomm.errors import DimensionError, GeometryError
from ltlcomm.geometry import (
    DisturbanceSums,
    HPolytope,
    ReachSet,
    VPolytope,
    Zonotope,
    box,
    uncertain_set,
)
from ltlcomm.geometry.generate import random_hpolytope, random_vpolytope, random_zonotope

seeds = st.integers(0, 2**32 - 1)


def _grid(rng, shape, scale=1.0, grid=4):
    return np.round(rng.uniform(-scale, scale, size=shape) * grid) / grid


def _random_reachset(rng, n, exact=False):
    """c + M1 B ⊕ M2 V ⊕ Z, with its explicit vertex set computed part by part."""
    B = random_hpolytope(rng, n, exact=exact)
    V = random_vpolytope(rng, n, npoints=n + 2, scale=0.5, exact=exact)
    Z = random_zonotope(rng, n, ngenerators=2, scale=0.5, exact=exact)
    M1 = _grid(rng, (n, n)) + np.eye(n)
    M2 = _grid(rng, (n, n))
    c = _grid(rng, (n,), 2.0)
    R = (
        ReachSet.from_set(B)
        .affine_map(M1, c)
        .minkowski_sum(VPolytope(np.asarray(V.points, float) @ M2.T, exact=exact))
        .minkowski_sum(Z)
    )
    parts = [
        np.asarray(B.vertices(), float) @ M1.T + c,
        np.asarray(V.points, float) @ M2.T,
        np.asarray(Z.vertices(), float),
    ]
    pts = parts[0]
    for P in parts[1:]:
        pts = (pts[:, None, :] + P[None, :, :]).reshape(-1, n)
    return R, pts


def _lp_tau(eq, H):
    """Oracle (scipy linprog directly): max tau with x in hull(eq) and a_i x + tau <= b_i."""
    n = H.dim
    A = np.asarray(H.A, float)
    nr = np.linalg.norm(A, axis=1)
    A, b = A / nr[:, None], np.asarray(H.b, float) / nr
    A_ub = np.block([[eq[:, :-1], np.zeros((eq.shape[0], 1))], [A, np.ones((A.shape[0], 1))]])
    b_ub = np.concatenate([-eq[:, -1], b])
    c = np.zeros(n + 1)
    c[-1] = -1
    res = linprog(c, A_ub=A_ub, b_ub=b_ub, bounds=[(None, None)] * n + [(None, 1)])
    assert res.status == 0
    return -res.fun


# --- hand-checked ------------------------------------------------------------------------


def test_reachset_by_hand():
    # the unit square sheared by [[1, 1], [0, 1]] plus a box of radius 0.1
    R = ReachSet.from_set(box([-1, -1], [1, 1])).affine_map([[1, 1], [0, 1]])
    X = R.minkowski_sum(box([-0.1, -0.1], [0.1, 0.1]))
    assert X.support([1, 0]) == pytest.approx(2.1)
    assert X.support([0, 1]) == pytest.approx(1.1)
    assert X.support([1, -1]) == pytest.approx(1.2)  # the sheared square: |y| <= 1 => 1
    v = X.support_vector([1, 0])  # a maximizer (ties broken arbitrarily)
    assert v[0] == pytest.approx(2.1) and X.contains(v)
    assert X.support_vector([1, 1]).tolist() == pytest.approx([2.1, 1.1])  # unique
    lo, hi = X.bounding_box()
    assert lo.tolist() == pytest.approx([-2.1, -1.1]) and hi.tolist() == pytest.approx([2.1, 1.1])
    assert X.contains([2.05, 1.05]) and not X.contains([2.05, -1.05])
    assert X.subset_of(box([-2.1, -1.1], [2.1, 1.1]))
    assert not X.subset_of(box([-2.0, -1.1], [2.1, 1.1]))
    # touches {x >= 2.1} at the single point (2.1, 1.1)
    right = box([2.1, -5], [5, 5])
    assert X.disjoint_from(right, interior=True) and not X.disjoint_from(right)
    assert X.disjoint_from(box([2.2, -5], [5, 5]))
    # the corner (2, -0.8) region: the sheared square misses it (y <= x - 1 - 0.2 ...)
    assert X.disjoint_from(box([1.5, -1.1], [2.1, -0.9]))
    assert len(X.vertices()) == 6


def test_exact_reachset_by_hand():
    third = Fraction(1, 3)
    R = ReachSet.from_set(box([0, 0], [1, 1], exact=True)).affine_map([["1/3", 0], [0, 1]])
    assert R.support([1, 0]) == third
    assert R.subset_of(box([0, 0], ["1/3", 1], exact=True))  # no tolerance needed or used
    # the float 1/3 is a little below 1/3: exact mode sees it, float mode's tolerance hides it
    assert not R.subset_of(box([0, 0], ["1/3", 1]))
    assert (
        ReachSet.from_set(box([0, 0], [1, 1]))
        .affine_map([[1 / 3, 0], [0, 1]])
        .subset_of(box([0, 0], [1 / 3, 1]))
    )
    assert not R.subset_of(box([0, 0], ["333333/1000000", 1], exact=True))
    right = box(["1/3", 0], [1, 1], exact=True)
    assert R.disjoint_from(right, interior=True) and not R.disjoint_from(right)
    # with the float 0.333... the sets overlap by a sliver, which exact mode reports
    assert not R.disjoint_from(box([1 / 3, 0], [1, 1]), interior=True)
    assert R.contains(["1/3", "1/2"]) and not R.contains(["1/3", "3/2"])


def test_polytope_terms_and_empty_terms():
    tri = HPolytope([[-1, 0], [0, -1], [1, 1]], [0, 0, 1])
    R = ReachSet.from_set(tri).minkowski_sum(Zonotope([0, 0], [[1], [1]]))
    assert len(R.terms) == 1 and R.generators.shape == (2, 1)
    assert R.support([1, 0]) == pytest.approx(2.0) and R.support([-1, 0]) == pytest.approx(1.0)
    assert R.to_h().equals(tri.minkowski_sum(Zonotope([0, 0], [[1], [1]])))
    empty = HPolytope([[1, 0], [-1, 0]], [0, -1])
    E = ReachSet.from_set(empty).minkowski_sum(box([0, 0], [1, 1]))
    assert E.is_empty() and E.support([1, 0]) == -np.inf
    assert E.subset_of(box([5, 5], [6, 6])) and E.disjoint_from(box([-9, -9], [9, 9]))
    Ee = ReachSet.from_set(HPolytope([[1, 0], [-1, 0]], [0, -1], exact=True))
    assert Ee.support([1, 0]) == -np.inf and Ee.disjoint_from(box([-9, -9], [9, 9]))


def test_errors():
    R = ReachSet.from_set(box([0, 0], [1, 1]))
    with pytest.raises(DimensionError, match="X has dimension 3"):
        R.minkowski_sum(box([0, 0, 0], [1, 1, 1]))
    with pytest.raises(DimensionError, match="M must have 2 columns"):
        R.affine_map(np.eye(3))
    with pytest.raises(GeometryError, match=r"terms\[0\]"):
        ReachSet([0, 0], [(np.eye(2), "not a set")])
    with pytest.raises(GeometryError, match="index must be an integer"):
        DisturbanceSums(np.eye(2), box([0, 0], [1, 1]))[-1]


# --- disturbance sums and (14) ----------------------------------------------------------


def test_disturbance_sums_by_hand():
    A = np.array([[1.0, 1.0], [0.0, 1.0]])
    W = box([-1, -1], [1, 1])
    sums = DisturbanceSums(A, W)
    # D_2 = W ⊕ A W: x-extent 1 + 2, y-extent 1 + 1
    assert sums[2].support([1, 0]) == pytest.approx(3.0)
    assert sums[2].support([0, 1]) == pytest.approx(2.0)
    assert sums[3].generators.shape == (2, 6)
    assert np.allclose(sums.power(3), np.linalg.matrix_power(A, 3))
    # incremental: the generators of D_l are a prefix of those of D_{l+1}
    assert np.array_equal(sums[5].generators[:, :8], sums[4].generators)


@settings(max_examples=25)
@given(seeds, st.integers(2, 3), st.booleans())
def test_disturbance_sums_match_explicit_sums(seed, n, polytopic):
    rng = np.random.default_rng(seed)
    A = _grid(rng, (n, n), 0.5) + 0.5 * np.eye(n)
    W = (
        random_vpolytope(rng, n, npoints=n + 2, scale=0.3)
        if polytopic
        else box(-np.full(n, 0.25), np.full(n, 0.5))
    )
    sums = DisturbanceSums(A, W)
    for l in (1, 2, 4):
        pts = np.zeros((1, n))
        for k in range(l):
            img = W.vertices() @ np.linalg.matrix_power(A, k).T
            pts = (pts[:, None, :] + img[None, :, :]).reshape(-1, n)
        D = rng.normal(size=(8, n))
        assert np.allclose(sums[l].support_many(D), (D @ pts.T).max(axis=1), atol=1e-9)


@settings(max_examples=25)
@given(seeds)
def test_uncertain_set_matches_formula_14(seed):
    # X_l = x_l + Phi (X0 - x0) ⊕ D_l, X0 itself a ReachSet from an earlier step
    rng = np.random.default_rng(seed)
    n = 2
    A = np.array([[1.0, 0.5], [0.0, 1.0]])
    Bm = np.array([[0.125], [0.5]])
    K = np.array([[-0.5, -1.0]])
    W = box([-0.05, -0.05], [0.05, 0.05])
    sums = DisturbanceSums(A, W)
    R0 = random_hpolytope(rng, n, scale=0.5)
    x0 = R0.chebyshev_center()[0]
    X0 = uncertain_set(R0, x0, x0 + 1.0, 0.8 * np.eye(n), sums[2])  # an earlier set
    l = 3
    Phi = np.linalg.matrix_power(A, l) + sum(
        np.linalg.matrix_power(A, k - 1) @ Bm @ K for k in range(1, l + 1)
    )
    xl = rng.normal(size=n)
    Xl = uncertain_set(X0, x0 + 1.0, xl, Phi, sums[l])
    # explicit: vertices of X0, mapped, plus the vertices of D_l
    V0 = X0.vertices()
    img = (V0 - (x0 + 1.0)) @ Phi.T + xl
    Dv = sums[l].vertices()
    pts = (img[:, None, :] + Dv[None, :, :]).reshape(-1, n)
    Dirs = rng.normal(size=(10, n))
    assert np.allclose(Xl.support_many(Dirs), (Dirs @ pts.T).max(axis=1), atol=1e-9)


# --- lazy versus explicit, float --------------------------------------------------------


@settings(max_examples=40)
@given(seeds, st.integers(2, 3))
def test_lazy_answers_equal_explicit_float(oracle, seed, n):
    rng = np.random.default_rng(seed)
    R, pts = _random_reachset(rng, n)
    V = oracle.hull_vertices(pts)
    eq = ConvexHull(V).equations
    # support function
    D = rng.normal(size=(12, n))
    assert np.allclose(R.support_many(D), (D @ V.T).max(axis=1), atol=1e-8)
    # explicit conversion
    assert oracle.same_points(R.vertices(), V)
    # containment in random polytopes around it
    for _ in range(3):
        H = random_hpolytope(rng, n, scale=3.0)
        slack = (V @ np.asarray(H.A).T - H.b).max()
        if abs(slack) > 1e-7:
            assert R.subset_of(H) == (slack <= 0)
        tau = _lp_tau(eq, H)
        if abs(tau) > 1e-7:
            assert R.disjoint_from(H) == (tau < 0)
            assert R.disjoint_from(H, interior=True) == (tau <= 0)
    # point membership
    lo, hi = V.min(axis=0), V.max(axis=0)
    X = rng.uniform(lo - 0.3, hi + 0.3, size=(10, n))
    dist = (X @ eq[:, :-1].T + eq[:, -1]).max(axis=1)
    for x, d in zip(X, dist, strict=True):
        if abs(d) > 1e-7:
            assert R.contains(x) == (d < 0)


# --- lazy versus explicit, exact (no tolerance anywhere) -----------------------------------


@settings(max_examples=15)
@given(seeds)
def test_lazy_answers_equal_explicit_exact(seed):
    rng = np.random.default_rng(seed)
    n = 2
    R, _ = _random_reachset(rng, n, exact=True)
    assert R.exact
    E = R.to_h()  # explicit, exact (cdd.gmp)
    assert E.exact and all(isinstance(v, Fraction) for v in E.b)
    D = _grid(rng, (6, n), 1.0)
    assert list(R.support_many(D)) == list(E.support_many(D))
    for _ in range(3):
        H = random_hpolytope(rng, n, scale=2.5, exact=True)
        assert R.subset_of(H) == E.subset_of(H)
        assert R.disjoint_from(H) == E.intersection(H).is_empty()
        assert R.disjoint_from(H, interior=True) == E.disjoint_from(H, interior=True)
        # a polytope touching R from outside, exactly: a supporting halfplane
        d = _grid(rng, (n,), 1.0)
        if np.any(d != 0):
            h = R.support(d)
            touch = HPolytope([[-v for v in d]], [-h], exact=True).intersection(
                box([-9, -9], [9, 9], exact=True)
            )
            assert R.disjoint_from(touch, interior=True)
            assert not R.disjoint_from(touch)
            assert not R.subset_of(HPolytope([list(d)], [h - Fraction(1, 10**12)], exact=True))
            assert R.subset_of(HPolytope([list(d)], [h], exact=True))
