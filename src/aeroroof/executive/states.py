"""Mission states, transition reasons and outcomes of the nailing executive.

The executive is a state machine over :class:`MissionState`. Every change of state is a
:class:`Transition` with the autopilot time, the reason (a :class:`Reason`), the nail it
concerns and a human-readable detail. A finished run has an :class:`ExitReason`.

Nominal sequence (paper, Fig. 1 and section 'Nailing Trajectory')::

    PREFLIGHT -> ARMING -> TAKEOFF -> HOLD -> TRANSFER
      -> per nail i: HOLD -> APPROACH -> CONTACT -> FIRED -> RETRACT
      -> RETURN -> LAND -> DONE

Abort paths: ABORT_RETRACT (away from the roof, or stop), ABORT_HOLD (hover),
ABORT_RETURN (to the hold waypoint), ABORT_LAND (planned descent or the autopilot's LAND
mode), ending in ABORTED once landed and disarmed. FAILED ends a run that never left the
ground (preflight or arming refused). CRASHED ends a run, from any state, once the autopilot
reports a crash (:attr:`aeroroof.interfaces.VehicleState.crashed`).
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import Enum

__all__ = [
    "ABORT_STATES",
    "FLYING_STATES",
    "NAILING_STATES",
    "TERMINAL_STATES",
    "ExitReason",
    "FireSource",
    "MissionState",
    "Reason",
    "Transition",
]


class MissionState(str, Enum):
    """State of the nailing executive; the values are the ``state`` telemetry column."""

    PREFLIGHT = "preflight"
    ARMING = "arming"
    TAKEOFF = "takeoff"
    TRANSFER = "transfer"
    HOLD = "hold"
    APPROACH = "approach"
    CONTACT = "contact"
    FIRED = "fired"
    RETRACT = "retract"
    RETURN = "return"
    LAND = "land"
    DONE = "done"
    ABORT_RETRACT = "abort_retract"
    ABORT_HOLD = "abort_hold"
    ABORT_RETURN = "abort_return"
    ABORT_LAND = "abort_land"
    ABORTED = "aborted"
    FAILED = "failed"
    CRASHED = "crashed"
    PILOT = "pilot"
    """A pilot (or the autopilot itself) took over with a mode the executive did not command:
    relay open, nailing disabled, no setpoints or mode commands until landed and disarmed."""
    OVERRIDDEN = "overridden"
    """Terminal after PILOT: landed and disarmed, or the pilot's time ran out."""


NAILING_STATES = frozenset({MissionState.APPROACH, MissionState.CONTACT})
"""The only states in which the interlock may close the relay."""

TERMINAL_STATES = frozenset(
    {
        MissionState.DONE,
        MissionState.ABORTED,
        MissionState.FAILED,
        MissionState.CRASHED,
        MissionState.OVERRIDDEN,
    }
)
"""States the executive never leaves."""

ABORT_STATES = frozenset(
    {
        MissionState.ABORT_RETRACT,
        MissionState.ABORT_HOLD,
        MissionState.ABORT_RETURN,
        MissionState.ABORT_LAND,
    }
)
"""States of an abort path (nailing is over once one is entered, except after a calm gust)."""

FLYING_STATES = frozenset(
    {
        MissionState.TAKEOFF,
        MissionState.TRANSFER,
        MissionState.HOLD,
        MissionState.APPROACH,
        MissionState.CONTACT,
        MissionState.FIRED,
        MissionState.RETRACT,
        MissionState.RETURN,
        MissionState.LAND,
    }
    | ABORT_STATES
)
"""States in which the vehicle is armed and (possibly) airborne."""


