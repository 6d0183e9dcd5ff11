"""Telemetry the GCS keeps from the vehicle, and how it becomes a :class:`VehicleState`.

:class:`Telemetry` is the state container that
:class:`~aeroroof.mavlink.ground.autopilot.MavlinkAutopilot` fills from its receive thread;
:func:`decode_telemetry` updates it from one message and :func:`vehicle_state_from_telemetry`
turns it into what the executive reads. The stream ids are what the GCS asks the vehicle for
(MAV_CMD_SET_MESSAGE_INTERVAL).
"""

from __future__ import annotations

import math
from collections.abc import Iterator
from dataclasses import dataclass, field

import numpy as np

from aeroroof.interfaces import FlightMode, VehicleState
from aeroroof.mavlink.ground.config import GcsConfig
from aeroroof.mavlink.link.ardupilot import CRASH_STATUSTEXT, flight_mode_from_number, mavlink2
from aeroroof.units import MS_PER_S, PERCENT

__all__ = [
    "EKF_POSITION_OK",
    "STATUS_IDS",
    "TELEMETRY_IDS",
    "Telemetry",
    "decode_telemetry",
    "named_value_name",
    "stream_rates_hz",
    "vehicle_state_from_telemetry",
]

_UNKNOWN_BATTERY = -1
_BATTERY_MESSAGES = (mavlink2.MAVLink_sys_status_message, mavlink2.MAVLink_battery_status_message)
"""The messages whose battery_remaining (%, -1 unknown) gives the battery fraction."""
EKF_POSITION_OK = mavlink2.EKF_ATTITUDE | mavlink2.EKF_VELOCITY_HORIZ | mavlink2.EKF_POS_HORIZ_REL
"""EKF_STATUS_REPORT flags that must all be set for a usable position estimate."""
TELEMETRY_IDS = (
    mavlink2.MAVLINK_MSG_ID_LOCAL_POSITION_NED,
    mavlink2.MAVLINK_MSG_ID_ATTITUDE,
)
"""Streams requested at ``GcsConfig.telemetry_hz``."""
STATUS_IDS = (
    mavlink2.MAVLINK_MSG_ID_SYS_STATUS,
    mavlink2.MAVLINK_MSG_ID_BATTERY_STATUS,
    mavlink2.MAVLINK_MSG_ID_EXTENDED_SYS_STATE,
    mavlink2.MAVLINK_MSG_ID_EKF_STATUS_REPORT,
    mavlink2.MAVLINK_MSG_ID_SYSTEM_TIME,
)
"""Streams requested at ``GcsConfig.status_hz``."""


def stream_rates_hz(cfg: GcsConfig) -> Iterator[tuple[int, float]]:
    """(message id, rate (Hz)) of every stream the GCS requests."""
    for ids, hz in ((TELEMETRY_IDS, cfg.telemetry_hz), (STATUS_IDS, cfg.status_hz)):
        for msg_id in ids:
            yield msg_id, hz


@dataclass
class Telemetry:
    """Latest values from the vehicle (guarded by the autopilot's lock).

    Attributes
    ----------
    p_G, v_G : ndarray, shape (3,)
        Position (m) and velocity (m/s) in G, NED, from LOCAL_POSITION_NED.
    euler : ndarray, shape (3,)
        ZYX Euler angles (yaw, pitch, roll) of V in G (rad), from ATTITUDE.
    omega_V : ndarray, shape (3,)
        Body rates in V (rad/s), from ATTITUDE.
    pos_t : float
        Vehicle time of the last LOCAL_POSITION_NED (s).
    armed, custom_mode
        From the last vehicle HEARTBEAT.
    landed_state, ekf_flags, battery_fraction
        From EXTENDED_SYS_STATE, EKF_STATUS_REPORT (None: never received) and
        SYS_STATUS/BATTERY_STATUS (0..1).
    last_hb_wall, last_pos_wall, last_msg_wall : float
        ``time.monotonic()`` of the last HEARTBEAT, LOCAL_POSITION_NED and any message (s).
    crashed : bool
        The vehicle said its crash check disarmed it (a STATUSTEXT starting with
        :data:`~aeroroof.mavlink.link.ardupilot.CRASH_STATUSTEXT`); latched.
    """

    p_G: np.ndarray = field(default_factory=lambda: np.zeros(3))
    v_G: np.ndarray = field(default_factory=lambda: np.zeros(3))
    euler: np.ndarray = field(default_factory=lambda: np.zeros(3))
    omega_V: np.ndarray = field(default_factory=lambda: np.zeros(3))
    pos_t: float = -math.inf
    armed: bool = False
    custom_mode: int = 0
    landed_state: int = mavlink2.MAV_LANDED_STATE_UNDEFINED
    ekf_flags: int | None = None
    battery_fraction: float = 1.0
    last_hb_wall: float = -math.inf
    last_pos_wall: float = -math.inf
    last_msg_wall: float = -math.inf
    crashed: bool = False


