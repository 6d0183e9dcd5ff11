"""What the GCS sends: COMMAND_LONG and its ACKs, GUIDED setpoints and motion-capture poses.

The message builders are plain functions of their inputs; :class:`CommandAcks` is where the
receive thread leaves COMMAND_ACK results for a sender waiting on them.
"""

from __future__ import annotations

import math
import threading
import time

import numpy as np

from aeroroof.geometry.rotations import quat_from_euler_zyx
from aeroroof.interfaces import AttitudeTarget, Setpoint
from aeroroof.mavlink.ground.config import MocapMessage
from aeroroof.mavlink.link.ardupilot import POS_VEL_ACC_YAW_MASK, mavlink2
from aeroroof.units import MS_PER_S, US_PER_S

__all__ = [
    "ATTITUDE_THRUST_MASK",
    "CommandAcks",
    "attitude_target_message",
    "command_long_message",
    "mocap_message",
    "setpoint_due",
    "setpoint_message",
]

_COMMAND_LONG_PARAMS = 7
_COVARIANCE_LEN = 21
"""Length of the upper-right covariance triangle in ODOMETRY / VISION_POSITION_ESTIMATE."""
ATTITUDE_THRUST_MASK = (
    mavlink2.ATTITUDE_TARGET_TYPEMASK_BODY_ROLL_RATE_IGNORE
    | mavlink2.ATTITUDE_TARGET_TYPEMASK_BODY_PITCH_RATE_IGNORE
    | mavlink2.ATTITUDE_TARGET_TYPEMASK_BODY_YAW_RATE_IGNORE
)
"""SET_ATTITUDE_TARGET type_mask of the thrust press: attitude and thrust used, the three body
rates ignored (all three, as ArduCopter requires: some but not all ignored is refused)."""
_SETPOINT_SLOT_SLACK_S = 0.5 / MS_PER_S
"""Half a time_boot_ms tick: a setpoint slot counts as due despite millisecond rounding (s)."""


class CommandAcks:
    """COMMAND_ACK results by command id, shared with the receive thread.

    Parameters
    ----------
    lock
        The autopilot's condition; :meth:`record` is called with it held and notifies it.
    """

    def __init__(self, lock: threading.Condition) -> None:
        self._lock = lock
        self._results: dict[int, int] = {}

    def clear(self, command: int) -> None:
        """Forget an earlier ACK of ``command`` before (re)sending it."""
        with self._lock:
            self._results.pop(command, None)

    def record(self, command: int, result: int) -> None:
        """Store a COMMAND_ACK (the caller holds the lock and notifies waiters)."""
        self._results[command] = result

    def wait(self, command: int, timeout_s: float) -> int | None:
        """Wait up to ``timeout_s`` (s, wall) for the ACK of ``command``; its MAV_RESULT or None."""
        deadline = time.monotonic() + timeout_s
        with self._lock:
            while command not in self._results:
                left = deadline - time.monotonic()
                if left <= 0:
                    break
                self._lock.wait(left)
            return self._results.get(command)


def command_long_message(
    target_system: int, target_component: int, command: int, *params: float, confirmation: int = 0
) -> mavlink2.MAVLink_message:
    """COMMAND_LONG with ``params`` as param1.. (the rest zero)."""
    p = [float(x) for x in params] + [0.0] * (_COMMAND_LONG_PARAMS - len(params))
    return mavlink2.MAVLink_command_long_message(
        target_system, target_component, command, confirmation, *p
    )


def setpoint_due(t: float, last_t: float, setpoint_hz: float) -> bool:
    """Whether the ``setpoint_hz`` slot after ``last_t`` has come at vehicle time ``t`` (s)."""
    return t - last_t >= 1.0 / setpoint_hz - _SETPOINT_SLOT_SLACK_S


