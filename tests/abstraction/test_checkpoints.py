"""Tests of the checkpoint files: atomic writes, reuse, and distrust of bad files."""

from __future__ import annotations

import json
import os

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from ltlcomm.abstraction import (
    BuildProgress,
    CheckpointStore,
    SerialExecutor,
    build_transition_system,
    fingerprint,
)
from ltlcomm.abstraction.checkpoints import CHECKPOINT_FORMAT, CHECKPOINT_VERSION, content_hash
from ltlcomm.errors import CheckpointError
from ltlcomm.problem import Problem


def _hashed(**fields):
    # A well-formed record (current version, valid content hash) with the given fields,
    # so the check under test is the one that fires.
    record = {"format": CHECKPOINT_FORMAT, "version": CHECKPOINT_VERSION, **fields}
    return json.dumps(record | {"sha256": content_hash(record)})


json_values = st.recursive(
    st.none()
    | st.booleans()
    | st.integers()
    | st.floats(allow_nan=False, allow_infinity=False)
    | st.text(),
    lambda inner: st.lists(inner, max_size=4) | st.dictionaries(st.text(), inner, max_size=4),
    max_leaves=20,
)


@settings(max_examples=40)
@given(st.dictionaries(st.text(), json_values, max_size=5))
def test_save_load_round_trip(tmp_path_factory, result):
    store = CheckpointStore(tmp_path_factory.mktemp("ck"), fingerprint="f")
    store.save("p1", "p2", result)
    assert store.load("p1", "p2") == (result, None)
    assert store.load("p2", "p1") == (None, None)  # another pair: no file
    # the temporary file is gone after the rename
    assert [p.name for p in store.directory.iterdir()] == ["pair-p1--p2.json"]


def test_fingerprint_is_order_independent_and_sensitive():
    assert fingerprint({"a": 1, "b": [1, 2]}) == fingerprint({"b": [1, 2], "a": 1})
    assert fingerprint({"a": 1}) != fingerprint({"a": 1.5})
    assert len(fingerprint({})) == 64


@pytest.mark.parametrize(
    ("content", "why"),
    [
        ("{not json", "is corrupt"),
        ('{"format": "ltlcomm.abstraction-checkpoint"', "is corrupt"),  # truncated
        ("[1, 2]", "is not a JSON object"),
        (json.dumps({"format": "other"}), "has format 'other'"),
        (json.dumps({"format": CHECKPOINT_FORMAT, "version": 9}), "has version 9"),
        (
            _hashed(fingerprint="zz", source="p1", target="p2", result={}),
            "another problem",
        ),
        (
            _hashed(fingerprint="f", source="p2", target="p1", result={}),
            "is for the pair",
        ),
        (
            _hashed(fingerprint="f", source="p1", target="p2", result=3),
            "has no result",
        ),
    ],
)
def test_bad_files_are_reported_not_trusted(tmp_path, content, why):
    store = CheckpointStore(tmp_path, fingerprint="f")
    store.path("p1", "p2").write_text(content)
    result, warning = store.load("p1", "p2")
    assert result is None and warning is not None and why in warning, warning
    assert "ignoring it" in warning


def test_directory_that_is_a_file(tmp_path):
    f = tmp_path / "file"
    f.write_text("x")
    with pytest.raises(CheckpointError, match="not a directory"):
        CheckpointStore(f, fingerprint="f")


def test_build_writes_and_reuses_checkpoints(small_problem, fake, tmp_path):
    ck = tmp_path / "ck"
    ts1, r1 = build_transition_system(
        small_problem, solver=fake, checkpoint_dir=ck, executor=SerialExecutor()
    )
    files = sorted(p.name for p in ck.iterdir())
    assert len(files) == 6 and files[0] == "pair-a--b.json"
    assert r1.computed == 6
    calls = []

    def counting(job):
        calls.append(job)
        return fake(job)

    # same solver identity is part of the fingerprint: reuse needs the same solver
    ts2, r2 = build_transition_system(
        small_problem, solver=fake, checkpoint_dir=ck, executor=SerialExecutor()
    )
    assert r2.computed == 0 and all(p.from_checkpoint for p in r2.pairs)
    assert ts2 == ts1 and ts2.to_json() == ts1.to_json()
    # a different solver is a foreign build: everything is recomputed, with warnings
    events: list[BuildProgress] = []
    _, r3 = build_transition_system(
        small_problem,
        solver=counting,
        checkpoint_dir=ck,
        executor=SerialExecutor(),
        progress=events.append,
    )
    assert len(calls) == 6 and r3.computed == 6
    assert len(r3.warnings) == 6 and all("another problem" in w for w in r3.warnings)
    assert [e.message for e in events if e.message] == list(r3.warnings)


