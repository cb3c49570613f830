"""Algorithm 1: hand-checked cases, determinism, parameters, errors, the explicit baseline."""

from __future__ import annotations

import dataclasses
import json
from fractions import Fraction

import numpy as np
import pytest

from ltlcomm.errors import DimensionError, GeometryError, LinearSystemError
from ltlcomm.geometry import box, simplex
from ltlcomm.reach import Trajectory, certify, find_transition, if_close, steer
from ltlcomm.reach.uset import as_halfspaces, closed_loop_maps


def test_if_close_keeps_the_largest_close_enough_hold():
    # L=2 is closer than L=1, L=3 closer than L=2, L=4 is within epsilon (though farther
    # than L=3), L=5 is neither: the answer is 4.
    assert if_close([3.0, 2.0, 0.4, 0.45, 1.0], epsilon=0.5) == 4
    assert if_close([0.1, 0.2, 0.3], epsilon=0.05) == 1
    assert if_close([0.1, 0.2, 0.3], epsilon=1.0) == 3


def test_steer_is_least_squares_per_hold():
    A = np.array([[1.0, 0.5], [0.0, 1.0]])
    B = np.array([[0.125], [0.5]])
    Apow, Gam, _ = closed_loop_maps(A, B, np.zeros((1, 2)), 6)
    Gpinv = np.stack([np.linalg.pinv(Gam[L]) for L in range(1, 7)])
    x0, xs = np.array([0.0, 0.0]), np.array([2.0, 0.3])
    ends, us = steer(Apow, Gam, Gpinv, x0, xs)
    for L in range(1, 7):
        u_ls = np.linalg.lstsq(Gam[L], xs - Apow[L] @ x0, rcond=None)[0]
        np.testing.assert_allclose(us[L - 1], u_ls, atol=1e-12)
        # no input does better than the least-squares one (brute force on a grid)
        grid = np.linspace(-5, 5, 2001)[:, None]
        best = np.min(np.linalg.norm(Apow[L] @ x0 + grid @ Gam[L].T - xs, axis=1))
        assert np.linalg.norm(ends[L - 1] - xs) <= best + 1e-12


def test_single_integrator_by_hand(plane, plane_ab):
    # x+ = x + u: Steer reaches every sample exactly for every L, so IfClose keeps L_max = 3
    # for every edge: k_M = 3 M. K = -I/2 gives Phi_3 = (1 - 3/2) I = -I/2.
    res = plane_ab
    assert res.found, res.reason
    t = res.trajectory
    assert set(t.holds) == {3}
    assert t.k_M == 3 * t.M and t.rate == Fraction(1, 3)
    assert np.all(res.tree.holds[1:] == 3)
    # the root is the centre of region a; the nominal dynamics hold exactly in floats
    np.testing.assert_array_equal(t.states[0], [1.0, 1.0])
    np.testing.assert_allclose(t.states[1:], t.states[:-1] + t.inputs, atol=1e-12)
    # X_{k_M} = x_hat + Phi_3 (X_{k_{M-1}} - x_hat) + D_3 lies in b
    assert t.sets[-1].subset_of(as_halfspaces(plane.workspace.regions["b"], 2))
    assert res.certificate is not None and res.certificate.ok


def test_tree_statistics_are_consistent(plane_ab):
    res = plane_ab
    tree, stats = res.tree, res.stats
    assert stats.nodes == tree.size
    assert stats.iterations == res.params.N_max
    # every iteration either adds a node or is rejected for a recorded reason
    assert sum(stats.rejections.values()) + tree.size - 1 == stats.iterations
    for i in range(1, tree.size):
        p = tree.parents[i]
        assert tree.times[i] == tree.times[p] + tree.holds[i]
        assert tree.comms[i] == tree.comms[p] + 1
        seg = tree.segment(i, res.trajectory.system)
        np.testing.assert_array_equal(seg[-1], tree.states[i])
    path = tree.path(int(np.flatnonzero(tree.goal)[0]))
    assert path[0] == 0
    json.dumps(res.to_dict())


def test_find_traj_picks_the_least_rate_candidate(plane):
    res = find_transition(
        plane.system, plane.workspace, "b", "a", plane.K, plane.params, seed=1, recheck=False
    )
    tree = res.tree
    goals = np.flatnonzero(tree.goal)
    rates = [Fraction(int(tree.comms[i]), int(tree.times[i])) for i in goals]
    assert res.found
    assert res.trajectory.rate == min(rates)


