"""Parameters of the press: along the plan (the paper's) or a GUIDED attitude/thrust press."""

from __future__ import annotations

from enum import Enum

from pydantic import Field

from aeroroof.config.base import Frozen

__all__ = ["PressConfig", "PressMode"]


class PressMode(str, Enum):
    """How the executive presses once the tooltip switch first closes."""

    PLAN = "plan"
    """Keep following the planned approach past the nail point (position targets): the
    position loops' errors and integrators make the push (the paper's press)."""
    THRUST = "thrust"
    """From the first touch to the fire, a SET_ATTITUDE_TARGET (GUID_OPTIONS bit 3, thrust as
    thrust) with the attitude and thrust of the static balance for a push of
    ``normal_force_N`` inside the friction cone (:mod:`aeroroof.executive.press`); the
    position loops do not run, so nothing winds up."""


class PressConfig(Frozen):
    """The press (``executive.press``); the defaults keep today's press along the plan."""

    @property
    def slow_time_s(self) -> float:
        """Nominal duration of the slow final approach (s)."""
        return self.slow_standoff_m / self.slow_speed_m_s

    mode: PressMode = Field(
        PressMode.PLAN,
        description="plan: follow the approach past the point (the paper's press); thrust: a "
        "GUIDED attitude/thrust press from the first touch until the fire",
    )
    max_slope_deg: float = Field(
        20.0,
        ge=0.0,
        le=60.0,
        description="thrust press: used on roofs up to this slope (deg); steeper ones keep the "
        "press along the plan. At 30 deg (lab, seeds 20000-20002) the tip force's moment "
        "pitched the vehicle nose-up before the rate loop's integrator took it, the push "
        "leaned down the slope (|F_t| / F_n ~0.8 > mu 0.7) and the tip slid: 0/12 nails in "
        "the band against set2's 9/12, while the position loop of the plan's press holds the "
        "CoM; at 15 deg a vertical push has |F_t| / F_n = tan 15 = 0.27 and sticks",
    )
    normal_force_N: float = Field(
        33.0,
        gt=0.0,
        le=200.0,
        description="thrust press: normal force on the roof (N). The bundled tool's switch "
        "closes at 0.9 x k c = 22 N and bottoms at k c = 24.5 N (k 3500 N/m, c 7 mm); 33 N "
        "(1.5 x the switch force) keeps the switch closed against an 11 N shortfall (a 5 % "
        "hover-throttle error is 4.5 N on the 9.2 kg vehicle; at 30 N the first touch's "
        "swing dipped to 17 N, lab seed 2)",
    )
    slow_standoff_m: float = Field(
        0.015,
        ge=0.0,
        le=0.1,
        description="thrust press: within this distance of the believed deck (m, estimated tip "
        "along the roof normal) the approach slows to slow_speed_m_s until the first touch. "
        "The tool spring and the vehicle ring at sqrt(k / m) = 19.5 rad/s (k 3500 N/m, "
        "9.2 kg): a touch at the plan's 0.15 m/s swings the spring by v / omega = 7.7 mm, "
        "more than its 7 mm travel, and rebounds the tip past the switch (the bounce); the "
        "first touch is answered over the link ~50 ms later, too late to stop that swing",
    )
    slow_speed_m_s: float = Field(
        0.03,
        gt=0.0,
        le=0.15,
        description="thrust press: the final approach speed (m/s); 0.03 swings the spring by "
        "1.5 mm, inside the 7 mm travel, so the position loop compresses it to the switch "
        "nearly quasi-statically; 1.5 cm at 3 cm/s costs 0.4 s against the 0.7 s bounce",
    )
    slow_timeout_factor: float = Field(
        1.5,
        ge=1.0,
        le=10.0,
        description="thrust press: the slow approach gives way to the plan's (whose setpoint "
        "has run ahead, so its position loop pushes on) after this multiple of "
        "slow_standoff_m / slow_speed_m_s without a touch (-): the deck is farther than "
        "believed, and at 3 cm/s the position loop's push (mostly its integrators) builds "
        "too slowly to close the switch before the window (lab seed 20001, 15 deg)",
    )
    engage_depth_m: float | None = Field(
        0.004,
        ge=-0.02,
        le=0.007,
        description="thrust press: also engage once the estimated tip is this far into the "
        "believed deck (m, along its normal); null: at the first switch closure only. An "
        "engagement before the spring is loaded drops the position loop's push and the spring "
        "swings the tip back past the switch (lab, seed 20000, 0 deg: 2 bounces at 0.0 m)",
    )
    overrun_m: float = Field(
        0.02,
        gt=0.0,
        le=0.2,
        description="thrust press: engaged on the estimate (engage_depth_m) and no switch "
        "closure this much farther into the believed deck (m): the deck is not where it was "
        "believed, the press ends and the approach goes on along the plan (its no-contact "
        "retry); a push with no deck under the tip would accelerate the vehicle at "
        "normal_force_N / m = 3.6 m/s^2",
    )
    ramp_s: float = Field(
        0.3,
        ge=0.0,
        le=5.0,
        description="thrust press: time over which the attitude goes from the engagement's to "
        "the press attitude (s), along a smoothstep; the push is normal_force_N from the "
        "engagement on (the switch closes at 22 N: stepping to 30 N keeps it closed, while a "
        "ramp from less let the spring swing back). The lean turns in contact, the vehicle "
        "pivoting about the pinned tip (CoM ~0.56 m from it); a faster turn asks friction "
        "for more tangential force",
    )
    tangential_ratio: float = Field(
        0.5,
        ge=0.0,
        le=1.0,
        description="thrust press: largest down-slope share |F_t| / F_n of the push (-). "
        "Along the normal (0) leans the thrust 18 deg at 45 deg and puts the front rotor "
        "discs on the deck (prop-clearance abort, lab seed 20000); 0.5 leans it ~8 deg, the "
        "share steep's press reached (sim/data/steep.yaml), at the low end of shingle "
        "friction (mu 0.5-0.9, realism.md section 7)",
    )
