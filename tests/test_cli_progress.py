"""Progress on standard error: the plain log lines off a terminal (with a fake clock, and
from a subprocess writing to a file), the tqdm bar on a pseudo-terminal, the stages of
`ltlcomm run`, --quiet, --stop, and the build options that `build` and `run` share."""

from __future__ import annotations

import io
import json
import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

from ltlcomm.abstraction import BuildProgress, build_transition_system
from ltlcomm.cli import EXIT_INPUT, EXIT_OK, build_parser, main
from ltlcomm.cli._progress import Reporter, choose_mode
from ltlcomm.graphs import TransitionSystem
from ltlcomm.pipeline import STAGES, StageProgress
from ltlcomm.problem import Problem
from ltlcomm.reach import RRTProgress

ROOT = Path(__file__).resolve().parents[1]
SMALL = ROOT / "examples" / "small.toml"

STAMP = r"ltlcomm \[ *\d+\.\d s\] "
PAIR_LINE = re.compile(
    STAMP + r"pair (\w+) -> (\w+): (found, M = \d+, k_M = \d+|no transition), "
    r"(\d+\.\d\d s|from a checkpoint) \((\d+) of (\d+) pairs\)$"
)
STATUS_LINE = re.compile(
    STAMP + r"build: \d+ of \d+ pairs done, \d+ nodes(; in flight: .+ iteration \d+/\d+, .+)?$"
)
STAGE_LINE = re.compile(STAMP + r"(\w+) done in \d+\.\d s(: .+)?$")


class FakeClock:
    def __init__(self) -> None:
        self.now = 100.0

    def __call__(self) -> float:
        return self.now


def pair_event(done: int, src: str = "a", dst: str = "b", found: bool = True) -> BuildProgress:
    return BuildProgress(
        done, 6, 10 * done, (src, dst), found, False, None, 3 if found else None,
        25 if found else None, 0.5,
    )  # fmt: skip


