"""Property: on random planar problems, every transition found keeps its promise.

The oracle is closed-loop simulation (vertex and random disturbances, runs from the corners
of the initial set) and the independent certificate; the inputs are random region layouts,
disturbance sizes, gains and seeds.
"""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from ltlcomm.dynamics import LinearSystem
from ltlcomm.geometry import Workspace, box
from ltlcomm.reach import RRTParams, certify, find_transition


@settings(max_examples=6)
@given(
    seed=st.integers(0, 2**16),
    w=st.sampled_from([0.0, 0.01, 0.05]),
    k=st.sampled_from([0.4, 0.5]),
    L_max=st.integers(2, 3),
)
def test_found_transitions_keep_their_promise(seed, w, k, L_max, mc):
    rng = np.random.default_rng(seed)
    # two unit squares at random places in [0, 8] x [0, 5], apart; one obstacle between
    a = rng.uniform([0.2, 0.2], [2.0, 3.8])
    b = rng.uniform([5.0, 0.2], [6.8, 3.8])
    o = rng.uniform([3.0, 0.0], [4.0, 2.5])
    regions = {"a": box(a, a + 1), "b": box(b, b + 1)}
    ws = Workspace(box([0, 0], [8, 5]), [box(o, np.add(o, (0.8, 2.0)))], regions)
    W = box([-w, -w], [w, w]) if w > 0 else None
    system = LinearSystem(np.eye(2), np.eye(2), W=W)
    K = -k * np.eye(2)
    params = RRTParams(
        L_max=L_max,
        N_max=400,
        epsilon=0.25,
        sampling="near",
        sample_radius=1.5,
        goal_bias=0.1,
        stop_when_found=True,
    )
    res = find_transition(system, ws, "a", "b", K, params, seed=seed)
    # Single integrator: Steer is exact, so every hold is L_max and the deviation shrinks
    # by |1 - k L_max| <= 0.6 per communication: the pair is always feasible here.
    assert res.found, res.reason
    t = res.trajectory
    assert certify(t, workspace=ws).ok

    class Pair:  # what the Monte-Carlo checker needs
        pass

    pair = Pair()
    pair.workspace, pair.system, pair.K = ws, system, K
    if W is None:  # the checker samples disturbances from W
        pair.system = LinearSystem(np.eye(2), np.eye(2), W=box([0, 0], [0, 0]))
    assert mc(t, pair, runs=8, seed=seed) == []
