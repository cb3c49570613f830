from __future__ import annotations

import shutil
import subprocess

from ltlcomm.omega import to_dot, to_text, translate


def test_dot_and_text():
    aut = translate("G F p", "tableau")
    dot = to_dot(aut)
    assert dot.count("->") == len(aut.edges) + len(aut.initial)
    assert "doublecircle" in dot
    # every state is listed once, marked accepting exactly when it is (G F p: one of two)
    heads = [ln for ln in to_text(aut).splitlines() if ln.startswith("State ")]
    assert len(heads) == aut.num_states == 2 and len(aut.accepting) == 1
    for q, line in enumerate(heads):
        assert line.startswith(f"State {q}") and ("accepting" in line) == (q in aut.accepting)
    if shutil.which("dot"):
        svg = subprocess.run(
            ["dot", "-Tsvg"], input=dot, capture_output=True, text=True, check=True, timeout=30
        ).stdout
        assert "<svg" in svg
