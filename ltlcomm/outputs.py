"""The files of a run: JSON documents, figures and the report, written into one directory.

``ts.json``
    T, with each edge's trajectory as payload (:meth:`~ltlcomm.graphs.TransitionSystem.write`);
``build.json``
    how T was built: per pair the seed, weights, tree size and time; the fingerprint;
``plan.json``
    the plan document (:meth:`~ltlcomm.synthesis.Plan.to_dict`, ``{"format": "ltlcomm.plan",
    "version": 1, ...}``), or the reason there is none;
``simulation.json``
    per run: the trace, whether it satisfies the formula, the measured rate, violations (and
    the states, with ``save_states``);
figures
    the paper's figures (:func:`ltlcomm.control.figures.draw_paper_figures`):
    ``fig3b_tree``, ``fig3c_runs``, ``fig4a_run``, ``fig4b_rate``, ``fig5_cycles``, as PNG
    (200 dpi), PDF or SVG;
``report.md``
    all of the above in words and tables, with the paper's Table 1 (:mod:`ltlcomm.report`);
``manifest.json``
    written last: every file above with its size and sha256.

The JSON Schemas of these documents are in ``docs/schemas/`` (see ``docs/outputs.md``).
An output directory that already holds the files of an earlier run is refused, unless
``force`` is given, in which case those files (and only those) are removed first.
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
import os
import time
from collections.abc import Iterable, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from ltlcomm.control.figures import FIGURE_FORMATS, FigureFormat
from ltlcomm.control.simulation import SimulationResult
from ltlcomm.errors import OutputError
from ltlcomm.synthesis import NoPlan, Plan

if TYPE_CHECKING:  # pragma: no cover
    from ltlcomm.pipeline import RunResult, StageCallback
    from ltlcomm.problem import Problem

__all__ = [
    "MANIFEST_FORMAT",
    "OUTPUT_NAMES",
    "PNG_DPI",
    "SIMULATION_FORMAT",
    "plan_dict",
    "prepare_out_dir",
    "simulation_dict",
    "update_manifest",
    "write_json",
    "write_manifest",
    "write_outputs",
]

#: ``"format"`` of ``manifest.json``.
MANIFEST_FORMAT = "ltlcomm.run-manifest"
#: ``"format"`` of ``simulation.json``.
SIMULATION_FORMAT = "ltlcomm.simulation"
#: Resolution of PNG figures (a printed page needs >= 200).
PNG_DPI = 200
#: The fixed names a run writes (figures are ``fig*`` in any of the figure formats).
OUTPUT_NAMES = ("ts.json", "build.json", "plan.json", "simulation.json", "report.md")
FIGURE_NAMES = ("fig3b_tree", "fig3c_runs", "fig4a_run", "fig4b_rate", "fig5_cycles")


def plan_dict(plan: Plan | NoPlan) -> dict[str, Any]:
    """``plan.json``: the plan document of ``plan`` (see :meth:`Plan.to_dict`)."""
    return plan.to_dict()


def simulation_dict(
    sims: Sequence[SimulationResult],
    timing: SimulationResult | None,
    problem: Problem,
    *,
    save_states: bool = False,
) -> dict[str, Any]:
    """``simulation.json``: per run the trace, satisfaction, measured rate, violations.

    With ``save_states``, each run also holds ``states`` (``(steps + 1) x n``), ``inputs``
    (``steps x m``) and ``comm_times``, to plot the runs elsewhere.
    """
    runs = []
    for s in sims:
        d = s.to_dict()
        if save_states:
            d["states"] = np.asarray(s.states, dtype=float).tolist()
            d["inputs"] = np.asarray(s.inputs, dtype=float).tolist()
            d["comm_times"] = [int(k) for k in s.comm_times]
        runs.append(d)
    return {
        "format": SIMULATION_FORMAT,
        "version": 1,
        "x0": np.asarray(problem.x0).tolist(),
        "rho_bar": problem.rho_bar,
        "runs": runs,
        "violations": sum(len(s.violations) for s in sims),
        "satisfied": sum(bool(s.satisfied) for s in sims),
        "mean_compute_time_s": None if timing is None else timing.mean_compute_time,
        "median_compute_time_s": None if timing is None else timing.median_compute_time,
    }


def write_json(path: Path, data: Any) -> Path:
    """Write ``data`` as indented JSON (one trailing newline), atomically; return the path."""
    from ltlcomm._write import atomic_write_text

    atomic_write_text(path, json.dumps(data, indent=1) + "\n")
    return path


# --- the output directory ----------------------------------------------------------------


def _ours(out: Path) -> list[Path]:
    """Files in ``out`` that a run writes (by name), plus those its manifest lists."""
    names = set(OUTPUT_NAMES) | {"manifest.json"}
    names |= {f"{f}.{ext}" for f in FIGURE_NAMES for ext in FIGURE_FORMATS}
    manifest = out / "manifest.json"
    if manifest.is_file():
        try:
            listed = json.loads(manifest.read_text()).get("files", [])
            names |= {Path(str(e["name"])).name for e in listed if isinstance(e, dict)}
        except (ValueError, AttributeError, KeyError):
            pass
    return sorted(p for p in (out / n for n in names) if p.is_file())


def prepare_out_dir(out: str | Path, *, force: bool = False) -> Path:
    """Make ``out`` ready for the files of a run, before any work is done.

    Creates it if missing and checks that a file can be written there. If it holds the
    files of an earlier run (by name, or listed in its ``manifest.json``), refuses, or with
    ``force`` removes exactly those files (nothing else in the directory is touched).

    Raises
    ------
    OutputError
        ``out`` is a file, cannot be created or written, or holds earlier outputs and
        ``force`` is False; the message says what to do.
    """
    out = Path(out)
    if out.exists() and not out.is_dir():
        raise OutputError(
            f"--out {out}: is a file, not a directory; give a directory (it is created if missing)"
        )
    try:
        out.mkdir(parents=True, exist_ok=True)
        probe = out / f".ltlcomm-write-test-{os.getpid()}"
        probe.write_bytes(b"")
        probe.unlink()
    except OSError as exc:
        raise OutputError(
            f"--out {out}: cannot write there ({exc.strerror or exc}); choose a directory you "
            "can write to"
        ) from None
    old = _ours(out)
    if old and not force:
        shown = ", ".join(p.name for p in old[:5]) + (", ..." if len(old) > 5 else "")
        raise OutputError(
            f"--out {out}: holds the outputs of an earlier run ({shown}); pass --force to "
            "replace them, or choose another directory"
        )
    for p in old:
        p.unlink()
    return out


def _sha256(path: Path) -> str:
    h = hashlib.sha256()
    with path.open("rb") as fh:
        for block in iter(lambda: fh.read(1 << 16), b""):
            h.update(block)
    return h.hexdigest()


def _entries(out: Path, files: Iterable[Path]) -> list[dict[str, Any]]:
    return [
        {"name": p.name, "bytes": p.stat().st_size, "sha256": _sha256(p)}
        for p in files
        if p.parent.resolve() == out.resolve()
    ]


def write_manifest(out: Path, files: Sequence[Path], *, problem: Problem | None = None) -> Path:
    """Write ``out/manifest.json``: the files written, each with its size and sha256."""
    from ltlcomm import __version__

    data = {
        "format": MANIFEST_FORMAT,
        "version": 1,
        "ltlcomm": __version__,
        "problem": None if problem is None or problem.source is None else str(problem.source),
        "files": _entries(out, files),
    }
    return write_json(out / "manifest.json", data)


def update_manifest(out: Path, files: Sequence[Path]) -> None:
    """Refresh the entries of ``files`` in ``out/manifest.json`` (if there is one), after a
    command such as ``ltlcomm simulate`` rewrote them."""
    path = out / "manifest.json"
    if not path.is_file():
        return
    data = json.loads(path.read_text())
    fresh = {e["name"]: e for e in _entries(out, files)}
    entries = [fresh.pop(e["name"], e) for e in data.get("files", [])]
    data["files"] = entries + list(fresh.values())
    write_json(path, data)


def write_outputs(
    result: RunResult,
    out: Path,
    *,
    figures: bool = True,
    figure_format: FigureFormat = "png",
    save_states: bool = False,
    force: bool = False,
    stages: StageCallback | None = None,
) -> RunResult:
    """Write every output file of :func:`~ltlcomm.pipeline.run` into ``out``; return the
    result with ``out_dir`` and ``files`` set (and the time of the figures in ``seconds``).

    ``out`` is first made ready by :func:`prepare_out_dir` (refusing earlier outputs unless
    ``force``); ``manifest.json`` is written last. ``stages`` gets the
    :class:`~ltlcomm.pipeline.StageProgress` events of the stages "figures" (one step per
    file) and "report" (the JSON documents, report.md, manifest.json).
    """
    from ltlcomm.pipeline import _Stages
    from ltlcomm.report import report_markdown

    stage = _Stages(stages)
    t0 = time.perf_counter()

    prepare_out_dir(out, force=force)
    result.ts.write(out / "ts.json")
    files = [
        out / "ts.json",
        write_json(out / "build.json", result.build.to_dict()),
        write_json(out / "plan.json", plan_dict(result.plan)),
    ]
    seconds = dict(result.seconds)
    if result.has_plan:
        sims = simulation_dict(
            result.simulations, result.timing_run, result.problem, save_states=save_states
        )
        files.append(write_json(out / "simulation.json", sims))
    documents = time.perf_counter() - t0  # counted in "report", which ends the run
    figs: dict[str, Path] = {}
    if figures:
        from ltlcomm.control.figures import draw_paper_figures
        from ltlcomm.pipeline import figure_data

        stage.start("figures")
        dpi = PNG_DPI if figure_format == "png" else 100
        figs = draw_paper_figures(
            figure_data(result),
            out,
            fmt=figure_format,
            dpi=dpi,
            progress=lambda done, total, path: stage.step(done, total, path.name),
        )
        files += list(figs.values())
        seconds["figures"] = stage.done(f"{len(figs)} files")
    stage.start("report", already=documents)
    new = dataclasses.replace(result, seconds=seconds, out_dir=out, files=tuple(files))
    report = out / "report.md"
    from ltlcomm._write import atomic_write_text

    atomic_write_text(report, report_markdown(new, figs))
    files.append(report)
    manifest = write_manifest(out, files, problem=result.problem)
    stage.done(f"{len(files) + 1} files")
    return dataclasses.replace(new, files=(*files, manifest))
