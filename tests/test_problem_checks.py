"""Tests of the preflight checks (ltlcomm.problem.checks): each check by hand, the held
loop against numpy's matrix powers, the disturbance widths against a direct sum."""

from __future__ import annotations

import copy
import dataclasses
from types import SimpleNamespace
from typing import Any

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from ltlcomm.errors import ProblemError
from ltlcomm.geometry import box
from ltlcomm.problem import Problem, preflight
from ltlcomm.problem import checks as preflight_module


def small(**rrt: Any) -> dict[str, Any]:
    """A 2-D single integrator (A = B = I), K = -0.5 I: A^L + Gamma_L K = (1 - L/2) I."""
    return {
        "system": {"time": "discrete", "A": [[1, 0], [0, 1]], "B": [[1, 0], [0, 1]]},
        "disturbance": {"radius": 0.01},
        "constraints": {"state": {"lo": [0, 0], "hi": [10, 10]}},
        "regions": [
            {"name": "a", "lo": [1, 1], "hi": [2, 2]},
            {"name": "b", "lo": [8, 1], "hi": [9, 2]},
            {"name": "c", "vertices": [[5, 7], [6, 9], [4, 9]]},
        ],
        "initial": {"region": "a", "x0": [1.5, 1.5]},
        "gain": {"K": [[-0.5, 0], [0, -0.5]]},
        "rrt": {"L_max": 3, "N_max": 50, "seed": 3, **rrt},
    }


def run(data: dict[str, Any]) -> tuple[str, ...]:
    return preflight(Problem.from_dict(data))


def fails(data: dict[str, Any]) -> ProblemError:
    with pytest.raises(ProblemError) as info:
        run(data)
    return info.value


def test_a_sound_problem_passes():
    assert run(small()) == ()


# --- 1. regions in the free space ----------------------------------------------------------


def test_region_through_an_obstacle():
    d = small()
    d["workspace"] = {"obstacles": [{"name": "wall", "lo": [1.5, 0], "hi": [3, 3]}]}
    err = fails(d)
    assert str(err).startswith("regions[0]: region 'a' meets the interior of")
    assert "workspace.obstacles[0] (wall)" in str(err)
    # touching is allowed: the obstacle starts where the region ends
    d["workspace"] = {"obstacles": [{"lo": [2, 0], "hi": [3, 3]}]}
    assert run(d) == ()


def test_region_inside_an_obstacle():
    d = small()
    d["workspace"] = {"obstacles": [{"lo": [0.5, 0.5], "hi": [2.5, 2.5]}]}
    assert str(fails(d)).startswith("regions[0]: region 'a' meets the interior")


def test_region_partly_outside_the_state_set():
    d = small()
    d["regions"][1] |= {"lo": [9, 1], "hi": [11, 2]}
    err = fails(d)
    assert str(err).startswith("regions[1]: region 'b' reaches outside constraints.state")


# --- 2. regions pairwise disjoint ------------------------------------------------------------


def test_overlapping_regions():
    # the loader's Workspace refuses overlapping regions already; the check itself, on a
    # stand-in with two overlapping boxes and one apart
    stub = SimpleNamespace(
        region_names=("a", "b", "c"),
        workspace=SimpleNamespace(
            regions={"a": box([0, 0], [2, 2]), "b": box([5, 5], [6, 6]), "c": box([1, 1], [3, 3])}
        ),
    )
    with pytest.raises(ProblemError, match=r"regions\[2\]: region 'c' overlaps region 'a'"):
        preflight_module._regions_disjoint(stub)  # type: ignore[arg-type]
    stub.workspace.regions["c"] = box([2.5, 2.5], [3, 3])
    preflight_module._regions_disjoint(stub)  # type: ignore[arg-type]


# --- 3. the held loop ----------------------------------------------------------------------


def test_held_loop_unstable_by_hand():
    # rho((1 - L/2) I) = |1 - L/2|: 0.5, 0, 0.5, 1, 1.5 for L = 1..5
    err = fails(small(L_max=5))
    msg = str(err)
    assert msg.startswith("rrt.L_max: the held loop is unstable for some holds L <= L_max = 5")
    assert "L = 4, 5 (spectral radii 1.000, 1.500)" in msg
    assert "lower rrt.L_max to 3" in msg and "held_dlqr" in msg
    assert err.path == "rrt.L_max"


