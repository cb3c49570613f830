from fractions import Fraction

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from ltlcomm.errors import DimensionError, GeometryError, NonFiniteError
from ltlcomm.geometry._numbers import as_matrix, as_vector, exact_det, exact_solve, fraction_array


def test_fraction_array_is_exact():
    a = fraction_array([0.1, "1/3", 2, Fraction(5, 7)])
    assert a.tolist() == [Fraction(0.1), Fraction(1, 3), Fraction(2), Fraction(5, 7)]
    assert Fraction(0.1) != Fraction(1, 10)  # floats keep their binary value


def test_bad_arrays_name_argument_and_shape():
    with pytest.raises(DimensionError, match=r"A must be a 2-D array, got shape \(3,\)"):
        as_matrix([1, 2, 3], "A")
    with pytest.raises(DimensionError, match=r"b must have length 2, got shape \(3,\)"):
        as_vector([1, 2, 3], "b", size=2)
    with pytest.raises(NonFiniteError, match="x contains NaN"):
        as_vector([1, np.nan], "x")
    with pytest.raises(NonFiniteError, match="inf"):
        as_vector([1, np.inf], "x", exact=True)
    with pytest.raises(GeometryError, match="cannot read"):
        as_vector(["a"], "x")
    assert as_vector(["1/4"], "x").tolist() == [0.25]


def test_exact_solve_and_det_hand_case():
    M = fraction_array([[2, 1], [1, 1]])
    assert exact_det(M) == 1
    X = exact_solve(M, fraction_array([3, 2]))
    assert X.tolist() == [1, 1]
    assert exact_solve(fraction_array([[1, 2], [2, 4]]), fraction_array([1, 1])) is None


@settings(max_examples=50)
@given(st.integers(0, 2**32 - 1), st.integers(1, 4))
def test_exact_det_and_solve_match_numpy(seed, n):
    rng = np.random.default_rng(seed)
    M = rng.integers(-4, 5, size=(n, n)).astype(float)
    d = exact_det(fraction_array(M))
    assert abs(float(d) - np.linalg.det(M)) <= 1e-8 * max(1.0, abs(float(d)))
    rhs = rng.integers(-4, 5, size=n).astype(float)
    x = exact_solve(fraction_array(M), fraction_array(rhs))
    if d == 0:
        assert x is None
    else:
        assert x is not None
        assert (fraction_array(M) @ x == fraction_array(rhs)).all()
