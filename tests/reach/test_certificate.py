"""certify: hand cases that pass and fail each condition, exact mode, found trajectories."""

from __future__ import annotations

import dataclasses

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from ltlcomm.dynamics import LinearSystem
from ltlcomm.errors import CertificationError
from ltlcomm.geometry import Workspace, box
from ltlcomm.reach import Trajectory, certify, find_transition

# A 1-D plant x+ = x + u + w, |w| <= 0.1, K = -1/2, from a = [0, 1] to b = [3, 5];
# c = [-3, -2] is the other region, the obstacle is [6, 7].
SYS = LinearSystem([[1.0]], [[1.0]], W=box([-0.1], [0.1]))
WS = Workspace(
    box([-4], [8]), [box([6], [7])], {"a": box([0], [1]), "b": box([3], [5]), "c": box([-3], [-2])}
)


def traj(states, inputs, times, **kw):
    return Trajectory(
        "a",
        "b",
        states=[[x] for x in states],
        inputs=[[u] for u in inputs],
        comm_times=times,
        K=[[-0.5]],
        initial_set=box([0], [1]),
        system=SYS,
        **kw,
    )


GOOD = dict(states=[0.5, 1.5, 2.5, 3.5, 4.0], inputs=[1, 1, 1, 0.5], times=(0, 3, 4))


def names(report):
    return {c.name for c in report.failures}


def test_good_trajectory_by_hand():
    # X_3 = 3.5 + Phi_3 (X_0 - 0.5) + D_3, Phi_3 = 1 - 3/2 = -1/2: 3.5 + [-0.25, 0.25]
    # + [-0.3, 0.3] = [2.95, 4.05]: meets b and not a; X_4 = 4 + 1/2 [-0.55, 0.55] +
    # [-0.1, 0.1] = [3.625, 4.375], inside b.
    t = traj(**GOOD)
    for exact in (False, True):
        report = certify(t, workspace=WS, exact=exact)
        assert report.ok, report.summary()
        assert report.exact is exact
    lo, hi = t.sets[3].bounding_box()
    assert (round(lo[0], 9), round(hi[0], 9)) == (2.95, 4.05)


def test_target_missed_fails_c1():
    # X_4 = 3.2 + [-0.375, 0.375] leaves b = [3, 5]
    t = traj(states=[0.5, 1.5, 2.5, 3.5, 3.2], inputs=[1, 1, 1, -0.3], times=(0, 3, 4))
    report = certify(t, workspace=WS)
    assert names(report) == {"(C.1) X_(k_M) inside the target region"}
    with pytest.raises(CertificationError, match="X_4 leaves b"):
        report.raise_if_failed()


def test_obstacle_and_bounds_fail_c2():
    WS2 = Workspace(box([-4], [8]), [box([1.8], [2.2])], dict(WS.regions))
    assert "(C.2) avoids obstacle 0" in names(certify(traj(**GOOD), workspace=WS2))
    WS3 = Workspace(box([0], [4.2]), [], dict(WS.regions))
    assert "(C.2) inside bounds" in names(certify(traj(**GOOD), workspace=WS3))


def test_other_region_fails_c2():
    WS4 = Workspace(
        box([-4], [8]), [], {"a": box([0], [1]), "b": box([3], [5]), "c": box([2.2], [2.4])}
    )  # meets X_2
    report = certify(traj(**GOOD), workspace=WS4)
    assert "(C.2) avoids region c" in names(report)


def test_return_to_the_source_fails_c3():
    # go into b (3.5), come back over a, and end in b again
    states = [0.5, 2.0, 3.5, 2.0, 0.5, 2.0, 3.5, 4.0]
    inputs = [1.5, 1.5, -1.5, -1.5, 1.5, 1.5, 0.5]
    t = traj(states=states, inputs=inputs, times=(0, 1, 2, 3, 4, 5, 6, 7))
    WS5 = Workspace(box([-4], [8]), [], {"a": box([0], [1]), "b": box([3], [5])})
    report = certify(t, workspace=WS5)
    assert "(C.3) no return to the source after meeting the target (24)" in names(report)


def test_tampered_data_is_caught():
    t = traj(states=[0.5, 1.5, 2.5, 3.6, 4.0], inputs=[1, 1, 1, 0.5], times=(0, 3, 4))
    assert names(certify(t, workspace=WS)) == {"nominal dynamics"}
    t = traj(states=[0.5, 1.5, 2.5, 3.5, 4.0], inputs=[1, 1, 1, 0.5], times=(0, 4))
    assert "inputs held between communications" in names(certify(t, workspace=WS))


