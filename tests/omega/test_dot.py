from __future__ import annotations

import shutil
import subprocess

from ltlcomm.omega import to_dot, to_text, translate


def test_dot_and_text():
    aut = translate("G F p", "tableau")
    dot = to_dot(aut)
    assert dot.count("->") == len(aut.edges) + len(aut.initial)
    assert "doublecircle" in dot
    assert "State 1 (accepting)" in to_text(aut)
    if shutil.which("dot"):
        svg = subprocess.run(
            ["dot", "-Tsvg"], input=dot, capture_output=True, text=True, check=True, timeout=30
        ).stdout
        assert "<svg" in svg