@settings(max_examples=40, deadline=None)
@given(st.floats(-1.9, -0.05), st.floats(-1.9, -0.05), st.integers(1, 12))
def test_held_loop_against_matrix_powers(k1, k2, L_max):
    A, B, K = np.eye(2), np.eye(2), np.diag([k1, k2])
    radii = []
    for L in range(1, L_max + 1):
        gamma = sum(np.linalg.matrix_power(A, j) @ B for j in range(L))
        M = np.linalg.matrix_power(A, L) + gamma @ K
        radii.append(max(abs(np.linalg.eigvals(M))))
    d = small(L_max=L_max)
    d["gain"] = {"K": K.tolist()}
    if max(abs(1 + k1), abs(1 + k2)) >= 1:  # not Schur at L = 1: the loader refuses K
        with pytest.raises(ProblemError, match="gain"):
            Problem.from_dict(d)
        return
    p = Problem.from_dict(d)
    bad = [L for L, r in enumerate(radii, start=1) if r >= 1]
    if not bad:
        preflight_module._held_loop_stable(p)
        return
    with pytest.raises(ProblemError) as info:
        preflight_module._held_loop_stable(p)
    assert f"L = {', '.join(map(str, bad[:10]))}" in str(info.value)


# --- 4. the disturbance over one hold --------------------------------------------------------


def test_disturbance_warning_and_error():
    # A = I: after L steps the disturbance box of radius r has width 2 r L; regions a, b are
    # 1 wide, c 2 wide
    d = small()
    d["disturbance"] = {"radius": 0.2}  # 2 * 0.2 * 3 = 1.2 > 1
    (warning,) = run(d)
    assert "L_max = 3" in warning and "width of 1.2" in warning and "only 1 wide" in warning
    d["disturbance"] = {"radius": 0.6}  # one step: 1.2 > 1
    err = fails(d)
    assert str(err).startswith("disturbance: one step of the disturbance alone")
    assert "width of 1.2" in str(err) and "only 1 wide" in str(err)


@settings(max_examples=20, deadline=None)
@given(st.floats(0.1, 0.95), st.floats(0.001, 0.05), st.integers(1, 6))
def test_disturbance_width_is_the_sum_over_the_hold(a, r, L):
    # a scalar-per-axis system x+ = a x + u + w: width after L steps = 2 r sum a^l
    d = small(L_max=L)
    d["system"]["A"] = [[a, 0], [0, a]]
    d["gain"] = {"K": [[-a / 2, 0], [0, -a / 2]]}
    d["disturbance"] = {"radius": r}
    p = Problem.from_dict(d)
    width = preflight_module._disturbance_extent(p, L)
    expect = 2 * r * sum(a**j for j in range(L))
    assert width == pytest.approx([expect, expect], rel=1e-6)


# --- 5. and 6. the formula -------------------------------------------------------------------


def test_formula_atoms_are_region_names():
    p = Problem.from_dict(small())
    q = dataclasses.replace(p, formula="G F a & G F zz")
    with pytest.raises(ProblemError, match=r"specification.formula: proposition\(s\) zz name no"):
        preflight(q)


def test_formula_only_staying_satisfies():
    d = small()
    d["specification"] = {"formula": "F G a"}
    err = fails(d)
    assert str(err).startswith("specification.formula: no transition system over these")
    assert "staying in one region forever" in str(err)
    for ok in ("G F a & G F b", "F G a | G F c", "F c"):
        d = copy.deepcopy(d)
        d["specification"] = {"formula": ok}
        assert run(d) == ()


def test_warnings_go_to_the_progress_callback():
    d = small()
    d["disturbance"] = {"radius": 0.2}
    events = []
    p = Problem.from_dict(d)
    assert preflight(p, progress=events.append) == preflight(p)
    assert [e.message for e in events] == list(preflight(p)) and events[0].pair is None
