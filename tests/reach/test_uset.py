"""The search's uncertain sets: by hand, and against vertex enumeration and ltlcomm.geometry."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.spatial import ConvexHull

from ltlcomm.geometry import ReachSet, VPolytope, box
from ltlcomm.reach.feasibility import _separated_planar
from ltlcomm.reach.uset import (
    UncertainSet,
    as_halfspaces,
    closed_loop_maps,
    disturbance_sums,
    explicit,
    path_sets,
)


def test_box_support_and_affine_map_by_hand():
    S = UncertainSet.box([1.0, 0.0], [1.0, 0.5])  # [0, 2] x [-0.5, 0.5]
    assert S.support([1, 0]) == 2.0
    assert S.support([0, -1]) == 0.5
    assert S.support([1, 1]) == 2.5
    R = S.affine_map([[0, -1], [1, 0]], [10, 0])  # rotate by 90 degrees, shift
    lo, hi = R.bounding_box()
    np.testing.assert_allclose(lo, [9.5, 0.0])
    np.testing.assert_allclose(hi, [10.5, 2.0])
    assert R.contains([10.0, 1.0]) and not R.contains([11.0, 1.0])


def test_from_polytope_recognises_boxes_and_uses_vertices_otherwise():
    B = UncertainSet.from_polytope(box([0, 0], [2, 4]))
    assert not B.parts and B.G.shape == (2, 2)
    tri = SimpleNamespace(
        A=np.array([[-1.0, 0], [0, -1], [1, 1]]),
        b=np.array([0.0, 0, 1]),
        vertices=lambda: np.array([[0.0, 0], [1, 0], [0, 1]]),
    )
    T = UncertainSet.from_polytope(tri)
    assert T.parts and T.support([1, 1]) == pytest.approx(1.0)
    assert T.support([-1, -1]) == pytest.approx(0.0)


def test_depth_into_by_hand():
    S = UncertainSet.box([0.0, 0.0], [1.0, 1.0])
    H = as_halfspaces(box([0.5, -5], [3, 5]), 2)
    assert S.depth_into(H) == pytest.approx(0.5)  # the point (1, 0) is 0.5 inside
    far = as_halfspaces(box([2, -5], [3, 5]), 2)
    assert S.depth_into(far) == pytest.approx(-1.0)  # the closest point is 1 away


def test_as_halfspaces_lifts_position_regions_and_finds_cylinders():
    sq = box([1, 1], [2, 2])
    H = as_halfspaces(sq, 4)
    assert H.A.shape == (4, 4) and H.p == 2 and H.vertices is not None
    assert H.contains([1.5, 1.5, 100, -100]) and not H.contains([2.5, 1.5, 0, 0])
    cyl = SimpleNamespace(A=np.hstack([sq.A, np.zeros((4, 2))]), b=sq.b)
    H2 = as_halfspaces(cyl, 4)
    assert H2.p == 2 and H2.vertices is not None


def test_disturbance_sums_and_path_sets_by_hand():
    A = np.array([[2.0]])
    W = box([-0.1], [0.1])
    D = disturbance_sums(A, W, 3)
    assert [round(d.support([1.0]), 9) for d in D] == [0.0, 0.1, 0.3, 0.7]
    # x+ = x + u, K = -1/2: Phi_1 = 1/2, Phi_2 = 0
    X0 = UncertainSet.box([0.0], [1.0])
    states = np.array([[0.0], [1.0], [2.0], [2.5]])
    sets = path_sets(np.eye(1), np.eye(1), np.array([[-0.5]]), W, X0, states, (0, 2, 3))
    half = [round(s.support([1.0]) - x[0], 9) for s, x in zip(sets, states, strict=True)]
    # X_1: 1/2 * 1 + 0.1; X_2: 0 * 1 + 0.2; X_3: 1/2 * 0.2 + 0.1
    assert half == [1.0, 0.6, 0.2, 0.2]


def test_closed_loop_maps_match_powers():
    A = np.array([[1.0, 0.5], [0.0, 1.0]])
    B = np.array([[0.125], [0.5]])
    K = np.array([[-0.3, -0.7]])
    Apow, Gam, Phi = closed_loop_maps(A, B, K, 5)
    for L in range(6):
        AL = np.linalg.matrix_power(A, L)
        GL = sum((np.linalg.matrix_power(A, j) @ B for j in range(L)), np.zeros((2, 1)))
        np.testing.assert_allclose(Apow[L], AL)
        np.testing.assert_allclose(Gam[L], GL)
        np.testing.assert_allclose(Phi[L], AL + GL @ K)


@st.composite
def usets(draw, n=2):
    seed = draw(st.integers(0, 2**32 - 1))
    rng = np.random.default_rng(seed)
    g = draw(st.integers(0, 3))
    r = draw(st.integers(0 if g else 1, 2))
    c = rng.normal(size=n)
    G = rng.normal(size=(n, g))
    parts = tuple(rng.normal(size=(int(rng.integers(1, 5)), n)) for _ in range(r))
    return UncertainSet(c, G, parts)


@settings(max_examples=60)
@given(S=usets(), seed=st.integers(0, 2**32 - 1))
def test_support_matches_vertex_enumeration(S, seed):
    # Oracle: enumerate the vertices (sign patterns, pairwise sums, hull) and maximise.
    D = np.random.default_rng(seed).normal(size=(8, 2))
    V = explicit(S)
    pts = V.c + V.parts[0]
    np.testing.assert_allclose(S.support_many(D), (D @ pts.T).max(axis=1), atol=1e-9)


@settings(max_examples=60)
@given(S=usets(), seed=st.integers(0, 2**32 - 1))
def test_contains_matches_the_convex_hull(S, seed):
    rng = np.random.default_rng(seed)
    pts = explicit(S).c + explicit(S).parts[0]
    lo, hi = pts.min(axis=0) - 0.5, pts.max(axis=0) + 0.5
    try:
        hull = ConvexHull(pts)
    except Exception:  # flat sets: skip the hull oracle, keep the vertices' membership
        for p in pts:
            assert S.contains(p, tol=1e-7)
        return
    for x in rng.uniform(lo, hi, size=(10, 2)):
        margin = float(np.max(hull.equations[:, :2] @ x + hull.equations[:, 2]))
        if abs(margin) < 1e-6:
            continue
        assert S.contains(x) == (margin < 0)


@settings(max_examples=60)
@given(S=usets(), seed=st.integers(0, 2**32 - 1))
def test_depth_into_agrees_with_geometry_disjointness(S, seed):
    # Oracle: ltlcomm.geometry's own lazy set and LP.
    rng = np.random.default_rng(seed)
    lo = rng.uniform(-3, 2, size=2)
    H = box(lo, lo + rng.uniform(0.1, 2, size=2))
    terms = [(np.eye(2), VPolytope(P)) for P in S.parts]
    R = ReachSet(S.c, terms, S.G)
    depth = S.depth_into(as_halfspaces(H, 2))
    if abs(depth) < 1e-7:
        return
    assert (depth < 0) == R.disjoint_from(H)
    assert (depth <= 0) == R.disjoint_from(H, interior=True)


@settings(max_examples=60)
@given(seed=st.integers(0, 2**32 - 1), closed=st.booleans())
def test_planar_separation_is_exact_for_zonotopes(seed, closed):
    # Oracle: the LP (depth_into). A 4-D zonotope against a cylinder over a polygon.
    rng = np.random.default_rng(seed)
    S = UncertainSet(rng.normal(size=4) * 1.5, rng.normal(size=(4, int(rng.integers(1, 6)))) * 0.5)
    lo = rng.uniform(-2, 1, size=2)
    H = as_halfspaces(box(lo, lo + rng.uniform(0.2, 2, size=2)), 4)
    depth = S.depth_into(H)
    if abs(depth) < 1e-7:
        return
    low = -S.support_many(-H.A)
    if np.any(low > H.b) or np.any(low >= H.b):
        return  # a facet of H separates: the planar test is not reached in the search
    assert _separated_planar(S, H, 1e-9, closed) == (depth < 0)


@settings(max_examples=40)
@given(S=usets(n=3))
def test_projected_polygon_is_the_hull_of_the_projected_vertices(S):
    # Oracle: enumerate all vertices in 3-D, project, take scipy's planar hull.
    pts = (explicit(S).c + explicit(S).parts[0])[:, :2]
    poly = S.project_polygon((0, 1))
    try:
        hull = ConvexHull(pts)
    except Exception:
        return  # flat projection
    np.testing.assert_allclose(
        sorted(map(tuple, np.round(poly, 8))),
        sorted(map(tuple, np.round(pts[hull.vertices], 8))),
        atol=1e-7,
    )
