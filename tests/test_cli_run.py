"""`ltlcomm run` and `ltlcomm simulate`: files, exit codes, one-line errors."""

from __future__ import annotations

import hashlib
import json
import shutil
from pathlib import Path

import pytest

from ltlcomm.cli import EXIT_INPUT, EXIT_NO, EXIT_OK, main

ROOT = Path(__file__).resolve().parents[1]
SMALL = ROOT / "examples" / "small.toml"


@pytest.fixture(scope="module")
def built(tmp_path_factory):
    """One `ltlcomm run` of the small example (no figures) and its checkpoints."""
    base = tmp_path_factory.mktemp("run")
    out, ck = base / "out", base / "ck"
    code = main(
        [
            "run",
            str(SMALL),
            "--out",
            str(out),
            "--jobs",
            "1",
            "--no-figures",
            "--checkpoint",
            str(ck),
        ]
    )
    assert code == EXIT_OK
    return out, ck


def _copy(built, tmp_path) -> Path:
    out = tmp_path / "copy"
    shutil.copytree(built[0], out)
    return out


def test_run_then_simulate(tmp_path, capsys):
    out = tmp_path / "out"
    ck = tmp_path / "ck"
    args = ["--jobs", "1", "--no-figures", "--checkpoint", str(ck)]
    assert main(["run", str(SMALL), "--out", str(out), *args]) == EXIT_OK
    text = capsys.readouterr().out
    assert "plan: prefix" in text and "0 violations" in text
    # --no-figures: the summary does not promise figures
    assert "*.png" not in text and "no figures" in text
    for name in ("ts.json", "plan.json", "simulation.json", "report.md", "manifest.json"):
        assert (out / name).exists()
    assert (
        main(["simulate", str(SMALL), "--from", str(out), "--runs", "5", "--disturbance", "vertex"])
        == EXIT_OK
    )
    saved = json.loads((out / "simulation.json").read_text())
    assert len(saved["runs"]) == 5 and saved["violations"] == 0
    assert all(r["satisfied"] and r["measured_rate"] == r["plan_rate"] for r in saved["runs"])
    assert "states" not in saved["runs"][0]
    # the manifest follows the rewritten simulation.json
    manifest = json.loads((out / "manifest.json").read_text())
    entry = next(e for e in manifest["files"] if e["name"] == "simulation.json")
    assert entry["sha256"] == hashlib.sha256((out / "simulation.json").read_bytes()).hexdigest()

    # the same T (from the checkpoints) with a rate bound no cycle meets: exit 1, said why
    strict = tmp_path / "strict.toml"
    strict.write_text(SMALL.read_text().replace("rho_bar = 0.2", "rho_bar = 0.01"))
    out2 = tmp_path / "out2"
    assert main(["run", str(strict), "--out", str(out2), *args]) == EXIT_NO
    text = capsys.readouterr().out
    assert "no plan:" in text
    # resumed from checkpoints: the pairs reused are said apart from those computed now
    assert "reused from checkpoints" in text
    assert "reused from checkpoints" in (out2 / "report.md").read_text()
    plan = json.loads((out2 / "plan.json").read_text())
    assert plan["format"] == "ltlcomm.plan" and plan["version"] == 1
    assert plan["found"] is False and plan["kind"] == "rate-too-high" and plan["reason"]
    assert main(["simulate", str(strict), "--from", str(out2)]) == EXIT_NO


def test_manifest_lists_every_file_with_its_sha256(built):
    out = built[0]
    manifest = json.loads((out / "manifest.json").read_text())
    assert manifest["format"] == "ltlcomm.run-manifest" and manifest["version"] == 1
    names = {e["name"] for e in manifest["files"]}
    assert names == {"ts.json", "build.json", "plan.json", "simulation.json", "report.md"}
    for e in manifest["files"]:
        data = (out / e["name"]).read_bytes()
        assert e["bytes"] == len(data) and e["sha256"] == hashlib.sha256(data).hexdigest()


