"""RTL parameters of the simulated vehicle (``sim.rtl``): ArduCopter's return-to-launch.

Also FS_GCS_TIMEOUT, the GCS failsafe's delay before it flies this RTL.

Off by default: the ``ideal`` world keeps the simplified RTL of before (climb to the hold
altitude only if below it, return, land). On (the ``lab`` and ``outdoor`` worlds'
``autopilot.yaml`` fragments), the simulated vehicle flies ArduCopter's RTL
(ArduCopter/mode_rtl.cpp, ``ModeRTL::compute_return_target`` and ``build_path``; see
shared/reference/ardupilot.md and :mod:`aeroroof.sim.rtl`): climb straight up to the return
altitude, fly straight home at it, loiter RTL_LOIT_TIME above home, then LAND. The return
altitude (above home) is

    min_alt = max(RTL_ALT_MIN, alt + max(0, RTL_CLIMB_MIN))
    target  = max(RTL_ALT, min_alt)
    target  = min(target, max(dist * RTL_CONE_SLOPE, min_alt))  if RTL_CONE_SLOPE >= 0.5
    target  = max(target, alt)                                   (RTL never descends first)

with ``alt`` the altitude above home where RTL starts and ``dist`` the horizontal distance to
home. Parameters are in metres and seconds here (ArduPilot: RTL_ALT and RTL_CLIMB_MIN in cm,
RTL_LOIT_TIME in ms); INSTALL.md lists the values to set on the real vehicle.
"""

from __future__ import annotations

from pydantic import Field

from aeroroof.config.base import Frozen

__all__ = ["RTL_ALT_MIN_M", "RTL_MIN_CONE_SLOPE", "RtlConfig"]

RTL_ALT_MIN_M = 0.3
"""ArduCopter's RTL_ALT_MIN (config.h: 30 cm): the lowest return altitude above home (m)."""
RTL_MIN_CONE_SLOPE = 0.5
"""ArduCopter's RTL_MIN_CONE_SLOPE (config.h): a smaller RTL_CONE_SLOPE turns the cone off."""


class RtlConfig(Frozen):
    """ArduCopter's RTL parameters for the simulated vehicle (``sim.rtl``)."""

    enabled: bool = Field(
        False,
        description="fly ArduCopter's RTL (climb to the return altitude, return, loiter, land); "
        "false: the ideal world's simplified RTL (climb to the hold altitude only when below "
        "it, return, land at once)",
    )
    rtl_alt_m: float = Field(
        15.0,
        ge=0.0,
        le=3000.0,
        description="RTL_ALT (m above home; ArduPilot: cm, default 1500 = 15 m, range "
        "30-300000 cm): the altitude RTL climbs to before it returns; a value below "
        "RTL_ALT_MIN (0.3 m) acts as RTL_ALT_MIN, as in mode_rtl.cpp",
    )
    rtl_climb_min_m: float = Field(
        0.0,
        ge=0.0,
        le=30.0,
        description="RTL_CLIMB_MIN (m; ArduPilot: cm, default 0, range 0-30 m): RTL climbs at "
        "least this much above where it starts, even above RTL_ALT",
    )
    rtl_cone_slope: float = Field(
        3.0,
        ge=0.0,
        le=10.0,
        description="RTL_CONE_SLOPE (ArduPilot default 3, range 0.5-10; below 0.5 no cone): "
        "the return altitude is at most this times the horizontal distance to home (but at "
        "least RTL_ALT_MIN and the climb minimum), so a vehicle close to home climbs less",
    )
    fs_gcs_timeout_s: float = Field(
        5.0,
        ge=2.0,
        le=120.0,
        description="FS_GCS_TIMEOUT (s; ArduPilot default 5, range 2-120): the GCS failsafe "
        "(FS_GCS_ENABLE 1) flies this RTL once no ground heartbeat came for this long",
    )
    rtl_loit_time_s: float = Field(
        5.0,
        ge=0.0,
        le=60.0,
        description="RTL_LOIT_TIME (s; ArduPilot: ms, default 5000): hover above home before "
        "the final descent",
    )
    hold_stopping_point: bool = Field(
        False,
        description="LAND and LOITER hold the position controller's stopping point, as "
        "ArduCopter's ModeLand::init and AC_Loiter::init_target do (get_stopping_point_xy, "
        "AC_PosControl's "
        "stopping_distance with PSC_POSXY_P, WPNAV_ACCEL and WPNAV_SPEED), not the position "
        "where LAND was taken: a pilot's LAND at 1.9 m/s away from the deck otherwise comes "
        "back 0.9 m onto it (false keeps the older entry-point hold)",
    )
