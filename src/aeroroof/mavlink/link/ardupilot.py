"""ArduPilot Copter's MAVLink vocabulary in one place: dialect, modes, masks, named values.

Everything that talks MAVLink imports the dialect from here, so the choice of
``ardupilotmega`` (MAVLink 2) is made once. The nailer's limit switch, relay state and fire
counter come from the vehicle script ``nail_interlock.lua`` as NAMED_VALUE_FLOAT
(:class:`~aeroroof.vehicle_script.protocol.NailReport`; :class:`NailerValue` names the first
three); the relay is the script's, commanded with MAV_CMD_DO_SEND_SCRIPT_MESSAGE.
"""

from __future__ import annotations

from enum import Enum

from pymavlink.dialects.v20 import ardupilotmega as mavlink2

from aeroroof.interfaces import FlightMode

__all__ = [
    "ARMABLE_MODES",
    "CRASH_STATUSTEXT",
    "GCS_COMPONENT_ID",
    "GCS_SYSTEM_ID",
    "GUID_OPTIONS_THRUST_AS_THRUST",
    "NailerValue",
    "POS_VEL_ACC_YAW_MASK",
    "VEHICLE_COMPONENT_ID",
    "VEHICLE_SYSTEM_ID",
    "flight_mode_from_number",
    "mavlink2",
]

GUID_OPTIONS_THRUST_AS_THRUST = 8
"""GUID_OPTIONS bit 3 (ArduCopter 4.5+, ``ModeGuided::Option::SetAttitudeTarget_ThrustAsThrust``):
SET_ATTITUDE_TARGET's thrust is thrust; clear (the default), it is a climb rate."""
GCS_SYSTEM_ID = 255
"""System id of a ground station (ArduPilot's SYSID_MYGCS default)."""
GCS_COMPONENT_ID = mavlink2.MAV_COMP_ID_MISSIONPLANNER
"""Component id of the ground station (190)."""
VEHICLE_SYSTEM_ID = 1
"""System id of the vehicle (SYSID_THISMAV default)."""
VEHICLE_COMPONENT_ID = mavlink2.MAV_COMP_ID_AUTOPILOT1
"""Component id of the autopilot (1)."""

POS_VEL_ACC_YAW_MASK = mavlink2.POSITION_TARGET_TYPEMASK_YAW_RATE_IGNORE
"""SET_POSITION_TARGET_LOCAL_NED type_mask using position, velocity, acceleration and yaw:
only the yaw-rate bit (11) is set; the force bit (9) is clear, so ``af*`` are accelerations."""

ARMABLE_MODES = frozenset({FlightMode.STABILIZE, FlightMode.GUIDED, FlightMode.LOITER})
"""Modes in which Copter allows arming (not RTL, LAND or BRAKE)."""

CRASH_STATUSTEXT = "Crash: Disarming"
"""How ArduCopter's crash check (ArduCopter/crash_check.cpp) starts the STATUSTEXT it sends when
it disarms a crashed vehicle in flight (newer versions append the angle error and the
acceleration); a GCS that sees it knows the vehicle crashed."""

_BY_NUMBER = {m.ardupilot_number: m for m in FlightMode}


def flight_mode_from_number(custom_mode: int) -> FlightMode | None:
    """Return the :class:`FlightMode` of an ArduCopter custom_mode number (None: not ours)."""
    return _BY_NUMBER.get(int(custom_mode))


class NailerValue(str, Enum):
    """NAMED_VALUE_INT names (at most 10 characters) the vehicle reports for the nailer."""

    SWITCH = "NAILSW"
    """Tooltip limit switch, 1 pressed (debounced)."""
    RELAY = "NAILRLY"
    """Trigger relay, 1 closed."""
    FIRES = "NAILFIRE"
    """Fires since boot (counter)."""
