"""The simulated GUIDED command path: setpoints and telemetry over a MAVLink link.

``sim.command`` of a mission file. Off by default: the executive's setpoints then reach the
controller in-process at once and it reads the estimate directly (the ``ideal`` world). On,
the ground station streams the executive's latest setpoint as SET_POSITION_TARGET_LOCAL_NED at
``stream_hz``; each message leaves late by a random send jitter, is lost with
``loss_probability`` and otherwise arrives after a latency drawn per message from a shifted
gamma distribution (minimum, mean, standard deviation); the link is a FIFO (no reordering: a
late message delays the ones behind it, as 802.11 retries and a serial UART do). The vehicle
applies each arrival as ArduCopter's GUIDED does (advanced every tick, GUID_TIMEOUT; see
:mod:`aeroroof.guidance.guided_target`). The executive's telemetry comes back the same way at
``telemetry_hz``.

Figures: ``reference/realism.md`` sec. 2 (GUID_TIMEOUT, 10-50 Hz setpoint streams).
"""

from __future__ import annotations

from enum import StrEnum

from pydantic import Field, model_validator

from aeroroof.config.base import Frozen

__all__ = ["CommandConfig", "TargetTime"]


class TargetTime(StrEnum):
    """Which instant a received GUIDED target is referred to (where it is advanced from)."""

    ARRIVAL = "arrival"
    """When the vehicle handles the message: ArduCopter (``update_time_ms = millis()``)."""
    MESSAGE = "message"
    """The message's time_boot_ms (the executive tick it was made for) when that lies within
    GUID_TIMEOUT in the past, else the arrival: the aeroroof SITL vehicle's extension."""


class CommandConfig(Frozen):
    """Setpoint uplink and telemetry downlink between the executive and the autopilot."""

    enabled: bool = Field(
        False,
        description="model the link; false: setpoints and state pass in-process at once (today)",
    )
    vehicle_script: bool = Field(
        False,
        description="run the vehicle-side interlock nail_interlock.lua (lupa) in simulated "
        "flights: the executive's relay commands travel as the script protocol (sequence "
        "numbers, 10 Hz ENABLE) and the script owns the relay, as on a real ArduPilot 4.5+; "
        "false: the executive drives the simulated relay directly (the ideal world)",
    )
    stream_hz: float = Field(
        20.0,
        gt=0.0,
        le=400.0,
        description="SET_POSITION_TARGET_LOCAL_NED stream rate of the ground station (Hz); "
        "default: aeroroof fly's setpoint_hz; 10-50 Hz is typical (realism.md sec. 2). A slot "
        "with no setpoint new since the last message sends nothing",
    )
    send_jitter_s: float = Field(
        0.001,
        ge=0.0,
        le=0.1,
        description="mean lateness of a send after its nominal slot (s), exponential: a "
        "user-space loop on a non-real-time OS wakes late, never early (engineering "
        "assumption, about 1 ms on Linux); the slots stay on the nominal grid",
    )
    latency_min_s: float = Field(
        0.0015,
        ge=0.0,
        le=1.0,
        description="smallest one-way latency (s): radio air time, router forwarding and the "
        "UART to the flight controller (a 65-byte MAVLink2 frame at 921600 baud is 0.7 ms)",
    )
    latency_mean_s: float = Field(
        0.005,
        ge=0.0,
        le=1.0,
        description="mean one-way latency (s), to the vehicle's receive buffer (handled at the "
        "next controller tick)",
    )
    latency_std_s: float = Field(
        0.003,
        ge=0.0,
        le=1.0,
        description="standard deviation of the one-way latency (s); the part above the minimum "
        "is gamma-distributed (skewed, a tail of retries); 0: constant latency = the mean",
    )
    loss_probability: float = Field(
        0.0,
        ge=0.0,
        lt=1.0,
        description="probability that a message is lost, independently per message (-)",
    )
    guid_timeout_s: float = Field(
        3.0,
        ge=0.1,
        le=5.0,
        description="GUID_TIMEOUT (s): after this long without a target, velocity and "
        "acceleration are zeroed and the advanced position held; ArduCopter default 3 s, range "
        "0.1-5 s (realism.md sec. 2)",
    )
    target_time: TargetTime = Field(
        TargetTime.ARRIVAL,
        description="instant a received target is advanced from: arrival (ArduCopter) or the "
        "message's time_boot_ms (aeroroof SITL vehicle)",
    )
    telemetry: bool = Field(
        True,
        description="the executive reads position, velocity, attitude and rates from "
        "LOCAL_POSITION_NED / ATTITUDE delayed over the link (modes, arming, health and battery "
        "stay current); false: it reads the estimate directly",
    )
    telemetry_hz: float = Field(
        50.0,
        gt=0.0,
        le=400.0,
        description="LOCAL_POSITION_NED / ATTITUDE rate (Hz), sent from the vehicle's 400 Hz "
        "loop; default: what aeroroof fly requests (telemetry_hz)",
    )

    @model_validator(mode="after")
    def _check_latency(self) -> CommandConfig:
        if self.latency_mean_s < self.latency_min_s:
            raise ValueError(
                f"latency_mean_s ({self.latency_mean_s}) must be at least latency_min_s "
                f"({self.latency_min_s})"
            )
        if self.latency_std_s > 0.0 and self.latency_mean_s == self.latency_min_s:
            raise ValueError(
                f"latency_std_s ({self.latency_std_s}) > 0 needs latency_mean_s above "
                f"latency_min_s (both {self.latency_min_s})"
            )
        return self
