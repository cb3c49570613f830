import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from ltlcomm.errors import DimensionError, GeometryError, UnboundedSetError
from ltlcomm.geometry import HPolytope, ReachSet, Workspace, box

seeds = st.integers(0, 2**32 - 1)


def _ws():
    return Workspace(
        box([0, 0], [10, 10]),
        obstacles=[box([4, 0], [6, 6]), HPolytope([[1, 1], [-1, 0], [0, -1]], [17, -7, -7])],
        regions={"R1": box([1, 1], [2, 2]), "R2": box([8, 1], [9, 2])},
    )


def test_workspace_by_hand():
    ws = _ws()
    assert ws.dim == 2 and list(ws.regions) == ["R1", "R2"]
    assert ws.contains([1, 1]) and ws.contains([4, 3])  # on an obstacle's boundary: free
    assert not ws.contains([5, 3]) and not ws.contains([11, 1])
    assert not ws.contains([8, 8.5]) and ws.contains([9.5, 9.5])  # the triangle x+y<=17
    assert ws.region_of([8.5, 1.5]) == "R2" and ws.region_of([5, 8]) is None
    S = box([1, 7], [3, 9])
    assert ws.set_in_free_space(S)
    assert not ws.set_in_free_space(box([3, 1], [5, 2]))  # enters the first obstacle
    assert ws.set_in_free_space(box([3, 1], [4, 2]))  # touches it: allowed
    assert not ws.set_in_free_space(box([9, 9], [11, 10]))  # leaves the bounds
    assert not ws.set_in_free_space(box([0.5, 0.5], [1.5, 1.5]), avoid_regions=["R1"])
    assert ws.set_in_free_space(box([0.5, 0.5], [1.5, 1.5]), avoid_regions=["R2"])
    # touching a region to avoid counts as meeting it (closed sets)
    assert not ws.set_in_free_space(box([2, 1], [3, 2]), avoid_regions=["R1"])
    lazy = ReachSet.from_set(box([-0.5, -0.5], [0.5, 0.5])).translate([2, 8])
    assert ws.set_in_free_space(lazy) and ws.set_in_free_space(lazy, exact=True)


def test_workspace_errors_name_the_problem():
    with pytest.raises(GeometryError, match="regions 'A' and 'B' overlap"):
        Workspace(
            box([0, 0], [10, 10]), regions={"A": box([0, 0], [2, 2]), "B": box([2, 0], [3, 1])}
        )
    with pytest.raises(DimensionError, match=r"obstacles\[0\] has dimension 3"):
        Workspace(box([0, 0], [1, 1]), obstacles=[box([0, 0, 0], [1, 1, 1])])
    with pytest.raises(UnboundedSetError):
        Workspace(HPolytope([[1, 0]], [1]))
    with pytest.raises(GeometryError, match="unknown regions"):
        _ws().set_in_free_space(box([1, 7], [3, 9]), avoid_regions=["R9"])
    with pytest.raises(GeometryError, match="must be an HPolytope"):
        Workspace(box([0, 0], [1, 1]), regions={"A": "box"})


@settings(max_examples=60)
@given(seeds)
def test_free_space_set_check_against_closed_form(seed):
    # S a random box; oracle: closed-form tests for the bounds, the box obstacle and the
    # triangle obstacle {x >= 7, y >= 7, x + y <= 17} (interiors meet iff the open
    # intervals overlap), plus sampled points of S for the free-point test
    rng = np.random.default_rng(seed)
    ws = _ws()
    c = rng.uniform(0, 10, size=2)
    r = rng.uniform(0.1, 1.5, size=2)
    lo, hi = c - r, c + r
    inside = bool(np.all(lo >= 0) and np.all(hi <= 10))
    hits_box = lo[0] < 6 and hi[0] > 4 and lo[1] < 6 and hi[1] > 0
    a, b = max(lo[0], 7.0), max(lo[1], 7.0)
    hits_triangle = a < hi[0] and b < hi[1] and a + b < 17
    expected = inside and not hits_box and not hits_triangle
    S = box(lo, hi)
    assert ws.set_in_free_space(S) == expected
    assert ws.set_in_free_space(ReachSet.from_set(S)) == expected
    if expected:
        assert all(ws.contains(x) for x in S.sample(100, rng))


def test_free_cells_make_a_non_convex_free_space():
    # an L-shaped corridor: the bottom strip and the left strip of [0, 10]^2
    cells = [box([0, 0], [10, 2]), box([0, 0], [2, 10])]
    ws = Workspace(box([0, 0], [10, 10]), free_cells=cells, regions={"a": box([8, 0], [9, 1])})
    assert ws.contains([9, 1]) and ws.contains([1, 9]) and not ws.contains([5, 5])
    assert ws.set_in_free_space(box([3, 0.5], [6, 1.5]))
    assert ws.set_in_free_space(box([0.5, 0.5], [1.5, 1.5]))  # in both cells
    assert not ws.set_in_free_space(box([1, 1], [3, 3]))  # pokes out of the L
    with pytest.raises(DimensionError, match=r"free_cells\[0\]"):
        Workspace(box([0, 0], [1, 1]), free_cells=[box([0], [1])])
