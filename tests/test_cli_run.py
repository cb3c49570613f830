"""`ltlcomm run` and `ltlcomm simulate`: files, exit codes, one-line errors."""

from __future__ import annotations

import json
from pathlib import Path

from ltlcomm.cli import EXIT_INPUT, EXIT_OK, main

ROOT = Path(__file__).resolve().parents[1]
SMALL = ROOT / "examples" / "small.toml"


def test_run_then_simulate(tmp_path, capsys):
    out = tmp_path / "out"
    assert main(["run", str(SMALL), "--out", str(out), "--jobs", "1", "--no-figures"]) == EXIT_OK
    text = capsys.readouterr().out
    assert "plan: prefix" in text and "0 violations" in text
    for name in ("ts.json", "plan.json", "simulation.json", "report.md"):
        assert (out / name).exists()
    assert (
        main(["simulate", str(SMALL), "--out", str(out), "--runs", "5", "--disturbance", "vertex"])
        == EXIT_OK
    )
    saved = json.loads((out / "simulation.json").read_text())
    assert len(saved["runs"]) == 5 and saved["violations"] == 0


def test_bad_problem_is_one_line_exit_2(tmp_path, capsys):
    bad = tmp_path / "bad.toml"
    bad.write_text(SMALL.read_text().replace("N_max", "Nmax"))
    assert main(["run", str(bad), "--out", str(tmp_path / "o")]) == EXIT_INPUT
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0 and "rrt.Nmax" in err
    assert main(["simulate", str(SMALL), "--out", str(tmp_path / "missing")]) == EXIT_INPUT