def test_save_states(built, tmp_path):
    out = _copy(built, tmp_path)
    assert main(["simulate", str(SMALL), "--from", str(out), "--runs", "2", "--save-states"]) == 0
    import jsonschema

    from ltlcomm.schemas import output_schemas

    saved = json.loads((out / "simulation.json").read_text())
    jsonschema.validate(saved, output_schemas()["simulation"])
    run = saved["runs"][0]
    assert len(run["states"]) == run["steps"] + 1 and len(run["inputs"]) == run["steps"]
    assert len(run["comm_times"]) == run["communications"]


def test_stale_outputs_are_refused_or_replaced_with_force(built, tmp_path, capsys):
    out = _copy(built, tmp_path)
    (out / "fig3b_tree.png").write_bytes(b"old figure")
    (out / "notes.txt").write_text("mine")
    ck = ["--jobs", "1", "--no-figures", "--checkpoint", str(built[1])]
    assert main(["run", str(SMALL), "--out", str(out), *ck]) == EXIT_INPUT
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0 and "earlier run" in err and "--force" in err
    assert main(["run", str(SMALL), "--out", str(out), *ck, "--force"]) == EXIT_OK
    assert not (out / "fig3b_tree.png").exists()  # the stale figure is gone
    assert (out / "notes.txt").read_text() == "mine"  # files not ours are left alone


@pytest.mark.parametrize("kind", ["file", "under a file", "proc"])
def test_unusable_out_is_refused_before_the_build(tmp_path, capsys, kind, monkeypatch):
    import ltlcomm.abstraction

    def no_build(*args, **kwargs):
        raise AssertionError("the build started before --out was checked")

    monkeypatch.setattr(ltlcomm.abstraction, "build_transition_system", no_build)
    if kind == "file":
        out = tmp_path / "f"
        out.write_text("x")
    elif kind == "under a file":
        (tmp_path / "f").write_text("x")
        out = tmp_path / "f" / "out"
    else:
        out = Path("/proc/ltlcomm-out")
    assert main(["run", str(SMALL), "--out", str(out), "--jobs", "1"]) == EXIT_INPUT
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0 and f"--out {out}" in err
    assert "Errno" not in err and ("directory" in err)


def _inconsistent(built, tmp_path, case) -> tuple[Path, Path]:
    out = _copy(built, tmp_path)
    problem = SMALL
    plan = out / "plan.json"
    data = json.loads(plan.read_text())
    if case == "unknown state":
        data["cycle"][0] = "nowhere"
        plan.write_text(json.dumps(data))
    elif case == "missing edge":
        ts = json.loads((out / "ts.json").read_text())
        e = data["cycle_edges"][0]
        ts["edges"] = [x for x in ts["edges"] if (x["src"], x["dst"]) != (e["src"], e["dst"])]
        (out / "ts.json").write_text(json.dumps(ts))
        (out / "build.json").unlink()
    elif case == "not json":
        plan.write_text("{this is not json")
    elif case == "no prefix":
        del data["prefix"]
        plan.write_text(json.dumps(data))
    elif case == "another problem":
        problem = tmp_path / "other.toml"
        problem.write_text(SMALL.read_text().replace("N_max = 300", "N_max = 301"))
    elif case == "no specification":
        text = SMALL.read_text()
        start = text.index("[specification]")
        end = text.index("\n[", start + 1)
        problem = tmp_path / "nospec.toml"
        problem.write_text(text[:start] + text[end + 1 :])
    return out, problem


@pytest.mark.parametrize(
    ("case", "words"),
    [
        ("unknown state", "'nowhere' is not a state"),
        ("missing edge", "is not a transition"),
        ("not json", "not JSON"),
        ("no prefix", "missing key 'prefix'"),
        ("another problem", "built from another problem"),
        ("no specification", "no [specification] formula"),
    ],
)
def test_simulate_inconsistent_inputs_exit_2_one_line(built, tmp_path, capsys, case, words):
    out, problem = _inconsistent(built, tmp_path, case)
    capsys.readouterr()
    assert main(["simulate", str(problem), "--from", str(out)]) == EXIT_INPUT
    err = capsys.readouterr().err.strip()
    assert err.startswith("ltlcomm: error:") and err.count("\n") == 0, err
    assert words in err


