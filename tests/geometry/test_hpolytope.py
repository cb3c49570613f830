from fractions import Fraction

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.spatial import ConvexHull

from ltlcomm.errors import DimensionError, EmptySetError, NonFiniteError, UnboundedSetError
from ltlcomm.geometry import HPolytope, VPolytope, Zonotope, box, simplex
from ltlcomm.geometry.generate import random_hpolytope, random_vpolytope

seeds = st.integers(0, 2**32 - 1)
dims = st.integers(2, 4)

TRIANGLE = HPolytope([[-1, 0], [0, -1], [1, 1]], [0, 0, 1])  # vertices (0,0), (1,0), (0,1)


# --- hand-checked cases ----------------------------------------------------------------


def test_triangle_by_hand():
    P = TRIANGLE
    assert P.dim == 2
    assert not P.is_empty() and P.is_bounded()
    assert P.contains([0.25, 0.25]) and P.contains([1, 0]) and not P.contains([0.6, 0.6])
    assert P.support([1, 1]) == 1.0
    assert P.support([-1, -1]) == 0.0
    assert P.support_many([[1, 0], [0, 2]]).tolist() == [1.0, 2.0]
    assert sorted(map(tuple, P.vertices().tolist())) == [(0, 0), (0, 1), (1, 0)]
    assert P.support_vector([1, -1]).tolist() == [1, 0]
    lo, hi = P.bounding_box()
    assert lo.tolist() == [0, 0] and hi.tolist() == [1, 1]
    assert P.volume() == pytest.approx(0.5)
    c, r = P.chebyshev_center()
    assert r == pytest.approx(1 / (2 + np.sqrt(2)))
    assert c == pytest.approx([r, r])


def test_exact_triangle_by_hand():
    P = HPolytope([[-1, 0], [0, -1], [3, 3]], [0, 0, 1], exact=True)  # legs of length 1/3
    assert P.support([1, 0]) == Fraction(1, 3)
    assert P.volume() == Fraction(1, 18)
    assert P.contains(["1/6", "1/6"]) and not P.contains(["1/6", "1/5"])
    assert P.subset_of(box([0, 0], ["1/3", "1/3"], exact=True))
    assert not P.subset_of(box([0, 0], ["1/3", "33/100"], exact=True))


def test_unbounded_and_empty():
    H = HPolytope([[1, 0]], [1])  # halfplane x <= 1
    assert not H.is_bounded() and not H.is_empty()
    assert H.support([1, 0]) == 1.0 and H.support([0, 1]) == np.inf
    pts, rays, lines = H.generators()
    assert pts.shape[0] == 1 and rays.tolist() == [[-1, 0]] and lines.shape[0] == 1
    with pytest.raises(UnboundedSetError, match="1 rays and 1 lines"):
        H.to_v()
    with pytest.raises(UnboundedSetError):
        H.bounding_box()
    E = HPolytope([[1, 0], [-1, 0]], [0, -1])  # x <= 0 and x >= 1
    assert E.is_empty() and E.is_bounded()
    assert E.support([1, 0]) == -np.inf
    assert E.vertices().shape == (0, 2)
    with pytest.raises(EmptySetError):
        E.bounding_box()
    with pytest.raises(EmptySetError):
        E.chebyshev_center()
    assert E.subset_of(box([5, 5], [6, 6]))  # the empty set is a subset of anything


def test_equalities():
    # the segment from (0, 0) to (1, 1): x = y, 0 <= x <= 1
    S = HPolytope([[1, 0], [-1, 0]], [1, 0], Aeq=[[1, -1]], beq=[0])
    assert S.contains([0.5, 0.5]) and not S.contains([0.5, 0.4])
    assert sorted(map(tuple, S.vertices().tolist())) == [(0, 0), (1, 1)]
    assert S.volume() == 0.0
    c, r = S.chebyshev_center()
    assert r == pytest.approx(np.sqrt(2) / 2) and c == pytest.approx([0.5, 0.5])
    assert S.subset_of(box([0, 0], [1, 1]))
    assert not box([0, 0], [1, 1]).subset_of(S)
    assert box([0, 0], [1, 1]).disjoint_from(S, interior=True)  # a segment has no interior
    assert not box([0, 0], [1, 1]).disjoint_from(S)
    assert box([2, 2], [3, 3]).disjoint_from(S)
    # a box given with a redundant row: canonical form drops it and finds x = 1 as equality
    P = HPolytope([[1, 0], [-1, 0], [0, 1], [0, -1], [1, 1]], [1, -1, 1, 0, 5])
    Q = P.remove_redundancy()
    assert Q.Aeq.shape[0] == 1 and Q.A.shape[0] == 2
    assert Q.equals(P)


