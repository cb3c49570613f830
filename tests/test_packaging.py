"""The package as users install it: a wheel and an sdist, installed outside the repository.

The sources are copied to a temporary directory (so building leaves no ``build/`` or
``*.egg-info`` in the checkout), built with ``python -m build --no-isolation`` (offline),
and each wheel is installed with ``pip --no-deps`` into a fresh virtual environment. The
dependencies (numpy, lark, ...) are made visible through a ``.pth`` file that lists the
development environment's site-packages: a path line in a ``.pth`` file is only added to
``sys.path`` -- the ``.pth`` files *inside* that directory, among them the hook of the
editable install of this checkout, are not executed -- so the installed copy is the one
that gets imported, and the check below proves it.
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
import sysconfig
import tarfile
import tomllib
import zipfile
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]

pytestmark = pytest.mark.slow

SNIPPET = r"""
import importlib, importlib.resources, json, sys
import ltlcomm
from ltlcomm.logic import parse, parse_word, holds

packages = json.loads(sys.argv[1])
for name in packages:
    importlib.import_module(name)
grammar = importlib.resources.files("ltlcomm.grammar")
f = parse("G F p1 & (p2 U p3) /* from the installed grammar */")
prefix, cycle = parse_word("p2; p3; cycle{p1; true}")
print(json.dumps({
    "ltlcomm": ltlcomm.__file__,
    "grammar": str(grammar.joinpath("ltl.lark")),
    "grammars": sorted(p.name for p in grammar.iterdir() if p.name.endswith(".lark")),
    "typed": importlib.resources.files("ltlcomm").joinpath("py.typed").is_file(),
    "formula": str(f),
    "holds": holds(f, prefix, cycle),
    "path": sys.path,
    "finders": [repr(f) for f in sys.meta_path],
    "editable_loaded": sorted(m for m in sys.modules if "editable" in m.lower()),
}))
"""


def _declared_packages() -> list[str]:
    config = tomllib.loads((ROOT / "pyproject.toml").read_text())
    return list(config["tool"]["setuptools"]["packages"])


def test_declared_packages_match_the_source_tree():
    on_disk = {"ltlcomm"} | {
        "ltlcomm." + ".".join(p.parent.relative_to(ROOT / "ltlcomm").parts)
        for p in (ROOT / "ltlcomm").rglob("__init__.py")
        if p.parent != ROOT / "ltlcomm" and "__pycache__" not in p.parts
    }
    declared = _declared_packages()
    assert len(declared) == len(set(declared))
    assert set(declared) == on_disk | {"ltlcomm.grammar"}
    config = tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["setuptools"]
    assert config["package-dir"] == {"ltlcomm.grammar": "grammar"}
    assert (ROOT / "grammar" / "__init__.py").is_file()


def _source_copy(dest: Path) -> Path:
    """The files of the checkout (tracked, or new and not ignored), copied to dest."""
    listed = subprocess.run(
        ["git", "ls-files", "-z", "--cached", "--others", "--exclude-standard"],
        cwd=ROOT,
        capture_output=True,
        check=True,
    ).stdout.split(b"\0")
    for raw in listed:
        if not raw:
            continue
        rel = Path(os.fsdecode(raw))
        src = ROOT / rel
        if src.is_file():
            (dest / rel).parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(src, dest / rel)
    return dest


def _build(source: Path, outdir: Path, *args: str) -> None:
    result = subprocess.run(
        [sys.executable, "-m", "build", "--no-isolation", "--outdir", str(outdir), *args, "."],
        cwd=source,
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert result.returncode == 0, result.stdout[-3000:] + result.stderr[-3000:]


def _venv_with(wheel: Path, where: Path) -> Path:
    """A fresh venv with only ``wheel`` installed; returns its python."""
    subprocess.run([sys.executable, "-m", "venv", "--without-pip", str(where)], check=True)
    python = where / "bin" / "python"
    install = subprocess.run(
        [
            sys.executable,
            "-m",
            "pip",
            "--python",
            str(python),
            "install",
            "--no-deps",
            "--no-index",
            "--quiet",
            str(wheel),
        ],
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert install.returncode == 0, install.stdout + install.stderr
    site = subprocess.run(
        [str(python), "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])"],
        capture_output=True,
        text=True,
        check=True,
    ).stdout.strip()
    # the dependencies, from the development environment (see the module docstring)
    Path(site, "ltlcomm_test_dependencies.pth").write_text(sysconfig.get_paths()["purelib"] + "\n")
    return python


def _check_installed(python: Path, venv: Path, cwd: Path) -> None:
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "PYTHONHOME")}
    packages = _declared_packages()
    result = subprocess.run(
        [str(python), "-c", SNIPPET, json.dumps(packages)],
        cwd=cwd,
        env=env,
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert result.returncode == 0, result.stderr
    report = json.loads(result.stdout)
    assert Path(report["ltlcomm"]).is_relative_to(venv), report["ltlcomm"]  # not the checkout
    assert Path(report["grammar"]).is_relative_to(venv)
    assert report["grammars"] == ["ltl.lark", "word.lark"]
    assert report["typed"] is True
    assert report["formula"] == "G F p1 & p2 U p3"
    assert report["holds"] is True
    assert not any(Path(p).resolve() == ROOT for p in report["path"] if p)
    # the editable install's hook (a .pth in the development site-packages) did not run
    assert report["editable_loaded"] == []
    assert not any("editable" in f.lower() for f in report["finders"]), report["finders"]
    script = venv / "bin" / "ltlcomm"
    cli = subprocess.run(
        [str(script), "check", "F p1", "cycle{p1}"],
        cwd=cwd,
        env=env,
        capture_output=True,
        text=True,
    )
    assert (cli.returncode, cli.stdout) == (0, "satisfied\n"), cli.stderr


def test_wheel_and_sdist_install_and_work_outside_the_repository(tmp_path):
    source = _source_copy(tmp_path / "src")
    direct, via_sdist = tmp_path / "direct", tmp_path / "via-sdist"
    _build(source, direct, "--wheel")
    _build(source, via_sdist)  # an sdist, then a wheel built from that sdist
    (sdist,) = via_sdist.glob("ltlcomm-*.tar.gz")
    with tarfile.open(sdist) as tar:
        names = tar.getnames()
    assert any(n.endswith("grammar/ltl.lark") for n in names)
    assert any(n.endswith("grammar/word.lark") for n in names)
    outside = tmp_path / "elsewhere"
    outside.mkdir()
    for label, folder in (("direct", direct), ("via-sdist", via_sdist)):
        (wheel,) = folder.glob("ltlcomm-*.whl")
        with zipfile.ZipFile(wheel) as zf:
            members = zf.namelist()
        assert "ltlcomm/grammar/ltl.lark" in members and "ltlcomm/py.typed" in members
        assert not any(m.startswith(("tests/", "grammar/")) for m in members)
        venv = tmp_path / f"venv-{label}"
        python = _venv_with(wheel, venv)
        _check_installed(python, venv, outside)
