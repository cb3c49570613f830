"""Closed-loop simulation: Theorem 1 on synthetic plans with an interval-arithmetic oracle."""

from __future__ import annotations

import itertools
from fractions import Fraction
from types import SimpleNamespace

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from ltlcomm.control.simulation import simulate, simulate_runs
from ltlcomm.errors import SimulationError

H = 0.5  # region half-width


def regions_on_circle(n, radius, box):
    centers = {
        f"R{i + 1}": radius * np.array([np.cos(2 * np.pi * i / n), np.sin(2 * np.pi * i / n)])
        for i in range(n)
    }
    return centers, {k: box(c - H, c + H) for k, c in centers.items()}


def tube_is_safe(sys, seg, centers):
    """Interval oracle: Lemma 1's box sets along seg keep (C.1)-(C.3)."""
    widths = sys.tube(seg, H)
    if widths[-1] > H + 1e-12:
        return False  # (C.1): the final set must lie in the target region
    entered = False
    for x, e in zip(seg.states, widths, strict=True):
        for name, c in centers.items():
            meets = np.all(np.abs(x - c) <= H + e)
            if name == seg.target and meets:
                entered = True
            elif name == seg.source:
                if entered and meets:
                    return False  # (C.3)
            elif meets:
                return False  # (C.2)
    return True


def simple_plan(integrator, make_plan, holds_out=(2, 3, 1, 2), holds_back=(3, 3, 2, 1, 1)):
    sys = integrator(2, 0.01, 0.4)
    centers, regions = regions_on_circle(3, 4.0, box=_box)
    out = sys.segment("R1", "R2", centers["R1"], centers["R2"], holds_out)
    back = sys.segment("R2", "R1", centers["R2"], centers["R1"], holds_back)
    return sys, centers, regions, make_plan((), (out, back))


def _box(lo, hi):
    lo, hi = np.asarray(lo, float), np.asarray(hi, float)
    return np.vstack([np.eye(lo.size), -np.eye(lo.size)]), np.concatenate([hi, -lo])


def test_hand_built_plan_keeps_theorem_1(integrator, make_plan):
    sys, centers, regions, plan = simple_plan(integrator, make_plan)
    assert all(tube_is_safe(sys, e.payload, centers) for e in plan.cycle_edges)
    x0 = centers["R1"] + [0.3, -0.4]
    for model in ("vertex", "uniform", "zero"):
        sim = simulate(
            plan,
            sys,
            sys.K,
            x0,
            periods=5,
            disturbance=model,
            seed=3,
            regions=regions,
            formula="G F R1 & G F R2 & G !R3",
        )
        assert sim.violations == ()
        assert sim.lasso == ((), ("R1", "R2")) and sim.follows_plan
        assert sim.satisfied is True and sim.ok
        # 4 + 5 communications over 8 + 10 steps per period, five whole periods
        assert sim.measured_rate == Fraction(9, 18) == sim.plan_rate
        assert sim.trace == ("R1", "R2") * 5 + ("R1",)
        assert len(sim.comm_times) == 45 and sim.steps == 90
        assert sim.disturbance == model and len(sim.compute_times) == 45
        np.testing.assert_allclose(sim.rate_sequence()[:3], [1 / 2, 2 / 5, 3 / 6])


def test_runs_are_seeded(integrator, make_plan):
    sys, centers, regions, plan = simple_plan(integrator, make_plan)
    a = simulate(plan, sys, sys.K, centers["R1"], seed=7, regions=regions)
    b = simulate(plan, sys, sys.K, centers["R1"], seed=7, regions=regions)
    c = simulate(plan, sys, sys.K, centers["R1"], seed=8, regions=regions)
    np.testing.assert_array_equal(a.states, b.states)
    assert not np.array_equal(a.states, c.states)


def test_violations_are_found(integrator, make_plan):
    sys, centers, regions, plan = simple_plan(integrator, make_plan)
    # a disturbance far outside the certified W pushes the run off course: the checker
    # must notice (here: the run never arrives where it should)
    big = SimpleNamespace(A=sys.A, B=sys.B, W=_box([-3, -3], [3, 3]))
    sim = simulate(
        plan,
        big,
        sys.K,
        centers["R1"],
        periods=2,
        disturbance="vertex",
        seed=0,
        regions=regions,
        formula="G F R1 & G F R2",
    )
    assert {v.kind for v in sim.violations} & {"C.1", "C.2", "C.3"}
    assert not sim.ok
    # a straight path R1 -> R3 -> ... passing through R2's box breaks (C.2)
    centers2 = {"R1": np.array([0.0, 0.0]), "R2": np.array([3.0, 0.0]), "R3": np.array([6.0, 0.0])}
    regions2 = {k: _box(c - H, c + H) for k, c in centers2.items()}
    through = sys.segment("R1", "R3", centers2["R1"], centers2["R3"], (1, 1, 1, 1, 1, 1))
    home = sys.segment("R3", "R1", centers2["R3"], centers2["R1"], (1,) * 6)
    sim = simulate(
        make_plan((), (through, home)),
        sys,
        sys.K,
        [0, 0],
        periods=1,
        disturbance="zero",
        regions=regions2,
    )
    kinds = [v.kind for v in sim.violations]
    assert kinds.count("C.2") == 2 and set(kinds) == {"C.2"}
    assert "passes through R2" in sim.violations[0].detail


