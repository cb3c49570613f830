"""Tests of build_transition_system: T's structure, determinism, executors, progress."""

from __future__ import annotations

import json
from concurrent.futures import ThreadPoolExecutor

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from ltlcomm.abstraction import (
    BuildProgress,
    PairResult,
    SerialExecutor,
    build_transition_system,
    make_jobs,
    pair_seed,
)
from ltlcomm.graphs import TransitionSystem
from ltlcomm.problem import Problem


def test_jobs_cover_all_ordered_pairs(small_problem):
    jobs = make_jobs(small_problem)
    pairs = [(j.source, j.target) for j in jobs]
    # N_I (N_I - 1) = 6 ordered pairs, in region order (docs/paper.md, erratum 5)
    assert pairs == [("a", "b"), ("a", "c"), ("b", "a"), ("b", "c"), ("c", "a"), ("c", "b")]
    assert [j.seed for j in jobs] == [pair_seed(3, s, t) for s, t in pairs]
    j = jobs[0]
    # plain arrays only: no cdd or polytope objects travel to the workers
    for value in (j.A, j.B, j.K, *j.W, *j.X, *j.initial_set, *j.target_set):
        assert type(value) is np.ndarray
    assert [name for name, _ in j.regions] == ["a", "b", "c"]


def test_fake_build_structure(small_problem, fake):
    ts, report = build_transition_system(small_problem, solver=fake, executor=SerialExecutor())
    assert isinstance(ts, TransitionSystem)
    assert ts.states == ("a", "b", "c") and ts.initial == "a"
    assert {s: set(ts.label(s)) for s in ts.states} == {"a": {"a"}, "b": {"b"}, "c": {"c"}}
    found = [p for p in report.pairs if p.found]
    assert len(report.pairs) == 6 and found == list(report.found)
    assert len(ts.edges) == len(found)
    for p in found:
        w1, w2, payload = ts.edge(p.source, p.target)
        assert (w1, w2) == (p.communications, p.steps)
        assert payload == p.trajectory and payload["M"] == w1 and payload["k_M"] == w2
    assert report.computed == 6 and report.nodes == sum(p.nodes for p in report.pairs)
    # the seed of each pair is the derived one, whatever the executor
    assert [p.seed for p in report.pairs] == [j.seed for j in make_jobs(small_problem)]


def test_result_does_not_depend_on_scheduling(small_problem, jittery):
    ts1, r1 = build_transition_system(small_problem, solver=jittery, executor=SerialExecutor())
    with ThreadPoolExecutor(max_workers=4) as pool:
        ts2, r2 = build_transition_system(small_problem, solver=jittery, executor=pool)
    assert ts1 == ts2
    assert ts1.to_json() == ts2.to_json()
    assert [p.to_dict() | {"seconds": 0} for p in r1.pairs] == [
        p.to_dict() | {"seconds": 0} for p in r2.pairs
    ]


def test_seed_override_changes_pair_seeds(small_problem, fake):
    _, r0 = build_transition_system(small_problem, solver=fake, executor=SerialExecutor())
    _, r1 = build_transition_system(small_problem, solver=fake, executor=SerialExecutor(), seed=4)
    assert r0.seed == 3 and r1.seed == 4
    assert all(a.seed != b.seed for a, b in zip(r0.pairs, r1.pairs, strict=True))
    assert r0.fingerprint != r1.fingerprint


def test_progress_events(small_problem, fake):
    events: list[BuildProgress] = []
    _, report = build_transition_system(
        small_problem, solver=fake, progress=events.append, executor=SerialExecutor()
    )
    assert [e.pairs_done for e in events] == [1, 2, 3, 4, 5, 6]
    assert all(e.pairs_total == 6 and e.message is None for e in events)
    assert events[-1].nodes == report.nodes
    # nodes grow monotonically, one pair's worth at a time
    steps = np.diff([0] + [e.nodes for e in events]).tolist()
    assert steps == [p.nodes for p in report.pairs]  # serial: completion order = pair order
    assert {e.pair for e in events} == {(p.source, p.target) for p in report.pairs}


def test_solver_errors_propagate(small_problem):
    def broken(job):
        raise ZeroDivisionError("boom")

    with pytest.raises(ZeroDivisionError, match="boom"):
        build_transition_system(small_problem, solver=broken, executor=SerialExecutor())


def test_report_table_and_dict(small_problem, fake):
    _, report = build_transition_system(small_problem, solver=fake, executor=SerialExecutor())
    lines = report.table().splitlines()
    assert lines[0].split() == ["source", "target", "found", "M", "k_M", "nodes", "time", "[s]"]
    assert len(lines) == 1 + 6 + 1
    for line, p in zip(lines[1:7], report.pairs, strict=True):
        cells = line.split()
        assert cells[:3] == [p.source, p.target, "yes" if p.found else "no"]
        assert cells[3] == (str(p.communications) if p.found else "-")
    assert lines[-1].startswith(f"{len(report.found)} of 6 pairs found, 0 from checkpoints")
    d = json.loads(json.dumps(report.to_dict()))
    assert len(d["pairs"]) == 6 and "trajectory" not in d["pairs"][0]


