"""GUIDED targets on the vehicle side, advanced between messages as ArduPilot Copter does.

A SET_POSITION_TARGET_LOCAL_NED becomes a :class:`GuidedTarget` referred to the message's
time_boot_ms when that lies within GUID_TIMEOUT in the past (else to its arrival). Until
GUID_TIMEOUT has passed the target runs on (``p + v dt + a dt^2 / 2``, ``v + a dt``); after it
the velocity and acceleration are zeroed and the vehicle holds the advanced position.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from aeroroof.interfaces import FlightMode, Setpoint, VehicleState
from aeroroof.mavlink.link.ardupilot import mavlink2
from aeroroof.units import MS_PER_S

__all__ = ["GuidedTarget", "advance_guided", "guided_target_from_message"]

_POS_IGNORED = 0b111
_VEL_IGNORED = 0b111000
_ACC_IGNORED = 0b111000000
"""POSITION_TARGET_TYPEMASK bits that mark the position, velocity, acceleration unused."""


@dataclass
class GuidedTarget:
    """The last GUIDED target and the vehicle time it refers to.

    Attributes
    ----------
    p, v, a : ndarray, shape (3,)
        Position (m), velocity (m/s) and acceleration (m/s^2) in G, NED.
    yaw : float
        Yaw (rad).
    t_ref : float
        Vehicle time the target is for (s).
    """

    p: np.ndarray
    v: np.ndarray
    a: np.ndarray
    yaw: float
    t_ref: float


def guided_target_from_message(
    msg: mavlink2.MAVLink_set_position_target_local_ned_message,
    st: VehicleState,
    t: float,
    guid_timeout_s: float,
) -> GuidedTarget | None:
    """Build the GUIDED target of a SET_POSITION_TARGET_LOCAL_NED.

    Ignored fields (``type_mask``) come from the vehicle state ``st`` (position, yaw) or are
    zero (velocity, acceleration).

    Parameters
    ----------
    msg
        The message: position (m), velocity (m/s) and acceleration (m/s^2) in G, NED, yaw
        (rad), and the vehicle time the target is for (time_boot_ms).
    st
        The vehicle state when it arrived (its estimate).
    t
        Vehicle time of arrival (s).
    guid_timeout_s
        GUID_TIMEOUT (s): a time_boot_ms older than this (or in the future) is replaced by
        ``t``.

    Returns
    -------
    GuidedTarget or None
        None when the vehicle is not in GUIDED, the frame is not LOCAL_NED or a value is not
        finite.
    """
    if st.mode is not FlightMode.GUIDED or msg.coordinate_frame != mavlink2.MAV_FRAME_LOCAL_NED:
        return None
    mask = int(msg.type_mask)
    pos_ignored = mask & _POS_IGNORED == _POS_IGNORED
    p = st.p_G.copy() if pos_ignored else np.array([msg.x, msg.y, msg.z], float)
    v = np.zeros(3) if mask & _VEL_IGNORED == _VEL_IGNORED else np.array([msg.vx, msg.vy, msg.vz])
    a = (
        np.zeros(3)
        if mask & _ACC_IGNORED == _ACC_IGNORED
        else np.array([msg.afx, msg.afy, msg.afz])
    )
    yaw_ignored = bool(mask & mavlink2.POSITION_TARGET_TYPEMASK_YAW_IGNORE)
    yaw = float(st.euler[0]) if yaw_ignored else float(msg.yaw)
    if not all(math.isfinite(x) for x in (*p, *v, *a, yaw)):
        return None
    t_msg = msg.time_boot_ms / MS_PER_S
    t_ref = t_msg if t - guid_timeout_s <= t_msg <= t else t
    return GuidedTarget(p, v.astype(float), a.astype(float), yaw, t_ref)


def advance_guided(g: GuidedTarget, t: float, guid_timeout_s: float) -> Setpoint:
    """Advance ``g`` to vehicle time ``t`` (s); after GUID_TIMEOUT hold the advanced position."""
    dt = t - g.t_ref
    if dt > guid_timeout_s:
        # ArduPilot zeroes the velocity and acceleration targets after GUID_TIMEOUT.
        timeout = guid_timeout_s
        p = g.p + g.v * timeout + 0.5 * g.a * timeout**2
        return Setpoint(p, np.zeros(3), np.zeros(3), g.yaw)
    return Setpoint(g.p + g.v * dt + 0.5 * g.a * dt**2, g.v + g.a * dt, g.a, g.yaw)
