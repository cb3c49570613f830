"""Integrity of T on resume: no checkpoint file, however damaged or forged, changes T.

The oracle is the clean build of a tiny problem (three regions, the real Algorithm 1; two
pairs found, four not found because a thick wall cuts region ``c`` off): after any
mutation of its checkpoint files, the resumed build writes a ``ts.json`` byte-identical to
the clean one, and every file that was not reused is named in a warning.
"""

from __future__ import annotations

import json
import os
import shutil
import threading
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from ltlcomm.abstraction import SerialExecutor, build_transition_system
from ltlcomm.abstraction.checkpoints import content_hash, verify_pair_result
from ltlcomm.errors import CheckpointError
from ltlcomm.problem import Problem
from ltlcomm.reach import Trajectory, certify

TINY: dict[str, Any] = {
    "name": "tiny",
    "system": {"time": "discrete", "A": [[1, 0], [0, 1]], "B": [[1, 0], [0, 1]]},
    "disturbance": {"radius": 0.01},
    "constraints": {"state": {"lo": [0, 0], "hi": [10, 4]}},
    # 4.5 wide: wider than any step the tree can take, so c is unreachable
    "workspace": {"obstacles": [{"lo": [4, 0], "hi": [8.5, 4]}]},
    "regions": [
        {"name": "a", "lo": [1, 1], "hi": [2, 2]},
        {"name": "b", "lo": [2.5, 2.5], "hi": [3.5, 3.5]},
        {"name": "c", "lo": [9, 1], "hi": [9.8, 2]},
    ],
    "initial": {"region": "a", "x0": [1.5, 1.5]},
    "gain": {"K": [[-0.2, 0], [0, -0.2]]},
    "rrt": {
        "L_max": 5,
        "N_max": 30,
        "sampling": "near",
        "goal_bias": 0.3,
        "stop_when_found": True,
        "seed": 3,
    },
    "executor": {"jobs": 1},
}


@pytest.fixture(scope="module")
def clean(tmp_path_factory):
    """The clean build: (problem, checkpoint dir, ts.json bytes, report)."""
    problem = Problem.from_dict(TINY)
    ck = tmp_path_factory.mktemp("clean-ck")
    ts, report = build_transition_system(problem, checkpoint_dir=ck, executor=SerialExecutor())
    out = tmp_path_factory.mktemp("clean-out") / "ts.json"
    ts.write(out)
    found = {(p.source, p.target) for p in report.pairs if p.found}
    assert found == {("a", "b"), ("b", "a")}, report.table()
    return problem, ck, out.read_bytes(), report


def _copy(clean, tmp_path: Path) -> Path:
    ck = tmp_path / "ck"
    shutil.copytree(clean[1], ck)
    return ck


def _resume(clean, ck: Path, tmp_path: Path):
    ts, report = build_transition_system(clean[0], checkpoint_dir=ck, executor=SerialExecutor())
    out = tmp_path / "resumed-ts.json"
    ts.write(out)
    return out.read_bytes(), report


def _load(path: Path) -> dict[str, Any]:
    return json.loads(path.read_text())


def _store(path: Path, record: dict[str, Any], *, rehash: bool) -> None:
    if rehash:  # what a forger who knows the format does
        record["sha256"] = content_hash(record)
    path.write_text(json.dumps(record))


def _assert_recomputed(clean, ck, tmp_path, names: set[str]) -> None:
    data, report = _resume(clean, ck, tmp_path)
    recomputed = {
        f"pair-{p.source}--{p.target}.json" for p in report.pairs if not p.from_checkpoint
    }
    assert recomputed == names, report.warnings
    for name in names:
        assert any(name in w for w in report.warnings), (name, report.warnings)
    assert data == clean[2]


def test_clean_build_is_resumed_without_recomputation(clean, tmp_path):
    ck = _copy(clean, tmp_path)
    data, report = _resume(clean, ck, tmp_path)
    assert report.computed == 0 and report.warnings == ()
    assert data == clean[2]
    # and the checkpointed build equals one without checkpoints
    ts, _ = build_transition_system(clean[0], executor=SerialExecutor())
    assert ts.to_json().encode() == clean[2]


def test_reformatted_file_is_still_reused(clean, tmp_path):
    # the hash is over the canonical JSON, not the bytes: whitespace does not matter
    ck = _copy(clean, tmp_path)
    p = ck / "pair-a--b.json"
    p.write_text(json.dumps(_load(p), indent=4))
    data, report = _resume(clean, ck, tmp_path)
    assert report.computed == 0 and data == clean[2]


# --- the mutations named in the issue, each with and without a recomputed hash -----------