def test_operations_by_hand():
    B = box([0, 0], [2, 2])
    assert B.intersection(box([1, 1], [3, 3])).equals(box([1, 1], [2, 2]))
    assert B.minkowski_sum(box([-1, 0], [1, 0.5])).equals(box([-1, 0], [3, 2.5]))
    assert B.pontryagin_difference(box([-0.5, -0.5], [0.5, 0.5])).equals(box([0.5] * 2, [1.5] * 2))
    assert B.affine_map([[2, 0], [0, 1]], [1, 0]).equals(box([1, 0], [5, 2]))
    assert B.translate([1, -1]).equals(box([1, -1], [3, 1]))
    seg = B.affine_map([[1, 1]])  # x + y over the square: [0, 4]
    assert seg.dim == 1 and seg.equals(box([0], [4]))
    proj = box([0, 1, 2], [1, 2, 3]).project([2, 0])
    assert proj.equals(box([2, 0], [3, 1]))
    assert TRIANGLE.pontryagin_difference(TRIANGLE).equals(
        HPolytope(np.eye(2), [0, 0], Aeq=np.eye(2), beq=[0, 0])
    )
    assert simplex(3).volume() == pytest.approx(1 / 6)
    assert not B.equals(box([0, 0], [2, 2.01]))


def test_errors_name_arguments():
    with pytest.raises(DimensionError, match=r"b must have length 2, got shape \(3,\)"):
        HPolytope([[1, 0], [0, 1]], [1, 2, 3])
    with pytest.raises(DimensionError, match=r"Aeq must have 2 columns"):
        HPolytope([[1, 0]], [1], Aeq=[[1, 0, 0]], beq=[0])
    with pytest.raises(NonFiniteError, match="b contains NaN"):
        HPolytope([[1, 0]], [np.nan])
    with pytest.raises(DimensionError, match="x must have length 2"):
        TRIANGLE.contains([0, 0, 0])
    with pytest.raises(DimensionError, match="H has dimension 3"):
        TRIANGLE.subset_of(box([0, 0, 0], [1, 1, 1]))
    with pytest.raises(DimensionError, match="dims"):
        TRIANGLE.project([0, 5])
    with pytest.raises(EmptySetError, match=r"lo\[1\] = 2.0 > hi\[1\] = 1.0"):
        box([0, 2], [1, 1])


def test_arrays_are_read_only():
    with pytest.raises(ValueError, match="read-only"):
        TRIANGLE.A[0, 0] = 5


# --- property tests against Qhull --------------------------------------------------------


@settings(max_examples=40)
@given(seeds, dims)
def test_vertices_match_qhull_halfspace_intersection(oracle, seed, n):
    P = random_hpolytope(np.random.default_rng(seed), n)
    center, _ = P.chebyshev_center()
    expected = oracle.halfspace_vertices(P.A, P.b, center)
    assert oracle.same_points(P.vertices(), expected)


@settings(max_examples=40)
@given(seeds, dims)
def test_contains_support_and_bounding_box_match_vertices(oracle, seed, n):
    rng = np.random.default_rng(seed)
    P = random_hpolytope(rng, n)
    V = oracle.halfspace_vertices(P.A, P.b, P.chebyshev_center()[0])
    D = rng.normal(size=(6, n))
    assert np.allclose(P.support_many(D), (D @ V.T).max(axis=1), atol=1e-7)
    for d in D[:2]:
        assert P.support_vector(d) @ d == pytest.approx((V @ d).max(), abs=1e-7)
    lo, hi = P.bounding_box()
    assert np.allclose(lo, V.min(axis=0)) and np.allclose(hi, V.max(axis=0))
    X = rng.uniform(lo - 0.5, hi + 0.5, size=(40, n))
    inside = oracle.in_hull(V, X, tol=1e-9)
    margin = np.min(np.abs(X @ P.A.T - P.b), axis=1) > 1e-6  # skip points on a facet
    got = np.array([P.contains(x) for x in X])
    assert (got[margin] == inside[margin]).all()


@settings(max_examples=40)
@given(seeds, dims)
def test_volume_matches_qhull_and_exact(seed, n):
    P = random_hpolytope(np.random.default_rng(seed), n)
    V = P.vertices()
    assert P.volume() == pytest.approx(ConvexHull(V).volume, rel=1e-9)
    Pe = HPolytope(P.A, P.b, exact=True)
    assert float(Pe.volume()) == pytest.approx(ConvexHull(V).volume, rel=1e-9)


