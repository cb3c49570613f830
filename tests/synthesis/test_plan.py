"""Plan, PlanEdge and NoPlan: derived numbers and JSON form."""

from __future__ import annotations

import json
from fractions import Fraction

import jsonschema
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from ltlcomm.errors import PlanError
from ltlcomm.graphs import TransitionSystem
from ltlcomm.schemas import output_schemas
from ltlcomm.synthesis import (
    NoPlan,
    Plan,
    PlanEdge,
    format_rate,
    plan_from_dict,
    read_plan,
    synthesize,
    write_plan,
)

PLAN_SCHEMA = output_schemas()["plan"]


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
    assert d["format"] == "ltlcomm.plan" and d["version"] == 1 and d["found"] is True
    # the trajectory stays T's (ts.json); the plan names the edge and its weights
    assert d["prefix_edges"][0] == {"src": "R4", "dst": "R1", "w1": 5, "w2": 40}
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


def test_round_trip_by_hand(tmp_path) -> None:
    plan = _plan()
    back = Plan.from_dict(json.loads(json.dumps(plan.to_dict())))
    assert back == plan and back.rate == Fraction(19, 148)
    assert back.prefix_edges[0].payload is None  # payloads come from T, see below
    write_plan(plan, tmp_path / "plan.json")
    assert read_plan(tmp_path / "plan.json") == plan
    no = NoPlan("no-accepting-run", "T has no cycle through c", formula="G F c")
    assert plan_from_dict(no.to_dict()) == no


def _t() -> TransitionSystem:
    return TransitionSystem(
        ["R1", "R3", "R4"],
        "R4",
        {s: {s} for s in ("R1", "R3", "R4")},
        [
            ("R4", "R1", 5, 40, {"traj": "R4R1"}),
            ("R1", "R3", 10, 78, {"traj": "R1R3"}),
            ("R3", "R1", 9, 70, {"traj": "R3R1"}),
        ],
    )


def test_with_ts_attaches_the_trajectories_of_t() -> None:
    plan = Plan.from_dict(_plan().to_dict(), ts=_t())
    assert [e.payload for e in plan.cycle_edges] == [{"traj": "R1R3"}, {"traj": "R3R1"}]


def _bad(change):
    d = json.loads(json.dumps(_plan().to_dict()))
    change(d)
    return d


@pytest.mark.parametrize(
    ("change", "words"),
    [
        (lambda d: d.update(format="nope"), "'format' is 'nope'"),
        (lambda d: d.update(version=2), "version 2 is not supported"),
        (lambda d: d.pop("prefix"), "missing key 'prefix'"),
        (lambda d: d.update(rate="0.128"), "exact fraction"),
        (lambda d: d.update(rate="1/0"), "exact fraction"),
        (lambda d: d.update(rate="1/5"), "is not the cycle's communications"),
        (lambda d: d.update(cycle=[]), "'cycle' is empty"),
        (lambda d: d.update(cycle_steps=1), "'cycle_steps' is 1"),
        (lambda d: d["cycle_edges"][0].update(w2=0), "cycle_edges[0].w2 must be an integer >= 1"),
        (lambda d: d["cycle_edges"][0].update(dst="R4"), "'cycle_edges' are"),
        (lambda d: d.update(attained="yes"), "'attained' must be bool"),
        (lambda d: d.update(objective="fast"), "'objective' must be"),
    ],
)
def test_malformed_documents_name_the_key(change, words) -> None:
    with pytest.raises(PlanError) as info:
        Plan.from_dict(_bad(change))
    assert words in str(info.value)


def test_plan_for_another_t_is_refused() -> None:
    d = _plan().to_dict()
    other = TransitionSystem(["R1", "R3"], "R1", {"R1": {"R1"}, "R3": {"R3"}}, [("R1", "R3", 1, 5)])
    with pytest.raises(PlanError, match="state 'R4' is not a state"):
        Plan.from_dict(d, ts=other)
    missing = TransitionSystem(
        ["R1", "R3", "R4"], "R4", {s: {s} for s in ("R1", "R3", "R4")}, [("R4", "R1", 5, 40)]
    )
    with pytest.raises(PlanError, match="R1 -> R3 is not a transition"):
        Plan.from_dict(d, ts=missing)
    reweighted = TransitionSystem(
        ["R1", "R3", "R4"],
        "R4",
        {s: {s} for s in ("R1", "R3", "R4")},
        [("R4", "R1", 5, 40), ("R1", "R3", 10, 78), ("R3", "R1", 8, 70)],
    )
    with pytest.raises(PlanError, match="w1 = 9, w2 = 70 in the plan but w1 = 8"):
        Plan.from_dict(d, ts=reweighted)


def test_read_plan_names_the_file_when_not_json(tmp_path) -> None:
    (tmp_path / "plan.json").write_text("{not json")
    with pytest.raises(PlanError, match=r"plan.json: not JSON \(line 1"):
        read_plan(tmp_path / "plan.json")


@st.composite
def _systems(draw):
    n = draw(st.integers(2, 5))
    states = [f"s{i}" for i in range(n)]
    pairs = [(a, b) for a in states for b in states if a != b]
    chosen = draw(st.lists(st.sampled_from(pairs), unique=True, min_size=1))
    edges = []
    for a, b in chosen:
        w2 = draw(st.integers(1, 30))
        edges.append((a, b, draw(st.integers(0, w2)), w2))
    return TransitionSystem(states, "s0", {s: {s} for s in states}, edges)


@settings(max_examples=60, deadline=None)
@given(
    ts=_systems(),
    formula=st.sampled_from(["G F s1", "F s1 & G F s0", "G F s1 & G F s2", "s0 U s1", "F G s1"]),
    rho_bar=st.sampled_from([None, "1/10", "1/3", "9/10"]),
    objective=st.sampled_from(["rate", "time"]),
)
def test_round_trip_of_synthesized_plans(ts, formula, rho_bar, objective) -> None:
    if objective == "time" and rho_bar is None:
        return
    result = synthesize(ts, formula, rho_bar=rho_bar, objective=objective)
    d = json.loads(json.dumps(result.to_dict()))
    jsonschema.validate(d, PLAN_SCHEMA)  # docs/schemas/plan.schema.json
    back = plan_from_dict(d, ts=ts)
    assert back == result
    if isinstance(result, Plan):
        # rates as exact fractions, and the edges carry T's weights again
        assert isinstance(back, Plan) and back.rate == result.rate
        assert back.to_dict() == d
        assert all(ts.edge(e.src, e.dst)[:2] == (e.w1, e.w2) for e in back.cycle_edges)


@pytest.mark.parametrize(
    "content, fragment",
    [
        (b'{"format": "\xff"}', "is not UTF-8"),
        (b"[" * 5000 + b"]" * 5000, "nested too deeply"),
        (b'{"format": "ltlcomm.plan", "version": ' + b"9" * 5000 + b"}", "number too long"),
    ],
    ids=["non-utf8", "deep", "long-number"],
)
def test_hostile_plan_files_are_plan_errors(tmp_path, content, fragment):
    from ltlcomm.errors import PlanError
    from ltlcomm.synthesis import read_plan

    path = tmp_path / "plan.json"
    path.write_bytes(content)
    with pytest.raises(PlanError, match=fragment):
        read_plan(path)


def test_a_fifo_in_place_of_a_plan_file_is_refused(tmp_path):
    import os

    from ltlcomm.errors import PlanError
    from ltlcomm.synthesis import read_plan

    fifo = tmp_path / "plan.json"
    os.mkfifo(fifo)
    with pytest.raises(PlanError, match="not a regular file"):
        read_plan(fifo)
