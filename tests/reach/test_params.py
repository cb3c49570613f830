"""RRTParams: defaults, validation, JSON form."""

from __future__ import annotations

import json

import pytest

from ltlcomm.reach import RRTParams


def test_defaults_are_the_papers():
    p = RRTParams()
    assert (p.L_max, p.N_max, p.sampling, p.goal_bias, p.sets) == (20, 500, "uniform", 0.0, "lazy")


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"L_max": 0}, "L_max must be an integer >= 1, got 0"),
        ({"N_max": 2.5}, "N_max must be an integer >= 1"),
        ({"epsilon": 0}, "epsilon must be a number > 0"),
        ({"sampling": "gaussian"}, "sampling must be 'uniform' or 'near'"),
        ({"sample_radius": -1}, "sample_radius must be a number > 0"),
        ({"sample_radius": (1.0, 0.0)}, "sample_radius must be a number > 0 or a non-empty"),
        ({"goal_bias": 1.0}, r"goal_bias must be in \[0, 1\)"),
        ({"sets": "vertex"}, "sets must be 'lazy' or 'explicit'"),
    ],
)
def test_bad_values_name_the_field(kwargs, message):
    with pytest.raises(ValueError, match=message):
        RRTParams(**kwargs)


def test_to_dict_round_trips_through_json():
    p = RRTParams(L_max=8, sampling="near", sample_radius=[2, 2, 1, 1], goal_bias=0.1)
    assert p.sample_radius == (2.0, 2.0, 1.0, 1.0)
    q = RRTParams(**json.loads(json.dumps(p.to_dict())))
    assert q == p