@pytest.mark.parametrize("rehash", [False, True])
def test_nominal_state_shifted(clean, tmp_path, rehash):
    ck = _copy(clean, tmp_path)
    p = ck / "pair-a--b.json"
    rec = _load(p)
    rec["result"]["trajectory"]["states"][2][0] += 0.5
    _store(p, rec, rehash=rehash)
    _assert_recomputed(clean, ck, tmp_path, {p.name})


def _change_digit(text: str) -> str:
    # the first decimal digit of the fourth state's second coordinate
    rec = json.loads(text)
    x = rec["result"]["trajectory"]["states"][3][1]
    s = repr(x)
    i = s.index(".") + 1
    t = s[:i] + str((int(s[i]) + 1) % 10) + s[i + 1 :]
    assert s in text and float(t) != x
    return text.replace(s, t, 1)


@pytest.mark.parametrize("rehash", [False, True])
def test_one_digit_changed(clean, tmp_path, rehash):
    ck = _copy(clean, tmp_path)
    p = ck / "pair-b--a.json"
    text = _change_digit(p.read_text())
    if rehash:
        _store(p, json.loads(text), rehash=True)
    else:
        p.write_text(text)
    _assert_recomputed(clean, ck, tmp_path, {p.name})


def _drop_communication(rec: dict[str, Any]) -> None:
    """Drop the first communication after the start (hold the first input on until the
    next one), re-simulate the nominal states, and fix the weights to match."""
    tr = rec["result"]["trajectory"]
    times = tr["comm_times"]
    assert len(times) >= 3, times
    u = tr["inputs"]
    new_inputs = [u[0]] * times[2] + u[times[2] :]
    A = np.array(tr["system"]["A"])
    B = np.array(tr["system"]["B"])
    xs = [np.array(tr["states"][0])]
    for uk in new_inputs:
        xs.append(A @ xs[-1] + B @ np.array(uk))
    tr["states"] = [x.tolist() for x in xs]
    tr["inputs"] = new_inputs
    tr["comm_times"] = [times[0], *times[2:]]
    tr["M"] = len(tr["comm_times"]) - 1
    rec["result"]["communications"] = tr["M"]


def _certified(clean, rec: dict[str, Any]) -> bool:
    """The independent oracle: certify against the problem's own objects."""
    res = rec["result"]
    traj = Trajectory.from_dict(res["trajectory"])
    spec = clean[0].abstraction_spec()
    return certify(
        traj,
        spec.system,
        spec.workspace,
        spec.K,
        spec.initial_set(res["source"]),
        target_set=spec.initial_set(res["target"]),
    ).ok


@pytest.mark.parametrize("rehash", [False, True])
def test_communication_dropped_states_resimulated(clean, tmp_path, rehash):
    ck = _copy(clean, tmp_path)
    p = ck / "pair-b--a.json"
    rec = _load(p)
    _drop_communication(rec)
    # the forged trajectory is consistent data (weights match it, dynamics hold) but not
    # a certified transition (it ends outside a)
    forged = Trajectory.from_dict(rec["result"]["trajectory"])
    assert rec["result"]["communications"] == forged.M
    assert not _certified(clean, rec)
    _store(p, rec, rehash=rehash)
    _assert_recomputed(clean, ck, tmp_path, {p.name})


def test_forged_trajectory_that_certifies_enters_t_only_with_a_recomputed_hash(clean, tmp_path):
    # Dropping a communication of a -> b happens to give another certified transition
    # (fewer communications). Without the hash it is refused like any edit; with a
    # recomputed hash it is reused: T changes, but its every edge is still certified.
    rec = _load(clean[1] / "pair-a--b.json")
    _drop_communication(rec)
    assert _certified(clean, rec)
    ck = _copy(clean, tmp_path)
    _store(ck / "pair-a--b.json", rec, rehash=False)
    _assert_recomputed(clean, ck, tmp_path, {"pair-a--b.json"})
    _store(ck / "pair-a--b.json", rec, rehash=True)
    data, report = _resume(clean, ck, tmp_path)
    assert report.computed == 0 and data != clean[2]
    from ltlcomm.graphs import TransitionSystem

    ts = TransitionSystem.from_json(data)
    assert ts.edge("a", "b")[0] == rec["result"]["communications"]
    for src, dst, _w1, _w2, payload in ts.edges:
        assert _certified(clean, {"result": {"trajectory": payload, "source": src, "target": dst}})


def test_file_of_the_reverse_pair_copied(clean, tmp_path):
    ck = _copy(clean, tmp_path)
    shutil.copyfile(ck / "pair-a--b.json", ck / "pair-b--a.json")
    _assert_recomputed(clean, ck, tmp_path, {"pair-b--a.json"})