def test_same_seed_same_tree_and_answer(plane):
    runs = [
        find_transition(plane.system, plane.workspace, "a", "c", plane.K, plane.params, seed=s)
        for s in (7, 7, 8)
    ]
    a, b, c = runs
    np.testing.assert_array_equal(a.tree.states, b.tree.states)
    np.testing.assert_array_equal(a.tree.parents, b.tree.parents)
    assert a.trajectory.to_dict() == b.trajectory.to_dict()
    assert a.stats.rejections == b.stats.rejections
    assert a.tree.size != c.tree.size or not np.array_equal(a.tree.states, c.tree.states)
    # a Generator works too and consumes only its own stream
    g = np.random.default_rng(7)
    d = find_transition(plane.system, plane.workspace, "a", "c", plane.K, plane.params, seed=g)
    np.testing.assert_array_equal(a.tree.states, d.tree.states)


def test_stop_when_found_stops_early_with_a_certified_answer(plane):
    params = dataclasses.replace(plane.params, stop_when_found=True)
    res = find_transition(plane.system, plane.workspace, "a", "b", plane.K, params, seed=0)
    assert res.found and res.stats.iterations < params.N_max
    assert certify(res.trajectory, workspace=plane.workspace).ok


def test_not_found_explains_why(plane):
    # the target walled in by an obstacle ring: nothing can enter it
    from ltlcomm.geometry import Workspace

    ws = plane.workspace
    walls = [
        box([4.2, 0.2], [5.8, 0.4]),
        box([4.2, 1.6], [5.8, 1.8]),
        box([4.2, 0.2], [4.4, 1.8]),
        box([5.6, 0.2], [5.8, 1.8]),
    ]
    closed = Workspace(ws.bounds, list(ws.obstacles) + walls, dict(ws.regions))
    params = dataclasses.replace(plane.params, N_max=80)
    res = find_transition(plane.system, closed, "a", "b", plane.K, params, seed=0)
    assert not res.found and res.trajectory is None
    assert "no node of the tree" in res.reason and "meets obstacle" in res.reason
    assert res.stats.candidates == 0


def test_uniform_sampling_and_goal_bias(plane):
    p = dataclasses.replace(plane.params, sampling="uniform", goal_bias=0.2, N_max=200)
    res = find_transition(plane.system, plane.workspace, "a", "b", plane.K, p, seed=3)
    assert res.found
    assert res.certificate.ok


def test_target_set_is_where_the_last_set_ends(vehicle, vehicle_cb):
    res = vehicle_cb
    assert res.found, res.reason
    t = res.trajectory
    target = box([4.5, 0.5, -1.5, -1.5], [5.5, 1.5, 1.5, 1.5])
    assert t.sets[-1].subset_of(as_halfspaces(target, 4))
    # a tighter target set (velocity box) is honoured, or the pair is reported not found
    tight = vehicle.initial_set("b")
    params = dataclasses.replace(vehicle.params, N_max=300)
    r2 = find_transition(
        vehicle.system,
        vehicle.workspace,
        "c",
        "b",
        vehicle.K,
        params,
        seed=0,
        initial_set=vehicle.initial_set("c"),
        target_set=tight,
    )
    if r2.found:
        assert certify(r2.trajectory, workspace=vehicle.workspace, target_set=tight).ok
    else:
        assert "inside b" in r2.reason


def test_input_constraint_is_enforced(plane):
    from ltlcomm.dynamics import LinearSystem

    s = plane.system
    U = box([-0.6, -0.6], [0.6, 0.6])
    sysU = LinearSystem(s.A, s.B, W=s.W, U=U)
    res = find_transition(sysU, plane.workspace, "a", "b", plane.K, plane.params, seed=0)
    assert res.stats.rejections.get("input constraint", 0) > 0
    if res.found:
        t = res.trajectory
        # every feedback input u_hat + K (x - x_hat), x in X_{k_m}, lies in U
        for k in t.comm_times[:-1]:
            S = t.sets[k].affine_map(plane.K, t.inputs[k] - plane.K @ t.states[k])
            lo, hi = S.bounding_box()
            assert np.all(lo >= -0.6 - 1e-9) and np.all(hi <= 0.6 + 1e-9)
        assert certify(t, sysU, plane.workspace).ok


