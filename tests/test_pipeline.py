"""The whole pipeline on the small example: build, plan, simulate, files, Theorem 1."""

from __future__ import annotations

import json
from fractions import Fraction
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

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


# --- the paper's example (examples/paper.toml, about 15 s of CPU) ---------------------------

PAPER = ROOT / "examples" / "paper.toml"


@pytest.fixture(scope="module")
def paper():
    return run(PAPER, jobs=2)


def test_paper_plan_meets_rho_bar(paper):
    assert paper.has_plan, paper.plan
    assert paper.plan.rate < Fraction(1, 10)
    assert holds(
        paper.problem.formula,
        [frozenset({s}) for s in paper.plan.prefix],
        [frozenset({s}) for s in paper.plan.cycle],
    )


@pytest.mark.parametrize("model", ["vertex", "uniform"])
def test_paper_theorem_1_over_many_runs(paper, model):
    import numpy as np

    from ltlcomm.pipeline import _sample_set

    prob = paper.problem
    x0s = _sample_set(prob.initial_set("p4"), 50, np.random.default_rng(3))
    sims = simulate_runs(
        paper.plan,
        prob.system,
        prob.K,
        x0s,
        periods=2,
        disturbance=model,
        seed=4,
        regions=prob.workspace,
        formula=prob.formula,
        initial_sets={r: prob.initial_set(r) for r in prob.region_names},
    )
    assert sum(len(s.violations) for s in sims) == 0
    assert all(s.satisfied and s.follows_plan for s in sims)
    assert {s.measured_rate for s in sims} == {paper.plan.rate}


def test_paper_tree_rerun_is_the_edge_of_t(paper):
    from ltlcomm.pipeline import tree_for_pair

    res = tree_for_pair(paper.problem, paper.build.seed, "p1", "p3")
    edge = paper.ts.graph.edges["p1", "p3"]
    assert res.found and (res.trajectory.M, res.trajectory.k_M) == (edge["w1"], edge["w2"])
    assert res.tree.size > 1


def test_docs_paper_numbers_are_current(paper):
    """docs/paper.md, the README and tutorial 06 quote these numbers of `make demo`
    (build seed 0); if the reach layer changes, rerun `make demo` and update them."""
    edge = paper.ts.graph.edges["p1", "p3"]
    assert (edge["w1"], edge["w2"]) == (9, 82)
    assert paper.ts.graph.number_of_edges() == 12
    assert paper.plan.cycle in (("p2", "p1"), ("p1", "p2"))
    assert paper.plan.rate == Fraction(5, 53)
    rates = {o.cycle: o.rate for o in paper.options}
    r123 = [r for c, r in rates.items() if set(c) == {"p1", "p2", "p3"} and len(c) == 3]
    assert min(r123) == Fraction(15, 146) > Fraction(1, 10)  # Fig. 5: R1 R2 R3 above


# --- random feasible problems through the real pipeline ---------------------------------------


