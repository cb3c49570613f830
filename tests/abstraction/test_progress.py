"""Tests of a build's progress: tree events (serial and relayed from a process pool), their
order and completeness, the throttle, the tqdm bar's postfix, and that progress never
changes T."""

from __future__ import annotations

import io

import pytest

from ltlcomm.abstraction import (
    BuildProgress,
    PairJob,
    PairResult,
    SerialExecutor,
    TqdmProgress,
    build_transition_system,
)
from ltlcomm.abstraction.progress import (
    _Throttled,
    tree_events,
    tree_reporter,
    trees_text,
)
from ltlcomm.reach import RRTProgress

from .conftest import make_fake_result


def tree(src: str, dst: str, it: int, nodes: int = 1) -> RRTProgress:
    return RRTProgress(src, dst, it, 10, nodes, 0)


class FakeClock:
    def __init__(self) -> None:
        self.now = 0.0

    def __call__(self) -> float:
        return self.now


def test_throttle_passes_the_first_event_then_one_per_interval():
    seen: list[RRTProgress] = []
    clock = FakeClock()
    throttled = _Throttled(seen.append, 0.25, clock)
    for k in range(1, 11):  # one event every 0.1 s
        throttled(tree("a", "b", k))
        clock.now += 0.1
    # passed at t = 0 (k=1), 0.3 (k=4), 0.6 (k=7), 0.9 (k=10): never two within 0.25 s
    assert [e.iteration for e in seen] == [1, 4, 7, 10]


def test_tree_reporter_listens_only_inside_tree_events():
    assert tree_reporter() is None
    seen: list[RRTProgress] = []
    with tree_events(seen.append):
        report = tree_reporter(interval=0.0)
        assert report is not None
        report(tree("a", "b", 1))
        with tree_events(None):
            assert tree_reporter() is None
        assert tree_reporter() is not None
    assert tree_reporter() is None
    assert seen == [tree("a", "b", 1)]


def reporting_solver(job: PairJob) -> PairResult:
    """A stand-in solver that reports three iterations of a tree, unthrottled."""
    report = tree_reporter(interval=0.0)
    if report is not None:
        for k in (1, 2, 3):
            report(RRTProgress(job.source, job.target, k, 3, 10 * k, 0))
    return make_fake_result(job)


def test_serial_events_in_order_and_complete(small_problem):
    events: list[BuildProgress] = []
    _, report = build_transition_system(
        small_problem, solver=reporting_solver, progress=events.append, executor=SerialExecutor()
    )
    expected: list[tuple[object, ...]] = []
    for k, p in enumerate(report.pairs):  # serial: each pair's trees, then the pair
        pair = (p.source, p.target)
        expected += [("tree", k, pair, it) for it in (1, 2, 3)]
        expected.append(("pair", k + 1, pair, None))
    got = [
        (
            e.kind,
            e.pairs_done,
            e.pair if e.kind == "pair" else (e.trees[0].source, e.trees[0].target),
            e.trees[0].iteration if e.kind == "tree" else None,
        )
        for e in events
    ]
    assert got == expected
    assert all(len(e.trees) == (1 if e.kind == "tree" else 0) for e in events)
    # a finished pair's event carries its weights and time, as the report has them
    finished = [e for e in events if e.kind == "pair"]
    for e, p in zip(finished, report.pairs, strict=True):
        assert (e.found, e.communications, e.steps, e.seconds) == (
            p.found,
            p.communications,
            p.steps,
            p.seconds,
        )


def test_real_solver_reports_its_tree_serial(small_problem):
    events: list[BuildProgress] = []
    _, report = build_transition_system(small_problem, progress=events.append, jobs=1)
    pairs = [(p.source, p.target) for p in report.pairs]
    done: set[tuple[str, str]] = set()
    started: list[tuple[str, str]] = []
    for e in events:
        if e.kind == "pair":
            assert e.pair not in done
            done.add(e.pair)
            continue
        (t,) = e.trees  # serial: one tree in flight
        pair = (t.source, t.target)
        assert pair not in done and 1 <= t.iteration <= t.N_max and t.nodes >= 1
        if pair not in started:
            started.append(pair)
            assert t.iteration == 1  # the first iteration is reported at once
    assert started == pairs and done == set(pairs)


