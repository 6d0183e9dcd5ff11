"""ArduPilot flight-mode numbers by vehicle, and which vehicle wrote a DataFlash log.

The mode number in a DataFlash ``MODE`` record (and in a HEARTBEAT's ``custom_mode``) means
a different mode on each ArduPilot vehicle. The tables follow the firmware's mode enums
(``Mode::Number`` in ArduCopter/mode.h, ArduPlane/mode.h, Rover/mode.h and ArduSub/mode.h,
the same numbers as the COPTER_MODE, PLANE_MODE, ROVER_MODE and SUB_MODE enums of MAVLink's
ardupilotmega.xml, plus modes of older releases); names are the enum names, with Plane's
FLY_BY_WIRE_A/B shortened to FBWA/FBWB as the ground stations show them.

The vehicle of a DataFlash log is read from the firmware banner the autopilot writes as a
``MSG`` text at the start of every log ("ArduCopter V4.5.7 (...)", "ArduPlane V4.4.0",
"ArduRover V4.2.3", "ArduSub V4.1.0"; "APM:Copter V3.3" and "APM:Plane V3.5.2" in older
releases) or from ``VER.BU``, the build type (ArduPilot 4.1+: 1 Rover, 2 Copter, 3 Plane,
7 Sub, 13 Heli).
"""

from __future__ import annotations

import re
from enum import Enum

__all__ = [
    "COPTER_MODES",
    "PLANE_MODES",
    "ROVER_MODES",
    "SUB_MODES",
    "Vehicle",
    "ardupilot_mode_name",
    "vehicle_from_banner",
    "vehicle_from_build_type",
]


class Vehicle(str, Enum):
    """ArduPilot vehicle firmware."""

    COPTER = "copter"
    PLANE = "plane"
    ROVER = "rover"
    SUB = "sub"


COPTER_MODES = {
    0: "STABILIZE", 1: "ACRO", 2: "ALT_HOLD", 3: "AUTO", 4: "GUIDED", 5: "LOITER", 6: "RTL",
    7: "CIRCLE", 8: "POSITION", 9: "LAND", 10: "OF_LOITER", 11: "DRIFT", 13: "SPORT",
    14: "FLIP", 15: "AUTOTUNE", 16: "POSHOLD", 17: "BRAKE", 18: "THROW", 19: "AVOID_ADSB",
    20: "GUIDED_NOGPS", 21: "SMART_RTL", 22: "FLOWHOLD", 23: "FOLLOW", 24: "ZIGZAG", 25: "SYSTEMID",
    26: "AUTOROTATE", 27: "AUTO_RTL", 28: "TURTLE",
}  # fmt: skip
"""ArduCopter (and heli) mode numbers; 8 POSITION and 10 OF_LOITER only in Copter 3.2 and
earlier."""
PLANE_MODES = {
    0: "MANUAL", 1: "CIRCLE", 2: "STABILIZE", 3: "TRAINING", 4: "ACRO", 5: "FBWA",
    6: "FBWB", 7: "CRUISE", 8: "AUTOTUNE", 10: "AUTO", 11: "RTL", 12: "LOITER",
    13: "TAKEOFF", 14: "AVOID_ADSB", 15: "GUIDED", 16: "INITIALISING", 17: "QSTABILIZE",
    18: "QHOVER", 19: "QLOITER", 20: "QLAND", 21: "QRTL", 22: "QAUTOTUNE", 23: "QACRO",
    24: "THERMAL", 25: "LOITER_ALT_QLAND", 26: "AUTOLAND",
}  # fmt: skip
"""ArduPlane (and QuadPlane) mode numbers."""
ROVER_MODES = {
    0: "MANUAL", 1: "ACRO", 2: "LEARNING", 3: "STEERING", 4: "HOLD", 5: "LOITER",
    6: "FOLLOW", 7: "SIMPLE", 8: "DOCK", 9: "CIRCLE", 10: "AUTO", 11: "RTL", 12: "SMART_RTL",
    15: "GUIDED", 16: "INITIALISING",
}  # fmt: skip
"""Rover (and boat) mode numbers; 2 LEARNING only in Rover 3.x and earlier."""
SUB_MODES = {
    0: "STABILIZE", 1: "ACRO", 2: "ALT_HOLD", 3: "AUTO", 4: "GUIDED", 7: "CIRCLE",
    9: "SURFACE", 16: "POSHOLD", 19: "MANUAL", 20: "MOTOR_DETECT", 21: "SURFTRAK",
}  # fmt: skip
"""ArduSub mode numbers."""
_TABLES = {Vehicle.COPTER: COPTER_MODES, Vehicle.PLANE: PLANE_MODES,
           Vehicle.ROVER: ROVER_MODES, Vehicle.SUB: SUB_MODES}  # fmt: skip
_BANNER = re.compile(r"\b(?:Ardu|APM:)(Copter|Heli|Plane|Rover|Sub)\b", re.IGNORECASE)
_BANNER_VEHICLE = {"copter": Vehicle.COPTER, "heli": Vehicle.COPTER, "plane": Vehicle.PLANE,
                   "rover": Vehicle.ROVER, "sub": Vehicle.SUB}  # fmt: skip
_BUILD_TYPES = {1: Vehicle.ROVER, 2: Vehicle.COPTER, 3: Vehicle.PLANE, 7: Vehicle.SUB,
                13: Vehicle.COPTER}  # fmt: skip


def vehicle_from_banner(text: str) -> Vehicle | None:
    """Find the vehicle a firmware banner such as ``"ArduPlane V4.4.0 (a1b2c3d4)"`` names.

    Parameters
    ----------
    text : str
        A DataFlash ``MSG`` or MAVLink STATUSTEXT text.

    Returns
    -------
    Vehicle or None
        None when the text is not a firmware banner.
    """
    m = _BANNER.search(text)
    return _BANNER_VEHICLE[m.group(1).lower()] if m else None


def vehicle_from_build_type(build_type: int) -> Vehicle | None:
    """Map a DataFlash ``VER.BU`` build type to its vehicle.

    Parameters
    ----------
    build_type : int
        ArduPilot's APM_BUILD type (1 Rover, 2 Copter, 3 Plane, 7 Sub, 13 Heli).

    Returns
    -------
    Vehicle or None
        None for builds without flight modes here (tracker, periph, blimp, ...).
    """
    return _BUILD_TYPES.get(int(build_type))


def ardupilot_mode_name(vehicle: Vehicle | None, num: int) -> str:
    """Name ArduPilot mode ``num`` of ``vehicle``.

    Parameters
    ----------
    vehicle : Vehicle or None
        The vehicle firmware; None when the log does not say.
    num : int
        The mode number.

    Returns
    -------
    str
        The mode name, or ``MODE_<num>`` for a number the vehicle has no mode for or an
        unknown vehicle.
    """
    table = _TABLES.get(vehicle) if vehicle is not None else None
    return table.get(int(num), f"MODE_{int(num)}") if table else f"MODE_{int(num)}"
