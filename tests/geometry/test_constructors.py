from fractions import Fraction

import numpy as np
import pytest

from ltlcomm.errors import DimensionError, EmptySetError, GeometryError
from ltlcomm.geometry import box, simplex, unit_ball_inf


def test_box():
    B = box([0, -1], [2, 1])
    assert B.A.shape == (4, 2) and B.b.tolist() == [2, 1, 0, 1]
    assert B.volume() == pytest.approx(4.0)
    assert B.contains([2, 1]) and not B.contains([2.1, 0])
    assert box([1], [1]).vertices().tolist() == [[1.0]]  # a point
    with pytest.raises(DimensionError, match="same length"):
        box([0, 0], [1])
    with pytest.raises(EmptySetError, match=r"lo\[0\]"):
        box([2], [1])


def test_simplex_and_ball():
    S = simplex(3, 2, exact=True)
    assert S.volume() == Fraction(8, 6)
    assert sorted(map(tuple, S.vertices().tolist()))[0] == (0, 0, 0)
    U = unit_ball_inf(4, 0.5)
    assert U.support(np.ones(4)) == pytest.approx(2.0)
    with pytest.raises(DimensionError):
        unit_ball_inf(0)
    with pytest.raises(GeometryError):
        unit_ball_inf(2, -1)
    with pytest.raises(EmptySetError):
        simplex(2, -1)
