"""Tests of the problem-file format (ltlcomm.problem) and its JSON Schema."""

from __future__ import annotations

import copy
import dataclasses
import json
import textwrap
import tomllib
from pathlib import Path
from typing import Any

import jsonschema
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import ltlcomm.problem as problem_module
from ltlcomm.errors import ProblemError
from ltlcomm.problem import EXAMPLE, Problem, problem_schema, schema_json

ROOT = Path(__file__).resolve().parents[1]
SCHEMA_FILE = ROOT / "docs" / "problem-schema.json"
EXAMPLE_DATA = tomllib.loads(EXAMPLE)
VALIDATOR = jsonschema.Draft202012Validator(problem_schema())


def small() -> dict[str, Any]:
    """A small discrete problem: a 2-D single integrator with three box regions."""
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
        "rrt": {"L_max": 5, "N_max": 50, "seed": 3},
    }


def check(data: dict[str, Any]) -> Problem:
    return Problem.from_dict(data)


def error_of(data: dict[str, Any]) -> ProblemError:
    with pytest.raises(ProblemError) as info:
        Problem.from_dict(data)
    return info.value


# --- the example ----------------------------------------------------------------------


def test_docstring_shows_the_example_verbatim():
    assert problem_module.__doc__ is not None
    assert textwrap.indent(EXAMPLE, "    ") in problem_module.__doc__


def test_example_by_hand():
    p = Problem.from_text(EXAMPLE)
    assert p.region_names == ("p1", "p2", "p3", "p4")
    assert (p.n, p.m, p.dims, p.initial_region) == (4, 2, (0, 1), "p4")
    # ZOH of the double integrator with dt = 0.5: A = [[I, 0.5 I], [0, I]], B = [[I/8], [I/2]]
    assert np.allclose(p.system.A, [[1, 0, 0.5, 0], [0, 1, 0, 0.5], [0, 0, 1, 0], [0, 0, 0, 1]])
    assert np.allclose(p.system.B, [[0.125, 0], [0, 0.125], [0.5, 0], [0, 0.5]])
    assert p.system.dt == 0.5
    # the held (L = 8) LQR gain of docs/paper.md, erratum 6, per axis [-0.0807, -0.4098]
    assert np.allclose(p.K, [[-0.0807, 0, -0.4098, 0], [0, -0.0807, 0, -0.4098]], atol=1e-4)
    assert p.system.W.support(np.array([1.0, 0, 0, 0])) == pytest.approx(0.004)
    assert p.system.X.support(np.array([0, 0, 1.0, 0])) == pytest.approx(2.0)
    assert p.system.U.support(np.array([0, 1.0])) == pytest.approx(10.0)
    # regions are lifted: position in the square, any velocity in X
    p2 = p.workspace.regions["p2"]
    assert p2.contains([8.0, 8.0, 1.9, -1.9]) and not p2.contains([8.0, 8.6, 0, 0])
    p4 = p.workspace.regions["p4"]  # given as A x <= b: [7.8, 8.8] x [-8.9, -7.9]
    assert p4.contains([8.7, -8.8, 0, 0]) and not p4.contains([8.9, -8.8, 0, 0])
    # initial sets: region x velocity box of radius 0.2
    init = p.initial_set("p4")
    assert init.contains(p.x0) and init.contains([7.8, -7.9, 0.2, -0.2])
    assert not init.contains([8.3, -8.4, 0.3, 0])
    assert len(p.lifted_obstacles) == 1 and p.lifted_obstacles[0].contains([0, 0, 1.5, 0])
    assert p.rrt.L_max == 20 and p.rrt.N_max == 500 and p.rrt.sampling == "near"
    assert (p.seed, p.jobs, p.scheduler) == (0, 2, None)
    assert p.formula is not None and p.formula.startswith("(F p1")
    assert (p.rho_bar, p.objective) == (0.1, "rate")
    assert p.simulation == problem_module.SimulationSpec(3, "uniform", 10, 1)


def test_to_dict_round_trips():
    p = Problem.from_text(EXAMPLE)
    d = p.to_dict()
    q = Problem.from_dict(d)
    assert q.to_dict() == d
    assert np.array_equal(q.K, p.K)
    assert json.loads(json.dumps(d)) == d


