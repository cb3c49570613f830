"""Tests of `ltlcomm build`: output files, table, progress bar, errors, and resuming a build
killed with SIGKILL."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from ltlcomm.cli import main
from ltlcomm.graphs import TransitionSystem

# the shared test problem (N_max = 200) with a serial executor; `{n_max}` marks N_max
PROBLEM = (Path(__file__).parent / "data" / "three_regions.toml").read_text().replace(
    "N_max = 200", "N_max = {n_max}"
) + "\n[executor]\njobs = 1\n"


def write_problem(tmp_path: Path, n_max: int = 200) -> Path:
    path = tmp_path / "problem.toml"
    path.write_text(PROBLEM.replace("{n_max}", str(n_max)))
    return path


def test_build_writes_ts_and_prints_table(tmp_path, capsys):
    problem = write_problem(tmp_path)
    out = tmp_path / "out"
    code = main(["build", str(problem), "--out", str(out), "--jobs", "1", "--seed", "5"])
    captured = capsys.readouterr()
    assert code == 0
    ts = TransitionSystem.read(out / "ts.json")
    assert ts.states == ("a", "b", "c") and ts.initial == "a"
    report = json.loads((out / "build.json").read_text())
    assert report["seed"] == 5 and len(report["pairs"]) == 6
    lines = captured.out.splitlines()
    assert lines[0].split()[:5] == ["source", "target", "found", "M", "k_M"]
    for line, pair in zip(lines[1:7], report["pairs"], strict=True):
        cells = line.split()
        assert cells[:3] == [pair["source"], pair["target"], "yes" if pair["found"] else "no"]
        if pair["found"]:
            assert ts.edge(pair["source"], pair["target"])[:2] == (int(cells[3]), int(cells[4]))
    assert sum(p["found"] for p in report["pairs"]) == len(ts.edges) > 0
    assert f"wrote {out / 'ts.json'}" in captured.out
    # not a terminal: no bar; one plain log line per finished pair, and (on a slow machine)
    # periodic status lines, nothing else
    err_lines = captured.err.splitlines()
    assert all(ln.startswith("ltlcomm [") for ln in err_lines)
    pair_lines = [ln for ln in err_lines if "] pair " in ln]
    assert len(pair_lines) == 6
    assert all("] build: " in ln for ln in err_lines if ln not in pair_lines)


def test_progress_bar_on_a_terminal(tmp_path, capsys, monkeypatch):
    problem = write_problem(tmp_path)
    monkeypatch.setattr(sys.stderr, "isatty", lambda: True)
    assert main(["build", str(problem), "--out", str(tmp_path / "o")]) == 0
    err = capsys.readouterr().err
    assert "building T" in err and "6/6" in err


def test_no_transition_gives_exit_code_1(tmp_path, capsys):
    problem = write_problem(tmp_path, n_max=1)
    assert main(["build", str(problem), "--out", str(tmp_path / "o")]) == 1
    out = capsys.readouterr().out
    assert "0 of 6 pairs found" in out
    # each pair's most frequent rejection reasons, as build.json has them
    assert "no transition for 6 pairs; their most frequent rejections:" in out
    report = json.loads((tmp_path / "o" / "build.json").read_text())
    for pair in report["pairs"]:
        counts = pair["stats"].get("rejections", {})
        top = max(counts, key=lambda k: counts[k]) if counts else "no rejection reported"
        line = next(
            li
            for li in out.splitlines()
            if li.startswith(f"  {pair['source']} -> {pair['target']}: ")
        )
        assert top in line


def test_preflight_stops_an_unstable_hold_before_any_tree(tmp_path, capsys):
    # K = -0.5 I on A = B = I: A^L + Gamma_L K = (1 - L/2) I, unstable for L = 4, 5
    path = tmp_path / "p.toml"
    path.write_text(PROBLEM.replace("{n_max}", "200").replace("-0.2", "-0.5"))
    assert main(["build", str(path), "--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err
    assert (
        err.startswith("ltlcomm: error: rrt.L_max: the held loop is unstable")
        and err.count("\n") == 1
    )
    assert "L = 4, 5" in err and not (tmp_path / "o" / "ts.json").exists()


@pytest.mark.parametrize(
    ("edit", "message"),
    [
        (lambda t: t.replace('name = "c"', 'name = "C"'), "regions[2].name: expected a lowercase"),
        (lambda t: t.replace("seed = 3", "seed = 3\nNmax = 4"), "rrt.Nmax: unknown key"),
        (lambda t: t + "[[regions\n", "not valid TOML"),
    ],
)
def test_bad_problem_files_one_line_exit_2(tmp_path, capsys, edit, message):
    path = tmp_path / "bad.toml"
    path.write_text(edit(PROBLEM.replace("{n_max}", "10")))
    assert main(["build", str(path), "--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err
    assert err.startswith("ltlcomm: error: ") and message in err
    assert err.count("\n") == 1


def test_bad_arguments_exit_2(tmp_path, capsys):
    problem = write_problem(tmp_path)
    with pytest.raises(SystemExit) as info:
        main(["build", str(problem), "--out", str(tmp_path), "--jobs", "0"])
    assert info.value.code == 2
    assert "expected a positive integer" in capsys.readouterr().err
    assert main(["build", str(tmp_path / "missing.toml"), "--out", str(tmp_path)]) == 2


def _build_cmd(problem: Path, out: Path, *extra: str) -> list[str]:
    return [
        sys.executable,
        "-m",
        "ltlcomm.cli",
        "build",
        str(problem),
        "--out",
        str(out),
        "--jobs",
        "1",
        *extra,
    ]


def test_sigkill_then_resume_gives_the_same_t(tmp_path):
    problem = write_problem(tmp_path, n_max=400)
    env = {**os.environ, "PYTHONHASHSEED": "0"}
    # the reference: one uninterrupted build, no checkpoints
    ref = subprocess.run(
        _build_cmd(problem, tmp_path / "ref"), env=env, capture_output=True, text=True, timeout=300
    )
    assert ref.returncode == 0, ref.stderr
    ck = tmp_path / "ck"
    proc = subprocess.Popen(
        _build_cmd(problem, tmp_path / "out", "--checkpoint", str(ck)),
        env=env,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
    )
    deadline = time.monotonic() + 120
    try:
        while time.monotonic() < deadline:
            if ck.is_dir() and len(list(ck.glob("pair-*.json"))) >= 2:
                proc.send_signal(signal.SIGKILL)
                break
            if proc.poll() is not None:
                break
            time.sleep(0.005)
    finally:
        proc.wait(timeout=60)
        proc.stderr.close()
    assert proc.returncode == -signal.SIGKILL, "the build finished before it could be killed"
    done = {p.name: p.read_bytes() for p in ck.glob("pair-*.json")}
    assert 2 <= len(done) < 6, done.keys()
    assert not (tmp_path / "out" / "ts.json").exists()
    # restart: only the unfinished pairs are computed, the result is the same T
    again = subprocess.run(
        _build_cmd(problem, tmp_path / "out", "--checkpoint", str(ck)),
        env=env,
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert again.returncode == 0, again.stderr
    report = json.loads((tmp_path / "out" / "build.json").read_text())
    reused = {
        f"pair-{p['source']}--{p['target']}.json" for p in report["pairs"] if p["from_checkpoint"]
    }
    assert reused == set(done)
    for name, content in done.items():
        assert (ck / name).read_bytes() == content  # finished pairs were not rewritten
    assert (tmp_path / "out" / "ts.json").read_text() == (tmp_path / "ref" / "ts.json").read_text()
    assert TransitionSystem.read(tmp_path / "out" / "ts.json") == TransitionSystem.read(
        tmp_path / "ref" / "ts.json"
    )


def test_on_demand_build_from_the_command_line(tmp_path, capsys):
    path = tmp_path / "p.toml"
    path.write_text(
        PROBLEM.replace("{n_max}", "200") + '\n[specification]\nformula = "G F a & G F b"\n'
    )
    out = tmp_path / "o"
    assert main(["build", str(path), "--out", str(out), "--transitions", "on-demand"]) == 0
    report = json.loads((out / "build.json").read_text())
    assert report["transitions"] == "on-demand" and report["pairs_total"] == 6
    assert report["pairs_computed"] == len(report["pairs"]) <= 6
    ts = TransitionSystem.read(out / "ts.json")
    assert len(ts.edges) == sum(p["found"] for p in report["pairs"])
    capsys.readouterr()
    # without a formula there is nothing to plan for: one line, exit 2
    bare = tmp_path / "bare.toml"
    bare.write_text(PROBLEM.replace("{n_max}", "200"))
    assert main(["build", str(bare), "--out", str(out), "--transitions", "on-demand"]) == 2
    err = capsys.readouterr().err
    assert err.startswith("ltlcomm: error: specification.formula: missing") and err.count("\n") == 1
