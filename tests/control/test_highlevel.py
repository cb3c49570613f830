"""The high-level controller: a plan as a sequence of T's trajectories."""

from __future__ import annotations

from fractions import Fraction
from types import SimpleNamespace

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from ltlcomm.control.highlevel import Schedule, Segment, schedule, segment_from_edge
from ltlcomm.errors import SimulationError


def seg(src, dst, times, n=2, m=1, start=0.0):
    k_M = times[-1]
    states = start + np.arange(k_M + 1, dtype=float)[:, None] * np.ones((1, n))
    return Segment(src, dst, states, np.ones((k_M, m)), tuple(times))


def edge(s, **kw):
    d = dict(src=s.source, dst=s.target, w1=s.communications, w2=s.steps, payload=s)
    d.update(kw)
    return SimpleNamespace(**d)


def test_segment_weights_and_holds():
    s = seg("R1", "R3", (0, 4, 9, 10))
    assert (s.communications, s.steps, s.holds) == (3, 10, (4, 5, 1))


@pytest.mark.parametrize(
    ("times", "n_states", "n_inputs", "match"),
    [
        ((0,), 1, 0, "M >= 1"),
        ((1, 3), 4, 3, "0 = k_0"),
        ((0, 3, 3), 4, 3, "k_1 <"),
        ((0, 3), 3, 3, "needs k_M \\+ 1 = 4 states"),
    ],
)
def test_segment_validation(times, n_states, n_inputs, match):
    with pytest.raises(SimulationError, match=match):
        Segment("a", "b", np.zeros((n_states, 2)), np.zeros((n_inputs, 1)), times)


def test_schedule_sums_all_cycle_edges_including_the_closing_one():
    # docs/paper.md, erratum 2: the rate is over ALL cycle edges. Two-state cycle where the
    # printed (33) (which drops the closing edge) would give 1/10 instead of 3/12.
    a = seg("R1", "R2", (0, 10))
    b = seg("R2", "R1", (0, 1, 2))
    p = seg("R4", "R1", (0, 2, 5))
    plan = SimpleNamespace(prefix_edges=(edge(p),), cycle_edges=(edge(a), edge(b)))
    sch = schedule(plan)
    assert (sch.prefix_steps, sch.prefix_communications) == (5, 2)
    assert (sch.cycle_steps, sch.cycle_communications) == (12, 3)
    assert sch.rate == Fraction(3, 12)
    assert sch.regions == ("R4", "R1", "R2")
    assert sch.steps(periods=3) == 5 + 36


def test_nominal_concatenation_follows_38_to_45():
    a = seg("R1", "R2", (0, 2, 3), start=0.0)
    b = seg("R2", "R1", (0, 2), start=100.0)
    xs, us, ks = Schedule((), (a, b)).nominal(periods=2)
    assert ks == (0, 2, 3, 5, 7, 8)  # k*_{m+1} = k*_m + L*_m, L* = 2, 1, 2, 2, 1, 2
    assert xs.shape == (11, 2) and us.shape == (10, 1)
    # at the junction k = 3 the sequence holds b's own x̂_0 (its region's center)
    assert xs[3, 0] == 100.0 and xs[2, 0] == 2.0 and xs[10, 0] == 102.0


def test_schedule_errors_name_the_problem():
    a = seg("R1", "R2", (0, 3))
    c = seg("R3", "R1", (0, 3))
    with pytest.raises(SimulationError, match="do not chain: R1 -> R2 is followed by R3 -> R1"):
        Schedule((), (a, c))
    with pytest.raises(SimulationError, match="has no edges"):
        Schedule((), ())
    with pytest.raises(SimulationError, match="no asymptotic rate"):
        _ = Schedule((a,), ()).rate
    with pytest.raises(SimulationError, match="w1 = 5, w2 = 3 but its trajectory has M = 1"):
        segment_from_edge(edge(a, w1=5))
    with pytest.raises(SimulationError, match="carries no trajectory"):
        segment_from_edge(edge(a, payload=None))
    with pytest.raises(SimulationError, match="carries no trajectory"):
        segment_from_edge(edge(a, payload=42))
    with pytest.raises(SimulationError, match="there is no plan \\(rate too high\\)"):
        schedule(SimpleNamespace(reason="rate too high"))
    with pytest.raises(SimulationError, match="periods must be >= 0"):
        list(Schedule((), (a, seg("R2", "R1", (0, 1)))).segments(-1))


def test_edge_names_win_over_payload_names():
    s = segment_from_edge(
        SimpleNamespace(src="A", dst="B", w1=1, w2=3, payload=seg("x", "y", (0, 3)))
    )
    assert (s.source, s.target) == ("A", "B")


@given(
    cycle_holds=st.lists(
        st.lists(st.integers(1, 6), min_size=1, max_size=4), min_size=2, max_size=4
    ),
    prefix_holds=st.lists(st.lists(st.integers(1, 6), min_size=1, max_size=4), max_size=2),
    periods=st.integers(0, 3),
)
def test_nominal_times_are_the_cumulative_holds(cycle_holds, prefix_holds, periods):
    """(45): k*_0 = 0, k*_{m+1} = k*_m + L*_m over the prefix and `periods` cycles."""

    def times(hs):
        return tuple(int(t) for t in np.concatenate([[0], np.cumsum(hs)]))

    p_names = [f"P{i}" for i in range(len(prefix_holds))] + ["C0"]
    prefix = [seg(p_names[i], p_names[i + 1], times(hs)) for i, hs in enumerate(prefix_holds)]
    c_names = [f"C{i}" for i in range(len(cycle_holds))] + ["C0"]
    cycle = [seg(c_names[i], c_names[i + 1], times(hs)) for i, hs in enumerate(cycle_holds)]
    sch = Schedule(tuple(prefix), tuple(cycle))
    L_star = [h for hs in [*prefix_holds, *cycle_holds * periods] for h in hs]
    if not L_star:
        with pytest.raises(SimulationError, match="no edges"):
            sch.nominal(periods)
        return
    xs, us, ks = sch.nominal(periods)
    assert ks == tuple(int(k) for k in np.concatenate([[0], np.cumsum(L_star)[:-1]]))
    assert us.shape[0] == sch.steps(periods) == sum(L_star)
    assert xs.shape[0] == us.shape[0] + 1
