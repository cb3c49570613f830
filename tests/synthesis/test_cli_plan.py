"""`ltlcomm plan TS.json FORMULA --rho-bar R [--objective time]`."""

from __future__ import annotations

import json

import pytest

from ltlcomm.cli import main
from ltlcomm.graphs import TransitionSystem


def _write(tmp_path):
    ts = TransitionSystem(
        ["a", "b", "c"],
        "a",
        {"a": {"a"}, "b": {"b"}, "c": {"c"}},
        [("a", "b", 2, 4), ("b", "a", 2, 4), ("b", "c", 1, 10), ("c", "b", 0, 10)],
    )
    path = tmp_path / "ts.json"
    ts.write(path)
    return str(path)


def test_plan_rate_and_time(tmp_path, capsys) -> None:
    path = _write(tmp_path)
    assert main(["plan", path, "G F b", "--rho-bar", "0.6"]) == 0
    out = capsys.readouterr().out
    assert "b -> c -> b" in out and "1/20" in out
    out_json = tmp_path / "plan.json"
    assert (
        main(
            [
                "plan",
                path,
                "G F b",
                "--rho-bar",
                "0.6",
                "--objective",
                "time",
                "--json",
                str(out_json),
            ]
        )
        == 0
    )
    out = capsys.readouterr().out
    assert "a -> b -> a" in out and "1/2" in out
    data = json.loads(out_json.read_text())
    assert data["objective"] == "time" and data["rate"] == "1/2" and data["rho_bar"] == "3/5"


def test_no_plan_exit_1_with_reason(tmp_path, capsys) -> None:
    path = _write(tmp_path)
    assert main(["plan", path, "G F b", "--rho-bar", "1/20"]) == 1
    out = capsys.readouterr().out
    assert "rate-too-high" in out and "1/20" in out
    assert main(["plan", path, "F G a", "--rho-bar", "0.5"]) == 1
    assert "staying in one region forever" in capsys.readouterr().out


def test_bad_input_exit_2(tmp_path, capsys) -> None:
    path = _write(tmp_path)
    assert main(["plan", path, "G F b", "--objective", "time"]) == 2
    assert "--rho-bar" in capsys.readouterr().err
    assert main(["plan", path, "G F (b", "--rho-bar", "0.5"]) == 2
    err = capsys.readouterr().err
    assert err.startswith("ltlcomm: error:") and len(err.strip().splitlines()) == 1
    assert main(["plan", str(tmp_path / "missing.json"), "G F b"]) == 2
    bad = tmp_path / "bad.json"
    bad.write_text('{"format": "nope"}')
    assert main(["plan", str(bad), "G F b"]) == 2
    assert "bad.json" in capsys.readouterr().err
    with pytest.raises(SystemExit) as info:
        main(["plan", path, "G F b", "--rho-bar", "-1"])
    assert info.value.code == 2
    assert "rho_bar must be positive" in capsys.readouterr().err
