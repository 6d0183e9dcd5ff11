"""GUIDED attitude targets on the vehicle side: SET_ATTITUDE_TARGET as ArduCopter reads it.

ArduCopter 4.5+ (``GCS_MAVLINK_Copter::handle_message_set_attitude_target``): outside GUIDED
the message is ignored; with the throttle marked ignored, a quaternion that is not of unit
length (+/- 1e-3), or some but not all body rates ignored, GUIDED re-initialises (holds its
position: ``mode_guided.init(true)``); otherwise ``set_angle`` puts GUIDED in its Angle
sub-mode. ``GUID_OPTIONS`` bit 3 (8, "SetAttitudeTarget interprets Thrust As Thrust") makes
``thrust`` the throttle (constrained to -1..1); without it ``thrust`` is a climb rate (0.5
holds the height, 1 climbs at WPNAV_SPEED_UP, 0 descends at WPNAV_SPEED_DN). After
GUID_TIMEOUT without a new target the vehicle levels, keeps its heading and holds zero climb
rate (``ModeGuided::angle_control_run``). Body rates sent with an attitude (all three used)
are a feed-forward in ArduCopter; this vehicle flies the attitude without it.

:func:`attitude_target_from_message` makes that decision; what the vehicle then flies is the
simulator's Angle sub-mode (:mod:`aeroroof.sim.guided_attitude`, through
:meth:`aeroroof.sim.backend.SimAutopilot.send_setpoint`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from enum import Enum

from aeroroof.geometry.rotations import euler_zyx_from_quat
from aeroroof.interfaces import AttitudeTarget
from aeroroof.mavlink.link.ardupilot import GUID_OPTIONS_THRUST_AS_THRUST, mavlink2

__all__ = [
    "GUID_OPTIONS_THRUST_AS_THRUST",
    "AttitudeDecision",
    "AttitudeOutcome",
    "attitude_target_from_message",
]

M = mavlink2
QUAT_UNIT_TOL = 1e-3
"""ArduPilot's ``Quaternion::is_unit_length`` tolerance on |q|."""
_RATES = (
    M.ATTITUDE_TARGET_TYPEMASK_BODY_ROLL_RATE_IGNORE
    | M.ATTITUDE_TARGET_TYPEMASK_BODY_PITCH_RATE_IGNORE
    | M.ATTITUDE_TARGET_TYPEMASK_BODY_YAW_RATE_IGNORE
)


class AttitudeOutcome(str, Enum):
    """What GUIDED does with a SET_ATTITUDE_TARGET."""

    FLY = "fly"
    """Angle sub-mode with the target's attitude and throttle."""
    HOLD = "hold"
    """Invalid input: GUIDED re-initialises and holds its position (``init(true)``)."""
    UNSUPPORTED = "unsupported"
    """Valid for ArduCopter but not simulated here (the reason says what); held as HOLD."""


@dataclass(frozen=True)
class AttitudeDecision:
    """The outcome of one SET_ATTITUDE_TARGET.

    Attributes
    ----------
    outcome : AttitudeOutcome
        Fly it, or hold the position.
    target : AttitudeTarget or None
        With FLY: the attitude (ZYX Euler of V in G, rad) and throttle (0..1).
    reason : str
        Why it is not flown (empty with FLY).
    """

    outcome: AttitudeOutcome
    target: AttitudeTarget | None = None
    reason: str = ""


def attitude_target_from_message(
    msg: mavlink2.MAVLink_set_attitude_target_message, guid_options: int
) -> AttitudeDecision:
    """Decide what GUIDED does with ``msg`` (the caller has checked the mode is GUIDED).

    Parameters
    ----------
    msg
        The message: ``q`` (w, x, y, z) of V in G (NED/FRD), ``thrust``, ``type_mask``.
    guid_options
        The vehicle's GUID_OPTIONS bitmask.

    Returns
    -------
    AttitudeDecision
        FLY with the target, HOLD for input ArduCopter refuses, UNSUPPORTED for the climb-rate
        reading of the thrust (GUID_OPTIONS bit 3 clear), attitude-ignored (body-rate only)
        targets and a negative (reverse) thrust, none of which this vehicle simulates.
    """
    mask = int(msg.type_mask)
    if mask & M.ATTITUDE_TARGET_TYPEMASK_THROTTLE_IGNORE:
        return AttitudeDecision(AttitudeOutcome.HOLD, reason="throttle ignored")
    rates = mask & _RATES
    if rates not in (0, _RATES):
        return AttitudeDecision(AttitudeOutcome.HOLD, reason="some body rates ignored")
    if mask & M.ATTITUDE_TARGET_TYPEMASK_ATTITUDE_IGNORE:
        return AttitudeDecision(AttitudeOutcome.UNSUPPORTED, reason="body-rate-only targets")
    q = [float(c) for c in msg.q]
    thrust = float(msg.thrust)
    if not all(math.isfinite(c) for c in (*q, thrust)):
        return AttitudeDecision(AttitudeOutcome.HOLD, reason="a value is not finite")
    if abs(math.sqrt(sum(c * c for c in q)) - 1.0) > QUAT_UNIT_TOL:
        return AttitudeDecision(AttitudeOutcome.HOLD, reason="quaternion not of unit length")
    if not int(guid_options) & GUID_OPTIONS_THRUST_AS_THRUST:
        return AttitudeDecision(
            AttitudeOutcome.UNSUPPORTED,
            reason=f"GUID_OPTIONS {int(guid_options)} has bit 3 (8) clear: ArduCopter reads the "
            "thrust as a climb rate, which this vehicle does not simulate",
        )
    thrust = min(max(thrust, -1.0), 1.0)  # ArduCopter: constrain_float(thrust, -1, 1)
    if thrust < 0.0:
        return AttitudeDecision(AttitudeOutcome.UNSUPPORTED, reason="reverse thrust")
    yaw, pitch, roll = euler_zyx_from_quat(q)
    return AttitudeDecision(
        AttitudeOutcome.FLY, AttitudeTarget(float(roll), float(pitch), float(yaw), thrust)
    )
