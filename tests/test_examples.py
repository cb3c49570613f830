"""Every problem file in examples/ is valid and consistent with its formula."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from ltlcomm.logic import parse
from ltlcomm.problem import Problem

ROOT = Path(__file__).resolve().parents[1]
EXAMPLES = sorted((ROOT / "examples").glob("*.toml"))


def test_paper_example_is_first_class():
    assert ROOT / "examples" / "paper.toml" in EXAMPLES
    assert ROOT / "examples" / "small.toml" in EXAMPLES


@pytest.mark.parametrize("path", EXAMPLES, ids=lambda p: p.name)
def test_example_is_valid(path):
    problem = Problem.from_toml(path)
    f = parse(problem.formula)
    assert f.atoms <= set(problem.region_names)
    assert problem.initial_set(problem.initial_region).contains(problem.x0)
    assert problem.rho_bar is not None and 0 < problem.rho_bar <= 1


@pytest.mark.parametrize("path", EXAMPLES, ids=lambda p: p.name)
def test_example_matches_the_schema(path):
    import tomllib

    import jsonschema  # a dev dependency: its absence is a broken install, not a skip

    from ltlcomm.problem import problem_schema

    jsonschema.validate(tomllib.loads(path.read_text()), problem_schema())


def test_paper_example_keeps_the_papers_setting():
    p = Problem.from_toml(ROOT / "examples" / "paper.toml")
    assert p.system.n == 4 and p.system.m == 2
    np.testing.assert_allclose(p.system.A[:2, 2:], 0.5 * np.eye(2))  # ZOH, dt = 0.5
    assert p.region_names == ("p1", "p2", "p3", "p4") and p.initial_region == "p4"
    np.testing.assert_allclose(p.x0, [8.3, -8.4, 0, 0])
    for name in p.region_names:  # four 1x1 regions
        lo, hi = p.workspace.regions[name].bounding_box()
        np.testing.assert_allclose(np.asarray(hi)[:2] - np.asarray(lo)[:2], [1.0, 1.0])
    assert (p.rrt.N_max, p.rho_bar) == (500, 0.1)
    # deviation (docs/paper.md): L_max = 13, the longest hold the gain keeps stable
    from ltlcomm.dynamics import held_spectral_radii

    assert p.rrt.L_max == 13
    assert held_spectral_radii(p.system.A, p.system.B, p.K, p.rrt.L_max).max() < 1
    assert str(parse(p.formula)) == str(
        parse("(F p1 & F p2 & F p3 & F p4) & ((G F p1 & G F p2) | (G F p1 & G F p2 & G F p3))")
    )
    json.dumps(p.to_dict())