@pytest.mark.parametrize("also_trajectory", [False, True])
def test_reverse_pair_copied_and_relabelled(clean, tmp_path, also_trajectory):
    # the forger also rewrites the pair (and the trajectory's own labels) and the hash
    ck = _copy(clean, tmp_path)
    rec = _load(ck / "pair-a--b.json")
    rec["source"], rec["target"] = "b", "a"
    res = rec["result"]
    res["source"], res["target"] = "b", "a"
    res["seed"] = _load(ck / "pair-b--a.json")["result"]["seed"]
    if also_trajectory:
        res["trajectory"]["source"], res["trajectory"]["target"] = "b", "a"
    _store(ck / "pair-b--a.json", rec, rehash=True)
    _assert_recomputed(clean, ck, tmp_path, {"pair-b--a.json"})


def _forge_not_found(rec: dict[str, Any]) -> None:
    res = rec["result"]
    res.update(found=False, communications=None, steps=None, trajectory=None)


def test_found_false_forged(clean, tmp_path):
    ck = _copy(clean, tmp_path)
    p = ck / "pair-a--b.json"
    rec = _load(p)
    _forge_not_found(rec)
    _store(p, rec, rehash=False)
    _assert_recomputed(clean, ck, tmp_path, {p.name})


def test_found_false_forged_with_recomputed_hash_is_the_documented_limit(clean, tmp_path):
    # docs/security.md: a not-found result cannot be certified without redoing the search;
    # a forger who recomputes the content hash can drop an edge. Pinned here so that a
    # stronger check updates the docs too.
    ck = _copy(clean, tmp_path)
    p = ck / "pair-a--b.json"
    rec = _load(p)
    _forge_not_found(rec)
    _store(p, rec, rehash=True)
    data, report = _resume(clean, ck, tmp_path)
    assert report.computed == 0 and data != clean[2]


def test_genuine_not_found_checkpoints_are_reused(clean, tmp_path):
    ck = _copy(clean, tmp_path)
    _, report = _resume(clean, ck, tmp_path)
    not_found = [p for p in report.pairs if not p.found]
    assert len(not_found) == 4 and all(p.from_checkpoint for p in not_found)


def test_foreign_fingerprint_with_recomputed_hash(clean, tmp_path):
    ck = _copy(clean, tmp_path)
    p = ck / "pair-c--a.json"
    rec = _load(p)
    rec["fingerprint"] = "0" * 64
    _store(p, rec, rehash=True)
    _assert_recomputed(clean, ck, tmp_path, {p.name})


def test_trajectory_for_another_gain_is_refused(clean, tmp_path):
    # the stored K differs from the build's: the payload would not describe this controller
    ck = _copy(clean, tmp_path)
    p = ck / "pair-a--b.json"
    rec = _load(p)
    rec["result"]["trajectory"]["K"][0][0] = -0.21
    _store(p, rec, rehash=True)
    data, report = _resume(clean, ck, tmp_path)
    assert report.computed == 1 and "another plant, gain" in report.warnings[0]
    assert data == clean[2]


def test_verify_pair_result_accepts_genuine_results_exactly(clean):
    # the exact mode is a proof about the stored floats: the genuine results pass it
    from ltlcomm.abstraction import make_jobs

    jobs = {(j.source, j.target): j for j in make_jobs(clean[0])}
    for r in clean[3].found:
        assert verify_pair_result(jobs[r.source, r.target], r) is None
    r = clean[3].found[0]
    assert verify_pair_result(jobs[r.source, r.target], r, exact=True) is None


# --- files that are not regular files --------------------------------------------------


def _resume_with_deadline(clean, ck, tmp_path, seconds: float = 60.0):
    box: dict[str, Any] = {}

    def run() -> None:
        box["value"] = _resume(clean, ck, tmp_path)

    t = threading.Thread(target=run, daemon=True)
    t.start()
    t.join(seconds)
    assert not t.is_alive(), "the build hangs on the checkpoint"
    return box["value"]


def test_fifo_in_place_of_a_checkpoint_does_not_hang(clean, tmp_path):
    ck = _copy(clean, tmp_path)
    p = ck / "pair-a--b.json"
    p.unlink()
    os.mkfifo(p)
    data, report = _resume_with_deadline(clean, ck, tmp_path)
    assert report.computed == 1 and "not a regular file" in report.warnings[0]
    assert p.name in report.warnings[0]
    assert data == clean[2]


def test_symlink_in_place_of_a_checkpoint_is_not_followed(clean, tmp_path):
    ck = _copy(clean, tmp_path)
    p = ck / "pair-b--a.json"
    real = tmp_path / "elsewhere.json"
    shutil.move(p, real)
    p.symlink_to(real)
    data, report = _resume(clean, ck, tmp_path)
    assert report.computed == 1 and "symbolic link" in report.warnings[0]
    assert data == clean[2]