@st.composite
def small_problems(draw):
    import tomllib

    data = tomllib.loads(SMALL.read_text())
    # three 1x1 regions in three distinct cells of a 3 x 3 grid over the 6 x 6 map
    # (centres 2.2 apart, jittered by up to 0.2), no obstacle
    cells = draw(st.lists(st.integers(0, 8), min_size=3, max_size=3, unique=True))
    centres = [
        (
            2.2 * (c % 3 - 1) + draw(st.floats(-0.2, 0.2)),
            2.2 * (c // 3 - 1) + draw(st.floats(-0.2, 0.2)),
        )
        for c in cells
    ]
    names = ["a", "b", "c"]
    data["regions"] = [
        {"name": n, "lo": [x - 0.5, y - 0.5], "hi": [x + 0.5, y + 0.5]}
        for n, (x, y) in zip(names, centres, strict=True)
    ]
    data["workspace"].pop("obstacles", None)
    data["initial"]["x0"] = [centres[0][0], centres[0][1], 0.0, 0.0]
    gf = draw(st.lists(st.sampled_from(names), min_size=1, max_size=3, unique=True))
    data["specification"]["formula"] = " & ".join(f"G F {n}" for n in gf) + (
        " & F " + draw(st.sampled_from(names))
    )
    data["rrt"]["N_max"] = 200
    data["rrt"]["seed"] = draw(st.integers(0, 1000))
    data["simulation"]["runs"] = 10
    return data


@settings(max_examples=5)
@given(data=small_problems())
def test_random_problems_keep_theorem_1(data):
    from ltlcomm.problem import Problem

    problem = Problem.from_dict(data)
    res = run(problem, jobs=1)
    if not res.has_plan:
        assert res.plan.reason  # a NoPlan says why in words
        return
    assert res.plan.rate < Fraction(problem.rho_bar)
    for sim in res.simulations:
        assert sim.violations == ()
        assert sim.satisfied and sim.measured_rate == res.plan.rate


def test_paper_runs_stay_in_the_uncertain_sets_of_lemma_1(paper):
    """x_k in X_k along the transition p1 -> p3 for worst-case runs (Lemma 1), checked with
    the reach layer's sets (one LP per state) -- independent of the trace checks."""
    import numpy as np

    from ltlcomm.pipeline import _sample_set
    from ltlcomm.reach import Trajectory

    prob = paper.problem
    traj = Trajectory.from_dict(dict(paper.ts.graph.edges["p1", "p3"]["payload"]))
    sets = traj.uncertain_sets()
    x0s = _sample_set(prob.initial_set("p1"), 6, np.random.default_rng(8))
    sims = simulate_runs(
        traj, prob.system, prob.K, x0s, disturbance="vertex", seed=9, regions=prob.workspace
    )
    for sim in sims:
        assert sim.violations == () and sim.trace == ("p1", "p3")
        assert all(S.contains(x, tol=1e-7) for S, x in zip(sets, sim.states, strict=True))
    # the sets are small enough that the check can fail: a state 0.5 away is outside
    assert not sets[-1].contains(sims[0].states[-1] + 0.5)


def test_every_json_file_written_validates_against_its_schema(result):
    """docs/schemas/ describe the files: ts, build, plan, simulation, manifest."""
    import jsonschema

    from ltlcomm.schemas import output_schemas

    checked = []
    for path in sorted(result.out_dir.glob("*.json")):
        jsonschema.validate(json.loads(path.read_text()), output_schemas()[path.stem])
        checked.append(path.name)
    assert checked == [
        "build.json",
        "manifest.json",
        "plan.json",
        "simulation.json",
        "ts.json",
    ]


def _kinds(ax) -> set[str]:
    """The kinds of marks on an Axes: lines by style and colour, patches by colour."""
    from matplotlib.colors import to_hex

    kinds = set()
    for ln in ax.get_lines():
        if len(ln.get_xdata()) == 0:
            continue
        kinds.add(f"line {ln.get_linestyle()} {ln.get_marker()} {to_hex(ln.get_color())}")
    for p in ax.patches:
        kinds.add(f"patch {to_hex(p.get_facecolor())}")
    return kinds


def test_every_figure_has_labelled_axes_and_a_legend(result):
    """Paper-quality figures: both axes labelled; a legend wherever there is more than one
    kind of mark (the map's outline and region names aside), naming every labelled mark."""
    import matplotlib.pyplot as plt

    from ltlcomm.control.figures import paper_figures
    from ltlcomm.pipeline import figure_data

    figs = paper_figures(figure_data(result))
    assert set(figs) >= {"fig3b_tree", "fig3c_runs", "fig4a_run", "fig4b_rate"}
    try:
        for name, fig in figs.items():
            for ax in fig.axes:
                assert ax.get_xlabel() and ax.get_ylabel(), (name, ax.get_title())
                kinds = _kinds(ax) - {"line - None #000000"}  # the outline of the map
                if len(kinds) > 1:
                    legend = ax.get_legend()
                    assert legend is not None, (name, kinds)
                    shown = {t.get_text() for t in legend.get_texts()}
                    _, labels = ax.get_legend_handles_labels()
                    assert set(labels) <= shown, (name, set(labels) - shown)
    finally:
        for fig in figs.values():
            plt.close(fig)


def test_figure_formats_and_png_resolution(result, tmp_path):
    from PIL import Image

    from ltlcomm.control.figures import draw_paper_figures
    from ltlcomm.pipeline import figure_data

    data = figure_data(result)
    png = draw_paper_figures(data, tmp_path, fmt="png", dpi=200)
    with Image.open(png["fig4a_run"]) as im:
        dpi = im.info["dpi"]
    assert round(dpi[0]) >= 200
    for fmt, magic in (("pdf", b"%PDF"), ("svg", b"<?xml")):
        paths = draw_paper_figures(data, tmp_path, fmt=fmt)
        assert all(
            p.suffix == f".{fmt}" and p.read_bytes().startswith(magic) for p in paths.values()
        )
    # the run writes 200-dpi PNGs by default
    with Image.open(result.out_dir / "fig3b_tree.png") as im:
        assert round(im.info["dpi"][0]) >= 200
