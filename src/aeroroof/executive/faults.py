"""Fault detection in flight: which fault (if any) a tick's readings show, and its outcome.

:func:`detect_fault` is pure: the executive calls it once per tick before stepping its state
and carries out the :class:`FaultOutcome`. Faults of a nail attempt (no contact, early
contact, press too short, tip slip) belong to the approach itself and are detected there.

Priority (first match wins): link lost, estimate lost (from every flying state, abort states
included), then, in nominal flight only, excessive tilt, low battery, stuck switch, gust.

Faults and their outcomes (limits in :class:`~aeroroof.executive.config.ExecutiveConfig`; the
executive, :mod:`aeroroof.executive.aborts` and :mod:`aeroroof.executive.nailing` carry them
out):

=====================  ===================================================================
fault                  outcome
=====================  ===================================================================
no contact by window   relay stays open; retract from the actual state; retry the nail
close (or press too    once (``on_no_contact: retry``) or skip it (``skip``)
short, early contact)
stuck switch (pressed  nailing disabled; ABORT_RETURN, ABORT_LAND, ABORTED
before the approach)
tip slip while         relay opens; retract; retry or skip (``on_slip``); seen past the
pressed                press's point of no return (``slip_forecast.commit_late``), the press
                       goes on (LATE_SLIP: an open relay could not stop a welded tool)
vehicle opens its      (a nailer reporting the vehicle's relay) the press count restarts;
relay mid-press        a press that cannot complete ends at the window close: retry or skip
counted press, no      the nail is not placed: hold ``fire_confirm_timeout_s``, then retract
vehicle fire report    to its safety point and press again (``fire_confirm_represses``),
                       then skip it (:mod:`aeroroof.executive.fire_confirm`)
excessive tilt         relay opens, nailing disabled; near the roof (APPROACH to RETRACT)
                       with the gust standoff: the gust's ABORT_RETRACT and ABORT_HOLD below,
                       then ABORT_RETURN via the standoff; elsewhere ABORT_RETRACT (away from
                       the roof, or a stop), ABORT_HOLD ``abort_hold_s``, ABORT_RETURN,
                       ABORT_LAND
estimate lost / link   relay opens, nailing disabled; ABORT_HOLD at the last good position
lost                   until a fresh, healthy estimate is back: ABORT_RETURN (path guard:
                       away from the roof first), ABORT_LAND at home; still lost after
                       ``estimate_loss_hold_s``: with the link up, LAND mode as the last
                       resort (left for the return if the estimate comes back); with the
                       link down, hold on (the vehicle's GCS failsafe, RTL, climbs first)
low battery            nailing disabled; setpoint stepped ``degraded_backoff_m``
                       horizontally away from the roof at the present height (a sagged pack
                       cannot climb; roofs under 10 deg: ABORT_RETRACT near the roof);
                       ABORT_RETURN, ABORT_LAND
lost authority (a      as low battery, then ABORT_HOLD, ABORT_RETURN, ABORT_LAND
lasting sink below the (:mod:`aeroroof.executive.degraded`: a lost motor); a predicted
setpoint)              strike while sinking takes this way out too
gust (tracking error   relay opens; ABORT_RETRACT: setpoint stepped out along the roof
beyond limits)         normal to ``gust_standoff_m`` above the deck's top (rims tilted
                       ``gust_tilt_deg``), ABORT_HOLD there (the anchor gives way to the
                       blown vehicle) until calm for ``calm_s``, then continue with the first
                       unfinished nail via its standoff point; if not calm within
                       ``gust_hold_timeout_s`` (or resumes used up), ABORT_RETURN via the
                       waypoint's standoff point (:mod:`aeroroof.executive.gust_hold`; a gust
                       in the timed hover or an abort return of another abort escalates to
                       this hold, without resuming)
predicted strike or    relay opens, nailing disabled; setpoint stepped ``path_backoff_m``
geofence entry         away from the roof; ABORT_HOLD, ABORT_RETURN, ABORT_LAND
pilot override (a      relay opens, nailing disabled, no setpoints or mode commands; PILOT
mode not commanded)    until landed and disarmed (or ``pilot_timeout_s``), OVERRIDDEN
=====================  ===================================================================
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import Enum

import numpy as np

from aeroroof.executive.config import ExecutiveConfig
from aeroroof.executive.monitors import tracking_error
from aeroroof.executive.states import MissionState, Reason
from aeroroof.interfaces import Setpoint, VehicleState

__all__ = [
    "BATTERY_SCOPE",
    "FAULT_OUTCOMES",
    "GUST_SCOPE",
    "NOMINAL_FLIGHT",
    "STUCK_SCOPE",
    "Fault",
    "FaultOutcome",
    "detect_fault",
]

S = MissionState

NOMINAL_FLIGHT = frozenset(
    {S.TAKEOFF, S.HOLD, S.TRANSFER, S.APPROACH, S.CONTACT, S.FIRED, S.RETRACT, S.RETURN}
)
"""States in which tilt, battery, stuck switch and gust are checked (LAND: only the estimate
and the link, since touchdown disturbs tracking and attitude)."""
BATTERY_SCOPE = NOMINAL_FLIGHT - {S.RETURN}
"""Low battery matters until the return has begun."""
STUCK_SCOPE = frozenset({S.TAKEOFF, S.HOLD, S.TRANSFER})
"""Far from the roof a pressed switch can only be stuck (in APPROACH it is early contact)."""
GUST_SCOPE = frozenset({S.TAKEOFF, S.HOLD, S.TRANSFER, S.APPROACH, S.RETRACT, S.RETURN})
"""Tracking is checked here; in CONTACT the tip slip check takes its place."""


class FaultOutcome(str, Enum):
    """What the executive does about a fault."""

    HOLD_THEN_LAND_MODE = "hold_then_land_mode"
    """Relay open, nailing disabled, hover at the last good position, then LAND mode."""
    RETRACT_HOLD_RETURN = "retract_hold_return"
    """Relay open, nailing disabled, abort retract (or stop), timed hover, return, land."""
    RETRACT_RETURN = "retract_return"
    """Nailing disabled, abort retract if near the roof, return, land."""
    RETRACT_HOLD_UNTIL_CALM = "retract_hold_until_calm"
    """Relay open, abort retract (or stop), hover until calm then continue, or return."""


FAULT_OUTCOMES = {
    Reason.LINK_LOST: FaultOutcome.HOLD_THEN_LAND_MODE,
    Reason.ESTIMATE_LOST: FaultOutcome.HOLD_THEN_LAND_MODE,
    Reason.EXCESSIVE_TILT: FaultOutcome.RETRACT_HOLD_RETURN,
    Reason.LOW_BATTERY: FaultOutcome.RETRACT_RETURN,
    Reason.STUCK_SWITCH: FaultOutcome.RETRACT_RETURN,
    Reason.GUST: FaultOutcome.RETRACT_HOLD_UNTIL_CALM,
    Reason.NOT_SETTLED: FaultOutcome.RETRACT_HOLD_UNTIL_CALM,
}
"""The outcome of each in-flight fault."""


@dataclass(frozen=True)
class Fault:
    """A detected fault.

    Attributes
    ----------
    reason : Reason
        Which fault.
    detail : str
        The numbers behind it.
    """

    reason: Reason
    detail: str

    @property
    def outcome(self) -> FaultOutcome:
        """What to do about it."""
        return FAULT_OUTCOMES[self.reason]


def detect_fault(
    state: MissionState,
    t: float,
    est: VehicleState,
    switch_pressed: bool,
    last_sp: Setpoint | None,
    config: ExecutiveConfig,
    roof_normal_G: np.ndarray,
    gust_since: float | None,
) -> tuple[Fault | None, float | None]:
    """Find the fault shown by one tick's readings, if any.

    Parameters
    ----------
    state
        Executive state before this tick's step.
    t
        Autopilot clock now (s).
    est
        Latest autopilot state (its ``t`` gives the link's age).
    switch_pressed
        Tooltip switch.
    last_sp
        Setpoint sent on the previous tick, None if none (tracking is not checked).
    config
        Limits.
    roof_normal_G : ndarray, shape (3,)
        Unit roof normal z_R in G; in APPROACH only the tracking error in the roof plane counts.
    gust_since
        Clock at which the tracking error first exceeded a limit, None if it does not.

    Returns
    -------
    (Fault | None, float | None)
        The fault and the updated ``gust_since``.
    """
    c = config
    age = t - est.t
    if age > c.max_state_age_s:
        return Fault(Reason.LINK_LOST, f"state age {age:.3f} s > {c.max_state_age_s} s"), None
    if not est.position_healthy:
        return Fault(Reason.ESTIMATE_LOST, "position estimate unhealthy"), None
    if state not in NOMINAL_FLIGHT:
        return None, None
    if not est.tilt <= c.max_tilt:
        detail = f"tilt {np.degrees(est.tilt):.2f} deg > {c.max_tilt_deg} deg"
        return Fault(Reason.EXCESSIVE_TILT, detail), None
    if state in BATTERY_SCOPE and est.battery_fraction < c.min_battery_fraction:
        detail = f"battery {est.battery_fraction:.3f} < {c.min_battery_fraction}"
        return Fault(Reason.LOW_BATTERY, detail), None
    if state in STUCK_SCOPE and switch_pressed:
        return Fault(Reason.STUCK_SWITCH, f"switch pressed in {state.value}"), None
    if state not in GUST_SCOPE or last_sp is None:
        return None, None
    normal = roof_normal_G if state is S.APPROACH else None
    ep, ev = tracking_error(last_sp, est, normal)
    if ep <= c.max_position_error_m and ev <= c.max_velocity_error_m_s:
        return None, None
    since = t if gust_since is None else gust_since
    if t - since < c.gust_persist_s:
        return None, since
    detail = (
        f"tracking error {ep:.3f} m (limit {c.max_position_error_m}), "
        f"{ev:.3f} m/s (limit {c.max_velocity_error_m_s}) for {t - since:.2f} s"
    )
    return Fault(Reason.GUST, detail), None
