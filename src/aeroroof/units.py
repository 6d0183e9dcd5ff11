"""Unit conversion factors for the edges of the system (files, MAVLink fields, plots).

Inside, everything is SI (m, s, kg, N, rad). These factors convert at the boundaries, where
ArduPilot's centimetres and centidegrees, MAVLink's milli- and microseconds, percentages and
feet appear. Each name reads as "target per source": ``x_cm = x_m * CM_PER_M``.
"""

from __future__ import annotations

import math

__all__ = [
    "CDEG_PER_DEG",
    "CDEG_PER_RAD",
    "CM_PER_M",
    "FT_PER_M",
    "MM_PER_M",
    "MS_PER_S",
    "PERCENT",
    "S_PER_MS",
    "S_PER_US",
    "US_PER_S",
]

CM_PER_M = 100.0
"""Centimetres per metre (ArduPilot's PSC_*/WPNAV_* lengths, plot labels)."""
MM_PER_M = 1000.0
"""Millimetres per metre (MAVLink int positions, report tables)."""
CDEG_PER_DEG = 100.0
"""Centidegrees per degree (ArduPilot ANGLE_MAX and attitude fields)."""
CDEG_PER_RAD = 18000.0 / math.pi
"""Centidegrees per radian."""
FT_PER_M = 1.0 / 0.3048
"""Feet per metre (MIL-F-8785C turbulence scales are in feet)."""
MS_PER_S = 1000.0
"""Milliseconds per second (MAVLink ``time_boot_ms``)."""
US_PER_S = 1_000_000.0
"""Microseconds per second (MAVLink ``time_usec``, stream intervals)."""
S_PER_MS = 1e-3
"""Seconds per millisecond (log readers multiply by it)."""
S_PER_US = 1e-6
"""Seconds per microsecond (log readers multiply by it)."""
PERCENT = 100.0
"""Percent per unit fraction (battery remaining)."""
