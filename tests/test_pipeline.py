"""The whole pipeline on the small example: build, plan, simulate, files, Theorem 1."""

from __future__ import annotations

import json
from fractions import Fraction
from pathlib import Path

import pytest

from ltlcomm.control import simulate_runs
from ltlcomm.logic import holds
from ltlcomm.pipeline import run

ROOT = Path(__file__).resolve().parents[1]
SMALL = ROOT / "examples" / "small.toml"


@pytest.fixture(scope="module")
def result(tmp_path_factory):
    return run(SMALL, tmp_path_factory.mktemp("small"), jobs=1)


def test_files_are_written(result):
    names = {p.name for p in result.files}
    assert {"ts.json", "plan.json", "simulation.json", "report.md"} <= names
    assert {"fig3b_tree.png", "fig3c_runs.png", "fig4a_run.png", "fig4b_rate.png"} <= names
    assert all(p.exists() and p.stat().st_size > 0 for p in result.files)


def test_plan_json_is_the_plan(result):
    assert result.has_plan, result.plan
    saved = json.loads((result.out_dir / "plan.json").read_text())
    plan = result.plan
    assert saved["prefix"] == list(plan.prefix) and saved["cycle"] == list(plan.cycle)
    assert Fraction(saved["rate"]) == plan.rate < Fraction(result.problem.rho_bar)
    assert Fraction(saved["infimum"]) == plan.infimum
    assert saved["cycle_steps"] == sum(e.w2 for e in plan.cycle_edges)
    assert saved["cycle_communications"] == sum(e.w1 for e in plan.cycle_edges)


def test_theorem_1_holds_in_every_simulated_run(result):
    plan = result.plan
    word = ([frozenset({s}) for s in plan.prefix], [frozenset({s}) for s in plan.cycle])
    assert holds(result.problem.formula, *word)
    assert result.simulations
    for sim in result.simulations:
        assert sim.violations == ()
        assert sim.satisfied is True and sim.follows_plan
        assert sim.measured_rate == plan.rate  # M_suf / K_suf over whole periods
    saved = json.loads((result.out_dir / "simulation.json").read_text())
    assert saved["violations"] == 0 and saved["satisfied"] == len(result.simulations)


@pytest.mark.parametrize("model", ["vertex", "uniform", "zero"])
def test_many_runs_from_random_initial_states(result, model):
    import numpy as np

    from ltlcomm.pipeline import _sample_set

    prob = result.problem
    rng = np.random.default_rng(5)
    x0s = _sample_set(prob.initial_set(prob.initial_region), 40, rng)
    sims = simulate_runs(
        result.plan,
        prob.system,
        prob.K,
        x0s,
        periods=2,
        disturbance=model,
        seed=11,
        regions=prob.workspace,
        formula=prob.formula,
        initial_sets={r: prob.initial_set(r) for r in prob.region_names},
    )
    assert sum(len(s.violations) for s in sims) == 0
    assert all(s.satisfied for s in sims)


def test_cycle_options_contain_the_chosen_cycle(result):
    chosen = [o for o in result.options if o.chosen]
    assert len(chosen) <= 1
    for o in result.options:
        word = ([frozenset({s}) for s in o.prefix], [frozenset({s}) for s in o.cycle])
        assert holds(result.problem.formula, *word)
    if result.plan.attained and chosen:
        assert chosen[0].rate == result.plan.rate


def test_report_has_table_1(result):
    text = (result.out_dir / "report.md").read_text()
    assert "## Table 1" in text and "5.0e-4" in text
    assert str(result.plan.rate) in text


def test_readme_example_runs():
    """The Python example of README.md runs as printed (from the repository root)."""
    import os
    import re

    text = (ROOT / "README.md").read_text()
    blocks = re.findall(r"```python\n(.*?)```", text, flags=re.S)
    assert len(blocks) == 1 and len(blocks[0].splitlines()) <= 16
    cwd = os.getcwd()
    try:
        os.chdir(ROOT)
        exec(compile(blocks[0], "README.md", "exec"), {})
    finally:
        os.chdir(cwd)
