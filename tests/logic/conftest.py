"""Shared helpers of the logic tests (exposed as fixtures, since test modules cannot import
each other under --import-mode=importlib)."""

from __future__ import annotations

import shutil

import pytest


def _spot():
    try:
        import spot
    except ImportError:
        return None
    return spot


@pytest.fixture(scope="session")
def spot_module():
    """Spot's Python bindings; the test is skipped only when they are not installed."""
    spot = _spot()
    if spot is None:
        pytest.skip("Spot's Python bindings are not installed (pip install 'ltlcomm[spot]')")
    return spot


@pytest.fixture(scope="session")
def spin_path():
    path = shutil.which("spin")
    if path is None:
        pytest.skip("Debian's spin is not installed (apt-get install spin)")
    return path


@pytest.fixture(scope="session")
def lbt_path():
    path = shutil.which("lbt")
    if path is None:
        pytest.skip("Debian's lbt is not installed (apt-get install lbt)")
    return path