def test_pool_relays_the_workers_trees(small_problem):
    events: list[BuildProgress] = []
    _, report = build_transition_system(small_problem, progress=events.append, jobs=2)
    trees = [t for e in events if e.kind == "tree" for t in e.trees]
    pairs = {(p.source, p.target) for p in report.pairs}
    assert trees, "no tree event came back from the workers"
    assert {(t.source, t.target) for t in trees} <= pairs
    finished = [e.pair for e in events if e.kind == "pair"]
    assert sorted(finished) == sorted(pairs)  # each pair once
    assert [e.pairs_done for e in events if e.kind == "pair"] == list(range(1, 7))
    # a tree event never names a pair that has already finished
    done: set[tuple[str, str] | None] = set()
    for e in events:
        if e.kind == "pair":
            done.add(e.pair)
        assert not {(t.source, t.target) for t in e.trees} & done


def _timeless(result: PairResult) -> dict[str, object]:
    d = result.to_dict()
    d["seconds"] = d["stats"]["seconds"] = 0  # wall times differ from run to run
    return d


@pytest.mark.parametrize("jobs", [1, 2])
def test_progress_never_changes_t(small_problem, jobs):
    plain_ts, plain = build_transition_system(small_problem, jobs=jobs)
    events: list[BuildProgress] = []
    ts, report = build_transition_system(small_problem, jobs=jobs, progress=events.append)
    assert any(e.kind == "tree" for e in events)
    assert ts.to_json() == plain_ts.to_json()  # the bytes of ts.json
    assert [_timeless(p) for p in report.pairs] == [_timeless(p) for p in plain.pairs]


def test_tqdm_postfix_shows_the_trees_in_flight():
    out = io.StringIO()
    bar = TqdmProgress(6, file=out, mininterval=0)
    t = (tree("a", "b", 7, nodes=5), tree("a", "c", 2, nodes=2))
    bar(BuildProgress(0, 6, 0, None, None, False, None, trees=t))
    bar(BuildProgress(1, 6, 40, ("a", "b"), True, False, None, 3, 25, 0.5, trees=t[1:]))
    bar(BuildProgress(1, 6, 40, None, None, False, "a checkpoint was ignored"))
    bar.close()
    text = out.getvalue()
    assert "building T" in text and "1/6" in text
    assert "a -> b iteration 7/10, 5 nodes; a -> c iteration 2/10, 2 nodes" in text
    assert "42 nodes" in text  # 40 of the finished pair + 2 of the tree in flight
    assert "warning: a checkpoint was ignored" in text


def test_trees_text_limits_the_list():
    t = tuple(tree("a", str(k), 1) for k in range(6))
    assert (
        trees_text(t, limit=2)
        == "a -> 0 iteration 1/10, 1 node; a -> 1 iteration 1/10, 1 node; 4 more"
    )


def _reporter_in_child() -> bool:
    return tree_reporter() is not None


def test_a_forked_process_does_not_call_its_parent_s_sink():
    import multiprocessing

    ctx = multiprocessing.get_context("fork")
    with tree_events(lambda event: None), ctx.Pool(1) as pool:  # forked inside the block
        assert tree_reporter() is not None
        assert pool.apply(_reporter_in_child) is False


def test_a_user_process_pool_gives_the_same_t_and_no_stray_output(small_problem, capfd):
    from concurrent.futures import ProcessPoolExecutor

    events: list[BuildProgress] = []
    with ProcessPoolExecutor(2) as pool:  # not ltlcomm's: no relay, so no tree events
        ts, _ = build_transition_system(small_problem, executor=pool, progress=events.append)
    plain, _ = build_transition_system(small_problem, jobs=1)
    assert ts.to_json() == plain.to_json()
    assert [e.kind for e in events] == ["pair"] * 6
    assert capfd.readouterr().err == ""