def test_defaults_of_optional_sections():
    p = check(small())
    assert p.dims == (0, 1) and p.formula is None and p.rho_bar is None
    assert p.objective == "rate" and p.jobs is None and p.scheduler is None
    assert p.simulation == problem_module.SimulationSpec()
    assert p.initial_set("a") is p.workspace.regions["a"]
    assert p.system.dt is None and p.seed == 3
    d = small()
    d["rrt"] |= {"sample_radius": [1, 0.5], "sets": "explicit"}
    p = check(d)
    assert p.rrt.sample_radius == (1.0, 0.5) and p.rrt.sets == "explicit"
    assert VALIDATOR.is_valid(d)


def test_gain_by_dlqr_matches_dynamics_layer():
    from ltlcomm.dynamics import dlqr

    d = small()
    d["gain"] = {"method": "dlqr", "Q": [1, 2], "R": 0.5}
    p = check(d)
    assert np.allclose(p.K, dlqr(np.eye(2), np.eye(2), np.diag([1.0, 2.0]), 0.5 * np.eye(2)))
    d["gain"] = {"Q": 1, "R": 1}  # method defaults to dlqr when K is absent
    assert check(d).gain.method == "dlqr"


def test_initial_set_of_unknown_region():
    with pytest.raises(ProblemError, match="no region named 'zz'"):
        check(small()).initial_set("zz")


def test_toml_file_errors(tmp_path):
    path = tmp_path / "bad.toml"
    path.write_text("[system\n")
    with pytest.raises(ProblemError, match=r"bad.toml: not valid TOML"):
        Problem.from_toml(path)
    with pytest.raises(OSError):
        Problem.from_toml(tmp_path / "missing.toml")


# --- errors name the key path ---------------------------------------------------------


def _set(d: dict[str, Any], path: tuple[Any, ...], value: Any) -> dict[str, Any]:
    d = copy.deepcopy(d)
    node = d
    for k in path[:-1]:
        node = node[k]
    if value is _DELETE:
        del node[path[-1]]
    else:
        node[path[-1]] = value
    return d


_DELETE = object()

