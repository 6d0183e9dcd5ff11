"""Fault reactions of the executive: abort paths, abort holds and the way to the ground.

:func:`aeroroof.executive.faults.detect_fault` says which fault a tick shows; this module
carries out its :class:`FaultOutcome` (the table in :mod:`aeroroof.executive.executive`):
an abort retract (away from the roof, or a stop), an ABORT_HOLD whose end depends on its
:class:`HoldPurpose`, a return to the hold waypoint, and a landing, either the plan's
descent or, when the estimate is lost or touchdown does not come, the autopilot's LAND mode.

LAND descends vertically, so an estimate-loss hold steps off the deck's footprint first
(:mod:`aeroroof.executive.deck_footprint`) and the last-resort LAND waits while the estimate
still puts the vehicle over it; with no estimate at all (nor its return) the vehicle's own EKF
failsafe (FS_EKF_ACTION 1) lands it where it has got to, and with the link down the GCS
failsafe's RTL (FS_GCS_TIMEOUT) climbs first. The way back after a loss leaves the footprint
before the return.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from aeroroof.executive.config import ExecutiveConfig
from aeroroof.executive.cursor import HoldPurpose, Next, PlanCursor
from aeroroof.executive.deck_footprint import (
    FOOTPRINT_MARGIN_M,
    FOOTPRINT_WAIT_S,
    HOLD_OUT_MARGIN_M,
    clear_point,
    over_footprint,
)
from aeroroof.executive.degraded import SinkMonitor, away_target
from aeroroof.executive.faults import FaultOutcome, detect_fault
from aeroroof.executive.guards import BelievedDeck
from aeroroof.executive.gust_hold import GustHold
from aeroroof.executive.hazards import detect_hazard
from aeroroof.executive.ledger import NailLedger
from aeroroof.executive.machine import MissionMachine
from aeroroof.executive.monitors import tracking_error
from aeroroof.executive.paths import PlanIndex, stop_point
from aeroroof.executive.roof_decks import RoofDecks
from aeroroof.executive.states import MissionState, Reason
from aeroroof.guidance.segments import Segment, SegmentKind
from aeroroof.interfaces import Autopilot, FlightMode, Setpoint, VehicleState

__all__ = ["NEAR_ROOF", "AbortHandler"]

S = MissionState
TILT_HOLD = Next(S.ABORT_HOLD, None, HoldPurpose.TILT)

NEAR_ROOF = frozenset({S.APPROACH, S.CONTACT, S.FIRED, S.RETRACT})
"""States in which an abort retracts to the safety point rather than stopping."""


class AbortHandler:
    """Reacts to faults and flies the abort states, ABORT_LAND and the end of LAND.

    Parameters
    ----------
    index
        Plan look-ups (safety points, hold waypoint, landing segment).
    config
        Limits and timings.
    roof_n_G : ndarray, shape (3,)
        Unit roof normal z_R in G, for the tracking check in APPROACH.
    autopilot
        Backend that takes LAND mode and the disarm.
    machine, cursor, ledger
        The executive's mission state, setpoint source and nail bookkeeping.

    Attributes
    ----------
    hold_p : ndarray | None
        Position held in ABORT_HOLD (G, m), shape (3,).
    hold_purpose : HoldPurpose | None
        Why the vehicle holds.
    land_by_mode : bool
        True once the autopilot's LAND mode has taken over the descent.
    last_good_p : ndarray | None
        Last position (G, m) with a healthy estimate, shape (3,).
    """

    def __init__(
        self,
        index: PlanIndex,
        config: ExecutiveConfig,
        roof_n_G: np.ndarray,
        autopilot: Autopilot,
        machine: MissionMachine,
        cursor: PlanCursor,
        ledger: NailLedger,
    ) -> None:
        self.index = index
        self.config = config
        self.roof_n_G = roof_n_G
        self.autopilot = autopilot
        self.machine = machine
        self.cursor = cursor
        self.ledger = ledger
        self.hold_p: np.ndarray | None = None
        self.hold_purpose: HoldPurpose | None = None
        self._calm_since: float | None = None
        self._gust_since: float | None = None
        self._gust_resumes = 0
        self.land_by_mode = False
        self._land_mode_sent = False
        # LAND mode as the last resort of a loss hold (left again if the estimate returns).
        self._lost_land = False
        self.last_good_p: np.ndarray | None = None
        self.deck: BelievedDeck | None = None
        # Every plane of a multi-plane plan for the hazard monitors (None: ``deck`` alone).
        self.roof_decks: RoofDecks | None = None
        self._sink = SinkMonitor(config)
        # Set by the first loss-of-authority abort, for the rest of the flight (a lost motor
        # or a sagged pack does not come back): the gust escalation, which climbs to a
        # standoff, is then not used, and its step away (metres) is no gust.
        self.degraded = False
        # Set once the way home after an estimate or link loss has begun: that return starts
        # from a LAND descent or a mode switch, and its lag (0.58 m in calm air, ideal world)
        # is no gust, so the gust escalation leaves it alone.
        self.after_loss = False
        # The gust hold at a standoff above the deck (None: the hold at the retract's end).
        self.gust: GustHold | None = None

    # ----------------------------------------------------------------------------- faults
    def check(self, t: float, st: VehicleState, switch: bool) -> None:
        """Detect a fault on this tick's readings and begin its outcome."""
        s = self.machine.state
        if self.land_by_mode or (s is S.ABORT_HOLD and self.hold_purpose is HoldPurpose.ESTIMATE):
            return
        fault, self._gust_since = detect_fault(
            s, t, st, switch, self.cursor.last_sp, self.config, self.roof_n_G, self._gust_since
        )
        lost = fault is not None and fault.outcome is FaultOutcome.HOLD_THEN_LAND_MODE
        if self.deck is not None and not lost:
            decks = self.deck if self.roof_decks is None else self.roof_decks
            hazard = detect_hazard(s, st, decks, self.config)
            if hazard is not None:
                # sinking as well: the step along the roof normal asks for a climb
                sinking = self._sink.sinking(st, self.cursor.last_sp)
                if not (sinking and self.abort_degraded(hazard.reason, hazard.detail, st)):
                    self.abort_away(hazard.reason, hazard.detail, st)
                return
        if fault is None:
            sink = self._sink.check(s, t, st, self.cursor.last_sp)
            if sink is not None and self.abort_degraded(sink.reason, sink.detail, st):
                return
            if self.gust is not None and not (self.degraded or self.after_loss):
                purpose = self.hold_purpose
                if s is S.ABORT_RETRACT:
                    purpose = self.cursor.next.hold if self.cursor.next is not None else None
                blown = self.gust.escalation(t, st, s, purpose, self.cursor.last_sp)
                if blown is not None:  # the abort under way meets a gust: no more nailing
                    self.machine.nailing_enabled = False
                    self.gust.abort(blown.reason, blown.detail, st)
            return
        if fault.reason is Reason.LOW_BATTERY and self.config.degraded_monitor:
            # a sagging pack cannot climb to the safety point: away horizontally, then home
            if self.abort_degraded(fault.reason, fault.detail, st, Next(S.ABORT_RETURN)):
                return
        outcome = fault.outcome
        if outcome is FaultOutcome.HOLD_THEN_LAND_MODE:
            self._lost(fault.reason, fault.detail, st)
        elif outcome is FaultOutcome.RETRACT_HOLD_RETURN:
            if self.gust is not None and s in NEAR_ROOF:
                # a tilt past the limit near the deck is what a gust does first: out along the
                # normal to the standoff, not in a path 8 cm off it (gust_hold module doc)
                self.machine.nailing_enabled = False
                self.gust.abort(fault.reason, fault.detail, st)
            else:
                nxt = Next(S.ABORT_HOLD, None, HoldPurpose.TILT)
                self.abort(fault.reason, fault.detail, st, nxt)
        elif outcome is FaultOutcome.RETRACT_RETURN:
            self.abort(fault.reason, fault.detail, st, Next(S.ABORT_RETURN))
        else:
            self.abort(fault.reason, fault.detail, st, Next(S.ABORT_HOLD, None, HoldPurpose.GUST))

    def note_estimate(self, st: VehicleState) -> None:
        """Remember the position of a healthy estimate: where a lost estimate holds."""
        if st.position_healthy:
            self.last_good_p = np.array(st.p_G, float)

    def abort(self, reason: Reason, detail: str, st: VehicleState, nxt: Next) -> None:
        """Leave nominal flight: retract or stop from the actual state, then ``nxt``."""
        m, cur = self.machine, self.cursor
        if nxt.hold is HoldPurpose.GUST and self.gust is not None:
            self.gust.abort(reason, detail, st)
            return
        if nxt.hold is not HoldPurpose.GUST:
            m.nailing_enabled = False
        m.note_abort(reason)
        s = m.state
        if nxt.state is S.ABORT_RETURN and s not in NEAR_ROOF:
            self.start_return(st, reason, detail)
            return
        if s in NEAR_ROOF:
            if s is S.RETRACT and cur.local is not None:
                target = cur.local_end()
            elif m.nail is not None:
                target = self.index.safety_p[m.nail]
            else:
                target = stop_point(st.p_G, st.v_G, cur.a_max)
            detail += "; retract to the safety point"
        else:
            target = stop_point(st.p_G, st.v_G, cur.a_max)
            detail += "; stop"
        cur.start_local(SegmentKind.RETRACT, st, target, S.ABORT_RETRACT, reason, detail, nxt)

    def abort_away(self, reason: Reason, detail: str, st: VehicleState) -> None:
        """Predicted strike or geofence entry: relay open, nailing disabled, retract away.

        The retract goes to rest ``path_backoff_m`` from where the vehicle would stop, along
        the roof normal away from the roof (a path the guard checks), then a timed hover,
        the return and the landing, as after excessive tilt.
        """
        m, cur = self.machine, self.cursor
        m.nailing_enabled = False
        m.note_abort(reason)
        away = -self.roof_n_G * self.config.path_backoff_m
        # A step of the setpoint away from the roof, not a path from the state: a path from the
        # state leaves the position error at zero, and the integrators wound up by the press
        # carry the vehicle on into the roof (lab survey, set1 at 39 deg).
        target = np.asarray(st.p_G, float) + away
        step = replace(st, p_G=target, v_G=np.zeros(3))
        nxt = Next(S.ABORT_HOLD, None, HoldPurpose.TILT)
        detail += f"; setpoint stepped {self.config.path_backoff_m} m away from the roof"
        cur.start_local(SegmentKind.RETRACT, step, target, S.ABORT_RETRACT, reason, detail, nxt)

    def abort_degraded(
        self, reason: Reason, detail: str, st: VehicleState, nxt: Next = TILT_HOLD
    ) -> bool:
        """Lost thrust authority: relay open, nailing disabled, step away horizontally.

        The setpoint steps ``degraded_backoff_m`` horizontally away from the roof at the
        estimated height (:func:`~aeroroof.executive.degraded.away_target`: no climb asked),
        then ``nxt``. False (nothing done) on a roof too flat for a horizontal way out.
        """
        target = away_target(st.p_G, self.roof_n_G, self.config.degraded_backoff_m)
        if target is None:
            return False
        m = self.machine
        m.nailing_enabled = False
        m.note_abort(reason)
        self.degraded = True
        # a step, not a quintic from the state: at the transfer's 0.3 m/s^2 (or even 1 m/s^2)
        # a path leaves a sinking vehicle near the deck for too long (tuning slice: 7 strikes
        # of 29 with a path of 1 m/s, 1 m/s^2, against 5 with the step)
        step = replace(st, p_G=target, v_G=np.zeros(3))
        detail += (
            f"; setpoint stepped {self.config.degraded_backoff_m} m horizontally away from the "
            "roof at the present height"
        )
        self.cursor.start_local(
            SegmentKind.RETRACT, step, target, S.ABORT_RETRACT, reason, detail, nxt
        )
        return True

    def start_return(self, st: VehicleState, reason: Reason, detail: str) -> Setpoint:
        """ABORT_RETURN from the estimated state to the hold waypoint, then ABORT_LAND."""
        return self.cursor.start_local(
            SegmentKind.RETURN,
            st,
            self.index.waypoint_p,
            S.ABORT_RETURN,
            reason,
            detail,
            Next(S.ABORT_LAND, self.index.land),
        )

    def _lost(self, reason: Reason, detail: str, st: VehicleState) -> None:
        m = self.machine
        m.nailing_enabled = False
        m.note_abort(reason)
        self.cursor.drop_local()
        if self.last_good_p is not None:
            self.hold_p = self.last_good_p.copy()
        elif self.cursor.last_sp is not None:
            self.hold_p = np.array(self.cursor.last_sp.p_G, float)
        else:
            self.hold_p = np.array(st.p_G, float)
        self.hold_purpose = HoldPurpose.ESTIMATE
        detail += "; hold the last good position"
        if self.deck is not None and over_footprint(self.hold_p, self.deck, FOOTPRINT_MARGIN_M):
            # The hold may end in LAND (ours or the vehicle's EKF failsafe, FS_EKF_ACTION 1,
            # after about 1 s), which descends vertically: hold off the deck's footprint, down
            # the slope at the same altitude, so that the LAND comes down beside the deck.
            self.hold_p = clear_point(self.hold_p, self.deck, HOLD_OUT_MARGIN_M)
            detail += ", moved off the deck's footprint"
        m.transition(S.ABORT_HOLD, reason, detail)

    # ----------------------------------------------------------------------------- holding
    def enter_hold(self, p_G: np.ndarray, purpose: HoldPurpose | None) -> None:
        """Enter ABORT_HOLD where the abort retract ended.

        Parameters
        ----------
        p_G : ndarray, shape (3,)
            Where to hover: vehicle position in G (m).
        purpose : HoldPurpose or None
            What ends the hold (calm air, a good estimate, ...).
        """
        self.hold_p = p_G
        self.hold_purpose = purpose
        self._calm_since = None
        self.machine.transition(S.ABORT_HOLD, Reason.PLAN_SEGMENT_DONE)

    def hold(self, t: float, st: VehicleState) -> Setpoint | None:
        """One tick of ABORT_HOLD: hover, and end the hold as its purpose says."""
        m = self.machine
        assert self.hold_p is not None and m.t_enter is not None
        c = self.config
        sp = Setpoint(self.hold_p.copy(), np.zeros(3), np.zeros(3), self.cursor.yaw)
        held = t - m.t_enter
        if self.hold_purpose is HoldPurpose.ESTIMATE:
            if st.landed:  # the vehicle's own EKF failsafe LAND came down during the hold
                self._finish_landed()
                return None
            if self.recovered(t, st):
                return self.abort_after_loss(st, f"after a hold of {held:.2f} s")
            if held >= c.estimate_loss_hold_s:
                if (
                    held < c.estimate_loss_hold_s + FOOTPRINT_WAIT_S
                    and self.deck is not None
                    and over_footprint(st.p_G, self.deck, FOOTPRINT_MARGIN_M)
                ):
                    # LAND here would come down on the deck: go on towards the hold point
                    # off the footprint a while (the vehicle's EKF failsafe may LAND anyway).
                    return sp
                if t - st.t > c.max_state_age_s:
                    # Link down: a LAND command would not arrive, and when it did it would
                    # land in place next to the roof. Hold on; the vehicle's GCS failsafe
                    # (RTL: climb first) acts if the link never comes back.
                    return sp
                # Last resort: the estimate has not come back, so no path can be flown.
                self.land_by_mode = True
                self._lost_land = True
                m.transition(S.ABORT_LAND, Reason.HOLD_DONE, "LAND mode")
                self.mode_land(st)
                return None
            return sp
        if self.hold_purpose is HoldPurpose.TILT:
            if held >= c.abort_hold_s:
                return self.start_return(st, Reason.HOLD_DONE, f"held {held:.2f} s")
            return sp
        if self.gust is not None:
            out, self.hold_p = self.gust.hold(t, st, self.hold_p, held)
            return out
        ep, ev = tracking_error(sp, st)
        calm = (
            ep <= c.settle_position_tol_m
            and ev <= c.settle_velocity_tol_m_s
            and st.tilt <= c.max_tilt
        )
        self._calm_since = (
            (self._calm_since if self._calm_since is not None else t) if calm else None
        )
        if self._calm_since is not None and t - self._calm_since >= c.calm_s:
            if self._gust_resumes < c.max_gust_resumes:
                self._gust_resumes += 1
                return self._resume_after_gust(st)
            return self.start_return(
                st, Reason.CALM, f"calm, but {c.max_gust_resumes} gust resumes used"
            )
        if held >= c.gust_hold_timeout_s:
            return self.start_return(st, Reason.HOLD_TIMEOUT, f"not calm after {held:.2f} s")
        return sp

    def _resume_after_gust(self, st: VehicleState) -> Setpoint:
        m, cur = self.machine, self.cursor
        done = self.ledger.fired_or_given_up()
        remaining = [i for i in self.index.nails if i not in done]
        detail = f"calm for {self.config.calm_s} s"
        if remaining and m.nailing_enabled:
            j = remaining[0]
            k = self.index.retry_resume[j]
            m.nail = None
            return cur.start_local(
                SegmentKind.TRANSFER,
                st,
                self.index.safety_p[j],
                S.TRANSFER,
                Reason.CALM,
                detail + f"; continue with nail {j}",
                cur.next_in_plan(k),
            )
        m.nail = None
        return cur.start_local(
            SegmentKind.RETURN,
            st,
            self.index.waypoint_p,
            S.RETURN,
            Reason.CALM,
            detail + "; no nails left",
            Next(S.LAND, self.index.land),
        )

    # ----------------------------------------------------------------------------- landing
    def landing(self, t: float, st: VehicleState, seg: Segment) -> Setpoint | None:
        """At the end of the landing segment ``seg``: wait for touchdown, or LAND mode."""
        cur = self.cursor
        if cur.land_end_t is None:
            cur.land_end_t = t
        if st.landed:
            self._finish_landed()
            return None
        if t - cur.land_end_t >= self.config.land_timeout_s:
            self.land_by_mode = True
            detail = f"no touchdown {self.config.land_timeout_s} s after the descent; LAND mode"
            self.machine.transition(self.machine.state, Reason.LAND_TIMEOUT, detail)
            self.mode_land(st)
            return None
        return cur.plan_setpoint(seg, seg.t_end)

    def recovered(self, t: float, st: VehicleState) -> bool:
        """Whether the estimate is healthy and fresh (the link delivers it) again."""
        return bool(st.position_healthy) and t - st.t <= self.config.max_state_age_s

    def abort_after_loss(self, st: VehicleState, detail: str) -> Setpoint:
        """Abort properly once the estimate and the link are back, instead of LAND in place.

        LAND descends vertically, and next to a sloped roof the deck is below the vehicle (a
        strike). The way home is a re-planned return from the estimated state, which the path
        guard first backs off along the roof normal where the direct path would bring a rotor
        disc near the deck; then the landing at home. A vehicle whose own EKF failsafe took LAND
        during the loss is taken back to GUIDED first.
        """
        self.hold_purpose = None
        self.land_by_mode = False
        self._lost_land = False
        self._land_mode_sent = False
        self.after_loss = True
        if st.mode is not FlightMode.GUIDED:
            self.autopilot.set_mode(FlightMode.GUIDED)
            detail += f"; {st.mode.value} -> GUIDED"
        if self.deck is not None and over_footprint(st.p_G, self.deck, FOOTPRINT_MARGIN_M):
            # Over the deck's footprint (a LAND or a hold beside the deck): leave it first,
            # then return. The setpoint steps path_backoff_m along the roof normal away from
            # the roof (a path from the state would keep a LAND's descent for most of a
            # second, as abort_away says), then goes down the slope off the footprint.
            up = np.asarray(st.p_G, float) - self.deck.R_G2R[2, :] * self.config.path_backoff_m
            return self.cursor.start_local(
                SegmentKind.RETRACT,
                replace(st, p_G=up, v_G=np.zeros(3)),
                clear_point(up, self.deck),
                S.ABORT_RETRACT,
                Reason.ESTIMATE_BACK,
                detail + "; off the deck's footprint first, then return and land at home",
                Next(S.ABORT_RETURN),
            )
        return self.start_return(st, Reason.ESTIMATE_BACK, detail + "; return and land at home")

    def land_tick(self, t: float, st: VehicleState) -> Setpoint | None:
        """One tick in LAND mode; a last-resort LAND is left once the estimate is back."""
        if self._lost_land and not st.landed and self.recovered(t, st):
            return self.abort_after_loss(st, "in LAND mode")
        self.mode_land(st)
        return None

    def mode_land(self, st: VehicleState) -> None:
        """Descend in the autopilot's LAND mode (asked until it accepts); finish on touchdown."""
        if not self._land_mode_sent:
            self._land_mode_sent = bool(self.autopilot.set_mode(FlightMode.LAND))
        if st.landed:
            self._finish_landed()

    def _finish_landed(self) -> None:
        self.autopilot.disarm()
        to = S.DONE if self.machine.state is S.LAND else S.ABORTED
        self.machine.transition(to, Reason.LANDED_DISARMED)
