"""Traces of state trajectories: Definitions 1-2."""

from __future__ import annotations

import itertools

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from ltlcomm.control.trace import RegionTable, collapse, label_states, trace


def unit_square(x, y):
    A = np.vstack([np.eye(2), -np.eye(2)])
    return A, np.array([x + 1.0, y + 1.0, -x, -y])


REGIONS = {"R1": unit_square(0, 0), "R2": unit_square(3, 0)}


def test_paper_example_after_definition_2():
    # x_k in R1 for k = 0, 1, 2; in no region for k = 3, 4, 5; in R2 from k = 6 on.
    states = [[0.2, 0.5], [0.5, 0.5], [0.9, 0.1], [1.5, 0.5], [2.0, 0.5], [2.9, 0.5]] + [
        [3.5, 0.5]
    ] * 4
    assert label_states(np.array(states), REGIONS)[:7] == ["R1"] * 3 + [None] * 3 + ["R2"]
    assert trace(states, REGIONS) == ("R1", "R2")


def test_constant_trace_when_staying_in_one_region():
    assert trace([[0.5, 0.5]] * 5, REGIONS) == ("R1",)
    assert trace([[9.0, 9.0]] * 3, REGIONS) == ()


def test_regions_are_closed_and_position_only():
    # a 4-D state (position, velocity) is labelled by its first two coordinates
    assert label_states(np.array([[1.0, 1.0, 5.0, -5.0], [1.0 + 1e-6, 1.0, 0, 0]]), REGIONS) == [
        "R1",
        None,
    ]


def test_region_table_accepts_polytope_like_objects():
    class P:
        def __init__(self, A, b):
            self.A, self.b = A, b

    table = RegionTable({name: P(*ab) for name, ab in REGIONS.items()})
    assert table.names == ("R1", "R2")
    assert table.labels(np.array([[3.5, 0.5]])).tolist() == [1]
    with pytest.raises(ValueError, match="unknown region 'R9'"):
        table.index("R9")


def test_bad_regions_are_named():
    with pytest.raises(TypeError, match="Workspace or a mapping"):
        RegionTable([1, 2])
    with pytest.raises(ValueError, match=r"region 'bad'.*3 rows but b has 2"):
        RegionTable({"bad": (np.ones((3, 2)), np.ones(2))})
    with pytest.raises(ValueError, match="dimension 2 but the states have only 1"):
        RegionTable(REGIONS).labels(np.zeros((1, 1)))


@given(st.lists(st.sampled_from(["a", "b", "c", None]), max_size=30))
def test_collapse_against_groupby(labels):
    expected = tuple(k for k, _ in itertools.groupby(x for x in labels if x is not None))
    got = collapse(labels)
    assert got == expected
    assert all(x != y for x, y in itertools.pairwise(got))


@given(st.lists(st.tuples(st.floats(-1.0, 5.0), st.floats(-1.0, 2.0)), min_size=1, max_size=25))
def test_labels_against_pointwise_membership(points):
    X = np.array(points)
    got = label_states(X, REGIONS)
    for x, label in zip(X, got, strict=True):
        inside = [n for n, (A, b) in REGIONS.items() if np.all(A @ x <= b + 1e-9)]
        assert label == (inside[0] if inside else None)