ERRORS = [
    (("colour",), "red", "colour: unknown key"),
    (("system", "C"), [[1, 0]], "system.C: unknown key"),
    (("regions", 2, "colour"), "red", "regions[2].colour: unknown key"),
    (("regions", 2, "vertices"), "[[5, 7]]", "regions[2].vertices: expected a matrix"),
    (
        ("regions", 2, "vertices"),
        [[5, 7], [6, 9], [7, 11]],
        "regions[2].vertices: expected points spanning a 2-dimensional",
    ),
    (("regions", 1, "lo"), [8, 1, 0], "regions[1].lo: expected 2 numbers, got 3"),
    (("regions", 1, "hi"), [7, 2], "regions[1].hi: expected lo < hi"),
    (("regions", 1, "hi"), _DELETE, "regions[1].hi: missing"),
    (
        ("regions", 1, "vertices"),
        [[0, 0], [1, 0], [0, 1]],
        "regions[1]: expected exactly one set form",
    ),
    (("regions", 1, "name"), "B", "regions[1].name: expected a lowercase identifier"),
    (("regions", 1, "name"), "true", "regions[1].name: expected a lowercase identifier"),
    (("regions", 1, "name"), "a", "regions[1].name: duplicate region name"),
    (("regions", 1, "lo"), [1.5, 1.5], "regions: "),  # overlaps region a
    (("regions", 0, "velocity"), {"radius": 1}, "regions[0].velocity: workspace.dims covers"),
    (("regions",), [{"name": "a", "lo": [1, 1], "hi": [2, 2]}], "regions: expected at least 2"),
    (("system",), _DELETE, "system: missing required key"),
    (("system", "time"), "continuous", "system.dt: missing"),
    (("system", "time"), "hybrid", 'system.time: expected one of "continuous", "discrete"'),
    (("system", "A"), [[1, 0], [0, 1], [0, 0]], "system.A: expected a square matrix"),
    (("system", "B"), [[1, 0]], "system.B: expected 2 rows, got 1"),
    (("system", "A", 1, 0), True, "system.A[1][0]: expected a finite number"),
    (("disturbance",), {"radius": [0.1, 0.1, 0.1]}, "disturbance.radius: expected 2 numbers"),
    (("disturbance",), {"radius": -0.1}, "disturbance.radius: expected a number >= 0"),
    (
        ("constraints", "state"),
        {"lo": [0, 0], "hi": [10, 10], "radius": 1},
        "constraints.state: expected exactly one set form",
    ),
    (
        ("constraints", "state"),
        {"A": [[1, 0], [0, 1]], "b": [10, 10]},
        "constraints.state: expected a bounded set",
    ),
    (("initial", "region"), "d", "initial.region: expected one of the region names a, b, c"),
    (("initial", "x0"), [5, 5], "initial.x0: x0 = [5.0, 5.0] is not in the initial set"),
    (("gain", "K"), [[0.5, 0], [0, 0.5]], "gain: A + BK is not Schur stable"),
    (("gain", "K"), [[0.5, 0]], "gain.K: expected 2 rows"),
    (("gain", "Q"), 1, 'gain.Q: not used with method = "matrix"'),
    (("gain",), {"method": "held_dlqr", "Q": 1, "R": 1}, "gain.hold: missing"),
    (("rrt", "Nmax"), 10, "rrt.Nmax: unknown key; expected one of L_max, N_max"),
    (("rrt", "L_max"), 0, "rrt.L_max: must be an integer >= 1"),
    (("rrt", "sampling"), "gauss", "rrt.sampling: must be 'uniform' or 'near'"),
    (("rrt", "goal_bias"), 1.0, "rrt.goal_bias: must be in [0, 1)"),
    (("rrt", "stop_when_found"), 1, "rrt.stop_when_found: expected true or false"),
    (("rrt", "sets"), "vertex", "rrt.sets: must be 'lazy' or 'explicit'"),
    (("rrt", "sample_radius"), [1.0, 2.0, 3.0], "rrt.sample_radius: expected one radius per"),
    (("rrt", "sample_radius"), [1.0, -2.0], "rrt.sample_radius[1]: must be a number > 0"),
    (("executor",), {"jobs": 0}, "executor.jobs: expected an integer >= 1"),
    (("specification",), {"formula": "F d"}, "specification.formula: proposition(s) d name no"),
    (("specification",), {"formula": "F (a"}, "specification.formula: "),
    (("specification",), {"rho_bar": 1.5}, "specification.rho_bar: expected a rate in (0, 1]"),
    (("specification",), {"objective": "cost"}, "specification.objective: expected one of"),
    (("simulation",), {"disturbance": "gauss"}, "simulation.disturbance: expected one of"),
    (("workspace",), {"dims": [1, 0]}, "workspace.dims: expected increasing"),
    (
        ("workspace",),
        {"obstacles": [{"lo": [20, 20], "hi": [30, 30]}]},
        "workspace.obstacles[0]: the obstacle does not meet",
    ),
    (("version",), 2, "version: this ltlcomm reads format version 1"),
    (("format",), "other", 'format: expected one of "ltlcomm.problem"'),
]


@pytest.mark.parametrize(("path", "value", "message"), ERRORS)
def test_errors_name_the_key_path(path, value, message):
    err = error_of(_set(small(), path, value))
    assert str(err).startswith(message), str(err)
    assert err.path is not None and str(err).startswith(err.path)


def test_velocity_and_dims():
    d = small()
    d["system"] = {"time": "discrete", "A": np.eye(3).tolist(), "B": np.eye(3).tolist()}
    d["disturbance"] = {"radius": 0.01}
    d["constraints"] = {"state": {"lo": [0, 0, -1], "hi": [10, 10, 1]}}
    d["gain"] = {"K": (-0.5 * np.eye(3)).tolist()}
    d["initial"]["x0"] = [1.5, 1.5, 0.05]
    d["workspace"] = {"dims": [0, 1], "velocity": {"radius": 0.1}}
    d["regions"][1]["velocity"] = {"lo": [0.5], "hi": [0.6]}
    p = check(d)
    assert p.initial_set("a").contains([1.5, 1.5, -0.1])
    assert not p.initial_set("a").contains([1.5, 1.5, 0.2])
    assert p.initial_set("b").contains([8.5, 1.5, 0.55])
    assert not p.initial_set("b").contains([8.5, 1.5, 0.0])
    assert p.workspace.regions["b"].contains([8.5, 1.5, -0.9])
    d["initial"]["x0"] = [1.5, 1.5, 0.5]
    assert str(error_of(d)).startswith("initial.x0:")