def tree_event(done: int, it: int) -> BuildProgress:
    t = (RRTProgress("b", "c", it, 200, it // 2 + 1, 0),)
    return BuildProgress(done, 6, 10 * done, None, None, False, None, trees=t)


# --- the log, with a fake clock ------------------------------------------------------------


def test_log_status_lines_every_interval_and_a_line_per_pair():
    out, clock = io.StringIO(), FakeClock()
    log = Reporter(mode="log", file=out, interval=5.0, clock=clock)
    for k in range(40):  # a tree event every 0.5 s for 20 s
        clock.now += 0.5
        log.build(tree_event(2, it=k + 1))
    clock.now += 0.25
    log.build(pair_event(3, "b", "c"))
    clock.now += 0.25
    log.build(pair_event(4, "c", "a", found=False))
    lines = out.getvalue().splitlines()
    status = [ln for ln in lines if STATUS_LINE.match(ln)]
    # due at 5, 10, 15, 20 s: one line each, the elapsed time in front
    assert [ln[: len("ltlcomm [    5.0 s]")] for ln in status] == [
        f"ltlcomm [{t:7.1f} s]" for t in (5.0, 10.0, 15.0, 20.0)
    ]
    assert status[0].endswith(
        "build: 2 of 6 pairs done, 26 nodes; in flight: b -> c iteration 10/200, 6 nodes"
    )
    assert lines[-2:] == [
        "ltlcomm [   20.2 s] pair b -> c: found, M = 3, k_M = 25, 0.50 s (3 of 6 pairs)",
        "ltlcomm [   20.5 s] pair c -> a: no transition, 0.50 s (4 of 6 pairs)",
    ]
    assert len(lines) == 6


def test_no_status_line_after_the_last_pair():
    out, clock = io.StringIO(), FakeClock()
    log = Reporter(mode="log", file=out, interval=1.0, clock=clock)
    clock.now += 10
    log.build(BuildProgress(6, 6, 60, ("c", "b"), True, True, None, 3, 25, 0.5))
    assert out.getvalue().splitlines() == [
        "ltlcomm [   10.0 s] pair c -> b: found, M = 3, k_M = 25, from a checkpoint (6 of 6 pairs)"
    ]


def test_quiet_keeps_warnings_only():
    out, clock = io.StringIO(), FakeClock()
    log = Reporter(mode="quiet", file=out, interval=1.0, clock=clock)
    for k in range(10):
        clock.now += 1
        log.build(tree_event(0, k + 1))
        log.runs(k, 10)
        log.stage(StageProgress("build", "done", 3.0))
    log.build(pair_event(1))
    log.build(BuildProgress(1, 6, 10, None, None, False, "checkpoint x is not usable"))
    assert out.getvalue() == "ltlcomm: warning: checkpoint x is not usable\n"


def test_stage_and_run_lines():
    out, clock = io.StringIO(), FakeClock()
    log = Reporter(mode="log", file=out, interval=2.0, clock=clock)
    log.stage(StageProgress("simulate", "start", 0.0))
    for k in range(1, 11):
        clock.now += 0.5
        log.stage(StageProgress("simulate", "step", 0.5 * k, k, 10))
    log.stage(StageProgress("simulate", "done", 5.0, detail="10 runs"))
    log.stage(StageProgress("figures", "start", 0.0))
    log.stage(StageProgress("figures", "step", 0.1, 1, 2, "fig3b_tree.png"))
    assert out.getvalue().splitlines() == [
        "ltlcomm [    2.0 s] simulate: 4 of 10 runs checked",
        "ltlcomm [    4.0 s] simulate: 8 of 10 runs checked",
        "ltlcomm [    5.0 s] simulate done in 5.0 s: 10 runs",
        "ltlcomm [    5.0 s] figures: wrote fig3b_tree.png (1 of 2)",
    ]


def test_choose_mode():
    class Tty(io.StringIO):
        def isatty(self) -> bool:
            return True

    assert choose_mode(False, Tty()) == "bar"
    assert choose_mode(False, io.StringIO()) == "log"
    assert choose_mode(True, Tty()) == "quiet"


# --- the command line ----------------------------------------------------------------------


def _cli(*args: str) -> list[str]:
    return [sys.executable, "-m", "ltlcomm.cli", *args]


def test_build_log_off_a_terminal(tmp_path):
    err = tmp_path / "err.log"
    with err.open("w") as f:
        proc = subprocess.run(
            _cli(
                "build",
                str(SMALL),
                "--out",
                str(tmp_path / "o"),
                "--jobs",
                "1",
                "--progress-interval",
                "1e-9",
            ),
            stdout=subprocess.PIPE,
            stderr=f,
            text=True,
            timeout=300,
        )
    assert proc.returncode == EXIT_OK, err.read_text()
    lines = err.read_text().splitlines()
    report = json.loads((tmp_path / "o" / "build.json").read_text())
    pairs = [m for m in map(PAIR_LINE.match, lines) if m]
    # one line per pair, in the order they finished (serial: the pairs' order), as built
    assert [(m[1], m[2]) for m in pairs] == [(p["source"], p["target"]) for p in report["pairs"]]
    for m, p in zip(pairs, report["pairs"], strict=True):
        want = (
            f"found, M = {p['communications']}, k_M = {p['steps']}"
            if p["found"]
            else ("no transition")
        )
        assert m[3] == want and m[6] == "6"
    assert [int(m[5]) for m in pairs] == list(range(1, 7))
    status = [ln for ln in lines if STATUS_LINE.match(ln)]
    # every interval is over at once: each pair's first reported iteration gives a line
    assert len(status) >= 6 and all("in flight" in ln for ln in status)
    assert len(status) + len(pairs) == len(lines)  # nothing else on standard error
    assert "source  target" in proc.stdout  # the table stays on standard output


def test_build_quiet_prints_nothing_on_stderr(tmp_path, capsys):
    code = main(["build", str(SMALL), "--out", str(tmp_path / "o"), "--jobs", "1", "--quiet"])
    captured = capsys.readouterr()
    assert code == EXIT_OK and captured.err == ""
    assert "pairs found" in captured.out


@pytest.mark.skipif(not hasattr(os, "openpty"), reason="no pseudo-terminals here")
def test_tqdm_bar_on_a_pseudo_terminal(tmp_path):
    import fcntl
    import struct
    import termios

    master, slave = os.openpty()
    # a terminal of 24 x 200 characters (a fresh pty has 0 columns: tqdm would draw nothing)
    fcntl.ioctl(slave, termios.TIOCSWINSZ, struct.pack("HHHH", 24, 200, 0, 0))
    try:
        proc = subprocess.Popen(
            _cli("build", str(SMALL), "--out", str(tmp_path / "o"), "--jobs", "2"),
            stdout=subprocess.DEVNULL,
            stderr=slave,
        )
        os.close(slave)
        chunks = []
        while True:
            try:
                chunk = os.read(master, 4096)
            except OSError:  # the terminal's other end was closed: the command ended
                break
            if not chunk:
                break
            chunks.append(chunk)
        assert proc.wait(timeout=300) == EXIT_OK
    finally:
        os.close(master)
    text = b"".join(chunks).decode("utf-8", "replace")
    assert "building T" in text and "6/6" in text
    assert "\r" in text  # redrawn in place, not a log line per event
    assert "ltlcomm [" not in text  # no plain log lines on a terminal
    assert re.search(r"\w -> \w iteration \d+/\d+", text), text[-2000:]


def test_run_shows_its_stages_in_order(tmp_path, capsys):
    out = tmp_path / "out"
    assert main(["run", str(SMALL), "--out", str(out), "--jobs", "1"]) == EXIT_OK
    lines = capsys.readouterr().err.splitlines()
    stages = [m[1] for m in map(STAGE_LINE.match, lines) if m]
    assert stages == list(STAGES)
    figures = [ln for ln in lines if " figures: wrote " in ln]
    written = sorted(p.name for p in out.glob("fig*.png"))
    assert sorted(re.search(r"wrote (\S+) ", ln)[1] for ln in figures) == written
    assert len(written) == 5
    assert [ln.endswith(f"({k} of 5)") for k, ln in enumerate(figures, 1)] == [True] * 5
    # each stage's line follows its own work: the pairs before "build done"
    build_done = next(i for i, ln in enumerate(lines) if " build done in " in ln)
    assert all(i < build_done for i, ln in enumerate(lines) if PAIR_LINE.match(ln))


def test_run_quiet(tmp_path, capsys):
    args = ["run", str(SMALL), "--out", str(tmp_path / "o"), "--jobs", "1", "--no-figures"]
    assert main([*args, "--quiet"]) == EXIT_OK
    captured = capsys.readouterr()
    assert captured.err == "" and "plan: prefix" in captured.out


# --- --stop ----------------------------------------------------------------------------------


@pytest.mark.parametrize("command", ["build", "run"])
def test_stop_with_all_transitions_is_refused_in_one_line(tmp_path, capsys, command):
    base = [command, str(SMALL), "--out", str(tmp_path / "o")]
    for extra in (["--transitions", "all", "--stop", "feasible"], ["--stop", "optimal"]):
        assert main([*base, *extra]) == EXIT_INPUT
        err = capsys.readouterr().err
        assert err.count("\n") == 1 and err.startswith("ltlcomm: error: --stop ")
        assert "--transitions on-demand" in err
        assert ("--transitions all" in err) == ("all" in extra)
        assert not (tmp_path / "o").exists()  # refused before anything is written


def test_build_stop_feasible_is_the_api_s_on_demand_build(tmp_path, capsys):
    out = tmp_path / "o"
    args = ["build", str(SMALL), "--out", str(out), "--jobs", "1", "--quiet"]
    assert main([*args, "--transitions", "on-demand", "--stop", "feasible"]) == EXIT_OK
    report = json.loads((out / "build.json").read_text())
    api_ts, api = build_transition_system(
        Problem.from_toml(SMALL), jobs=1, transitions="on-demand", stop="feasible"
    )
    assert report["transitions"] == "on-demand"
    assert report["pairs_computed"] == api.pairs_computed
    assert [(p["source"], p["target"]) for p in report["pairs"]] == [
        (p.source, p.target) for p in api.pairs
    ]
    assert TransitionSystem.read(out / "ts.json").to_json() == api_ts.to_json()


def test_run_stop_reaches_the_build(tmp_path, capsys, monkeypatch):
    import ltlcomm.pipeline

    seen: dict[str, object] = {}

    def fake_run(problem, out_dir, **kw):
        seen.update(kw)
        raise KeyboardInterrupt

    monkeypatch.setattr(ltlcomm.pipeline, "run", fake_run)
    args = ["run", str(SMALL), "--out", str(tmp_path / "o"), "--transitions", "on-demand"]
    assert main([*args, "--stop", "feasible"]) == 130
    assert seen["stop"] == "feasible" and seen["transitions"] == "on-demand"


# --- the options build and run share --------------------------------------------------------


def _options(command: str) -> dict[str, tuple[object, ...]]:
    parser = build_parser()
    sub = next(a for a in parser._actions if a.dest == "command")
    p = sub.choices[command]  # type: ignore[attr-defined]
    return {
        a.dest: (tuple(a.option_strings), a.default, a.choices, a.type, a.metavar)
        for a in p._actions
        if a.option_strings
    }


def test_build_and_run_share_their_build_options():
    shared = ("jobs", "seed", "checkpoint", "scheduler", "trust_problem_scheduler",
              "transitions", "stop", "quiet", "progress_interval")  # fmt: skip
    build, run = _options("build"), _options("run")
    for dest in shared:
        assert dest in build and build[dest] == run[dest], dest
    assert build["stop"][2] == ["optimal", "feasible"]
    assert build["progress_interval"][1] == 5.0


def test_progress_interval_must_be_positive(capsys):
    for bad in ("0", "-1", "x", "inf"):
        with pytest.raises(SystemExit) as info:
            main(["build", str(SMALL), "--out", "o", "--progress-interval", bad])
        assert info.value.code == EXIT_INPUT
        assert "expected a positive number" in capsys.readouterr().err
