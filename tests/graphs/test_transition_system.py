"""TransitionSystem: construction, validation messages, JSON round trips."""

from __future__ import annotations

import json

import networkx as nx
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from ltlcomm.errors import TransitionSystemError
from ltlcomm.graphs import TransitionSystem


def _paper_like() -> TransitionSystem:
    return TransitionSystem(
        states=["R1", "R2", "R3", "R4"],
        initial="R4",
        labels={r: {r} for r in ["R1", "R2", "R3", "R4"]},
        edges=[
            ("R1", "R3", 10, 78, {"k": [0, 8]}),
            ("R3", "R1", 9, 70),
            ("R4", "R1", 5, 40, None),
            ("R2", "R4", 3, 33),
        ],
    )


def test_graph_exposes_labels_and_weights() -> None:
    ts = _paper_like()
    g = ts.graph
    assert isinstance(g, nx.DiGraph)
    assert g.nodes["R1"]["label"] == frozenset({"R1"})
    assert g.edges["R1", "R3"] == {"w1": 10, "w2": 78, "payload": {"k": [0, 8]}}
    assert g.edges["R3", "R1"]["payload"] is None
    assert ts.initial == "R4"
    assert ts.is_exclusive
    assert ts.atoms == {"R1", "R2", "R3", "R4"}
    assert ts.edge("R4", "R1") == (5, 40, None)
    with pytest.raises(nx.NetworkXError):
        g.add_edge("R1", "R2")  # frozen: the system is immutable


def test_json_round_trip_and_format_fields(tmp_path) -> None:
    ts = _paper_like()
    data = json.loads(ts.to_json())
    assert data["format"] == "ltlcomm.transition-system"
    assert data["version"] == 1
    back = TransitionSystem.from_json(ts.to_json())
    assert back == ts
    assert back.graph.edges["R1", "R3"]["payload"] == {"k": [0, 8]}
    path = tmp_path / "ts.json"
    ts.write(path)
    assert TransitionSystem.read(path) == ts


def test_not_equal_when_a_weight_differs() -> None:
    ts = _paper_like()
    other = TransitionSystem(
        ts.states,
        ts.initial,
        ts.labels,
        [e if e[0] != "R2" else ("R2", "R4", 3, 34) for e in ts.edges],
    )
    assert other != ts


@pytest.mark.parametrize(
    ("kwargs", "words"),
    [
        ({"edges": [("a", "b", -1, 3)]}, ["edge 0", "'a' -> 'b'", "w1", "-1"]),
        ({"edges": [("a", "b", 1, 0)]}, ["edge 0", "w2", "at least one time step"]),
        ({"edges": [("a", "b", 1.5, 3)]}, ["w1", "integer"]),
        ({"edges": [("a", "b", True, 3)]}, ["w1", "integer", "bool"]),
        ({"edges": [("a", "a", 1, 3)]}, ["self-loop", "allow_self_loops"]),
        ({"edges": [("a", "c", 1, 3)]}, ["target 'c'", "not one of the states"]),
        ({"edges": [("a", "b", 1, 3), ("a", "b", 2, 4)]}, ["edge 1", "second edge"]),
        ({"edges": [("a", "b", 1, 3, [1, 2])]}, ["payload", "dict"]),
        ({"initial": "z"}, ["initial state 'z'"]),
        ({"labels": {"a": {"p"}}}, ["state 'b' has no label"]),
        ({"labels": {"a": "p", "b": set()}}, ["labels['a']", "string"]),
        ({"labels": {"a": {"p"}, "b": set(), "c": set()}}, ["'c'", "not one of the states"]),
        ({"states": ["a", "b", "a"]}, ["'a' is listed twice"]),
    ],
)
def test_validation_names_the_culprit(kwargs, words) -> None:
    args = {
        "states": ["a", "b"],
        "initial": "a",
        "labels": {"a": {"p"}, "b": set()},
        "edges": [("a", "b", 1, 3)],
    }
    args.update(kwargs)
    with pytest.raises(TransitionSystemError) as info:
        TransitionSystem(**args)
    for word in words:
        assert word in str(info.value)