@settings(max_examples=30)
@given(seeds, dims)
def test_minkowski_sum_matches_qhull_of_pairwise_sums(oracle, seed, n):
    rng = np.random.default_rng(seed)
    P = random_hpolytope(rng, n)
    Q = random_vpolytope(rng, n)
    S = P.minkowski_sum(Q)
    sums = (P.vertices()[:, None, :] + Q.vertices()[None, :, :]).reshape(-1, n)
    assert oracle.same_points(S.vertices(), oracle.hull_vertices(sums))


@settings(max_examples=30)
@given(seeds, dims)
def test_intersection_by_sampling(seed, n):
    rng = np.random.default_rng(seed)
    P = random_hpolytope(rng, n)
    Q = random_hpolytope(rng, n)
    I = P.intersection(Q)
    X = rng.uniform(-3, 3, size=(80, n))
    for x in X:
        assert I.contains(x) == (P.contains(x) and Q.contains(x))
    for v in I.vertices():
        assert P.contains(v, tol=1e-7) and Q.contains(v, tol=1e-7)


@settings(max_examples=30)
@given(seeds, dims)
def test_pontryagin_difference_by_vertex_translates(seed, n):
    # oracle: x in P - Q  iff  x + q in P for every vertex q of Q
    rng = np.random.default_rng(seed)
    P = random_hpolytope(rng, n, scale=2.0)
    Q = random_vpolytope(rng, n, scale=0.4)
    D = P.pontryagin_difference(Q)
    Vq = Q.vertices()
    for x in rng.uniform(-3, 3, size=(60, n)):
        slack = np.min(P.b - (x + Vq) @ P.A.T)
        if abs(slack) > 1e-7:
            assert D.contains(x) == (slack > 0)
    assert D.minkowski_sum(Q).subset_of(P, tol=1e-7) if not D.is_empty() else True


@settings(max_examples=30)
@given(seeds, dims)
def test_affine_maps_invertible_and_projection(oracle, seed, n):
    rng = np.random.default_rng(seed)
    P = random_hpolytope(rng, n)
    M = rng.integers(-1, 2, size=(n, n)).astype(float) + 5 * np.eye(n)  # diagonally dominant
    t = rng.normal(size=n)
    img = P.affine_map(M, t)
    assert oracle.same_points(img.vertices(), oracle.hull_vertices(P.vertices() @ M.T + t))
    # a general (non-square) map goes through the generators
    N = rng.normal(size=(2, n))
    low = P.affine_map(N)
    assert oracle.same_points(low.vertices(), oracle.hull_vertices(P.vertices() @ N.T))
    proj = P.project([0, n - 1])
    assert oracle.same_points(proj.vertices(), oracle.hull_vertices(P.vertices()[:, [0, n - 1]]))


@settings(max_examples=30)
@given(seeds, dims)
def test_chebyshev_ball_is_inside_and_touches(seed, n):
    P = random_hpolytope(np.random.default_rng(seed), n)
    c, r = P.chebyshev_center()
    slack = (P.b - P.A @ c) / np.linalg.norm(P.A, axis=1)
    assert r > 0 and np.all(slack >= r - 1e-7)
    # optimal: a larger ball around a nearby point does not fit (the LP's dual certificate
    # is not checked here; instead: shrinking every offset by r leaves a lower-dim. set)
    shrunk = HPolytope(P.A, P.b - (r + 1e-6) * np.linalg.norm(P.A, axis=1))
    assert shrunk.is_empty()


@settings(max_examples=30)
@given(seeds, dims)
def test_redundancy_removal_and_equality(seed, n):
    rng = np.random.default_rng(seed)
    P = random_hpolytope(rng, n, nfacets=2 * n + 4)
    Q = P.remove_redundancy()
    assert Q.equals(P) and P.equals(Q)
    hull = ConvexHull(P.vertices())
    facets = {tuple(np.round(e / np.abs(e[:-1]).max(), 6)) for e in hull.equations}
    assert Q.A.shape[0] == len(facets)
    # canonical: another description of the same set gives the same rows
    R = P.to_v().to_h().remove_redundancy()
    assert np.allclose(R.A, Q.A) and np.allclose(R.b, Q.b)
    Qe = HPolytope(P.A, P.b, exact=True).remove_redundancy()
    assert Qe.A.shape == Q.A.shape and Qe.equals(HPolytope(P.A, P.b, exact=True))
    bigger = HPolytope(P.A, P.b + 0.01)
    assert P.subset_of(bigger) and not bigger.subset_of(P) and not bigger.equals(P)


