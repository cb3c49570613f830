"""``report.md``: a run of :func:`ltlcomm.pipeline.run` in words and tables.

The report states the problem, T (the pairs of Algorithm 1 with their weights and times),
the plan, the satisfying simple cycles of T (Fig. 5), the closed-loop simulation, the paper's
Table 1 and links to the figures.
"""

from __future__ import annotations

import platform
from collections.abc import Mapping
from fractions import Fraction
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from ltlcomm.synthesis import Plan

if TYPE_CHECKING:  # pragma: no cover
    from ltlcomm.pipeline import RunResult

__all__ = ["report_markdown"]


def _fmt_rate(r: Fraction | float | None) -> str:
    if r is None:
        return "-"
    fr = Fraction(r)
    return f"{fr} = {float(fr):.4f}"


def _header(result: RunResult) -> list[str]:
    prob = result.problem
    return [
        f"# ltlcomm run: {prob.name or prob.source or 'problem'}",
        "",
        f"- formula: `{prob.formula}`",
        f"- rate bound rho_bar: {prob.rho_bar}; objective: {prob.objective}",
        f"- regions: {', '.join(prob.region_names)}; initial region {prob.initial_region}, "
        f"x0 = {np.asarray(prob.x0).tolist()}",
        f"- machine: {platform.platform()}, Python {platform.python_version()}",
    ]


def _transition_system(result: RunResult) -> list[str]:
    build = result.build
    lines = [
        "",
        "## Transition system T",
        "",
        f"{result.ts.graph.number_of_nodes()} states, {result.ts.graph.number_of_edges()} "
        f"transitions out of {len(build.pairs)} ordered pairs; built in "
        f"{result.seconds['build']:.1f} s (paper: 4 states, 4398 s for its T).",
        "",
        "| pair | found | M | k_M | k_M / M | tree nodes | seconds |",
        "|---|---|---|---|---|---|---|",
    ]
    for p in build.pairs:
        ratio = (
            f"{p.steps / p.communications:.1f}" if p.found and p.steps and p.communications else "-"
        )
        lines.append(
            f"| {p.source} -> {p.target} | {'yes' if p.found else 'no'} | "
            f"{p.communications if p.found else '-'} | {p.steps if p.found else '-'} | "
            f"{ratio} | {p.nodes} | {p.seconds:.1f} |"
        )
    return lines


def _plan(result: RunResult) -> list[str]:
    prob, plan = result.problem, result.plan
    lines = ["", "## Plan", ""]
    if isinstance(plan, Plan):
        lines += [
            f"- prefix: {' '.join(map(str, plan.prefix)) or '(empty)'}; cycle: "
            f"{' '.join(map(str, plan.cycle))}",
            f"- rate of the cycle M_suf / K_suf = {plan.cycle_communications} / "
            f"{plan.cycle_steps} = {_fmt_rate(plan.rate)} (rho_bar = {prob.rho_bar})",
            f"- infimum over suffixes: {_fmt_rate(plan.infimum)}; attained: {plan.attained}",
            f"- prefix: {plan.prefix_communications} communications over {plan.prefix_steps} steps",
        ]
    else:
        lines += [f"No plan: {plan.reason}"]
    if result.options:
        lines += [
            "",
            "### Simple cycles of T usable as the suffix (Fig. 5)",
            "",
            "| cycle | prefix | M_suf | K_suf | rate | below rho_bar | chosen |",
            "|---|---|---|---|---|---|---|",
        ]
        for o in result.options:
            below = "-" if prob.rho_bar is None else ("yes" if o.rate < prob.rho_bar else "no")
            lines.append(
                f"| {' '.join(map(str, o.cycle))} | {' '.join(map(str, o.prefix)) or '(empty)'} | "
                f"{o.cycle_communications} | {o.cycle_steps} | {_fmt_rate(o.rate)} | {below} | "
                f"{'yes' if o.chosen else ''} |"
            )
    return lines


def _simulation(result: RunResult) -> list[str]:
    sims = result.simulations
    if not sims:
        return []
    s0 = sims[0]
    rates = {s.measured_rate for s in sims}
    return [
        "",
        "## Closed-loop simulation (Algorithm 2)",
        "",
        f"- {len(sims)} runs from x0, disturbance {s0.disturbance!r} (seed "
        f"{s0.seed}), prefix + {s0.periods} suffix periods = {s0.steps} steps",
        f"- violations of (C.1)-(C.3), free space, obstacles, initial sets: {result.violations}",
        f"- runs whose trace satisfies the formula: {result.satisfied} / {len(sims)}",
        f"- measured rate over whole suffix periods: "
        f"{', '.join(_fmt_rate(r) for r in sorted(rates, key=lambda r: r or 0))}",
        f"- trace of run 0: {' '.join(s0.trace)}",
    ]


def _table_1(result: RunResult) -> list[str]:
    timing = result.timing_run
    if timing is None:
        return []
    from ltlcomm.pipeline import fig3_pair

    pair = fig3_pair(result)
    k13 = None if pair is None else result.ts.graph.edges[pair]["w2"]
    return [
        "",
        "## Table 1",
        "",
        "| | paper | ltlcomm |",
        "|---|---|---|",
        f"| time to compute one control input (46) [s] | 5.0e-4 | "
        f"{timing.mean_compute_time:.1e} (median {timing.median_compute_time:.1e}) |",
        f"| time steps of the transition {pair[0] if pair else 'R1'} -> "
        f"{pair[1] if pair else 'R3'} | 78 | {k13 if k13 is not None else '-'} |",
    ]


def report_markdown(result: RunResult, figs: Mapping[str, Path] | None = None) -> str:
    """``report.md``: the run in words and tables, with links to the figures ``figs``."""
    lines = [
        *_header(result),
        *_transition_system(result),
        *_plan(result),
        *_simulation(result),
        *_table_1(result),
    ]
    if figs:
        lines += ["", "## Figures", ""]
        for name, path in figs.items():
            lines.append(f"- {name}: ![{name}]({path.name})")
    return "\n".join(lines) + "\n"
