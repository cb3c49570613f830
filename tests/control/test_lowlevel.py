"""Algorithm 2 (the low-level controller) against Lemma 1's closed form."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from ltlcomm.control.highlevel import Schedule, Segment
from ltlcomm.control.lowlevel import LowLevelController
from ltlcomm.control.simulation import simulate
from ltlcomm.errors import SimulationError


def nominal_segment(A, B, x0, inputs_per_leg, holds, src, dst):
    """x̂ from x0 holding each leg's input for its hold (22), comm times from (19)."""
    xs, us, ks = [np.asarray(x0, float)], [], [0]
    for u, L in zip(inputs_per_leg, holds, strict=True):
        for _ in range(L):
            us.append(u)
            xs.append(A @ xs[-1] + B @ u)
        ks.append(ks[-1] + L)
    return Segment(src, dst, np.array(xs), np.array(us), tuple(ks))


def test_hand_checked_1d_run():
    # x+ = x + u, nominal 0 -> 1 -> 2 (hold 2, input 1), then 2 -> 2 (hold 1, input 0)
    seg = Segment("a", "b", [[0.0], [1.0], [2.0], [2.0]], [[1.0], [1.0], [0.0]], (0, 2, 3))
    back = Segment("b", "a", [[2.0], [0.0]], [[-2.0]], (0, 1))
    ctl = LowLevelController(Schedule((), (seg, back)), K=[[-0.25]], periods=1)
    x, log = np.array([0.4]), []
    while not ctl.done:
        u, sent = ctl.step(x)
        log.append((round(float(x[0]), 6), round(float(u[0]), 6), sent))
        x = x + u
    # k=0: u = -0.25*0.4 + 1 = 0.9; k=1: hold; k=2: x = 2.2, u = -0.25*(2.2-2) + 0 = -0.05;
    # k=3: x = 2.15, the next edge from its own x̂_0 = 2: u = -0.25*(2.15-2) - 2 = -2.0375.
    assert log == [
        (0.4, 0.9, True),
        (1.3, 0.9, False),
        (2.2, -0.05, True),
        (2.15, -2.0375, True),
    ]
    assert ctl.comm_times == [0, 2, 3] and len(ctl.compute_times) == 3
    with pytest.raises(SimulationError, match="schedule ends at k = 4"):
        ctl.step(x)


def test_gain_shape_is_checked():
    seg = Segment("a", "b", np.zeros((3, 2)), np.zeros((2, 1)), (0, 2))
    with pytest.raises(SimulationError, match="K must be 1x2"):
        LowLevelController(
            Schedule((), (seg, seg.__class__("b", "a", seg.states, seg.inputs, (0, 2)))),
            K=np.zeros((2, 2)),
            periods=1,
        )


@settings(max_examples=40)
@given(
    n=st.integers(1, 4),
    m=st.integers(1, 3),
    holds=st.lists(st.integers(1, 5), min_size=1, max_size=5),
    seed=st.integers(0, 2**32 - 1),
)
def test_deviation_follows_lemma_1(n, m, holds, seed):
    """x_{k_m+l} - x̂_{k_m+l} = (A^l + Σ A^{l'-1} B K)(x_{k_m} - x̂_{k_m}) + Σ A^{l'} w."""
    rng = np.random.default_rng(seed)
    A = rng.normal(size=(n, n)) * 0.5
    B = rng.normal(size=(n, m))
    K = rng.normal(size=(m, n)) * 0.3
    legs = [rng.normal(size=m) for _ in holds]
    x0hat = rng.normal(size=n)
    seg = nominal_segment(A, B, x0hat, legs, holds, "a", "b")
    back = nominal_segment(A, B, seg.states[-1], [rng.normal(size=m)], [1], "b", "a")
    ws = rng.uniform(-0.1, 0.1, size=(seg.steps + back.steps, n))

    class Plant:
        pass

    plant = Plant()
    plant.A, plant.B = A, B
    plant.W = (np.vstack([np.eye(n), -np.eye(n)]), np.full(2 * n, 0.1))
    x0 = x0hat + rng.uniform(-0.5, 0.5, size=n)
    sim = simulate(
        Schedule((), (seg, back)),
        plant,
        K,
        x0,
        periods=1,
        disturbance=lambda k, x, r: ws[k],
    )
    # the oracle: propagate the deviation leg by leg with Lemma 1's formula
    e = x0 - x0hat
    for a, b in zip(seg.comm_times[:-1], seg.comm_times[1:], strict=True):
        for l in range(1, b - a + 1):
            Phi = (
                np.linalg.matrix_power(A, l)
                + sum(np.linalg.matrix_power(A, j - 1) for j in range(1, l + 1)) @ B @ K
            )
            dist = sum(np.linalg.matrix_power(A, l - 1 - j) @ ws[a + j] for j in range(l))
            expect = Phi @ e + dist
            np.testing.assert_allclose(
                sim.states[a + l] - seg.states[l + a], expect, rtol=1e-7, atol=1e-7
            )
        e = sim.states[b] - seg.states[b]
    assert sim.comm_times == (*seg.comm_times[:-1], seg.steps)
    # inputs are held between communications
    for a, b in zip(seg.comm_times[:-1], seg.comm_times[1:], strict=True):
        assert np.all(sim.inputs[a:b] == sim.inputs[a])
