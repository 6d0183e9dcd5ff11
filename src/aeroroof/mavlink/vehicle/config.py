"""How the simulated vehicle serves MAVLink (:class:`SitlConfig`) and what it records.

Both are re-exported by :mod:`aeroroof.mavlink.vehicle.server`, where callers import them.
"""

from __future__ import annotations

from dataclasses import dataclass

from pydantic import Field

from aeroroof.config.base import Frozen

__all__ = ["SitlConfig", "SitlEvent"]


class SitlConfig(Frozen):
    """How the simulated vehicle serves MAVLink."""

    speedup: float = Field(1.0, gt=0.0, le=1000.0, description="vehicle clock / wall clock")
    loop_hz: float = Field(400.0, ge=50.0, le=2000.0, description="lock-step tick rate (Hz)")
    peer_timeout_s: float = Field(
        10.0, gt=0.0, le=600.0, description="stop sending to a silent UDP peer (s, wall)"
    )
    max_lag_s: float = Field(
        0.2, gt=0.0, le=10.0, description="behind the paced clock by more: stop catching up (s)"
    )
    min_battery_fraction: float = Field(
        0.2, ge=0.0, le=1.0, description="arming check: battery at least this (0..1)"
    )
    home_lat_deg: float = Field(-35.363261, ge=-90.0, le=90.0, description="home latitude (deg)")
    home_lon_deg: float = Field(149.165230, ge=-180.0, le=180.0, description="home longitude")
    home_alt_m: float = Field(584.0, ge=-500.0, le=9000.0, description="home altitude AMSL (m)")


@dataclass(frozen=True)
class SitlEvent:
    """Something the vehicle did: ``t`` vehicle clock (s), ``wall_s`` time.monotonic() (s)."""

    t: float
    wall_s: float
    kind: str
    detail: str = ""
