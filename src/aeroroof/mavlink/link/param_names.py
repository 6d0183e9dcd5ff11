"""ArduPilot's two spellings of the position-controller gains: legacy (cm) and metric (m).

A gain set (:class:`~aeroroof.config.sim_gains.GainsConfig`) keeps ArduPilot's legacy names and
units (``PSC_POSXY_P``, ``PSC_VELXY_IMAX`` in cm/s^2, ``WPNAV_SPEED`` in cm/s). ArduPilot 4.7.0
renamed the position controller, waypoint and landing parameters and moved them to metres:
``PSC_NE_*`` and ``PSC_D_*`` (the issue's "4.5+": the public sources below place the rename in
4.7.0, so the family is detected on the vehicle rather than assumed from a version).

The table :data:`METRIC_RENAMES` (legacy name -> (metric name, metric value per legacy value))
is from two public sources that agree: QGroundControl's ``ArduCopterFirmwarePlugin`` remap table
for 4.7 (names) and a 4.6 -> 4.7 migration table (names and factors: PSC_ACCZ_P/I/D x 0.1,
PSC_VELXY_IMAX x 0.01, PSC_ACCZ_IMAX x 0.001, the cm -> m speeds and accelerations x 0.01;
P/I/D of the position and velocity loops unchanged). ASSUMPTION (no public source found with the
factors): the attitude-controller limits that QGroundControl also lists as renamed for 4.7
(``ATC_ACCEL_*_MAX`` -> ``ATC_ACC_*_MAX``, ``ANGLE_MAX`` -> ``ATC_ANGLE_MAX``,
``ATC_SLEW_YAW`` -> ``ATC_RATE_WPY_MAX``) are left under their legacy names here; a vehicle that
lacks them reports them as absent in ``params verify`` (a failure, never a silent skip).
"""

from __future__ import annotations

from enum import StrEnum

__all__ = [
    "FAMILY_PROBE",
    "METRIC_RENAMES",
    "ParamFamily",
    "legacy_from_vehicle",
    "vehicle_from_legacy",
    "vehicle_name",
]


class ParamFamily(StrEnum):
    """Which spelling a vehicle's position-controller parameters use."""

    LEGACY = "legacy"
    """ArduPilot up to 4.6: PSC_POSXY_P, PSC_VELXY_*, PSC_ACCZ_* (cm units)."""
    METRIC = "metric"
    """ArduPilot 4.7.0 and later: PSC_NE_*, PSC_D_*, WP_* (m units)."""


_CM = 0.01
"""m per cm (cm/s -> m/s, cm/s^2 -> m/s^2)."""
_ACCZ_GAIN = 0.1
"""PSC_D_ACC_P/I/D per PSC_ACCZ_P/I/D (the migration table's factor)."""
_ACCZ_IMAX = 0.001
"""PSC_D_ACC_IMAX per PSC_ACCZ_IMAX (throttle/1000 -> throttle fraction)."""

METRIC_RENAMES: dict[str, tuple[str, float]] = {
    "PSC_POSXY_P": ("PSC_NE_POS_P", 1.0),
    "PSC_VELXY_P": ("PSC_NE_VEL_P", 1.0),
    "PSC_VELXY_I": ("PSC_NE_VEL_I", 1.0),
    "PSC_VELXY_D": ("PSC_NE_VEL_D", 1.0),
    "PSC_VELXY_IMAX": ("PSC_NE_VEL_IMAX", _CM),
    "PSC_VELXY_FLTE": ("PSC_NE_VEL_FLTE", 1.0),
    "PSC_VELXY_FLTD": ("PSC_NE_VEL_FLTD", 1.0),
    "PSC_POSZ_P": ("PSC_D_POS_P", 1.0),
    "PSC_VELZ_P": ("PSC_D_VEL_P", 1.0),
    "PSC_ACCZ_P": ("PSC_D_ACC_P", _ACCZ_GAIN),
    "PSC_ACCZ_I": ("PSC_D_ACC_I", _ACCZ_GAIN),
    "PSC_ACCZ_D": ("PSC_D_ACC_D", _ACCZ_GAIN),
    "PSC_ACCZ_IMAX": ("PSC_D_ACC_IMAX", _ACCZ_IMAX),
    "PSC_ACCZ_FLTE": ("PSC_D_ACC_FLTE", 1.0),
    "WPNAV_ACCEL": ("WP_ACC", _CM),
    "WPNAV_ACCEL_Z": ("WP_ACC_Z", _CM),
    "WPNAV_SPEED": ("WP_SPD", _CM),
    "WPNAV_SPEED_UP": ("WP_SPD_UP", _CM),
    "WPNAV_SPEED_DN": ("WP_SPD_DN", _CM),
    "LAND_SPEED": ("LAND_SPD_MS", _CM),
}
"""Legacy name -> (ArduPilot 4.7 name, metric value per legacy value)."""

_LEGACY_OF = {metric: (legacy, k) for legacy, (metric, k) in METRIC_RENAMES.items()}

FAMILY_PROBE: dict[ParamFamily, str] = {
    ParamFamily.LEGACY: "PSC_POSXY_P",
    ParamFamily.METRIC: "PSC_NE_POS_P",
}
"""One parameter each family has and the other lacks: read both to tell which the vehicle has."""


def vehicle_name(legacy: str, family: ParamFamily) -> str:
    """Return the vehicle's name of the gain-set field ``legacy`` in ``family``."""
    if family is ParamFamily.METRIC and legacy in METRIC_RENAMES:
        return METRIC_RENAMES[legacy][0]
    return legacy


def vehicle_from_legacy(legacy: str, value: float, family: ParamFamily) -> tuple[str, float]:
    """Return (name, value) on a ``family`` vehicle of the legacy field ``legacy`` = ``value``."""
    if family is ParamFamily.METRIC and legacy in METRIC_RENAMES:
        name, k = METRIC_RENAMES[legacy]
        return name, value * k
    return legacy, value


def legacy_from_vehicle(name: str, value: float) -> tuple[str, float]:
    """Return (legacy name, legacy value) of a vehicle parameter in either family."""
    if name in _LEGACY_OF:
        legacy, k = _LEGACY_OF[name]
        return legacy, value / k
    return name, value
