"""Parameters of the ground-station side of a MAVLink link (:class:`MavlinkAutopilot`).

Link timing (timeouts, heartbeat, brake hold after a link loss) is wall time: a lost link
stops the vehicle's clock from reaching us. Stream and setpoint rates are on the vehicle
clock (time_boot_ms), as ArduPilot schedules them.
"""

from __future__ import annotations

from enum import Enum

from pydantic import Field

from aeroroof.config.base import Frozen
from aeroroof.mavlink.link.ardupilot import GCS_COMPONENT_ID, GCS_SYSTEM_ID

__all__ = ["GcsConfig", "LinkLossAction", "MocapMessage"]

MAX_SETPOINT_HZ = 50.0
"""Highest setpoint stream rate (Hz): ArduPilot's GUIDED input is not faster."""


class LinkLossAction(str, Enum):
    """Mode commanded after BRAKE when the link is lost."""

    RTL = "RTL"
    LAND = "LAND"


class MocapMessage(str, Enum):
    """How motion-capture poses are forwarded to the autopilot's EKF."""

    ODOMETRY = "ODOMETRY"
    VISION_POSITION_ESTIMATE = "VISION_POSITION_ESTIMATE"


class GcsConfig(Frozen):
    """How the executive's MAVLink backend talks to the vehicle."""

    system_id: int = Field(
        GCS_SYSTEM_ID, ge=1, le=255, description="our system id (ArduPilot's SYSID_MYGCS)"
    )
    component_id: int = Field(GCS_COMPONENT_ID, ge=0, le=255, description="our component id")
    target_system: int | None = Field(
        None, ge=1, le=255, description="vehicle system id; null: the first autopilot heard"
    )
    setpoint_hz: float = Field(
        20.0, gt=0.0, le=MAX_SETPOINT_HZ, description="SET_POSITION_TARGET stream rate (Hz)"
    )
    telemetry_hz: float = Field(
        50.0, gt=0.0, le=400.0, description="LOCAL_POSITION_NED and ATTITUDE rate requested (Hz)"
    )
    status_hz: float = Field(
        2.0,
        gt=0.0,
        le=50.0,
        description="SYS_STATUS, BATTERY_STATUS, EXTENDED_SYS_STATE, EKF_STATUS_REPORT (Hz)",
    )
    heartbeat_hz: float = Field(
        2.0,
        gt=0.0,
        le=10.0,
        description="our HEARTBEAT rate (Hz, on the faster of wall and vehicle clock): 2 Hz so "
        "that the FS_GCS_TIMEOUT of 2 s the vehicle script's INSTALL.md sets survives one lost "
        "heartbeat (a GCS's usual 1 Hz would trip it)",
    )
    connect_timeout_s: float = Field(
        30.0, gt=0.0, le=600.0, description="wait this long for the vehicle (s, wall)"
    )
    link_timeout_s: float = Field(
        1.5,
        gt=0.0,
        le=60.0,
        description="no HEARTBEAT or no LOCAL_POSITION_NED for this long is a link loss (s, wall)",
    )
    link_loss_action: LinkLossAction = Field(
        LinkLossAction.RTL, description="after BRAKE on link loss: RTL or LAND"
    )
    brake_s: float = Field(
        1.0, ge=0.0, le=30.0, description="BRAKE this long before the link-loss action (s, wall)"
    )
    command_timeout_s: float = Field(
        1.0, gt=0.0, le=30.0, description="wait this long for a COMMAND_ACK (s, wall)"
    )
    command_retries: int = Field(3, ge=1, le=20, description="COMMAND_LONG attempts")
    arm_confirm_timeout_s: float = Field(
        3.0, gt=0.0, le=60.0, description="after an accepted arm, wait for the armed flag (s)"
    )
    require_signed: bool = Field(
        False, description="with a signing key: drop unsigned telemetry (signed links only)"
    )
    rate_window_s: float = Field(
        2.0, gt=0.0, le=60.0, description="window for the vehicle-clock / wall-clock rate (s)"
    )
    mocap_message: MocapMessage = Field(
        MocapMessage.ODOMETRY, description="message used by send_mocap_pose"
    )
