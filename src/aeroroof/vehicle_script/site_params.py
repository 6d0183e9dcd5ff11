"""The vehicle parameters the install notes set for safety, and the bounds pre-flight enforces.

INSTALL.md (shipped beside the script) tells the user to set these on the real vehicle; the
pre-flight check ``safety_params`` (:mod:`aeroroof.mavlink.ground.preflight`) reads them back
and refuses a flight when one is outside its bound, and ``aeroroof sitl`` boots its vehicle
with :data:`SITE_VEHICLE_PARAMS` (a vehicle set up as the notes say) unless told otherwise.

- ``FS_GCS_ENABLE`` 1 (RTL) or 5 (LAND): the stock GCS failsafe moves the vehicle when the
  ground goes silent; the script only opens the relay.
- ``FS_GCS_TIMEOUT`` <= 2 s (ArduPilot's minimum; INSTALL.md's table says why: a tip resting
  on the deck with a silent ground meets a front propeller with the deck ~3 s after, so
  Copter's 5 s comes too late). Per unit of clock rate like GUID_TIMEOUT, since the ground's
  heartbeats come at 2 Hz of wall time: ``aeroroof sitl --speedup N`` boots with
  ``min(2 N, 120)`` s (ArduPilot's upper bound).
- ``GUID_TIMEOUT`` <= 0.5 s: a silent ground's last approach target runs on at its velocity
  for this long, 15 cm/s x 3 s (Copter's default) = 45 cm into the deck, 0.5 s = 7.5 cm. The
  bound is 0.5 s per unit of the vehicle's clock rate (1 on a real vehicle): a simulated
  vehicle at N x real time stretches the ground's wall-clock hiccups N-fold (a 50 ms stall of a
  loaded ground is 0.5 s of vehicle time at 10x), so ``aeroroof sitl --speedup N`` boots with
  ``min(0.5 N, 5)`` s and the check allows 0.5 s x the measured rate.
- ``NAIL_EN_TMO`` in (0, 0.5] s: the relay opens this long after the last ENABLE (10 Hz).
- ``NAIL_PRESS_TMO`` in (0, 1] s: the press watchdog must send the vehicle home before
  ArduCopter's land detector (LAND_DETECTOR_TRIGGER_SEC = 1 s of landed conditions) calls it
  landed on the roof; 0 turns the watchdog off. Per unit of clock rate, like GUID_TIMEOUT:
  the ground re-sends every 100 ms of wall time at most, which a 10x simulator sees as 1 s, so
  ``aeroroof sitl --speedup N`` boots with N s.
- ``NAIL_ENABLE`` >= 1: 0 keeps the relay open (no nail can be set).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

__all__ = ["RATE_TOLERANCE", "SAFETY_RULES", "SITE_VEHICLE_PARAMS", "SafetyRule", "site_params_for"]

RATE_TOLERANCE = 0.05
"""A measured clock rate jitters by this much (fraction) around the simulator's setting."""
NAIL_PRESS_TMO_S = 1.0
"""The press watchdog's timeout on a real-time vehicle (s): the script's default."""
GUID_TIMEOUT_MAX_S = 5.0
"""ArduCopter's upper bound of GUID_TIMEOUT (s)."""
FS_GCS_TIMEOUT_MAX_S = 120.0
"""ArduCopter's upper bound of FS_GCS_TIMEOUT (s)."""


@dataclass(frozen=True)
class SafetyRule:
    """An allowed set or range for one parameter.

    Attributes
    ----------
    name : str
        ArduPilot parameter name.
    allowed : str
        What is allowed, in words (for the message).
    lo, hi : float
        Closed bounds (``lo_open``: ``lo`` itself is not allowed).
    values : tuple of float
        When not empty, the only allowed values (the bounds are then ignored).
    script : bool
        A parameter of the vehicle script (checked only when the script is in use).
    lo_open : bool
        ``lo`` is excluded.
    per_clock_rate : bool
        ``hi`` is per unit of the vehicle's clock rate (vehicle s per wall s).
    """

    name: str
    allowed: str
    lo: float = -math.inf
    hi: float = math.inf
    values: tuple[float, ...] = ()
    script: bool = False
    lo_open: bool = False
    per_clock_rate: bool = False

    def admits(self, value: float, clock_rate: float = 1.0) -> bool:
        """Whether ``value`` is allowed on a vehicle whose clock runs ``clock_rate`` x real time."""
        if self.values:
            return any(value == v for v in self.values)
        low_ok = value > self.lo if self.lo_open else value >= self.lo
        hi = (
            self.hi * max(clock_rate, 1.0) * (1.0 + RATE_TOLERANCE)
            if self.per_clock_rate
            else self.hi
        )
        return low_ok and value <= hi


SAFETY_RULES: tuple[SafetyRule, ...] = (
    SafetyRule("FS_GCS_ENABLE", "1 (RTL) or 5 (LAND)", values=(1.0, 5.0)),
    SafetyRule("FS_GCS_TIMEOUT", "above 0 and at most 2 s x the vehicle's clock rate", lo=0.0,
               hi=2.0, lo_open=True, per_clock_rate=True),
    SafetyRule("GUID_TIMEOUT", "at most 0.5 s x the vehicle's clock rate", hi=0.5, lo=0.0,
               lo_open=True, per_clock_rate=True),
    SafetyRule("NAIL_ENABLE", "1", values=(1.0,), script=True),
    SafetyRule("NAIL_EN_TMO", "above 0 and at most 0.5 s", lo=0.0, hi=0.5, lo_open=True,
               script=True),
    SafetyRule("NAIL_PRESS_TMO", "above 0 and at most 1 s (the land detector's) x the vehicle's "
               "clock rate", lo=0.0, hi=1.0, lo_open=True, script=True, per_clock_rate=True),
)  # fmt: skip
"""What pre-flight enforces (module docstring)."""

SITE_VEHICLE_PARAMS: dict[str, float] = {"FS_GCS_TIMEOUT": 2.0, "GUID_TIMEOUT": 0.5}
"""What INSTALL.md changes from a stock Copter's defaults (the others are Copter's own)."""


def site_params_for(speedup: float) -> dict[str, float]:
    """Return :data:`SITE_VEHICLE_PARAMS` for a simulated vehicle at ``speedup`` x real time.

    Parameters
    ----------
    speedup : float
        Vehicle seconds per wall second (> 0).

    Returns
    -------
    dict
        ``FS_GCS_TIMEOUT`` = ``min(2 max(speedup, 1), 120)`` s, ``GUID_TIMEOUT`` =
        ``min(0.5 max(speedup, 1), 5)`` s and ``NAIL_PRESS_TMO`` = ``1 max(speedup, 1)`` s
        (module docstring).
    """
    rate = max(speedup, 1.0)
    return {
        "FS_GCS_TIMEOUT": min(SITE_VEHICLE_PARAMS["FS_GCS_TIMEOUT"] * rate, FS_GCS_TIMEOUT_MAX_S),
        "GUID_TIMEOUT": min(SITE_VEHICLE_PARAMS["GUID_TIMEOUT"] * rate, GUID_TIMEOUT_MAX_S),
        "NAIL_PRESS_TMO": NAIL_PRESS_TMO_S * rate,
    }
