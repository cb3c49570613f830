"""The stages of pipeline.run as StageProgress events: in order, complete, timed, and
without effect on the results."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ltlcomm.abstraction import BuildProgress
from ltlcomm.pipeline import STAGES, StageProgress, run
from ltlcomm.problem import Problem

SMALL = Path(__file__).resolve().parents[1] / "examples" / "small.toml"


def test_stages_in_order_and_progress_changes_nothing():
    problem = Problem.from_toml(SMALL)
    events: list[StageProgress] = []
    build_events: list[BuildProgress] = []
    seen = run(problem, jobs=1, stages=events.append, progress=build_events.append)
    plain = run(Problem.from_toml(SMALL), jobs=1)
    # without an output directory: no figures, no report
    stages = [e.stage for e in events if e.phase != "step"]
    assert stages == [s for s in STAGES[:4] for _ in (0, 1)]
    assert [e.phase for e in events if e.phase != "step"] == ["start", "done"] * 4
    steps = [(e.done, e.total) for e in events if e.phase == "step"]
    runs = problem.simulation.runs
    assert steps == [(k, runs) for k in range(1, runs + 1)]
    assert all(e.stage == "simulate" for e in events if e.phase == "step")
    done = {e.stage: e.seconds for e in events if e.phase == "done"}
    assert done["build"] == seen.seconds["build"]
    assert done["plan"] == seen.seconds["synthesis"]
    assert done["simulate"] == seen.seconds["simulation"]
    assert any(e.kind == "tree" for e in build_events)
    # progress changes no result
    assert seen.ts.to_json() == plain.ts.to_json()
    assert (seen.plan.prefix, seen.plan.cycle, seen.plan.rate) == (
        plain.plan.prefix,
        plain.plan.cycle,
        plain.plan.rate,
    )
    for a, b in zip(seen.simulations, plain.simulations, strict=True):
        np.testing.assert_array_equal(a.states, b.states)
