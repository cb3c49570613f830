"""Synthetic plans for the control tests: single integrators with hand-built trajectories.

``x+ = x + u + w`` in R^d, ``|w_i| <= r_w``, gain ``K = -kappa I``. Regions are boxes of
half-width ``h`` at given centers; the trajectory of an edge goes straight from the source's
center to the target's center in M legs of random hold length. The uncertain sets of
Lemma 1 are boxes here, so ``tube`` computes them exactly by interval arithmetic: the
independent oracle of the tests.
"""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest

from ltlcomm.control.highlevel import Segment


def box_hrep(lo, hi):
    lo, hi = np.asarray(lo, float), np.asarray(hi, float)
    d = lo.size
    return np.vstack([np.eye(d), -np.eye(d)]), np.concatenate([hi, -lo])


class Integrator:
    def __init__(self, d, r_w, kappa):
        self.d, self.r_w, self.kappa = d, r_w, kappa
        self.A = np.eye(d)
        self.B = np.eye(d)
        self.W = box_hrep(-r_w * np.ones(d), r_w * np.ones(d))
        self.K = -kappa * np.eye(d)

    def segment(self, src, dst, c_src, c_dst, holds):
        """Straight nominal path c_src -> c_dst with the given holds (one leg each)."""
        c_src, c_dst = np.asarray(c_src, float), np.asarray(c_dst, float)
        M = len(holds)
        waypoints = [c_src + (c_dst - c_src) * (m / M) for m in range(M + 1)]
        states, inputs, times = [c_src], [], [0]
        for m, L in enumerate(holds):
            u = (waypoints[m + 1] - waypoints[m]) / L
            for _ in range(L):
                inputs.append(u)
                states.append(states[-1] + u)
            times.append(times[-1] + L)
        return Segment(src, dst, np.array(states), np.array(inputs), tuple(times))

    def tube(self, seg, e0):
        """Per-coordinate half-widths of the Lemma 1 sets along seg, from |e_0| <= e0."""
        widths = [e0]
        e = e0
        for a, b in zip(seg.comm_times[:-1], seg.comm_times[1:], strict=True):
            for l in range(1, b - a + 1):
                widths.append(abs(1.0 - l * self.kappa) * e + l * self.r_w)
            e = widths[-1]
        return np.array(widths)


def plan_of(segments_prefix, segments_cycle):
    def edge(s):
        return SimpleNamespace(
            src=s.source, dst=s.target, w1=s.communications, w2=s.steps, payload=s
        )

    return SimpleNamespace(
        prefix=tuple(s.source for s in segments_prefix),
        cycle=tuple(s.source for s in segments_cycle),
        prefix_edges=tuple(edge(s) for s in segments_prefix),
        cycle_edges=tuple(edge(s) for s in segments_cycle),
    )


@pytest.fixture(scope="session")
def integrator():
    return Integrator


@pytest.fixture(scope="session")
def make_plan():
    return plan_of


@pytest.fixture(scope="session")
def hbox():
    return box_hrep