# --- the checkpoint directory is checked before any tree grows -------------------------


def _counting_solver():
    calls = []

    def solver(job):  # pragma: no cover - must not be called
        calls.append(job)
        raise AssertionError("a pair was computed before the directory was checked")

    return solver, calls


def test_unusable_checkpoint_directory_fails_before_any_pair(clean, tmp_path):
    f = tmp_path / "file"
    f.write_text("x")
    for bad, why in [(f, "not a directory"), ("/proc/ltlcomm-ck", "cannot")]:
        solver, calls = _counting_solver()
        with pytest.raises(CheckpointError, match=why) as info:
            build_transition_system(
                clean[0], checkpoint_dir=bad, solver=solver, executor=SerialExecutor()
            )
        assert str(bad) in str(info.value) and "checkpoint directory" in str(info.value)
        assert calls == []


# --- fuzz: random damage to real checkpoint files --------------------------------------

FILES = [f"pair-{s}--{t}.json" for s in "abc" for t in "abc" if s != t]

byte_damage = st.one_of(
    st.tuples(st.just("flip"), st.integers(0, 10**6), st.integers(1, 255)),
    st.tuples(st.just("cut"), st.integers(0, 10**6), st.integers(1, 50)),
    st.tuples(st.just("insert"), st.integers(0, 10**6), st.binary(min_size=1, max_size=8)),
    st.tuples(st.just("truncate"), st.integers(0, 10**6), st.just(0)),
    st.tuples(st.just("swap"), st.integers(0, len(FILES) - 1), st.just(0)),
)


def _damage_bytes(data: bytes, how: tuple[str, int, Any]) -> bytes:
    kind, pos, arg = how
    pos %= len(data)
    if kind == "flip":
        return data[:pos] + bytes([data[pos] ^ arg]) + data[pos + 1 :]
    if kind == "cut":
        return data[:pos] + data[pos + arg :]
    if kind == "insert":
        return data[:pos] + arg + data[pos:]
    return data[:pos]


@settings(
    max_examples=15,
    deadline=None,
    suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow],
)
@given(st.sampled_from(FILES), byte_damage)
def test_fuzz_byte_damage_never_changes_t(clean, tmp_path_factory, name, how):
    tmp = tmp_path_factory.mktemp("fuzz")
    ck = _copy(clean, tmp)
    p = ck / name
    if how[0] == "swap":  # another pair's file copied over this one
        p.write_bytes((ck / FILES[how[1]]).read_bytes())
    else:
        p.write_bytes(_damage_bytes(p.read_bytes(), how))
    data, _ = _resume(clean, ck, tmp)
    assert data == clean[2]


def _leaves(obj: Any, path: tuple[Any, ...] = ()) -> list[tuple[Any, ...]]:
    if isinstance(obj, dict):
        return [q for k, v in obj.items() for q in _leaves(v, (*path, k))] or [path]
    if isinstance(obj, list):
        return [q for i, v in enumerate(obj) for q in _leaves(v, (*path, i))] or [path]
    return [path]


replacement = st.one_of(
    st.floats(min_value=1e-6, max_value=1e3).flatmap(lambda d: st.sampled_from([d, -d])),
    st.sampled_from([None, "x", [], {}, True, 10**30]),
)


@settings(
    max_examples=20,
    deadline=None,
    suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow],
)
@given(st.sampled_from(FILES), st.integers(0, 10**6), replacement, st.booleans())
def test_fuzz_forged_values_with_recomputed_hash_never_change_t(
    clean, tmp_path_factory, name, where, new, rehash
):
    """A value anywhere in the stored result is shifted by at least 1e-6 or replaced by
    another type, and the content hash is recomputed (or not): T stays the clean T.
    (Forging ``found`` itself is the documented limit, tested above.)"""
    tmp = tmp_path_factory.mktemp("forge")
    ck = _copy(clean, tmp)
    p = ck / name
    rec = _load(p)
    paths = [q for q in _leaves(rec["result"]) if q and q[0] != "found"]
    path = paths[where % len(paths)]
    parent = rec["result"]
    for key in path[:-1]:
        parent = parent[key]
    old = parent[path[-1]]
    if isinstance(new, float) and isinstance(old, int | float) and not isinstance(old, bool):
        parent[path[-1]] = old + new
    else:
        parent[path[-1]] = new
    _store(p, rec, rehash=rehash)
    data, report = _resume(clean, ck, tmp)
    assert data == clean[2], (path, old, parent[path[-1]], report.warnings)
