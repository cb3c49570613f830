"""Reading ts.json without trusting it: every defect a typed error naming the file, exit 2."""

from __future__ import annotations

import json
import os
import time

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from ltlcomm.errors import LtlcommError, TransitionSystemError
from ltlcomm.graphs import TransitionSystem

TS = TransitionSystem(
    ["R1", "R2", "R3"],
    "R1",
    {"R1": {"R1"}, "R2": {"R2"}, "R3": set()},
    [
        ("R1", "R2", 3, 30, {"states": [[0.0, 1.0], [0.5, 1.5]], "comm_times": [0, 30]}),
        ("R2", "R3", 2, 25, None),
        ("R3", "R1", 0, 4, None),
    ],
)
GOOD = TS.to_json()


def document(**changes: object) -> str:
    data = json.loads(GOOD)
    for path, value in changes.items():
        target = data
        keys = path.split("__")
        for k in keys[:-1]:
            target = target[int(k)] if k.isdigit() else target[k]
        last = keys[-1]
        target[int(last) if last.isdigit() else last] = value
    return json.dumps(data)


@pytest.mark.parametrize(
    ("text", "match"),
    [
        # was: TypeError (unhashable list)
        (document(initial=["a"]), r"'initial' must be a state name .* got \['a'\]"),
        (document(states__0__name={"x": 1}), r"states\[0\]\.name must be a state name"),
        (document(edges__1__src=[1]), r"edges\[1\]\.src must be a state name"),
        # was: ValueError in simulate(), long after reading
        (document(edges__0__payload={"states": "x"}), r"edges\[0\]\.payload\.states must be"),
        (document(edges__0__payload={"states": [[1.0], [1.0, 2.0]]}), "equal length"),
        (document(edges__0__payload={"comm_times": [0, "x"]}), "comm_times must be"),
        (document(edges__0__w1=10**30), r"edges\[0\]\.w1 has 31 digits"),
        # was: ValueError (more than 4,300 digits) and RecursionError
        (GOOD.replace('"w1": 3', '"w1": ' + "3" * 5000), "cannot be read"),
        (document(edges__0__payload={"deep": json.loads("[" * 900 + "]" * 900)}), "nest more"),
        ("[" * 1000 + "]" * 1000, "nest more than 64 deep"),
    ],
)
def test_bad_documents_are_typed_errors(text, match, tmp_path):
    with pytest.raises(TransitionSystemError, match=match):
        TransitionSystem.from_json(text)
    path = tmp_path / "ts.json"
    path.write_text(text)
    with pytest.raises(TransitionSystemError, match=r"ts\.json"):
        TransitionSystem.read(path)


def test_non_utf8_bytes_name_the_file_and_the_offset(tmp_path):
    # was: UnicodeDecodeError with exit status 1
    path = tmp_path / "ts.json"
    raw = GOOD.encode()
    at = raw.index(b'"R2"') + 1
    path.write_bytes(raw[:at] + b"\xff" + raw[at + 1 :])
    line = raw[:at].count(b"\n") + 1
    with pytest.raises(TransitionSystemError, match=rf"ts\.json: byte {at} \(line {line},"):
        TransitionSystem.read(path)


@pytest.mark.skipif(not hasattr(os, "mkfifo"), reason="no FIFOs here")
def test_a_fifo_is_refused(tmp_path):
    fifo = tmp_path / "ts.json"
    os.mkfifo(fifo)
    with pytest.raises(TransitionSystemError, match="FIFO"):
        TransitionSystem.read(fifo)


def test_a_good_file_still_reads(tmp_path):
    path = tmp_path / "ts.json"
    TS.write(path)
    assert TransitionSystem.read(path) == TS


@pytest.mark.parametrize(
    "content",
    [b"\xff\xfe", ("[" * 1000).encode(), document(initial=["a"]).encode()],
    ids=["bytes", "deep", "initial"],
)
def test_cli_exits_2_with_one_line(content, tmp_path, capsys):
    from ltlcomm.cli import main

    path = tmp_path / "ts.json"
    path.write_bytes(content)
    assert main(["plan", str(path), "G F R1"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "ts.json" in err[0] and "Traceback" not in err[0]


def mutations():
    @st.composite
    def strat(draw):
        out = GOOD
        for _ in range(draw(st.integers(1, 4))):
            pos = draw(st.integers(0, len(out)))
            piece = draw(
                st.sampled_from(
                    [
                        '"',
                        "[",
                        "]",
                        "{",
                        "}",
                        ",",
                        ":",
                        "-1",
                        "1e999",
                        "null",
                        '"x"',
                        "true",
                        "9" * 50,
                        "[" * 300,
                        "\\u00",
                    ]
                )
            )
            if draw(st.booleans()):
                out = out[:pos] + piece + out[pos:]
            else:
                out = out[:pos] + out[pos + draw(st.integers(1, 10)) :]
        return out

    return strat()


@settings(max_examples=150)
@given(mutations())
def test_fuzz_ts_json(text):
    # a typed error or a correct system (one that survives its own round trip), quickly
    start = time.process_time()
    try:
        ts = TransitionSystem.from_json(text)
    except LtlcommError as exc:
        assert isinstance(exc, TransitionSystemError)
    else:
        assert TransitionSystem.from_json(ts.to_json()) == ts
    assert time.process_time() - start < 2.0