class Reason(str, Enum):
    """Why a transition happened; the values are the ``reason`` field of events.jsonl."""

    PREFLIGHT_OK = "preflight_ok"
    ARMED = "armed"
    ARMING_REJECTED = "arming_rejected"
    MODE_REJECTED = "mode_rejected"
    PLAN_SEGMENT_DONE = "plan_segment_done"
    SETTLED = "settled"
    NOT_SETTLED = "not_settled"
    SWITCH_PRESSED = "switch_pressed"
    SWITCH_RELEASED = "switch_released"
    NAIL_FIRED = "nail_fired"
    NAILER_REPORTED_FIRE = "nailer_reported_fire"
    RETRACT_AFTER_FIRE = "retract_after_fire"
    NO_CONTACT = "no_contact"
    # --- fusion ---
    NO_FIX = "no_fix"
    NO_FRESH_FIX = "no_fresh_fix"
    EARLY_CONTACT = "early_contact"
    PRESS_TOO_SHORT = "press_too_short"
    STUCK_SWITCH = "stuck_switch"
    TIP_SLIP = "tip_slip"
    # --- rel45 ---
    FIRE_CLEARANCE = "fire_clearance"
    # --- late24 ---
    LATE_SLIP = "late_slip"
    EXCESSIVE_TILT = "excessive_tilt"
    ESTIMATE_LOST = "estimate_lost"
    LOW_BATTERY = "low_battery"
    GUST = "gust"
    LINK_LOST = "link_lost"
    CALM = "calm"
    HOLD_DONE = "hold_done"
    HOLD_TIMEOUT = "hold_timeout"
    LAND_TIMEOUT = "land_timeout"
    LANDED_DISARMED = "landed_disarmed"
    CRASHED = "crashed"
    PROP_CLEARANCE = "prop_clearance"
    """A rotor disc's predicted clearance to the believed deck is below the margin."""
    GEOFENCE = "geofence"
    """The vehicle or a rotor hub is predicted inside the no-go volume behind the deck."""
    APPROACH_SLIP = "approach_slip"
    """Near the deck in the approach, the estimated tip left the line to the nail point."""
    PILOT_OVERRIDE = "pilot_override"
    """The autopilot reports a mode the executive did not command."""
    WINDOW_DEADLINE = "window_deadline"
    """The window's deadline on the autopilot clock passed with the press under way."""
    FIRE_UNCONFIRMED = "fire_unconfirmed"
    """The interlock counted a fire and the nailer, which reports fires, sent no report in time."""
    # --- fireconf ---
    VEHICLE_RELAY_OPEN = "vehicle_relay_open"
    """Mid-press the vehicle reports its relay open (its enable timed out, its hold ran out)
    while the ground commands it closed: the press count restarts."""
    NAIL_COUNTED = "nail_counted"
    """A press count completed with a confirming nailer: waiting for the vehicle's report."""
    FIRE_REPRESS = "fire_repress"
    """A counted press the vehicle did not confirm: lift off and press the nail again."""
    FIRE_GIVEN_UP = "fire_given_up"
    """A counted press the vehicle did not confirm, re-presses used up: the nail is given up."""
    PILOT_DONE = "pilot_done"
    """After an override: landed and disarmed, or the pilot's time ran out."""
    # --- safe ---
    ESTIMATE_BACK = "estimate_back"
    """After an estimate or link loss: a healthy, fresh estimate again (abort from there)."""
    # --- degraded ---
    LOST_AUTHORITY = "lost_authority"
    """The estimate sinks below the setpoint for a while: thrust is missing (a lost motor, a
    sagging battery); abort horizontally away from the roof (aeroroof.executive.degraded)."""


class ExitReason(str, Enum):
    """How a run ended (``summary.json``'s outcome)."""

    COMPLETED = "completed"
    """Every planned nail fired; landed and disarmed."""
    COMPLETED_WITH_SKIPS = "completed_with_skips"
    """Mission flown to the end with some nails skipped; landed and disarmed."""
    ABORTED_LANDED = "aborted_landed"
    """An abort path ended on the ground, disarmed."""
    PREFLIGHT_FAILED = "preflight_failed"
    """Never armed: a preflight check failed (the reason says which)."""
    ARMING_FAILED = "arming_failed"
    """The autopilot refused to arm or to take off."""
    TIMED_OUT = "timed_out"
    CRASHED = "crashed"
    """The autopilot reported a crash (a propeller or arm touched something) and stopped the
    motors; the run ended there."""
    """``run(max_time_s)`` ran out before a terminal state (the vehicle may still fly)."""
    PILOT_OVERRIDE = "pilot_override"
    """A pilot took over (a mode the executive did not command); the executive stopped
    commanding and ended when the vehicle was landed and disarmed or the pilot's time ran out."""


class FireSource(str, Enum):
    """Where the executive learnt that a nail fired."""

    INTERLOCK_COUNT = "interlock_count"
    """The switch was pressed with the relay closed for the hold time (the normal case)."""
    NAILER_REPORT = "nailer_report"
    """The nailer reported a fire before the count completed; the nail is not re-armed."""


@dataclass(frozen=True)
class Transition:
    """One logged change of state.

    Attributes
    ----------
    t : float
        Autopilot clock at the transition (s).
    from_state, to_state : MissionState
        States before and after (equal for a logged in-state event such as a land timeout).
    reason : Reason
        Why.
    nail : int | None
        The nail concerned (from 1), None outside nailing.
    detail : str
        Human-readable numbers behind the reason (e.g. ``"tilt 17.2 deg > 15 deg"``).
    """

    t: float
    from_state: MissionState
    to_state: MissionState
    reason: Reason
    nail: int | None = None
    detail: str = ""