@settings(max_examples=20)
@given(seeds, st.integers(1, 3))
def test_sample_is_inside_and_uniform(seed, n):
    rng = np.random.default_rng(seed)
    P = random_hpolytope(rng, n)
    X = P.sample(3000, rng)
    assert X.shape == (3000, n) and all(P.contains(x, tol=1e-9) for x in X[:300])
    # uniform: the share of samples in a sub-box matches the volume ratio (5 sigma)
    lo, hi = P.bounding_box()
    mid = (lo + hi) / 2
    half = P.intersection(HPolytope(np.eye(n)[:1], [mid[0]]))
    p = half.volume() / P.volume()
    share = np.mean(X[:, 0] <= mid[0])
    assert abs(share - p) <= 5 * np.sqrt(p * (1 - p) / 3000) + 1e-9


def test_sample_thin_polytope_uses_triangulation():
    thin = HPolytope([[-1, 0], [0, -1], [1, 40]], [0, 0, 1])  # a sliver, 2.5% of its box
    X = thin.sample(500, np.random.default_rng(1))
    assert X.shape == (500, 2) and all(thin.contains(x) for x in X)
    assert np.all(X @ np.array([1, 40]) <= 1 + 1e-9)


@settings(max_examples=30)
@given(seeds, dims)
def test_exact_and_float_answers_agree(seed, n):
    rng = np.random.default_rng(seed)
    P = random_hpolytope(rng, n)
    Pe = HPolytope(P.A, P.b, exact=True)
    Ve = Pe.vertices()
    assert all(isinstance(v, Fraction) for v in Ve.ravel())
    assert np.allclose(np.sort(np.asarray(Ve, float), axis=0), np.sort(P.vertices(), axis=0))
    # vertices satisfy the constraints exactly, each with n tight rows
    for v in Ve:
        assert (Pe.A @ v <= Pe.b).all()
        assert int(np.sum(Pe.A @ v == Pe.b)) >= n
    H = random_hpolytope(rng, n, scale=3.0)
    He = HPolytope(H.A, H.b, exact=True)
    assert P.subset_of(H) == Pe.subset_of(He) or _near_boundary(P, H)
    assert P.disjoint_from(H) == Pe.disjoint_from(He) or _near_boundary(P, H)


def _near_boundary(P, H):
    return bool(np.min(np.abs(P.support_many(H.A) - H.b)) < 1e-6)


def test_vpolytope_round_trip_and_zonotope_sum():
    V = VPolytope([[0, 0], [1, 0], [0, 1]])
    assert V.to_h().equals(TRIANGLE)
    Z = Zonotope([0, 0], [[0.5], [0]])
    S = TRIANGLE.minkowski_sum(Z)
    assert S.support([1, 0]) == pytest.approx(1.5) and S.support([-1, 0]) == pytest.approx(0.5)


@settings(max_examples=50)
@given(seeds, dims, st.integers(1, 6))
def test_is_empty_and_is_bounded_against_exact_cdd_and_lps(seed, n, m):
    # random halfspaces, often empty or unbounded; oracles: the exact generators of
    # cdd.gmp (no points = empty, rays or lines = unbounded) and scipy's linprog directly
    from scipy.optimize import linprog

    rng = np.random.default_rng(seed)
    A = rng.integers(-3, 4, size=(m, n)).astype(float)
    b = rng.integers(-3, 4, size=m).astype(float)
    P = HPolytope(A, b)
    Pe = HPolytope(A, b, exact=True)
    pts, rays, lines = Pe.generators()
    empty = pts.shape[0] == 0
    feas = linprog(np.zeros(n), A_ub=A, b_ub=b, bounds=[(None, None)] * n)
    assert empty == (feas.status == 2)
    assert P.is_empty() == empty == Pe.is_empty()
    bounded = empty or (rays.shape[0] == 0 and lines.shape[0] == 0)
    if not empty:
        unb = any(
            linprog(-s * np.eye(n)[i], A_ub=A, b_ub=b, bounds=[(None, None)] * n).status == 3
            for i in range(n)
            for s in (1, -1)
        )
        assert bounded == (not unb)
    assert P.is_bounded() == bounded == Pe.is_bounded()


def test_exact_equality_has_no_tolerance():
    P = box([0, 0], ["1/3", 1], exact=True)
    Q = HPolytope([[3, 0], [-1, 0], [0, 1], [0, -1]], [1, 0, 1, 0], exact=True)
    assert P.equals(Q) and Q.equals(P)
    assert not P.equals(box([0, 0], ["333333333/1000000000", 1], exact=True))
    # float mode with its tolerance calls these equal
    assert box([0, 0], [1 / 3, 1]).equals(box([0, 0], [0.3333333333, 1]), tol=1e-9)


