"""Run the Python code blocks of every tutorial page as a test (Sybil).

Each page runs with the repository root as working directory, so a tutorial can name
``examples/paper.toml`` or ``automata/`` as a reader in a checkout would. Pages that write
files write them under a temporary directory of their own.
"""

from __future__ import annotations

import os
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

from sybil import Sybil
from sybil.parsers.myst import PythonCodeBlockParser, SkipParser

_ROOT = Path(__file__).resolve().parents[1]


def _enter_root(namespace: dict) -> None:
    namespace["_cwd"] = os.getcwd()
    os.chdir(_ROOT)


def _leave_root(namespace: dict) -> None:
    import matplotlib.pyplot as plt

    plt.close("all")
    os.chdir(namespace["_cwd"])


pytest_collect_file = Sybil(
    parsers=[PythonCodeBlockParser(), SkipParser()],
    patterns=["*.md"],
    setup=_enter_root,
    teardown=_leave_root,
).pytest()