def test_explicit_sets_give_the_same_tree(plane):
    params = dataclasses.replace(plane.params, N_max=40)
    lazy = find_transition(plane.system, plane.workspace, "a", "b", plane.K, params, seed=5)
    expl = find_transition(
        plane.system,
        plane.workspace,
        "a",
        "b",
        plane.K,
        dataclasses.replace(params, sets="explicit"),
        seed=5,
    )
    np.testing.assert_allclose(lazy.tree.states, expl.tree.states, atol=1e-12)
    np.testing.assert_array_equal(lazy.tree.holds, expl.tree.holds)
    assert lazy.stats.rejections == expl.stats.rejections


def test_trajectory_payload_round_trip(plane_ab):
    t = plane_ab.trajectory
    d = json.loads(json.dumps(t.to_dict()))
    u = Trajectory.from_dict(d)
    np.testing.assert_array_equal(u.states, t.states)
    np.testing.assert_array_equal(u.inputs, t.inputs)
    assert (u.M, u.k_M, u.comm_times, u.source, u.target) == (
        t.M,
        t.k_M,
        t.comm_times,
        t.source,
        t.target,
    )
    D = np.random.default_rng(0).normal(size=(5, 2))
    for S, R in zip(t.sets, u.sets, strict=True):
        np.testing.assert_allclose(S.support_many(D), R.support_many(D), atol=1e-12)
    with pytest.raises(ValueError, match="not a trajectory payload"):
        Trajectory.from_dict({"format": "other"})


@pytest.mark.parametrize(
    ("kwargs", "error", "message"),
    [
        ({"source": "zz"}, GeometryError, "source region 'zz' is not in the workspace"),
        ({"target": "a"}, GeometryError, "source and target are the same region"),
        ({"K": np.zeros((2, 3))}, LinearSystemError, "K must have 2 columns"),
        ({"initial_set": box([0, 0, 0], [1, 1, 1])}, DimensionError, "initial set has dimension 3"),
    ],
)
def test_bad_input(plane, kwargs, error, message):
    args = {"source": "a", "target": "b", "K": plane.K, **kwargs}
    with pytest.raises(error, match=message):
        find_transition(
            plane.system,
            plane.workspace,
            args.pop("source"),
            args.pop("target"),
            args.pop("K"),
            plane.params,
            seed=0,
            **args,
        )


def test_infeasible_initial_set_is_reported(plane):
    res = find_transition(
        plane.system,
        plane.workspace,
        "a",
        "b",
        plane.K,
        plane.params,
        seed=0,
        initial_set=box([0.5, 0.5], [3.0, 1.5]),
    )
    assert not res.found
    assert "the initial set is infeasible" in res.reason
    assert res.stats.iterations == 0


def test_free_cells_are_honoured(plane):
    from ltlcomm.geometry import Workspace

    ws = plane.workspace
    # an L-shaped free space: along the bottom-left, up, then along the top to the right
    cells = [box([0, 0], [2, 4]), box([0, 1.9], [6, 4]), box([4, 0], [6, 4])]
    cws = Workspace(ws.bounds, ws.obstacles, dict(ws.regions), free_cells=cells)
    params = dataclasses.replace(plane.params, goal_bias=0.1)
    res = find_transition(plane.system, cws, "a", "b", plane.K, params, seed=0)
    assert res.found, res.reason
    assert res.stats.rejections.get("outside the free cells", 0) > 0
    report = certify(res.trajectory, workspace=cws)
    assert report.ok and any(c.name == "(C.2) inside one free cell" for c in report.checks)
    for S in res.trajectory.sets:
        assert any(S.subset_of(as_halfspaces(C, 2)) for C in cells)


def test_high_dimensional_boxes_are_not_vertex_enumerated():
    import time

    n = 20
    t0 = time.perf_counter()
    H = as_halfspaces(box([-15] * n, [15] * n), n)
    assert H.vertices is None and time.perf_counter() - t0 < 1.0
    S = as_halfspaces(simplex(n), n)
    assert S.vertices is not None and S.vertices.shape == (n + 1, n)


