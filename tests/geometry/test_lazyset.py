"""The shared interface: disjoint_from's decision paths (prefilter, witness, separation
search, LP) must all agree with an explicit LP oracle, and contains/is_empty likewise."""

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.optimize import linprog

from ltlcomm.geometry import HPolytope, ReachSet, VPolytope, Zonotope, box
from ltlcomm.geometry.generate import random_hpolytope, random_vpolytope, random_zonotope
from ltlcomm.geometry.lazyset import _gilbert_separation

seeds = st.integers(0, 2**32 - 1)


def _tau_vertices(V, H):
    """Oracle: max tau with x in conv(V) (convex weights) and a_i x + tau |a_i| <= b_i."""
    k = V.shape[0]
    A = np.asarray(H.A, float)
    nr = np.linalg.norm(A, axis=1)
    A_ub = np.concatenate([A @ V.T, nr[:, None]], axis=1)
    A_eq = np.concatenate([np.ones((1, k)), np.zeros((1, 1))], axis=1)
    c = np.zeros(k + 1)
    c[-1] = -1
    res = linprog(
        c,
        A_ub=A_ub,
        b_ub=np.asarray(H.b, float),
        A_eq=A_eq,
        b_eq=[1],
        bounds=[(0, None)] * k + [(None, 1)],
    )
    assert res.status == 0
    return -res.fun


def test_each_decision_path_by_hand():
    Z = Zonotope([0, 0], [[1, 1], [0, 1]])  # a parallelogram, vertices (±2, ±1), (0, ±1)
    far = box([5, 5], [6, 6])  # a facet separates (prefilter)
    over = box([-0.1, -0.1], [0.1, 0.1])  # the centre is a witness
    diag = box([1.55, -0.45], [1.65, -0.35])  # beyond the edge x - y = 1 of Z... see below
    # the edge through (0, -1) and (2, 1) is x - y = 1; diag's corner (1.55, -0.35) has
    # x - y = 1.9 > 1, so they are disjoint, but no facet of the box separates them
    assert Z.support([1, -1]) == 1.0
    assert all(Z.disjoint_from(O) for O in (far, diag))
    assert not Z.disjoint_from(over)
    assert _gilbert_separation(Z, diag)
    assert not _gilbert_separation(Z, over)
    touch = box([2, 1], [3, 2])  # touches the vertex (2, 1) only
    assert Z.disjoint_from(touch, interior=True) and not Z.disjoint_from(touch)
    assert not _gilbert_separation(Z, touch)  # distance 0: closed sets meet
    # interiors: a unit d with h_Z(d) + h_touch(-d) <= 0 exists (d = (1, 1)/sqrt 2)
    assert _gilbert_separation(Z, touch, interior=True)
    A = np.asarray(touch.A, float)
    E = np.zeros((0, 2))
    assert Z._disjoint_lp(
        A, np.asarray(touch.b, float), E, np.zeros(0), interior=True, mode=False, tol=1e-9
    )
    assert not Z._disjoint_lp(
        A, np.asarray(touch.b, float), E, np.zeros(0), interior=False, mode=False, tol=1e-9
    )


@settings(max_examples=60)
@given(seeds, st.integers(2, 4), st.sampled_from(["zonotope", "vpolytope", "hpolytope", "reach"]))
def test_disjoint_from_agrees_with_lp_oracle(seed, n, kind):
    rng = np.random.default_rng(seed)
    if kind == "zonotope":
        S = random_zonotope(rng, n)
    elif kind == "vpolytope":
        S = random_vpolytope(rng, n)
    elif kind == "hpolytope":
        S = random_hpolytope(rng, n, scale=1.0)
    else:
        S = ReachSet.from_set(random_hpolytope(rng, n, scale=1.0)).minkowski_sum(
            random_zonotope(rng, n, scale=0.5)
        )
    V = S.vertices() if not isinstance(S, VPolytope) else S.points
    for _ in range(4):
        c = rng.uniform(-3, 3, size=n)
        r = rng.uniform(0.1, 1.5, size=n)
        H = box(c - r, c + r) if rng.random() < 0.6 else random_hpolytope(rng, n, scale=1.5)
        tau = _tau_vertices(np.asarray(V, float), H)
        if abs(tau) > 1e-7:
            assert S.disjoint_from(H) == (tau < 0)
            assert S.disjoint_from(H, interior=True) == (tau <= 0)
            # the search never claims a false separation (closed or interior sense)
            if _gilbert_separation(S, H):
                assert tau < 0
            if _gilbert_separation(S, H, interior=True):
                assert tau <= 0


@settings(max_examples=40)
@given(seeds, st.integers(2, 3))
def test_contains_and_is_empty_against_vertices(oracle, seed, n):
    rng = np.random.default_rng(seed)
    S = ReachSet.from_set(random_vpolytope(rng, n)).minkowski_sum(random_zonotope(rng, n))
    V = oracle.hull_vertices(S.vertices())
    assert not S.is_empty()
    for x in rng.uniform(-4, 4, size=(15, n)):
        inside = oracle.in_hull(V, x[None, :], tol=1e-7)[0]
        outside = not oracle.in_hull(V, x[None, :], tol=-1e-7)[0]
        if inside != outside:  # not within 1e-7 of the boundary
            continue
        assert S.contains(x) == bool(inside)


def test_empty_set_paths():
    E = HPolytope([[1, 0], [-1, 0]], [0, -1])
    assert E.is_empty() and E.disjoint_from(box([-5, -5], [5, 5]))
    assert VPolytope(np.zeros((0, 2))).is_empty()
    assert VPolytope(np.zeros((0, 2))).disjoint_from(box([-5, -5], [5, 5]))
