"""Parameters of the nailing executive: loop rate, interlock and fault limits.

Angles are degrees in the model (the file edge) and read in radians through properties;
everything else is SI and says its unit in its name.
"""

from __future__ import annotations

import math
from enum import Enum

from pydantic import Field, model_validator

from aeroroof.config.base import Frozen
from aeroroof.executive.fire_clearance import FireClearanceConfig
from aeroroof.executive.press_config import PressConfig
from aeroroof.executive.slip_forecast import SlipForecastConfig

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
    # --- exec (issue 12): monitors that prevent strikes, window deadline, pilot override ---
    window_grace_s: float = Field(
        0.6,
        ge=0.0,
        le=10.0,
        description=(
            "the interlock's window is a deadline on the autopilot clock fixed when the window "
            "opens: its nominal length plus this grace for a press under way (s); whatever the "
            "plan clock does, the relay is never closed later. 0.6 = press_grace_s's default, "
            "so the nominal flights are unchanged; a press cut by it is logged"
        ),
    )
    prop_clearance_margin_m: float | None = Field(
        0.02,
        gt=0.0,
        le=1.0,
        description=(
            "abort (retract away from the roof) when a rotor disc's predicted clearance to the "
            "believed deck falls below this (m); null: off. 2 cm: under the 6.4 cm a 45 deg "
            "nail leaves at the planned attitude (config.reach), above the estimate's noise"
        ),
    )
    clearance_horizon_s: float = Field(
        0.25,
        ge=0.0,
        le=2.0,
        description=(
            "the clearance and geofence are predicted this far ahead at constant velocity (s); "
            "0.25 s is about the time a position loop at 1 Hz bandwidth needs to stop"
        ),
    )
    geofence: bool = Field(
        True,
        description=(
            "abort when the vehicle's origin or a rotor hub is predicted inside the no-go "
            "volume behind the deck's plane and below the eave"
        ),
    )
    geofence_depth_m: float = Field(
        0.0,
        ge=-0.5,
        le=1.0,
        description="the no-go volume starts this far behind the deck's top face along z_R (m)",
    )
    geofence_margin_m: float = Field(
        0.5,
        ge=0.0,
        le=10.0,
        description=(
            "the no-go volume reaches this far beyond the deck's outline on every side (m); "
            "about one arm (0.52 m) of the octocopter: a hub that far out is over the deck"
        ),
    )
    approach_slip_limit_m: float | None = Field(
        0.03,
        gt=0.0,
        le=1.0,
        description=(
            "during the approach, a drift of the estimated tip in the roof plane above this since "
            "it came within approach_slip_range_m of the deck is a slip (m): 0.03, the nail band "
            "(a tip that slid further before its switch closed cannot nail in the band); null: "
            "off. set1 (ArduPilot's defaults) at 15 deg slides its resting tip more than 6 cm "
            "there before its switch closes: the check retries or skips that nail"
        ),
    )
    approach_slip_range_m: float = Field(
        0.01,
        gt=0.0,
        le=1.0,
        description=(
            "the approach slip check applies with the estimated tip this close to the deck "
            "(m): 1 cm, a little more than the tip's 7 mm travel, so it watches a tip touching "
            "or about to; further out a sideways move is tracking, the gust check's"
        ),
    )
    path_backoff_m: float = Field(
        0.3,
        gt=0.0,
        le=5.0,
        description=(
            "a re-planned path that would bring a rotor disc closer to the deck or into the "
            "no-go volume first backs off this far along the roof normal (m)"
        ),
    )
    path_clearance_floor_m: float = Field(
        0.08,
        ge=0.0,
        le=5.0,
        description=(
            "a re-planned path may bring a rotor disc no closer to the deck than this, or than "
            "it starts if it starts closer (m); 8 cm: below the 9.8 cm that set1's abort from a "
            "slip at 15 deg passes in the ideal world (kept identical), above the 6.4 cm a "
            "45 deg nail leaves (config.reach), so a retract from a press never heads back in"
        ),
    )
    fire_confirm_timeout_s: float = Field(
        0.5,
        gt=0.0,
        le=10.0,
        description=(
            "with a nailer that reports fires, a fire the interlock counted is confirmed when "
            "the report for its nail has come or comes within this (s), else unconfirmed "
            "(logged); 0.5 s: the vehicle script reports on change and at 5 Hz (0.2 s) over a "
            "link of a few tens of ms"
        ),
    )
    fire_confirm_represses: int = Field(
        2,
        ge=0,
        le=5,
        description=(
            "with a nailer that reports the vehicle's relay (the vehicle script), a counted "
            "press the vehicle does not confirm within fire_confirm_timeout_s is not a nail: "
            "the executive lifts off (retract to the nail's safety point) and presses again, at "
            "most this many times per nail, then gives the nail up (count); 2: a stall or a "
            "lost report is rare, and each re-press costs a hold and an approach (~5 s)"
        ),
    )
    pilot_override: bool = Field(
        True,
        description=(
            "a flight mode the executive did not command (a pilot on the radio) opens the "
            "relay, disables nailing and stops every setpoint and mode command"
        ),
    )
    pilot_timeout_s: float = Field(
        120.0,
        gt=0.0,
        le=3600.0,
        description=(
            "after a pilot override the run ends when landed and disarmed, or after this (s): "
            "two minutes, longer than a pilot needs to land from the roof"
        ),
    )
    use_takeoff_command: bool = Field(
        True, description="send the autopilot's take-off command before streaming setpoints"
    )
    # --- safe --- (the relay's tip-on-face gate, aeroroof.executive.tip_face)
    tip_face_nail_tol_m: float | None = Field(
        0.15,
        gt=0.0,
        le=1.0,
        description=(
            "the relay closes only with the estimated tip within this of the nail point in the "
            "roof plane (m): 15 cm, so that a press that landed off the nail (the 1-2 cm "
            "down-slope bias at 30 deg, README; lab survey, 30 deg windy: contact 3.5 cm off "
            "the nail, then 2 cm of slide) still counts, while a switch closed against the "
            "deck's edge (the campaign's off-deck closure: 24 cm from the nail) does not; "
            "null: the tip-on-face gate is off"
        ),
    )
    tip_face_plane_tol_m: float = Field(
        0.05,
        gt=0.0,
        le=1.0,
        description=(
            "... and within this of the believed deck plane, either side (m): the pressed tip's "
            "estimate sits up to 2 cm past the plane in the lab world (mount compliance, "
            "16-27 mrad over the 0.58 m tool arm, README; the deck pose error), with margin"
        ),
    )
    tip_face_margin_m: float = Field(
        0.03,
        ge=0.0,
        le=0.5,
        description=(
            "... and inside the believed deck outline shrunk by this on every side (m): 3 cm, "
            "the estimate's 1-2 cm error plus margin, so that a tip at an edge, where the "
            "switch can close against the edge, never fires"
        ),
    )
    # --- gust --- (the gust hold at a standoff above the deck, aeroroof.executive.gust_hold)
    gust_standoff_m: float | None = Field(
        0.5,
        gt=0.0,
        le=10.0,
        description=(
            "a gust abort steps the setpoint out along the roof normal until the lowest point "
            "of a rotor disc (tilted gust_tilt_deg) is this far above the believed deck's "
            "highest point, and holds there (m): the gusts are horizontal, so a drift of any "
            "length then passes over the deck, and a drop of this much stays off it. 0.5 m: "
            "on tuning seeds 20000-28999 (gust flights, 30 and 45 deg) it took the strikes "
            "from 31 to 2, the vehicle falling back from a post-gust climb at up to 4 m/s; "
            "null: off, the gust hold waits at the abort retract's end (25 cm off the deck)"
        ),
    )
    gust_tilt_deg: float = Field(
        30.0,
        ge=0.0,
        lt=90.0,
        description=(
            "tilt the gust standoff allows for (deg): a disc's rim dips span * sin(tilt) below "
            "the vehicle's origin. 30: ArduPilot's ANGLE_MAX default (3000 cdeg; "
            "shared/reference/ardupilot.md, default gains), the most a gust leans the vehicle "
            "while the autopilot holds it"
        ),
    )
    gust_leash_m: float = Field(
        0.5,
        gt=0.0,
        le=10.0,
        description=(
            "the gust hold's anchor gives way to a vehicle blown off it (m): it follows to "
            "within this horizontally once the vehicle is at the standoff height (where a "
            "horizontal move cannot reach the deck), and upwards, never down; so the autopilot "
            "is never sent back metres at full tilt when the gust stops. 0.5 = "
            "max_position_error_m's default, the error that counts as a gust"
        ),
    )

    # --- degraded ---
    degraded_monitor: bool = Field(
        True,
        description=(
            "watch for a loss of thrust authority (aeroroof.executive.degraded): a sink below "
            "the setpoint that lasts aborts horizontally away from the roof at the height the "
            "vehicle has, and so does a low battery near the roof"
        ),
    )
    degraded_sink_m_s: float = Field(
        0.15,
        gt=0.0,
        le=5.0,
        description=(
            "vertical velocity below the setpoint's (m/s, down) that counts as a sink: an "
            "S1000 losing one of eight rotors at hover loses ~1/8 of its thrust, 1.2 m/s^2, "
            "and reaches 0.15 m/s in ~0.15 s; a healthy vehicle tracks the vertical velocity "
            "to a few cm/s (the gust check's 0.5 m/s is for the whole vector)"
        ),
    )
    degraded_low_m: float = Field(
        0.05,
        gt=0.0,
        le=5.0,
        description=(
            "... while the estimate is at least this far below the setpoint (m): 5 cm, above "
            "the 1-2 cm the vertical loop leaves in calm or windy flight, below the ~10 cm a "
            "rotor may lose before the prop-clearance monitor's 2 cm margin at 45 deg"
        ),
    )
    degraded_persist_s: float = Field(
        0.15,
        ge=0.0,
        le=5.0,
        description=(
            "both must last this long (s): 0.15 s, longer than a tip-contact bounce or a "
            "gust's first jolt, short against the ~1 s a sinking vehicle takes to lose 30 cm"
        ),
    )
    degraded_backoff_m: float = Field(
        1.2,
        gt=0.0,
        le=5.0,
        description=(
            "how far the degraded abort steps the setpoint horizontally away from the roof "
            "(m), asking "
            "for no climb: at 45 deg 1.2 m adds 0.85 m of clearance from the deck's plane, "
            "and the vehicle brakes (nose down, front discs toward the roof) only once it is "
            "clear (a 0.6 m step braked 0.2 m from the deck and put a disc on it)"
        ),
    )
    # --- sched ---
    press: PressConfig = Field(
        PressConfig(),
        description="the press after the first touch: along the plan (default, the paper's) "
        "or a GUIDED attitude/thrust press (aeroroof.executive.press)",
    )
    # --- rel45 ---
    slip_forecast: SlipForecastConfig = Field(
        SlipForecastConfig(),
        description="abort a sliding press while the tool can still be stopped "
        "(aeroroof.executive.slip_forecast)",
    )
    fire_clearance: FireClearanceConfig = Field(
        FireClearanceConfig(),
        description="end a press whose rotor clearance leaves no room for the fire's recoil "
        "(aeroroof.executive.fire_clearance)",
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
