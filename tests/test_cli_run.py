"""`ltlcomm run` and `ltlcomm simulate`: files, exit codes, one-line errors."""

from __future__ import annotations

import json
from pathlib import Path

from ltlcomm.cli import EXIT_INPUT, EXIT_NO, EXIT_OK, main

ROOT = Path(__file__).resolve().parents[1]
SMALL = ROOT / "examples" / "small.toml"


def test_run_then_simulate(tmp_path, capsys):
    out = tmp_path / "out"
    ck = tmp_path / "ck"
    args = ["--jobs", "1", "--no-figures", "--checkpoint", str(ck)]
    assert main(["run", str(SMALL), "--out", str(out), *args]) == EXIT_OK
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
    assert all(r["satisfied"] and r["measured_rate"] == r["plan_rate"] for r in saved["runs"])

    # the same T (from the checkpoints) with a rate bound no cycle meets: exit 1, said why
    strict = tmp_path / "strict.toml"
    strict.write_text(SMALL.read_text().replace("rho_bar = 0.2", "rho_bar = 0.01"))
    out2 = tmp_path / "out2"
    assert main(["run", str(strict), "--out", str(out2), *args]) == EXIT_NO
    assert "no plan:" in capsys.readouterr().out
    plan = json.loads((out2 / "plan.json").read_text())
    assert plan["found"] is False and plan["kind"] == "rate-too-high" and plan["reason"]
    assert main(["simulate", str(strict), "--out", str(out2)]) == EXIT_NO


def test_bad_problem_is_one_line_exit_2(tmp_path, capsys):
    bad = tmp_path / "bad.toml"
    bad.write_text(SMALL.read_text().replace("N_max", "Nmax"))
    assert main(["run", str(bad), "--out", str(tmp_path / "o")]) == EXIT_INPUT
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0 and "rrt.Nmax" in err
    assert main(["simulate", str(SMALL), "--out", str(tmp_path / "missing")]) == EXIT_INPUT