# --- the schema -----------------------------------------------------------------------


def test_schema_is_valid_and_file_is_up_to_date():
    jsonschema.Draft202012Validator.check_schema(problem_schema())
    assert SCHEMA_FILE.read_text() == schema_json(), (
        "docs/problem-schema.json is stale: run "
        "`.venv/bin/python -m ltlcomm.problem --schema > docs/problem-schema.json`"
    )


def test_rrt_keys_are_the_fields_of_rrtparams():
    from ltlcomm.reach import RRTParams

    fields = {f.name for f in dataclasses.fields(RRTParams)}
    assert set(problem_schema()["properties"]["rrt"]["properties"]) == fields | {"seed"}
    # every field is a key of [rrt]: its default value is accepted and reaches RRTParams
    defaults = RRTParams()
    for name in fields:
        value = getattr(defaults, name)
        d = small()
        d["rrt"][name] = list(value) if isinstance(value, tuple) else value
        assert getattr(check(d).rrt, name) == value
    # and a key that is no field is refused
    assert str(error_of(_set(small(), ("rrt", "L_maxx"), 3))).startswith("rrt.L_maxx: unknown")


def test_every_example_file_validates():
    files = sorted((ROOT / "examples").glob("*.toml"))
    for f in files:
        data = tomllib.loads(f.read_text())
        VALIDATOR.validate(data)
        Problem.from_toml(f)
    VALIDATOR.validate(EXAMPLE_DATA)
    VALIDATOR.validate(small())


@pytest.mark.parametrize(("path", "value", "message"), ERRORS)
def test_schema_agrees_on_structural_errors(path, value, message):
    """Errors the schema can see (keys, types, enumerations) are errors for both."""
    data = _set(small(), path, value)
    structural = any(
        w in message
        for w in (
            "unknown key",
            "missing required",
            'expected one of "',
            "expected a matrix",
            "expected exactly one",
            "expected at least",
            "expected an integer >= 1",
            "a lowercase identifier",
            "format version",
            "expected true or false",
            "expected a finite number",
            ">= 0",
            "expected a rate",
            "system.dt: missing",
            "hold: missing",
            "rrt.L_max: must be",
            "rrt.sampling: must be",
            "rrt.goal_bias: must be",
            "rrt.sets: must be",
            "rrt.sample_radius[1]: must be",
        )
    )
    if structural and "duplicate" not in message:
        assert not VALIDATOR.is_valid(data), message
    with pytest.raises(ProblemError):
        Problem.from_dict(data)


def _tables(d: Any, path: tuple[Any, ...] = ()) -> list[tuple[Any, ...]]:
    """Paths of every table in a parsed problem (where an unknown key can be inserted)."""
    out = []
    if isinstance(d, dict):
        out.append(path)
        for k, v in d.items():
            out.extend(_tables(v, (*path, k)))
    elif isinstance(d, list):
        for i, v in enumerate(d):
            out.extend(_tables(v, (*path, i)))
    return out


def _dotted(path: tuple[Any, ...]) -> str:
    s = ""
    for k in path:
        s = f"{s}[{k}]" if isinstance(k, int) else (f"{s}.{k}" if s else k)
    return s


@settings(max_examples=60)
@given(st.data())
def test_unknown_keys_anywhere_are_rejected_by_both(data):
    base = EXAMPLE_DATA
    where = data.draw(st.sampled_from(_tables(base)))
    key = data.draw(st.from_regex(r"[a-z]{1,8}_x", fullmatch=True))
    d = _set(base, (*where, key), 1)
    assert not VALIDATOR.is_valid(d)
    err = error_of(d)
    assert str(err).startswith(_dotted((*where, key)) + ": unknown key")