def test_free_space_and_obstacles_and_initial_sets(integrator, make_plan):
    sys, centers, regions, plan = simple_plan(integrator, make_plan)
    ws = SimpleNamespace(
        regions=regions,
        bounds=_box([-10, -10], [10, 3.4]),  # R2 at y = 3.46: the run must leave the bounds
        obstacles=[_box([0.8, 1.5], [1.2, 2.0])],  # on the chord R1 -> R2, around (1, 1.73)
    )
    sim = simulate(
        plan,
        sys,
        sys.K,
        centers["R1"],
        periods=1,
        disturbance="zero",
        regions=ws,
        initial_sets={"R2": _box(centers["R2"] - 0.01, centers["R2"] + 0.01)},
    )
    kinds = {v.kind for v in sim.violations}
    assert kinds == {"free-space", "obstacle"}
    # the zero-disturbance run arrives at R2's center exactly: inside the tiny initial set;
    # with vertex disturbances it does not
    sim = simulate(
        plan,
        sys,
        sys.K,
        centers["R1"],
        periods=1,
        disturbance="vertex",
        regions=regions,
        initial_sets={"R2": _box(centers["R2"] - 1e-4, centers["R2"] + 1e-4)},
    )
    assert [v.kind for v in sim.violations] == ["initial-set"]


def test_bad_inputs(integrator, make_plan):
    sys, centers, regions, plan = simple_plan(integrator, make_plan)
    with pytest.raises(SimulationError, match="not in the initial region R1"):
        simulate(plan, sys, sys.K, centers["R2"], regions=regions)
    with pytest.raises(SimulationError, match="x0 must have 2 coordinates"):
        simulate(plan, sys, sys.K, [0.0], regions=regions)
    with pytest.raises(SimulationError, match="outside the initial set of R1"):
        simulate(
            plan,
            sys,
            sys.K,
            centers["R1"] + 0.3,
            regions=regions,
            initial_sets={"R1": _box(centers["R1"] - 0.1, centers["R1"] + 0.1)},
        )
    with pytest.raises(SimulationError, match="x0 has 3 rows but runs = 2"):
        simulate_runs(plan, sys, sys.K, np.zeros((3, 2)), runs=2)


def random_walk(draw, names, length, start=None):
    out = [] if start is None else [start]
    while len(out) < length:
        choices = [n for n in names if not out or n != out[-1]]
        out.append(draw(st.sampled_from(choices)))
    return out


@st.composite
def feasible_problems(draw):
    n_regions = draw(st.integers(3, 5))
    radius = draw(st.floats(4.0, 8.0))
    r_w = draw(st.floats(0.0, 0.03))
    kappa = draw(st.floats(0.25, 0.5))
    names = [f"R{i + 1}" for i in range(n_regions)]
    prefix = random_walk(draw, names, draw(st.integers(0, 2)), start="R1")
    cycle_start = draw(st.sampled_from([n for n in names if not prefix or n != prefix[-1]]))
    if not prefix:
        cycle_start = "R1"
    cycle = random_walk(draw, names, draw(st.integers(2, 4)), start=cycle_start)
    assume(cycle[-1] != cycle[0])
    holds = {
        (a, b): draw(st.lists(st.integers(1, 3), min_size=4, max_size=9))
        for a in names
        for b in names
        if a != b
    }
    return n_regions, radius, r_w, kappa, prefix, cycle, holds


@settings(max_examples=25)
@given(problem=feasible_problems(), seed=st.integers(0, 2**31 - 1))
def test_theorem_1_on_random_feasible_plans(integrator, make_plan, problem, seed):
    from ltlcomm.logic import holds, random_formula

    n_regions, radius, r_w, kappa, prefix, cycle, hold_table = problem
    sys = integrator(2, r_w, kappa)
    centers, regions = regions_on_circle(n_regions, radius, box=_box)
    walk = [*prefix, *cycle, cycle[0]]
    segs = [
        sys.segment(a, b, centers[a], centers[b], hold_table[a, b])
        for a, b in itertools.pairwise(walk)
    ]
    assume(all(tube_is_safe(sys, s, centers) for s in segs))
    plan = make_plan(segs[: len(prefix)], segs[len(prefix) :])
    rng = np.random.default_rng(seed)
    formula = random_formula(rng, 6, sorted(centers))
    word = ([frozenset({a}) for a in prefix], [frozenset({a}) for a in cycle])
    expected = holds(formula, *word)
    x0s = centers["R1"] + rng.uniform(-H, H, size=(12, 2))
    K_suf = sum(s.steps for s in segs[len(prefix) :])
    M_suf = sum(s.communications for s in segs[len(prefix) :])
    for model in ("vertex", "uniform"):
        sims = simulate_runs(
            plan,
            sys,
            sys.K,
            x0s,
            periods=3,
            disturbance=model,
            seed=seed,
            regions=regions,
            formula=formula,
        )
        for sim in sims:
            assert sim.violations == ()
            assert sim.lasso == (tuple(prefix), tuple(cycle))
            assert sim.satisfied is expected
            assert sim.measured_rate == Fraction(M_suf, K_suf)


def test_one_transition_alone(integrator, make_plan):
    # Fig. 3(c): many runs of one edge of T from random initial states in its source region
    sys, centers, regions, plan = simple_plan(integrator, make_plan)
    seg = plan.cycle_edges[0].payload
    rng = np.random.default_rng(0)
    x0s = centers["R1"] + rng.uniform(-H, H, size=(50, 2))
    sims = simulate_runs(seg, sys, sys.K, x0s, disturbance="vertex", seed=1, regions=regions)
    assert len(sims) == 50
    for sim in sims:
        assert sim.violations == () and sim.trace == ("R1", "R2")
        assert sim.steps == seg.steps and sim.periods == 0
        assert sim.measured_rate is None and sim.plan_rate is None and sim.lasso is None
