"""Shared test setup: headless plotting, hypothesis profiles sized for CI's 2 cores, and the
repository root on ``sys.path`` so ``tests.support`` imports under any pytest import mode."""

import os
import sys
from pathlib import Path

from hypothesis import HealthCheck, settings

os.environ.setdefault("MPLBACKEND", "Agg")
_ROOT = str(Path(__file__).resolve().parents[1])
if _ROOT not in sys.path:
    sys.path.insert(0, _ROOT)

settings.register_profile(
    "aeroroof", deadline=None, suppress_health_check=[HealthCheck.too_slow], derandomize=True
)
settings.load_profile("aeroroof")