@settings(max_examples=30)
@given(
    st.lists(st.tuples(st.integers(0, 8), st.integers(0, 8)), min_size=2, max_size=5, unique=True),
    st.floats(0.1, 0.9),
    st.integers(0, 2),
)
def test_random_box_regions_agree_with_schema_and_geometry(cells, size, form):
    """Random disjoint regions on a grid, in one of three set forms: both accept, and the
    lifted regions contain exactly the points an independent box test says."""
    d = small()
    regions = []
    for i, (cx, cy) in enumerate(cells):
        lo, hi = [cx + 0.5, cy + 0.5], [cx + 0.5 + size, cy + 0.5 + size]
        if form == 0:
            r = {"lo": lo, "hi": hi}
        elif form == 1:
            r = {"center": [(a + b) / 2 for a, b in zip(lo, hi, strict=True)], "radius": size / 2}
        else:
            r = {"vertices": [[lo[0], lo[1]], [hi[0], lo[1]], [hi[0], hi[1]], [lo[0], hi[1]]]}
        regions.append({"name": f"r{i}", **r})
    d["regions"] = regions
    d["initial"] = {
        "region": "r0",
        "x0": [cells[0][0] + 0.5 + size / 2, cells[0][1] + 0.5 + size / 2],
    }
    assert VALIDATOR.is_valid(d)
    p = check(d)
    rng = np.random.default_rng(len(cells))
    pts = rng.uniform(0, 10, size=(40, 2))
    for (cx, cy), name in zip(cells, p.region_names, strict=True):
        inside = (pts >= [cx + 0.5, cy + 0.5]) & (pts <= [cx + 0.5 + size, cy + 0.5 + size])
        expect = inside.all(axis=1)
        got = np.array([p.workspace.regions[name].contains(x) for x in pts])
        assert np.array_equal(got, expect)


def test_problem_format_page_shows_the_example_verbatim():
    """docs/problem-format.md writes EXAMPLE out (no literalinclude, so that the page reads on
    any Markdown viewer); the block must stay equal to the example that the code tests."""
    import re

    page = (ROOT / "docs" / "problem-format.md").read_text()
    section = page.split("## A complete example", 1)[1]
    blocks = re.findall(r"```toml\n(.*?)```", section, flags=re.S)
    assert blocks, "docs/problem-format.md has no toml block under 'A complete example'"
    expected = EXAMPLE.removesuffix("# (end of the example)\n").rstrip("\n") + "\n"
    assert blocks[0] == expected


# --- hostile files: typed errors, never another exception --------------------------------


@pytest.mark.parametrize(
    "content, fragment",
    [
        (b'format = "\xff\xfe"\n', "is not UTF-8"),
        (b"a = " + b"[" * 1000 + b"]" * 1000 + b"\n", "nested too deeply"),
        (b"[plant\n", "not valid TOML"),
    ],
    ids=["non-utf8", "deep-arrays", "bad-toml"],
)
def test_hostile_problem_files_are_problem_errors(tmp_path, content, fragment):
    path = tmp_path / "p.toml"
    path.write_bytes(content)
    with pytest.raises(ProblemError, match=fragment):
        Problem.from_toml(path)


def test_a_fifo_in_place_of_a_problem_file_is_refused_without_blocking(tmp_path):
    import os

    fifo = tmp_path / "p.toml"
    os.mkfifo(fifo)
    with pytest.raises(ProblemError, match="not a regular file"):
        Problem.from_toml(fifo)  # would block forever if it were opened for reading


@settings(max_examples=60, deadline=None)
@given(st.data())
def test_fuzzed_problem_files_give_a_problem_or_a_problem_error(data):
    raw = bytearray(EXAMPLE.encode())
    for _ in range(data.draw(st.integers(1, 4))):
        i = data.draw(st.integers(0, len(raw) - 1))
        op = data.draw(st.sampled_from(["flip", "cut", "dup"]))
        if op == "flip":
            raw[i] = data.draw(st.integers(0, 255))
        elif op == "cut":
            del raw[i : i + data.draw(st.integers(1, 40))]
        else:
            raw[i:i] = raw[i : i + data.draw(st.integers(1, 40))]
    try:
        text = bytes(raw).decode("utf-8")
    except UnicodeDecodeError:
        return  # the file reader's decoding is tested above
    import contextlib

    # a valid problem, or a ProblemError; any other exception fails the test
    with contextlib.suppress(ProblemError):
        Problem.from_text(text, source="fuzz.toml")


def test_a_huge_gain_hold_is_refused_at_once():
    import time

    data = tomllib.loads(EXAMPLE)
    data["gain"] = {"method": "held_dlqr", "Q": 1.0, "R": 1.0, "hold": 10_000_000}
    start = time.process_time()
    with pytest.raises(ProblemError, match=r"gain\.hold: must be at most"):
        Problem.from_dict(data)
    assert time.process_time() - start < 2.0  # it took a minute before the bound
