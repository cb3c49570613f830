"""Plan, PlanEdge and NoPlan: derived numbers and JSON form."""

from __future__ import annotations

import json
from fractions import Fraction

from ltlcomm.synthesis import NoPlan, Plan, PlanEdge, format_rate


def _plan() -> Plan:
    pre = (PlanEdge("R4", "R1", 5, 40, {"traj": 1}),)
    cyc = (PlanEdge("R1", "R3", 10, 78), PlanEdge("R3", "R1", 9, 70))
    return Plan(
        prefix=("R4",),
        cycle=("R1", "R3"),
        prefix_edges=pre,
        cycle_edges=cyc,
        rate=Fraction(19, 148),
        infimum=Fraction(19, 148),
        attained=True,
        rho_bar=Fraction(1, 5),
        product_prefix=(("R4", 0),),
        product_cycle=(("R1", 1), ("R3", 1)),
    )


def test_totals() -> None:
    plan = _plan()
    assert (plan.prefix_steps, plan.prefix_communications) == (40, 5)
    assert (plan.cycle_steps, plan.cycle_communications) == (148, 19)
    assert plan.total_steps == 188
    assert bool(plan) is True


def test_to_dict_is_json_with_fraction_strings() -> None:
    d = json.loads(json.dumps(_plan().to_dict()))
    assert d["rate"] == "19/148" and d["infimum"] == "19/148" and d["rho_bar"] == "1/5"
    assert d["prefix_edges"][0] == {
        "src": "R4",
        "dst": "R1",
        "w1": 5,
        "w2": 40,
        "payload": {"traj": 1},
    }
    assert d["product_cycle"] == [["R1", 1], ["R3", 1]]
    assert d["cycle_steps"] == 148


def test_summary_mentions_the_numbers() -> None:
    text = _plan().summary()
    assert "R4" in text and "R1 -> R3 -> R1" in text
    assert "19/148" in text and "(attained)" in text


def test_no_plan_is_falsy_and_serialisable() -> None:
    no = NoPlan(
        "rate-too-high",
        "because",
        best_rate=Fraction(1, 3),
        attained=False,
        rho_bar=Fraction(1, 10),
    )
    assert not no
    assert no.to_dict()["best_rate"] == "1/3"
    assert format_rate(Fraction(1, 3)) == "1/3 (≈ 0.3333)"
    assert format_rate(Fraction(2)) == "2"