@settings(max_examples=50)
@given(st.integers(0, 2**40), st.text(min_size=1, max_size=5), st.text(min_size=1, max_size=5))
def test_pair_seed_is_a_pure_function(seed, a, b):
    s = pair_seed(seed, a, b)
    assert 0 <= s < 2**63 and s == pair_seed(seed, a, b)
    if a != b:
        assert s != pair_seed(seed, b, a)


def test_pair_result_round_trip_and_validation():
    r = PairResult("a", "b", 5, False, None, None, None, {"nodes": 3}, 0.25)
    assert PairResult.from_dict(r.to_dict()) == r
    from ltlcomm.errors import CheckpointError

    bad = r.to_dict() | {"found": True}  # found without weights
    with pytest.raises(CheckpointError):
        PairResult.from_dict(bad)
    with pytest.raises(CheckpointError):
        PairResult.from_dict({"found": False})


# --- the real Algorithm 1 -------------------------------------------------------------


def test_real_build_matches_direct_calls(small_problem):
    """The shipped path (solve_pair -> find_transition) gives, pair by pair, what a direct
    call of find_transition with the derived seed and the initial sets gives."""
    from ltlcomm.reach import find_transition

    ts, report = build_transition_system(small_problem)
    assert report.found, "the small problem should have transitions"
    for p in report.pairs:
        direct = find_transition(
            small_problem.system,
            small_problem.workspace,
            p.source,
            p.target,
            K=small_problem.K,
            params=small_problem.rrt,
            seed=p.seed,
            initial_set=small_problem.initial_set(p.source),
            target_set=small_problem.initial_set(p.target),
        )
        assert direct.found == p.found
        if p.found:
            assert direct.trajectory.to_dict() == p.trajectory
            assert ts.edge(p.source, p.target)[:2] == (direct.trajectory.M, direct.trajectory.k_M)


def test_real_build_edges_are_certified(small_problem):
    """Every edge's payload passes the reach layer's independent certificate."""
    from ltlcomm.reach import Trajectory, certify

    ts, _ = build_transition_system(small_problem)
    for src, dst, _w1, _w2, payload in ts.edges:
        traj = Trajectory.from_dict(payload)
        rep = certify(
            traj,
            small_problem.system,
            small_problem.workspace,
            small_problem.K,
            small_problem.initial_set(src),
        )
        assert rep.ok, (src, dst, rep)


def test_process_pool_equals_serial(small_problem):
    ts1, _ = build_transition_system(small_problem, jobs=1)
    ts2, _r2 = build_transition_system(small_problem, jobs=2)
    assert ts1 == ts2 and ts1.to_json() == ts2.to_json()


def test_dask_executor_equals_serial(small_problem):
    import distributed  # the dask extra is part of the dev install: CI must exercise it

    ts1, _ = build_transition_system(small_problem, jobs=1)
    # a free port for the scheduler's HTTP server: with dashboard_address=None it still
    # binds 8787, and a cluster of a test running beside this one makes that a warning
    with (
        distributed.LocalCluster(
            processes=False, n_workers=1, threads_per_worker=2, dashboard_address="127.0.0.1:0"
        ) as cluster,
        distributed.Client(cluster) as client,
    ):
        ts2, _ = build_transition_system(small_problem, executor=client.get_executor())
    assert ts1 == ts2


def test_problem_without_any_transition(small_dict):
    d = small_dict()
    d["rrt"]["N_max"] = 1  # one iteration: the tree cannot reach anything
    p = Problem.from_dict(d)
    ts, report = build_transition_system(p)
    assert not report.found and ts.edges == ()
    assert all(r.nodes <= 2 for r in report.pairs)


# --- a scheduler address is trusted code --------------------------------------------------


def test_a_problem_files_scheduler_is_refused_before_any_pair_runs(small_problem, monkeypatch):
    import dataclasses

    from ltlcomm.errors import ProblemError

    spec = dataclasses.replace(small_problem.abstraction_spec(), scheduler="tcp://127.0.0.1:9")
    ran = []
    monkeypatch.setattr(
        "ltlcomm.abstraction.build.make_executor", lambda *a, **k: ran.append(a) or 1 / 0
    )
    with pytest.raises(ProblemError, match="--trust-problem-scheduler") as info:
        build_transition_system(spec)
    assert info.value.path == "executor.scheduler" and not ran
    # with the flag, the file's address is the one the executor is made for
    with pytest.raises(ZeroDivisionError):
        build_transition_system(spec, trust_problem_scheduler=True)
    assert ran and ran[-1][1] == "tcp://127.0.0.1:9"


def test_cli_refuses_a_problem_files_scheduler_with_one_line(tmp_path, capsys):
    from pathlib import Path

    from ltlcomm.cli import main

    small = (Path(__file__).resolve().parents[2] / "examples" / "small.toml").read_text()
    text = small.replace("[executor]\n", '[executor]\nscheduler = "tcp://127.0.0.1:9"\n', 1)
    assert text != small, "examples/small.toml has an [executor] section"
    problem = tmp_path / "p.toml"
    problem.write_text(text)
    assert main(["build", str(problem), "--out", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "--trust-problem-scheduler" in err[0]