def setpoint_message(
    t: float, target_system: int, target_component: int, sp: Setpoint
) -> mavlink2.MAVLink_message:
    """SET_POSITION_TARGET_LOCAL_NED (position, velocity, acceleration, yaw) for vehicle time ``t``.

    time_boot_ms is the vehicle time (s) the target is for, so a vehicle can advance it by
    ``v dt + a dt^2 / 2`` from that instant.
    """
    p, v, a = (np.asarray(x, float) for x in (sp.p_G, sp.v_G, sp.a_G))
    return mavlink2.MAVLink_set_position_target_local_ned_message(
        round(t * MS_PER_S),
        target_system,
        target_component,
        mavlink2.MAV_FRAME_LOCAL_NED,
        POS_VEL_ACC_YAW_MASK,
        *(float(x) for x in p),
        *(float(x) for x in v),
        *(float(x) for x in a),
        float(sp.yaw),
        0.0,
    )


def attitude_target_message(
    t: float, target_system: int, target_component: int, att: AttitudeTarget
) -> mavlink2.MAVLink_message:
    """SET_ATTITUDE_TARGET (attitude and thrust, body rates ignored) for vehicle time ``t`` (s).

    MAVLink common.xml: ``q`` is the attitude of the body (FRD, V) in the local NED frame (G),
    scalar first (w, x, y, z); ``thrust`` is the collective thrust normalised to 0..1.
    ArduCopter (``GCS_MAVLINK_Copter::handle_message_set_attitude_target``, 4.5+) flies it in
    GUIDED's Angle sub-mode; with GUID_OPTIONS bit 3 (8) it takes ``thrust`` as the throttle,
    without it as a climb rate (0.5 = hold height), so the vehicle must have bit 3 set
    (:mod:`aeroroof.mavlink.ground.preflight` checks it).

    Parameters
    ----------
    t
        Vehicle time the target is for (s), sent as time_boot_ms.
    target_system, target_component
        The autopilot.
    att
        Attitude (ZYX Euler angles of V in G, rad) and throttle (0..1).
    """
    q = [float(c) for c in quat_from_euler_zyx(att.yaw, att.pitch, att.roll)]
    return mavlink2.MAVLink_set_attitude_target_message(
        round(t * MS_PER_S),
        target_system,
        target_component,
        ATTITUDE_THRUST_MASK,
        q,
        0.0,
        0.0,
        0.0,
        float(att.thrust),
    )


def mocap_message(
    kind: MocapMessage,
    t_s: float,
    p_G: np.ndarray,
    euler: np.ndarray,
    v_G: np.ndarray | None = None,
) -> mavlink2.MAVLink_message:
    """Build a motion-capture pose as ODOMETRY or VISION_POSITION_ESTIMATE (covariances unknown).

    Parameters
    ----------
    kind
        Which message the EKF is set up to read.
    t_s
        Capture time (s, any monotonic clock; sent in microseconds).
    p_G : ndarray, shape (3,)
        Position in G, NED (m).
    euler : ndarray, shape (3,)
        ZYX Euler angles (yaw, pitch, roll) of V in G (rad).
    v_G : ndarray, shape (3,), optional
        Velocity in G, NED (m/s); ODOMETRY only (NaN when not given).
    """
    usec = int(t_s * US_PER_S)
    yaw, pitch, roll = (float(x) for x in euler)
    x, y, z = (float(c) for c in p_G)
    if kind is MocapMessage.VISION_POSITION_ESTIMATE:
        return mavlink2.MAVLink_vision_position_estimate_message(
            usec, x, y, z, roll, pitch, yaw, [math.nan] * _COVARIANCE_LEN, 0
        )
    q = [float(c) for c in quat_from_euler_zyx(yaw, pitch, roll)]
    v = [math.nan] * 3 if v_G is None else [float(c) for c in v_G]
    return mavlink2.MAVLink_odometry_message(
        usec,
        mavlink2.MAV_FRAME_LOCAL_FRD,
        mavlink2.MAV_FRAME_BODY_FRD,
        x,
        y,
        z,
        q,
        *v,
        math.nan,
        math.nan,
        math.nan,
        [math.nan] * _COVARIANCE_LEN,
        [math.nan] * _COVARIANCE_LEN,
        0,
        mavlink2.MAV_ESTIMATOR_TYPE_VISION,
        0,
    )
