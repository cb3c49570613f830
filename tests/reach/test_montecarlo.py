"""Monte-Carlo: closed-loop runs under (25)-(26) stay in their sets and reach the target.

Initial states are the vertices of the initial set (worst cases) and uniform samples;
disturbances are vertex (worst-case) and uniform sequences (see conftest.monte_carlo). A
search that drops the W term of (14) must be caught by the same check.
"""

from __future__ import annotations

import numpy as np
import pytest

from ltlcomm.reach import find_transition
from ltlcomm.reach import uset as uset_module


def test_plane_runs_stay_in_their_sets(plane, plane_ab, mc):
    assert plane_ab.found
    assert mc(plane_ab.trajectory, plane, runs=40, seed=1) == []


def test_vehicle_runs_stay_in_their_sets(vehicle, vehicle_cb, mc):
    assert vehicle_cb.found
    assert mc(vehicle_cb.trajectory, vehicle, runs=24, seed=2) == []


@pytest.mark.parametrize("pair", [("a", "c"), ("b", "a")])
def test_more_plane_pairs(plane, mc, pair):
    res = find_transition(plane.system, plane.workspace, *pair, plane.K, plane.params, seed=4)
    assert res.found, res.reason
    assert mc(res.trajectory, plane, runs=30, seed=3) == []


def _no_disturbance(A, W, L_max):
    n = A.shape[0]
    return [uset_module.UncertainSet.point(np.zeros(n)) for _ in range(L_max + 1)]


def test_dropping_the_w_term_is_caught(plane, mc, monkeypatch):
    # The broken search believes the disturbance does not spread the sets.
    monkeypatch.setattr(uset_module, "disturbance_sums", _no_disturbance)
    res = find_transition(
        plane.system, plane.workspace, "a", "b", plane.K, plane.params, seed=0, recheck=False
    )
    assert res.found
    violations = mc(res.trajectory, plane, runs=20, seed=1)
    assert any("outside its uncertain set" in v for v in violations)
    # the variant really is broken: the honest sets (recomputed with the real W from the
    # same trajectory data) are strictly larger in every direction after the first step
    claimed = res.trajectory.sets
    monkeypatch.undo()
    honest = type(res.trajectory).from_dict(res.trajectory.to_dict()).sets
    E = np.vstack([np.eye(2), -np.eye(2)])
    for a, b in zip(claimed[1:], honest[1:], strict=True):
        assert np.all(a.support_many(E) < b.support_many(E) - 1e-3)


def test_broken_search_is_rejected_by_the_recheck(plane, monkeypatch):
    # With recheck on (the default), every candidate goes through certify, which rebuilds
    # the sets with ltlcomm.geometry and the real W: none of the broken candidates passes.
    monkeypatch.setattr(uset_module, "disturbance_sums", _no_disturbance)
    res = find_transition(plane.system, plane.workspace, "a", "b", plane.K, plane.params, seed=0)
    assert res.stats.candidates > 0
    assert res.stats.rejections["failed the re-check"] == res.stats.candidates
    assert not res.found and "independent re-check" in res.reason