def test_initial_set_outside_the_source_is_caught():
    t = dataclasses.replace(traj(**GOOD), initial_set=box([0], [1.2]))
    assert "X_0 inside the source region" in names(certify(t, workspace=WS))


def test_exact_mode_decides_a_boundary_case_floats_cannot():
    # X_4 = [3.625, 4.375] when |w| <= 1/10 exactly. Against b = [29/8, 5] that is a
    # boundary case: with W given exactly, exact mode proves it; with W = {|w| <= 0.1}
    # written as a float (slightly more than 1/10), X_4 sticks out by ~1e-17, which exact
    # mode reports and float mode (tolerance 1e-9) does not see.
    ws = Workspace(box([-4], [8]), [], {"a": box([0], [1]), "b": box(["29/8"], [5])})
    t = traj(**GOOD)
    exact_W = LinearSystem([[1]], [[1]], W=box(["-1/10"], ["1/10"], exact=True))
    assert certify(t, exact_W, ws, exact=True).ok
    assert certify(t, workspace=ws).ok
    report = certify(t, workspace=ws, exact=True)
    assert names(report) == {"(C.1) X_(k_M) inside the target region"}


@settings(max_examples=4)
@given(seed=st.integers(0, 1000))
def test_found_trajectories_are_certified_exactly(plane, seed):
    params = dataclasses.replace(plane.params, goal_bias=0.1, stop_when_found=True)
    res = find_transition(plane.system, plane.workspace, "c", "a", plane.K, params, seed=seed)
    assert res.found, res.reason
    report = certify(res.trajectory, workspace=plane.workspace, exact=True)
    assert report.ok, report.summary()


def test_found_4d_trajectory_is_certified(vehicle, vehicle_cb):
    t = vehicle_cb.trajectory
    report = certify(t, vehicle.system, vehicle.workspace, vehicle.K, vehicle.initial_set("c"))
    assert report.ok, report.summary()
    assert len(report.checks) >= 9 and not report.failures


def test_a_set_straddling_two_free_cells_fails_c2():
    # X_2 = [2.3, 2.7] lies in neither [-4, 2.6] nor [2.4, 8] alone
    cells = [box([-4], [2.6]), box([2.4], [8])]
    ws = Workspace(box([-4], [8]), [], dict(WS.regions), free_cells=cells)
    report = certify(traj(**GOOD), workspace=ws)
    assert names(report) == {"(C.2) inside one free cell"}
    assert report.failures[0].step == 2
    wide = Workspace(
        box([-4], [8]), [], dict(WS.regions), free_cells=[box([-4], [2.8]), box([2.2], [8])]
    )
    assert certify(traj(**GOOD), workspace=wide).ok


def test_a_failing_linear_program_is_not_a_certificate(monkeypatch):
    """A solver failure inside a check makes the check fail (never pass by accident)."""
    from ltlcomm.errors import SolverError
    from ltlcomm.geometry import ReachSet

    def broken(*args, **kwargs):
        raise SolverError("HiGHS stopped with status 4")

    assert certify(traj(**GOOD), workspace=WS).ok
    monkeypatch.setattr(ReachSet, "disjoint_from", broken)
    report = certify(traj(**GOOD), workspace=WS)
    assert not report.ok
    assert "(C.2) avoids region c" in names(report)
    assert "(C.2) avoids obstacle 0" in names(report)


def test_a_failing_depth_lp_counts_as_meeting(monkeypatch):
    import numpy as np

    from ltlcomm.errors import SolverError
    from ltlcomm.reach.feasibility import FeasibilityChecker
    from ltlcomm.reach.uset import UncertainSet, as_halfspaces

    H = as_halfspaces(box([0, 0, 0], [1, 1, 1]), 3)
    # the segment from (2, 0.2, 0.5) to (0.2, 2, 0.5): x1 + x2 = 2.2 > 2, disjoint from
    # the cube, but no facet and no centre direction separates them: one LP decides
    S = UncertainSet(np.array([1.1, 1.1, 0.5]), np.array([[0.9], [-0.9], [0.0]]))
    checker = FeasibilityChecker(n=3, tol=1e-9, contain=[], avoid=[], obstacles=[])
    x_hat = np.array([2.0, 0.2, 0.5])
    h = S.support_many(-H.A)
    assert checker._separated(S, H, h, x_hat, True) is None
    assert not checker.meets(S, H, h, x_hat, closed=True)

    def broken(self, H):
        raise SolverError("HiGHS stopped with status 4")

    monkeypatch.setattr(UncertainSet, "depth_into", broken)
    assert checker.meets(S, H, h, x_hat, closed=True)
