"""Shared test setup: headless plotting and hypothesis profiles sized for CI's 2 cores.

``tests/`` has no ``__init__.py``, so pytest puts this directory on ``sys.path`` and the
shared helpers import as ``support.<module>``."""

import os

from hypothesis import HealthCheck, settings

os.environ.setdefault("MPLBACKEND", "Agg")

settings.register_profile(
    "aeroroof", deadline=None, suppress_health_check=[HealthCheck.too_slow], derandomize=True
)
settings.load_profile("aeroroof")