# --- redundancy removal by linear programs ---------------------------------------------


def test_remove_redundancy_by_hand():
    # the unit square with two redundant rows: x + y <= 5 (far away) and a copy of x <= 1
    A = [[1, 0], [0, 1], [-1, 0], [0, -1], [1, 1], [1, 0]]
    b = [1, 1, 0, 0, 5, 1]
    P = HPolytope(A, b)
    Q = P.remove_redundancy(canonical=False)
    # one of the two copies of x <= 1 stays, x + y <= 5 goes; the order is kept
    assert Q.A.tolist() == [[0, 1], [-1, 0], [0, -1], [1, 0]]
    assert Q.b.tolist() == [1, 0, 0, 1]
    assert Q.equals(P)
    # nothing to drop: the same object back
    assert Q.remove_redundancy(canonical=False) is Q
    # exact mode: Fractions in, Fractions out, decided without tolerance; x + y <= 2 only
    # touches the square at its corner (1, 1): redundant, exactly
    E = HPolytope([[1, 0], [0, 1], [-1, 0], [0, -1], [1, 1]], [1, 1, 0, 0, 2], exact=True)
    R = E.remove_redundancy(canonical=False)
    assert R.exact and R.A.shape == (4, 2) and isinstance(R.b[0], Fraction)
    F = HPolytope(
        [[1, 0], [0, 1], [-1, 0], [0, -1], [1, 1]], ["1", "1", "0", "0", "1999/1000"], exact=True
    )
    assert F.remove_redundancy(canonical=False).A.shape == (5, 2)  # cuts the corner
    # canonical form of a 5-D cube with a redundant diagonal row (the LP path, dim > 3)
    C = HPolytope(np.vstack([np.eye(5), -np.eye(5), np.ones((1, 5))]), [1] * 10 + [6])
    K = C.remove_redundancy()
    assert K.A.shape == (10, 5) and K.equals(box([-1] * 5, [1] * 5))


def test_remove_redundancy_of_a_15d_simplex_cut_by_a_box():
    # a simplex {x >= 0, sum x <= 3} cut by the box [0, 1]^15: 2^15 - ... vertices, so no
    # vertex enumeration; the LP path keeps the 31 rows that are facets and drops none
    n = 15
    S = simplex(n, 3)
    P = S.intersection(box([0] * n, [1] * n))
    Q = P.remove_redundancy(canonical=False)
    assert Q.A.shape == (31, n)  # x_i >= 0 appears twice (simplex and box): one goes
    # with sum x <= 20 instead, the simplex row is redundant too
    P2 = simplex(n, 20).intersection(box([0] * n, [1] * n))
    assert P2.remove_redundancy(canonical=False).A.shape == (2 * n, n)
    K = P2.remove_redundancy()
    assert K.A.shape == (2 * n, n) and np.allclose(np.abs(K.A).max(axis=1), 1)


def _facets(P):
    """The facets of a full-dimensional bounded polytope from its vertices (Qhull)."""
    hull = ConvexHull(P.vertices())
    return {tuple(np.round(e / np.abs(e[:-1]).max(), 6)) for e in hull.equations}


@settings(max_examples=40)
@given(seeds, st.integers(1, 4), st.booleans())
def test_lp_redundancy_removal_agrees_with_vertex_enumeration(seed, n, exact):
    rng = np.random.default_rng(seed)
    P = random_hpolytope(rng, n, nfacets=2 * n + 3)
    # duplicate a row and add a row far outside, both redundant
    A = np.vstack([P.A.astype(float), P.A[:1].astype(float), np.ones((1, n))])
    b = np.concatenate([P.b.astype(float), P.b[:1].astype(float), [1e3]])
    R = HPolytope(A, b, exact=exact)
    Q = R.remove_redundancy(canonical=False)
    # the same set
    assert Q.equals(R) and R.equals(Q)
    # no redundant row left: dropping any one row makes the set larger
    for i in range(Q.A.shape[0]):
        keep = np.arange(Q.A.shape[0]) != i
        assert not HPolytope(Q.A[keep], Q.b[keep], exact=exact).subset_of(Q)
    # as many rows as the hull of the vertices has facets (n >= 2; an interval has 2)
    if n >= 2:
        assert Q.A.shape[0] == len(_facets(HPolytope(A, b)))
    else:
        assert Q.A.shape[0] == 2
    # the kept rows are rows of the input, in their order (a subsequence)
    rows = iter(np.column_stack([A, b]).tolist())
    assert all(r in rows for r in np.column_stack([Q.A, Q.b]).astype(float).tolist())