def test_goal_biased_samples_land_in_a_small_target_set(vehicle):
    # a 4-D target set (position square x velocity box) is a tiny part of the map; the
    # goal-biased samples must come from its bounding box, not from the whole map
    params = dataclasses.replace(vehicle.params, goal_bias=0.9, N_max=40, max_sample_tries=50)
    res = find_transition(
        vehicle.system,
        vehicle.workspace,
        "c",
        "b",
        vehicle.K,
        params,
        seed=0,
        initial_set=vehicle.initial_set("c"),
        target_set=vehicle.initial_set("b"),
    )
    assert res.stats.rejections.get("no free sample", 0) == 0


def test_results_pickle_for_worker_processes(plane_ab):
    import pickle

    r = pickle.loads(pickle.dumps(plane_ab))
    assert r.found and r.trajectory.to_dict() == plane_ab.trajectory.to_dict()
    np.testing.assert_array_equal(r.tree.states, plane_ab.tree.states)
    assert r.certificate.ok


def test_progress_reports_every_iteration_and_changes_nothing(plane):
    seen = []
    res = find_transition(
        plane.system,
        plane.workspace,
        "a",
        "c",
        plane.K,
        plane.params,
        seed=0,
        progress=seen.append,
    )
    plain = find_transition(plane.system, plane.workspace, "a", "c", plane.K, plane.params, seed=0)
    assert [p.iteration for p in seen] == list(range(1, res.stats.iterations + 1))
    assert all(p.N_max == plane.params.N_max and (p.source, p.target) == ("a", "c") for p in seen)
    nodes = [p.nodes for p in seen]
    assert nodes == sorted(nodes) and nodes[-1] == res.stats.nodes
    assert seen[-1].candidates == res.stats.candidates
    np.testing.assert_array_equal(res.tree.states, plain.tree.states)
    assert res.trajectory.states.tolist() == plain.trajectory.states.tolist()


def _path_trajectory(res, i, system, K, X0):
    """The root path to node i of a result's tree, as a Trajectory (from the tree alone)."""
    tree = res.tree
    xs, us, times = [tree.states[0][None, :]], [], [0]
    for j in tree.path(i)[1:]:
        xs.append(tree.segment(j, system)[1:])
        us.append(np.repeat(tree.inputs[j][None, :], int(tree.holds[j]), axis=0))
        times.append(times[-1] + int(tree.holds[j]))
    return Trajectory("a", "b", np.vstack(xs), np.vstack(us), tuple(times), K, X0, system)


def test_pruning_keeps_only_nodes_whose_paths_pass_if_reachable():
    """A large source next to the target and a slow gain: without pruning many root paths
    fail (24) and no transition is found; with prune_unreachable every node's root path
    passes (24), checked by the certificate's own (C.3) test on sets rebuilt by the
    geometry layer, and the transition is found."""
    from ltlcomm.dynamics import LinearSystem
    from ltlcomm.geometry import Workspace
    from ltlcomm.reach import RRTParams

    system = LinearSystem(np.eye(2), np.eye(2), W=box([-0.01, -0.01], [0.01, 0.01]))
    regions = {"a": box([0, 0], [2, 2]), "b": box([2.4, 0], [4.4, 2])}
    ws = Workspace(box([-1, -1], [6, 4]), [], regions)
    K = -0.05 * np.eye(2)
    name = "(C.3) no return to the source after meeting the target (24)"
    bad = {}
    for prune in (False, True):
        params = RRTParams(
            L_max=3,
            N_max=60,
            epsilon=0.25,
            sampling="near",
            sample_radius=1.0,
            goal_bias=0.3,
            prune_unreachable=prune,
        )
        res = find_transition(system, ws, "a", "b", K, params, seed=0)
        bad[prune] = [
            i
            for i in range(1, res.tree.size)
            if not next(
                c
                for c in certify(
                    _path_trajectory(res, i, system, K, regions["a"]), workspace=ws
                ).checks
                if c.name == name
            ).ok
        ]
        if prune:
            assert res.found and res.certificate.ok and res.stats.unreachable == 0
            assert res.stats.rejections["meets the source after the target (24)"] > 0
        else:
            assert not res.found and res.stats.unreachable == res.stats.candidates > 0
    assert bad[False] and not bad[True]
