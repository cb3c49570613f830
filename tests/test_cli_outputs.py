"""`ltlcomm build` checks its output and checkpoint directories before any work."""

from __future__ import annotations

from pathlib import Path

import pytest

from ltlcomm.cli import main

ROOT = Path(__file__).resolve().parents[1]
SMALL = str(ROOT / "examples" / "small.toml")


@pytest.fixture
def no_build(monkeypatch):
    """Fail the test if the build (or its preflight) starts."""

    def refuse(*args, **kwargs):  # pragma: no cover - must not be called
        raise AssertionError("the build started before the directories were checked")

    monkeypatch.setattr("ltlcomm.abstraction.build_transition_system", refuse)
    monkeypatch.setattr("ltlcomm.problem.preflight", refuse)


@pytest.mark.parametrize("option", ["--out", "--checkpoint"])
@pytest.mark.parametrize("kind", ["file", "proc"])
def test_unusable_directory_is_an_input_error(tmp_path, capsys, no_build, option, kind):
    if kind == "file":
        bad = tmp_path / "taken"
        bad.write_text("not a directory")
    else:
        bad = Path("/proc/ltlcomm-out")
    dirs = {"--out": str(tmp_path / "out"), "--checkpoint": str(tmp_path / "ck")}
    dirs[option] = str(bad)
    args = ["build", SMALL, *(x for kv in dirs.items() for x in kv)]
    assert main(args) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith("ltlcomm: error: ")
    what = "output directory" if option == "--out" else "checkpoint directory"
    assert str(bad) in err and what in err and "Traceback" not in err
