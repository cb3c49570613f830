from fractions import Fraction

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from ltlcomm.errors import DimensionError
from ltlcomm.geometry.lp import solve_lp


def test_hand_cases():
    # max x + y on the unit square: 2 at (1, 1)
    A = [[1, 0], [0, 1], [-1, 0], [0, -1]]
    b = [1, 1, 0, 0]
    for exact in (False, True):
        r = solve_lp([1, 1], A, b, maximize=True, exact=exact)
        assert r.status == "optimal" and r.value == 2
        assert list(r.x) == [1, 1]
    # infeasible: x <= 0 and x >= 1
    for exact in (False, True):
        assert solve_lp([1], [[1], [-1]], [0, -1], exact=exact).status == "infeasible"
    # unbounded: max x with x >= 0
    for exact in (False, True):
        assert solve_lp([1], [[-1]], [0], maximize=True, exact=exact).status == "unbounded"
    # bounds and equalities; exact thirds
    r = solve_lp([1, 0], A_eq=[[3, 0]], b_eq=[1], lower=[0, 0], upper=[1, 1], exact=True)
    assert r.value == Fraction(1, 3)


def test_variables_are_free_by_default():
    r = solve_lp([1], [[1]], [5], maximize=False, lower=None)
    assert r.status == "unbounded"


def test_shapes_are_checked():
    with pytest.raises(DimensionError, match="A_ub must have 2 columns"):
        solve_lp([1, 1], [[1, 2, 3]], [1])
    with pytest.raises(DimensionError, match="lower/upper"):
        solve_lp([1, 1], lower=[0])


@settings(max_examples=60)
@given(st.integers(0, 2**32 - 1), st.integers(1, 4), st.integers(1, 7))
def test_float_and_exact_agree(seed, n, m):
    rng = np.random.default_rng(seed)
    A = rng.integers(-3, 4, size=(m, n)).astype(float)
    b = rng.integers(-2, 5, size=m).astype(float)
    c = rng.integers(-3, 4, size=n).astype(float)
    lo = -np.full(n, 5.0)
    hi = np.full(n, 5.0) if rng.random() < 0.7 else np.full(n, np.inf)
    rf = solve_lp(c, A, b, lower=lo, upper=hi, maximize=True)
    re = solve_lp(c, A, b, lower=lo, upper=hi, maximize=True, exact=True)
    assert rf.status == re.status
    if re.status == "optimal":
        assert abs(rf.value - float(re.value)) <= 1e-7
        # the exact optimum is feasible, exactly
        x = re.x
        assert all(sum(Fraction(A[i, j]) * x[j] for j in range(n)) <= b[i] for i in range(m))
