"""The files of a run: JSON documents, figures and the report, written into one directory.

``ts.json``
    T, with each edge's trajectory as payload (:meth:`~ltlcomm.graphs.TransitionSystem.write`);
``build.json``
    how T was built: per pair the seed, weights, tree size and time; the fingerprint;
``plan.json``
    prefix, cycle, rate and infimum as ``"p/q"`` strings, attained, steps, communications
    (or the reason there is no plan);
``simulation.json``
    per run: the trace, whether it satisfies the formula, the measured rate, violations;
figures
    the paper's figures (:func:`ltlcomm.control.figures.draw_paper_figures`):
    ``fig3b_tree``, ``fig3c_runs``, ``fig4a_run``, ``fig4b_rate``, ``fig5_cycles``;
``report.md``
    all of the above in words and tables, with the paper's Table 1 (:mod:`ltlcomm.report`).
"""

from __future__ import annotations

import dataclasses
import json
import time
from collections.abc import Sequence
from fractions import Fraction
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from ltlcomm.control.simulation import SimulationResult
from ltlcomm.synthesis import NoPlan, Plan

if TYPE_CHECKING:  # pragma: no cover
    from ltlcomm.pipeline import RunResult
    from ltlcomm.problem import Problem

__all__ = ["plan_dict", "simulation_dict", "write_json", "write_outputs"]


def _frac(x: Fraction | float | None) -> str | None:
    return None if x is None else str(Fraction(x))


def plan_dict(plan: Plan | NoPlan, problem: Problem) -> dict[str, Any]:
    """``plan.json``: the plan (or why there is none) with the rate bound it was made for."""
    head = {
        "formula": problem.formula,
        "rho_bar": problem.rho_bar,
        "objective": problem.objective,
    }
    if not isinstance(plan, Plan):
        return {
            **head,
            "found": False,
            "kind": plan.kind,
            "reason": plan.reason,
            "best_rate": _frac(plan.best_rate),
        }
    d = plan.to_dict()
    d = {k: v for k, v in d.items() if k not in ("prefix_edges", "cycle_edges")}
    d.update(
        {
            "found": True,
            "prefix": list(plan.prefix),
            "cycle": list(plan.cycle),
            "rate": str(plan.rate),
            "infimum": str(plan.infimum),
            "attained": bool(plan.attained),
            "prefix_steps": int(plan.prefix_steps),
            "prefix_communications": int(plan.prefix_communications),
            "cycle_steps": int(plan.cycle_steps),
            "cycle_communications": int(plan.cycle_communications),
            "edges": [
                {"src": e.src, "dst": e.dst, "communications": e.w1, "steps": e.w2}
                for e in (*plan.prefix_edges, *plan.cycle_edges)
            ],
        }
    )
    return {**head, **d}


def simulation_dict(
    sims: Sequence[SimulationResult], timing: SimulationResult | None, problem: Problem
) -> dict[str, Any]:
    """``simulation.json``: per run the trace, satisfaction, measured rate, violations."""
    return {
        "x0": np.asarray(problem.x0).tolist(),
        "rho_bar": problem.rho_bar,
        "runs": [s.to_dict() for s in sims],
        "violations": sum(len(s.violations) for s in sims),
        "satisfied": sum(bool(s.satisfied) for s in sims),
        "mean_compute_time_s": None if timing is None else timing.mean_compute_time,
        "median_compute_time_s": None if timing is None else timing.median_compute_time,
    }


def write_json(path: Path, data: Any) -> Path:
    """Write ``data`` as indented JSON (one trailing newline); return the path."""
    path.write_text(json.dumps(data, indent=1) + "\n")
    return path


def write_outputs(result: RunResult, out: Path, *, figures: bool = True) -> RunResult:
    """Write every output file of :func:`~ltlcomm.pipeline.run` into ``out``; return the
    result with ``out_dir`` and ``files`` set (and the time of the figures in ``seconds``)."""
    from ltlcomm.report import report_markdown

    out.mkdir(parents=True, exist_ok=True)
    result.ts.write(out / "ts.json")
    files = [
        out / "ts.json",
        write_json(out / "build.json", result.build.to_dict()),
        write_json(out / "plan.json", plan_dict(result.plan, result.problem)),
    ]
    seconds = dict(result.seconds)
    if result.has_plan:
        files.append(
            write_json(
                out / "simulation.json",
                simulation_dict(result.simulations, result.timing_run, result.problem),
            )
        )
    figs: dict[str, Path] = {}
    if figures:
        from ltlcomm.control.figures import draw_paper_figures
        from ltlcomm.pipeline import figure_data

        t0 = time.perf_counter()
        figs = draw_paper_figures(figure_data(result), out)
        files += list(figs.values())
        seconds["figures"] = time.perf_counter() - t0
    new = dataclasses.replace(result, seconds=seconds, out_dir=out, files=tuple(files))
    report = out / "report.md"
    report.write_text(report_markdown(new, figs))
    return dataclasses.replace(new, files=(*files, report))
