"""CI must exercise every optional backend for real.

Tests of Spot, spin and lbt skip when the tool is absent (a user's machine may lack them),
so on CI (the environment variable CI=true, set by the CI runner) their absence is a failure:
otherwise a broken install would turn those tests into silent skips.
"""

from __future__ import annotations

import importlib.util
import os
import shutil

import pytest

ON_CI = os.environ.get("CI", "").lower() in {"1", "true", "yes"}


@pytest.mark.skipif(not ON_CI, reason="only CI promises every optional tool")
@pytest.mark.parametrize("tool", ["spin", "lbt"])
def test_debian_translators_on_path(tool):
    assert shutil.which(tool), f"{tool} is missing: make test installs it with apt-get"


@pytest.mark.skipif(not ON_CI, reason="only CI promises every optional tool")
def test_spot_importable():
    assert importlib.util.find_spec("spot") is not None, "pip install -e '.[spot]' failed"
    from ltlcomm.omega import spot_available

    assert spot_available()
