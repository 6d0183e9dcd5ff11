"""Shared test setup: headless plotting and hypothesis profiles sized for CI's 2 cores."""

import os

os.environ.setdefault("MPLBACKEND", "Agg")

from hypothesis import HealthCheck, settings

settings.register_profile(
    "aeroroof", deadline=None, suppress_health_check=[HealthCheck.too_slow], derandomize=True
)
settings.load_profile("aeroroof")
