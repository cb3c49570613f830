"""Shared test settings: hypothesis profiles and a non-interactive matplotlib."""

from __future__ import annotations

import os

import matplotlib
from hypothesis import HealthCheck, settings

matplotlib.use("Agg")

# "ci" is the default: derandomized so a red CI run is reproducible, and no deadline,
# because the 2-core machines here are noisy. LTLCOMM_HYPOTHESIS=thorough runs more cases.
settings.register_profile(
    "ci",
    derandomize=True,
    deadline=None,
    max_examples=100,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large],
    print_blob=True,
    database=None,
)
settings.register_profile("thorough", parent=settings.get_profile("ci"), max_examples=2000)
settings.load_profile(os.environ.get("LTLCOMM_HYPOTHESIS", "ci"))
