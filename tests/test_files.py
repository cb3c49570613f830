"""The shared input-file helpers: regular files only, size cap, typed decode/JSON errors."""

from __future__ import annotations

import json
import os
import threading
import time

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from ltlcomm._files import check_depth, load_json, read_bytes, read_text
from ltlcomm.errors import LtlcommError, ProblemError

needs_fifo = pytest.mark.skipif(not hasattr(os, "mkfifo"), reason="no FIFOs here")


def test_reads_a_regular_file(tmp_path):
    path = tmp_path / "x.json"
    path.write_text('{"é": [1, 2.5, null]}', encoding="utf-8")
    assert read_text(path, error=ProblemError) == '{"é": [1, 2.5, null]}'
    assert load_json(read_bytes(path, error=ProblemError), error=ProblemError, source="x") == {
        "é": [1, 2.5, None]
    }


@needs_fifo
def test_a_fifo_is_refused_without_blocking(tmp_path):
    # was: open() of a FIFO without a writer blocks forever
    fifo = tmp_path / "ts.json"
    os.mkfifo(fifo)
    outcome: list[BaseException | None] = []

    def attempt() -> None:
        try:
            read_bytes(fifo, error=ProblemError)
            outcome.append(None)
        except BaseException as exc:  # the thread reports whatever it got
            outcome.append(exc)

    worker = threading.Thread(target=attempt, daemon=True)
    worker.start()
    worker.join(10)
    if worker.is_alive():  # unblock the reader so the test process can end
        fd = os.open(fifo, os.O_WRONLY | os.O_NONBLOCK)
        os.close(fd)
        worker.join(5)
        pytest.fail("reading a FIFO blocked")
    assert isinstance(outcome[0], ProblemError)
    assert "FIFO" in str(outcome[0]) and str(fifo) in str(outcome[0])


def test_a_directory_and_a_large_file_are_refused(tmp_path):
    with pytest.raises(ProblemError, match="a directory"):
        read_bytes(tmp_path, error=ProblemError)
    big = tmp_path / "big.json"
    big.write_bytes(b" " * 2000)
    with pytest.raises(ProblemError, match="2000 bytes, more than the 1000"):
        read_bytes(big, error=ProblemError, max_bytes=1000)
    with pytest.raises(FileNotFoundError):
        read_bytes(tmp_path / "missing.json", error=ProblemError)


def test_bytes_that_are_not_utf8_name_offset_line_and_column(tmp_path):
    path = tmp_path / "p.toml"
    path.write_bytes(b'name = "ok"\nlabel = "caf\xe9"\n')
    with pytest.raises(ProblemError, match=r"byte 24 \(line 2, column 13\) is not UTF-8"):
        read_text(path, error=ProblemError)


@pytest.mark.parametrize(
    ("text", "match"),
    [
        ("[" * 1000 + "]" * 1000, "nest more than 64 deep"),  # was: RecursionError
        ("[" * 100_000, "nest more than 64 deep"),
        ('{"w1": ' + "7" * 5000 + "}", "cannot be read"),  # was: ValueError (4300 digits)
        ('{"a": 1,}', "line 1, column 9"),
    ],
)
def test_json_failures_are_typed(text, match):
    with pytest.raises(ProblemError, match=match) as info:
        load_json(text, error=ProblemError, source="in.json")
    assert "in.json" in str(info.value)


def test_depth_limit_is_exact():
    check_depth([[1]], error=ProblemError, source="x", max_depth=2)
    with pytest.raises(ProblemError):
        check_depth([[[1]]], error=ProblemError, source="x", max_depth=2)
    check_depth({"a": [{"b": 1}]}, error=ProblemError, source="x", max_depth=3)


json_values = st.recursive(
    st.none() | st.booleans() | st.integers() | st.floats(allow_nan=False) | st.text(),
    lambda inner: st.lists(inner, max_size=4) | st.dictionaries(st.text(), inner, max_size=4),
    max_leaves=20,
)


@settings(max_examples=100)
@given(json_values)
def test_load_json_agrees_with_json_on_valid_documents(value):
    text = json.dumps(value)
    assert load_json(text, error=ProblemError, source="x") == json.loads(text)


@settings(max_examples=150)
@given(st.binary(max_size=400) | json_values.map(lambda v: json.dumps(v).encode()[:-1]))
def test_fuzz_load_json(data):
    # a typed error or the document json would read, within 2 s of CPU per input
    start = time.process_time()
    try:
        out = load_json(data, error=ProblemError, source="x")
    except LtlcommError:
        pass
    else:
        assert out == json.loads(data.decode("utf-8"))
    assert time.process_time() - start < 2.0