def test_partial_checkpoints_recompute_only_missing(small_problem, fake, tmp_path):
    ck = tmp_path / "ck"
    ts_full, _ = build_transition_system(
        small_problem, solver=fake, checkpoint_dir=ck, executor=SerialExecutor()
    )
    os.unlink(ck / "pair-b--c.json")
    (ck / "pair-c--a.json").write_text('{"format": "ltlcomm.abstr')  # torn write
    ts, report = build_transition_system(
        small_problem, solver=fake, checkpoint_dir=ck, executor=SerialExecutor()
    )
    recomputed = [(p.source, p.target) for p in report.pairs if not p.from_checkpoint]
    assert recomputed == [("b", "c"), ("c", "a")]
    assert len(report.warnings) == 1 and "pair-c--a.json is corrupt" in report.warnings[0]
    assert ts == ts_full and ts.to_json() == ts_full.to_json()


def test_tampered_checkpoint_is_not_trusted(small_problem, fake, tmp_path):
    ck = tmp_path / "ck"
    ts_full, r = build_transition_system(
        small_problem, solver=fake, checkpoint_dir=ck, executor=SerialExecutor()
    )
    found = r.found[0]
    path = ck / f"pair-{found.source}--{found.target}.json"
    record = json.loads(path.read_text())
    record["result"]["communications"] += 1  # weights no longer match the trajectory
    record["sha256"] = content_hash(record)  # a forger recomputes the content hash too
    path.write_text(json.dumps(record))
    ts, report = build_transition_system(
        small_problem, solver=fake, checkpoint_dir=ck, executor=SerialExecutor()
    )
    assert report.computed == 1 and "do not match" in report.warnings[0]
    assert ts == ts_full
    # and the recomputed pair was written back: a third build reuses everything
    _, again = build_transition_system(
        small_problem, solver=fake, checkpoint_dir=ck, executor=SerialExecutor()
    )
    assert again.computed == 0 and again.warnings == ()


def test_changed_problem_invalidates_checkpoints(small_dict, fake, tmp_path):
    ck = tmp_path / "ck"
    p1 = Problem.from_dict(small_dict())
    build_transition_system(p1, solver=fake, checkpoint_dir=ck, executor=SerialExecutor())
    d = small_dict()
    d["disturbance"] = {"radius": 0.02}
    _, r = build_transition_system(
        Problem.from_dict(d), solver=fake, checkpoint_dir=ck, executor=SerialExecutor()
    )
    assert r.computed == 6 and len(r.warnings) == 6
    build_transition_system(p1, solver=fake, checkpoint_dir=ck, executor=SerialExecutor())
    # the specification and the simulation do not change T: checkpoints stay valid
    d = small_dict()
    d["specification"] = {"formula": "G F a & G F b", "rho_bar": 0.5}
    d["simulation"] = {"runs": 3}
    d["executor"] = {"jobs": 2}
    _, r = build_transition_system(
        Problem.from_dict(d), solver=fake, checkpoint_dir=ck, executor=SerialExecutor()
    )
    assert r.computed == 0


@settings(max_examples=25, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(
    st.lists(
        st.sampled_from(["keep", "delete", "truncate", "garbage", "foreign"]),
        min_size=6,
        max_size=6,
    )
)
def test_any_damage_recomputes_exactly_the_damaged_pairs(
    tmp_path_factory, small_dict, fake, damage
):
    """Oracle: the uninterrupted build. Whatever happens to each checkpoint file, the
    resumed build equals it and recomputes exactly the pairs whose file was damaged."""
    small_problem = Problem.from_dict(small_dict())
    ck = tmp_path_factory.mktemp("ck")
    ref, _ = build_transition_system(
        small_problem, solver=fake, checkpoint_dir=ck, executor=SerialExecutor()
    )
    files = sorted(ck.glob("pair-*.json"))
    assert len(files) == 6
    for f, what in zip(files, damage, strict=True):
        if what == "delete":
            f.unlink()
        elif what == "truncate":
            f.write_bytes(f.read_bytes()[: len(f.read_bytes()) // 2])
        elif what == "garbage":
            f.write_bytes(b"\x00\xff not json")
        elif what == "foreign":
            rec = json.loads(f.read_text())
            rec["fingerprint"] = "0" * 64
            f.write_text(json.dumps(rec))
    ts, report = build_transition_system(
        small_problem, solver=fake, checkpoint_dir=ck, executor=SerialExecutor()
    )
    recomputed = {
        f"pair-{p.source}--{p.target}.json" for p in report.pairs if not p.from_checkpoint
    }
    assert recomputed == {f.name for f, w in zip(files, damage, strict=True) if w != "keep"}
    assert len(report.warnings) == sum(w not in ("keep", "delete") for w in damage)
    assert ts == ref and ts.to_json() == ref.to_json()