def test_simulate_reads_the_plan_of_plan_json(built, tmp_path, capsys):
    """`plan --json` and `run` write one format, which `simulate` reads."""
    out = _copy(built, tmp_path)
    run_plan = json.loads((out / "plan.json").read_text())
    (out / "plan.json").unlink()
    formula = run_plan["formula"]
    assert (
        main(
            [
                "plan",
                str(out / "ts.json"),
                formula,
                "--rho-bar",
                "0.2",
                "--json",
                str(out / "plan.json"),
            ]
        )
        == 0
    )
    assert json.loads((out / "plan.json").read_text()) == run_plan
    capsys.readouterr()
    assert main(["simulate", str(SMALL), "--from", str(out), "--runs", "2"]) == EXIT_OK
    assert "2 runs: 2 satisfy" in capsys.readouterr().out
    # the manifest, after simulate refreshed it, and every other file still validate
    import jsonschema

    from ltlcomm.schemas import output_schemas

    for path in out.glob("*.json"):
        jsonschema.validate(json.loads(path.read_text()), output_schemas()[path.stem])


def test_simulate_out_is_a_deprecated_alias_of_from(built, tmp_path, capsys):
    out = _copy(built, tmp_path)
    assert main(["simulate", str(SMALL), "--out", str(out), "--runs", "1"]) == EXIT_OK
    assert "deprecated" in capsys.readouterr().err


def test_bad_arguments_exit_2(built, tmp_path, capsys):
    out = _copy(built, tmp_path)
    with pytest.raises(SystemExit) as info:
        main(["simulate", str(SMALL), "--from", str(out), "--periods", "0"])
    assert info.value.code == EXIT_INPUT
    assert "expected a positive integer" in capsys.readouterr().err
    assert main(["simulate", str(SMALL)]) == EXIT_INPUT
    err = capsys.readouterr().err
    assert err.startswith("ltlcomm: error:") and "--from DIR" in err


def test_bad_problem_is_one_line_exit_2(tmp_path, capsys):
    bad = tmp_path / "bad.toml"
    bad.write_text(SMALL.read_text().replace("N_max", "Nmax"))
    assert main(["run", str(bad), "--out", str(tmp_path / "o")]) == EXIT_INPUT
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0 and "rrt.Nmax" in err
    assert main(["simulate", str(SMALL), "--from", str(tmp_path / "missing")]) == EXIT_INPUT


def test_top_level_help_lists_exit_codes_and_examples(capsys):
    from ltlcomm.cli import build_parser

    text = build_parser().format_help()
    assert "exit codes:" in text and "130" in text and "examples:" in text
    # every example line is a command the parser accepts
    for line in text.split("examples:")[1].split("exit codes:")[0].strip().splitlines():
        import shlex

        argv = shlex.split(line.split("#")[0])[1:]
        build_parser().parse_args(argv)
    sub = build_parser()._subparsers._group_actions[0].choices  # type: ignore[union-attr]
    for name in ("parse", "check", "translate", "run", "simulate", "plan", "build"):
        assert sub[name].description, name


def test_figure_format_svg(built, tmp_path, capsys):
    out = tmp_path / "svg"
    argv = ["run", str(SMALL), "--out", str(out), "--jobs", "1", "--checkpoint", str(built[1])]
    assert main([*argv, "--figure-format", "svg"]) == EXIT_OK
    assert "figures fig*.svg" in capsys.readouterr().out
    figs = sorted(p.name for p in out.glob("fig*"))
    assert figs and all(n.endswith(".svg") for n in figs)
    assert "fig4a_run.svg" in (out / "report.md").read_text()
    listed = {e["name"] for e in json.loads((out / "manifest.json").read_text())["files"]}
    assert set(figs) <= listed