def decode_telemetry(t: Telemetry, msg: mavlink2.MAVLink_message, now: float) -> None:
    """Update ``t`` from one message of the target vehicle received at wall time ``now`` (s).

    Messages that carry no telemetry (COMMAND_ACK, NAMED_VALUE_INT, ...) leave it unchanged.
    """
    if isinstance(msg, mavlink2.MAVLink_heartbeat_message):
        t.last_hb_wall = now
        t.armed = bool(msg.base_mode & mavlink2.MAV_MODE_FLAG_SAFETY_ARMED)
        t.custom_mode = int(msg.custom_mode)
    elif isinstance(msg, mavlink2.MAVLink_local_position_ned_message):
        t.p_G = np.array([msg.x, msg.y, msg.z])
        t.v_G = np.array([msg.vx, msg.vy, msg.vz])
        t.pos_t = msg.time_boot_ms / MS_PER_S
        t.last_pos_wall = now
    elif isinstance(msg, mavlink2.MAVLink_attitude_message):
        t.euler = np.array([msg.yaw, msg.pitch, msg.roll])
        t.omega_V = np.array([msg.rollspeed, msg.pitchspeed, msg.yawspeed])
    elif isinstance(msg, mavlink2.MAVLink_extended_sys_state_message):
        t.landed_state = int(msg.landed_state)
    elif isinstance(msg, mavlink2.MAVLink_ekf_status_report_message):
        t.ekf_flags = int(msg.flags)
    elif isinstance(msg, _BATTERY_MESSAGES) and msg.battery_remaining != _UNKNOWN_BATTERY:
        t.battery_fraction = msg.battery_remaining / PERCENT
    elif isinstance(msg, mavlink2.MAVLink_statustext_message):
        text = msg.text.decode("ascii", "replace") if isinstance(msg.text, bytes) else msg.text
        if text.startswith(CRASH_STATUSTEXT):
            t.crashed = True


def vehicle_state_from_telemetry(
    t: Telemetry, now: float, link_timeout_s: float, link_lost: bool
) -> VehicleState:
    """Build the executive's view of ``t`` at wall time ``now`` (s).

    The position is healthy only while LOCAL_POSITION_NED is fresher than ``link_timeout_s``,
    the EKF reports a position (or never said otherwise) and no link loss is latched. Modes
    outside :class:`FlightMode` (ALT_HOLD, AUTO, ...) are reported as STABILIZE, a
    pilot-controlled mode, so the executive treats them as "not GUIDED".
    """
    fresh = now - t.last_pos_wall <= link_timeout_s
    ekf_ok = t.ekf_flags is None or (t.ekf_flags & EKF_POSITION_OK) == EKF_POSITION_OK
    landed = t.landed_state in (
        mavlink2.MAV_LANDED_STATE_ON_GROUND,
        mavlink2.MAV_LANDED_STATE_UNDEFINED,
    )
    return VehicleState(
        t=t.pos_t,
        p_G=t.p_G.copy(),
        v_G=t.v_G.copy(),
        euler=t.euler.copy(),
        omega_V=t.omega_V.copy(),
        armed=t.armed,
        landed=landed,
        position_healthy=bool(fresh and ekf_ok and not link_lost),
        battery_fraction=t.battery_fraction,
        mode=flight_mode_from_number(t.custom_mode) or FlightMode.STABILIZE,
        crashed=t.crashed,
    )


def named_value_name(
    msg: mavlink2.MAVLink_named_value_int_message | mavlink2.MAVLink_named_value_float_message,
) -> str:
    """Return the name of a NAMED_VALUE_INT or _FLOAT as text, without its NUL padding."""
    name = msg.name
    if isinstance(name, bytes):
        name = name.decode("ascii", "replace")
    return name.rstrip("\x00")
