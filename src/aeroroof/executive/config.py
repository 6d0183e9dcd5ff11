"""Parameters of the nailing executive: loop rate, interlock and fault limits.

Angles are degrees in the model (the file edge) and read in radians through properties;
everything else is SI and says its unit in its name.
"""

from __future__ import annotations

import math
from enum import Enum

from pydantic import Field, model_validator

from aeroroof.config.base import Frozen

__all__ = ["ExecutiveConfig", "FaultPolicy"]


class FaultPolicy(str, Enum):
    """What to do with a nail whose attempt failed (no contact, tip slip)."""

    RETRY = "retry"
    """Retract to the nail's safety point and fly its hold and approach again."""
    SKIP = "skip"
    """Retract to the next nail's safety point; the nail is left unfired."""


class ExecutiveConfig(Frozen):
    """Limits and timings of :class:`aeroroof.executive.executive.NailingExecutive`."""

    exec_hz: float = Field(
        100.0, gt=0.0, le=1000.0, description="executive tick rate on the autopilot clock (Hz)"
    )
    fire_hold_s: float | None = Field(
        None,
        gt=0.0,
        le=10.0,
        description=(
            "continuous press with the relay closed after which a nail counts as fired (s); "
            "null: the mission's tool.fire_hold_s plus fire_hold_margin_s"
        ),
    )
    fire_hold_margin_s: float = Field(
        0.05,
        ge=0.0,
        le=1.0,
        description="relay held closed this long beyond the tool's own hold time (s)",
    )
    on_no_contact: FaultPolicy = Field(
        FaultPolicy.RETRY, description="nail not fired by the window's close: retry or skip"
    )
    on_slip: FaultPolicy = Field(
        FaultPolicy.RETRY, description="tip slid beyond slip_limit_m while pressed: retry or skip"
    )
    max_attempts_per_nail: int = Field(
        2, ge=1, le=10, description="approaches per nail, the first one included ('retry once')"
    )
    press_grace_s: float = Field(
        0.6,
        ge=0.0,
        le=10.0,
        description=(
            "a press under way when the approach ends may complete: the setpoint waits at the "
            "approach's end this long (s)"
        ),
    )
    max_tilt_deg: float = Field(
        15.0, gt=0.0, lt=90.0, description="tilt (body z vs ground z) above which nailing stops"
    )
    slip_limit_m: float = Field(
        0.02,
        gt=0.0,
        le=1.0,
        description=(
            "drift of the estimated tip position in the roof plane while pressed (m); the tip "
            "is computed from the estimated vehicle pose, there is no tip position sensor"
        ),
    )
    max_position_error_m: float = Field(
        0.5, gt=0.0, le=10.0, description="setpoint tracking error that counts as a gust (m)"
    )
    max_velocity_error_m_s: float = Field(
        0.5, gt=0.0, le=10.0, description="velocity tracking error that counts as a gust (m/s)"
    )
    gust_persist_s: float = Field(
        0.2, ge=0.0, le=10.0, description="a tracking error must last this long to be a gust (s)"
    )
    settle_position_tol_m: float = Field(
        0.05, gt=0.0, le=1.0, description="position error to call a hold settled (m)"
    )
    settle_velocity_tol_m_s: float = Field(
        0.1, gt=0.0, le=2.0, description="velocity error to call a hold settled (m/s)"
    )
    max_settle_extension_s: float = Field(
        5.0, ge=0.0, le=120.0, description="a hold may be extended this long to settle (s)"
    )
    calm_s: float = Field(
        2.0, ge=0.0, le=120.0, description="settled this long after a gust before continuing (s)"
    )
    gust_hold_timeout_s: float = Field(
        20.0, gt=0.0, le=600.0, description="hover this long for calm before returning (s)"
    )
    max_gust_resumes: int = Field(
        2, ge=0, le=100, description="times the mission may continue after a gust hold"
    )
    abort_hold_s: float = Field(
        3.0, ge=0.0, le=120.0, description="hover after an excessive-tilt retract (s)"
    )
    estimate_loss_hold_s: float = Field(
        1.0,
        ge=0.0,
        le=60.0,
        description="hover at the last good position before LAND mode on estimate loss (s)",
    )
    min_battery_fraction: float = Field(
        0.2, ge=0.0, le=1.0, description="below this remaining capacity nailing stops (0..1)"
    )
    takeoff_battery_fraction: float = Field(
        0.4, ge=0.0, le=1.0, description="remaining capacity needed to take off (0..1)"
    )
    max_state_age_s: float = Field(
        0.5,
        gt=0.0,
        le=10.0,
        description="an autopilot state older than this means the link is lost (s)",
    )
    preflight_timeout_s: float = Field(
        5.0, gt=0.0, le=600.0, description="preflight checks may take this long to pass (s)"
    )
    arming_timeout_s: float = Field(
        5.0, gt=0.0, le=600.0, description="arming may take this long to be accepted (s)"
    )
    disarm_confirm_s: float = Field(
        3.0,
        ge=0.0,
        le=60.0,
        description=(
            "after the final disarm, wait up to this long on the autopilot clock for a report "
            "that the motors are disarmed (a remote autopilot confirms with latency) (s)"
        ),
    )
    land_timeout_s: float = Field(
        2.0,
        gt=0.0,
        le=600.0,
        description="after the planned descent, wait this long for touchdown, then LAND mode (s)",
    )
    use_takeoff_command: bool = Field(
        True, description="send the autopilot's take-off command before streaming setpoints"
    )

    @model_validator(mode="after")
    def _check_battery(self) -> ExecutiveConfig:
        if self.takeoff_battery_fraction < self.min_battery_fraction:
            raise ValueError(
                f"takeoff_battery_fraction must be at least min_battery_fraction "
                f"({self.min_battery_fraction}), got {self.takeoff_battery_fraction}"
            )
        return self

    @property
    def max_tilt(self) -> float:
        """Tilt limit (rad)."""
        return math.radians(self.max_tilt_deg)

    @property
    def dt(self) -> float:
        """Tick period (s)."""
        return 1.0 / self.exec_hz

    def hold_time(self, tool_fire_hold_s: float) -> float:
        """Press time (s) after which the executive counts a fire, for a tool's hold time (s)."""
        if self.fire_hold_s is not None:
            return self.fire_hold_s
        return tool_fire_hold_s + self.fire_hold_margin_s