def test_self_loops_allowed_on_request() -> None:
    ts = TransitionSystem(["a"], "a", {"a": set()}, [("a", "a", 0, 1)], allow_self_loops=True)
    assert ts.successors("a") == ("a",)
    assert TransitionSystem.from_json(ts.to_json()) == ts


@pytest.mark.parametrize(
    ("mutate", "words"),
    [
        (lambda d: d.update(format="other"), ["'format'", "transition-system"]),
        (lambda d: d.update(version=7), ["'version' 7"]),
        (lambda d: d.pop("edges"), ["'edges'"]),
        (lambda d: d["edges"][0].update(w2=0), ["edge 0", "w2"]),
        (lambda d: d["states"][0].update(label="R1"), ["states[0].label"]),
        (lambda d: d.update(initial="R9"), ["initial state 'R9'"]),
    ],
)
def test_bad_documents(mutate, words) -> None:
    data = json.loads(_paper_like().to_json())
    mutate(data)
    with pytest.raises(TransitionSystemError) as info:
        TransitionSystem.from_json(json.dumps(data))
    for word in words:
        assert word in str(info.value)


def test_bad_json_text_and_file_name(tmp_path) -> None:
    with pytest.raises(TransitionSystemError, match="line 1"):
        TransitionSystem.from_json("{not json")
    path = tmp_path / "bad.json"
    path.write_text('{"format": "x"}')
    with pytest.raises(TransitionSystemError, match=r"bad\.json"):
        TransitionSystem.read(path)


def test_unserialisable_payload_is_reported() -> None:
    ts = TransitionSystem(
        ["a", "b"], "a", {"a": set(), "b": set()}, [("a", "b", 1, 2, {"x": {1, 2}})]
    )
    with pytest.raises(TransitionSystemError, match="JSON"):
        ts.to_json()


@st.composite
def _systems(draw):
    n = draw(st.integers(1, 6))
    states = [f"s{i}" for i in range(n)]
    labels = {s: draw(st.frozensets(st.sampled_from(["p", "q", "r"]), max_size=2)) for s in states}
    pairs = [(a, b) for a in states for b in states if a != b]
    chosen = draw(st.lists(st.sampled_from(pairs), unique=True)) if pairs else []
    edges = []
    for a, b in chosen:
        w2 = draw(st.integers(1, 200))
        # a T communicates at most once per step: w1 <= w2
        edges.append(
            (a, b, draw(st.integers(0, min(50, w2))), w2, draw(st.none() | st.just({"m": 1})))
        )
    return TransitionSystem(states, draw(st.sampled_from(states)), labels, edges)


@settings(max_examples=60)
@given(_systems())
def test_json_round_trip_property(ts) -> None:
    back = TransitionSystem.from_json(ts.to_json())
    assert back == ts
    assert nx.utils.graphs_equal(back.graph, ts.graph)
    assert back.is_exclusive == all(len(ts.label(s)) <= 1 for s in ts.states)


def test_more_communications_than_steps_is_refused():
    """At most one communication per time step: an edge with w1 > w2 is not a T's (a ts.json
    with w1 = 500 over w2 = 81 gave the rate 547/430 > 1)."""
    with pytest.raises(TransitionSystemError, match=r"w1 = 500 communications over w2 = 81"):
        TransitionSystem(["a", "b"], "a", {"a": {"a"}, "b": {"b"}}, [("a", "b", 500, 81)])
    ok = TransitionSystem(["a", "b"], "a", {"a": {"a"}, "b": {"b"}}, [("a", "b", 81, 81)])
    data = ok.to_dict()
    data["edges"][0]["w1"] = 500
    with pytest.raises(TransitionSystemError, match="so w1 <= w2"):
        TransitionSystem.from_json(json.dumps(data))
    loose = TransitionSystem(
        ["a", "b"], "a", {"a": set(), "b": set()}, [("a", "b", 3, 2)], allow_rate_above_one=True
    )
    assert loose.allow_rate_above_one and loose.edge("a", "b")[:2] == (3, 2)
