"""The steps of one nail: APPROACH, CONTACT, FIRED, and the relay through the interlock.

An approach follows the plan into the roof; the tooltip switch moves it to CONTACT, where
the interlock counts the press to a fire. An attempt that ends without a counted fire (no
contact by the window close, early contact, a press too short, tip slip) retracts from the
vehicle's estimated state and retries the nail or skips it, as :class:`ExecutiveConfig`
says. After a fire the executive retracts from the estimated state to the next safety point.
With ``config.press.mode`` thrust (:mod:`aeroroof.executive.press`) the last centimetres are
flown slowly and the press from the touch to the fire is a GUIDED attitude/thrust target.
With a nailer that reports the vehicle's relay the press counts only the reported closure and a
fire is the vehicle's report (:mod:`aeroroof.executive.fire_confirm`).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import replace

import numpy as np

from aeroroof.executive.config import ExecutiveConfig, FaultPolicy
from aeroroof.executive.cursor import PlanCursor
from aeroroof.executive.fire_clearance import fire_clearance, press_clearance
from aeroroof.executive.fire_confirm import FireConfirm
from aeroroof.executive.guards import BelievedDeck
from aeroroof.executive.interlock import Interlock, InterlockInputs
from aeroroof.executive.ledger import NailLedger
from aeroroof.executive.machine import MissionMachine
from aeroroof.executive.monitors import in_plane, tip_estimate_G
from aeroroof.executive.paths import PlanIndex
from aeroroof.executive.press import ThrustPress
from aeroroof.executive.reaim import AimGate
from aeroroof.executive.slip_forecast import past_no_return, slip_forecast
from aeroroof.executive.states import NAILING_STATES, FireSource, MissionState, Reason
from aeroroof.executive.tip_face import TipFace, tip_on_face
from aeroroof.geometry.transforms import Transform
from aeroroof.guidance.segments import Segment, SegmentKind
from aeroroof.interfaces import Setpoint, VehicleState

__all__ = ["NailSteps"]

S = MissionState


class NailSteps:
    """Steps the nailing states of the executive and drives the interlock.

    Parameters
    ----------
    index
        Plan look-ups (windows, safety points, where to resume).
    config
        Limits and policies.
    hold_s
        Press time the interlock counts to a fire (s).
    interlock
        The executive's interlock.
    p_tip_V : ndarray, shape (3,)
        Tooltip in the vehicle frame V (m).
    roof_n_G : ndarray, shape (3,)
        Unit roof normal z_R in G; tip slip is measured in the roof plane.
    machine, cursor, ledger
        The executive's mission state, setpoint source and nail bookkeeping.
    T_R2G
        The believed roof pose (the approach slip check's safety point is in R).
    deck_lw : (float, float)
        Believed deck extent along x_R and y_R (m), for the interlock's tip-on-face gate.
    """

    def __init__(
        self,
        index: PlanIndex,
        config: ExecutiveConfig,
        hold_s: float,
        interlock: Interlock,
        p_tip_V: np.ndarray,
        roof_n_G: np.ndarray,
        machine: MissionMachine,
        cursor: PlanCursor,
        ledger: NailLedger,
        T_R2G: Transform,
        deck_lw: tuple[float, float] = (np.inf, np.inf),
    ) -> None:
        self.T_R2G = T_R2G
        self.deck_length_m, self.deck_width_m = deck_lw
        self.reports_fires: Callable[[], bool] = lambda: False
        """Whether the nailer reports fires, asked at each counted fire (a remote nailer knows
        only once its first report arrived)."""
        self.index = index
        self.config = config
        self.hold_s = hold_s
        self.interlock = interlock
        self.p_tip_V = p_tip_V
        self.roof_n_G = roof_n_G
        self.machine = machine
        self.cursor = cursor
        self.ledger = ledger
        self.press: ThrustPress | None = None
        """The thrust press (``config.press.mode`` thrust), set by the executive; None: the
        press follows the plan."""
        self._press_attempt: object | None = None
        self._press_over = False
        self.aim: AimGate | None = None
        """The camera's aim gate (set by the executive; None: no gate)."""
        self.confirm = FireConfirm(index, config, interlock, machine, cursor, ledger)
        """Fire confirmation by the vehicle's report (its ``relay_report`` set by the
        executive)."""
        self.tool_hold_s = hold_s
        """The tool's own hold time (s), for the slip forecast (set by the executive)."""
        self.slope_deg = 90.0
        """The roof's slope (deg), for the slip forecast (set by the executive)."""
        self.deck_of: Callable[[], BelievedDeck | None] = lambda: None
        """The believed deck of the plane under way, for the fire-clearance gate (set by the
        executive; None: no gate)."""

    def step(
        self, t: float, st: VehicleState, switch: bool, seg: Segment, tau: float
    ) -> Setpoint | None:
        """One tick in APPROACH or CONTACT at plan time ``tau`` (s) of plan segment ``seg``."""
        nail = self.machine.nail
        if nail in self.ledger.awaiting:
            sp = self.confirm.waiting_step(t, st)
            return sp if self.press is None else self._thrust_press(st, sp)
        if nail in self.ledger.reported and not self.pressing(nail):
            return self.nailer_fired(st, "the nailer reported a fire and the press ended")
        if nail in self.ledger.reported and self.confirm.active:
            if self.ledger.attempt.report_seen:
                return self.nailer_fired(st, "the vehicle reported the fire: the press ends")
            # The press ends at the next tick: a tick stamped with the report's own time_boot_ms
            # (the ground's clock) then never reads as an open command at the fire.
            self.ledger.attempt.report_seen = True
        if self.aim is not None and not self.aim.fresh(t):
            # Never approach into contact nor press without a fresh camera fix.
            detail = self.aim.describe(t)
            return self._failed_attempt(st, Reason.NO_FRESH_FIX, detail, self.config.on_no_contact)
        if self.machine.state is S.APPROACH:
            sp = self._approach(t, st, switch, seg, tau)
        else:
            sp = self._contact(t, st, switch, seg, tau)
        return sp if self.press is None else self._thrust_press(st, sp)

    def _thrust_press(self, st: VehicleState, sp: Setpoint | None) -> Setpoint | None:
        """Fly the thrust press: a slow final approach, then the press from the first touch.

        Within ``slow_standoff_m`` of the believed deck (estimated tip) the approach goes on
        at ``slow_speed_m_s`` (for at most ``slow_timeout_factor`` times its nominal time);
        from the first switch closure (or ``engage_depth_m``) to the approach's end, the
        press's attitude/thrust target. Anything that leaves APPROACH/CONTACT ends it, and so
        does an engagement on the estimate with no closure within ``overrun_m`` further
        (the approach then goes on along the plan, to its no-contact retry).
        """
        press, c = self.press, self.config.press
        assert press is not None
        nail, attempt = self.machine.nail, self.ledger.attempt
        if self.machine.state not in (S.APPROACH, S.CONTACT) or nail is None or sp is None:
            press.end()
            return sp
        if attempt is not self._press_attempt:  # a new approach: a new press
            press.end()
            self._press_attempt, self._press_over = attempt, False
        tip = tip_estimate_G(st, self.p_tip_V)
        depth = float((tip - self.index.windows[nail].p_nail_G) @ self.roof_n_G)
        if self._press_over:
            return sp
        deep = c.engage_depth_m is not None and depth >= c.engage_depth_m
        if press.active and not attempt.pressed and depth > (c.engage_depth_m or 0.0) + c.overrun_m:
            # engaged on the estimate, no touch: the deck is not where it was believed
            press.end()
            self._press_over = True
            return sp
        if press.active or attempt.pressed or deep:
            if not press.active:
                press.start(st.t, st, float(sp.yaw))
            return press.setpoint(st.t, st)
        t_slow = press.slow_started
        if depth < -c.slow_standoff_m and t_slow is None:
            return sp
        if t_slow is not None and st.t - t_slow > c.slow_timeout_factor * c.slow_time_s:
            return sp  # the deck is farther than believed: the plan's approach pushes on
        return press.slow_setpoint(sp, st.t, self.roof_n_G)

    def _approach(
        self, t: float, st: VehicleState, switch: bool, seg: Segment, tau: float
    ) -> Setpoint | None:
        nail = self.machine.nail
        assert nail is not None
        attempt = self.ledger.attempt
        w = self.index.windows[nail]
        if switch:
            if tau < w.t_open:
                detail = (
                    f"switch pressed at plan time {tau:.3f} s before the window {w.t_open:.3f} s"
                )
                return self._failed_attempt(
                    st, Reason.EARLY_CONTACT, detail, self.config.on_no_contact
                )
            attempt.pressed = True
            # Slip is drift while pressed: measured from the start of each press.
            attempt.tip0_G = tip_estimate_G(st, self.p_tip_V)
            attempt.press_t = t
            attempt.late_slip = False
            attempt.clear0_m = press_clearance(st, self.deck_of())
            self.machine.transition(S.CONTACT, Reason.SWITCH_PRESSED, f"plan time {tau:.3f} s")
            return self._contact(t, st, switch, seg, tau)
        slip = self._approach_slip(st, w.p_nail_G)
        if slip is not None:
            return self._failed_attempt(st, Reason.APPROACH_SLIP, slip, self.config.on_slip)
        if tau >= seg.t_end:
            if attempt.pressed:
                reason, detail = Reason.PRESS_TOO_SHORT, f"press under {self.hold_s:.3f} s"
            else:
                reason, detail = (
                    Reason.NO_CONTACT,
                    f"no press by the window close {w.t_close:.3f} s",
                )
            return self._failed_attempt(st, reason, detail, self.config.on_no_contact)
        return self.cursor.plan_setpoint(seg, tau)

    def _approach_slip(self, st: VehicleState, p_nail_G: np.ndarray) -> str | None:
        """Describe an approach slip, if any (None otherwise).

        Near the deck in the approach: the estimated tip's drift in the roof plane since it
        came within ``approach_slip_range_m`` of the deck, if beyond ``approach_slip_limit_m``.

        The approach flies the tip along the roof normal onto the nail point, so near the deck
        a move in the roof plane is the tip sliding on the shingle before the switch closes
        (or the vehicle pushed sideways): the slip check of CONTACT, started earlier. Measured
        from where the tip came near, not from the planned line, so the tip's offset from the
        line that the tool geometry and the contact attitude leave does not count.
        """
        c = self.config
        if c.approach_slip_limit_m is None:
            return None
        tip = tip_estimate_G(st, self.p_tip_V)
        depth = float((tip - p_nail_G) @ self.roof_n_G)  # along z_R: 0 on the deck, < 0 off it
        attempt = self.ledger.attempt
        if abs(depth) > c.approach_slip_range_m:
            # Off the deck, or past the believed deck with no switch closed (the deck is not
            # where it was believed: no contact, nothing to slide on).
            attempt.near_tip0_G = None
            return None
        if attempt.near_tip0_G is None:
            attempt.near_tip0_G = tip
            return None
        slip = float(np.linalg.norm(in_plane(tip - attempt.near_tip0_G, self.roof_n_G)))
        if slip <= c.approach_slip_limit_m:
            return None
        return (
            f"tip drift {slip:.4f} m in the roof plane > {c.approach_slip_limit_m} m, "
            f"{-depth:.3f} m off the deck"
        )

    def _contact(
        self, t: float, st: VehicleState, switch: bool, seg: Segment, tau: float
    ) -> Setpoint | None:
        c = self.config
        if not switch:
            self.machine.transition(S.APPROACH, Reason.SWITCH_RELEASED)
            return self._approach(t, st, switch, seg, tau)
        attempt = self.ledger.attempt
        since = attempt.vehicle_open_since
        if since is not None and t - since >= c.fire_confirm_timeout_s:
            # The vehicle will not close again in this press (its hold ran out after an enable
            # timed out): lift off and press again rather than wait for the window's close.
            detail = f"the vehicle kept its relay open {t - since:.3f} s while commanded closed"
            return self._failed_attempt(st, Reason.VEHICLE_RELAY_OPEN, detail, c.on_no_contact)
        assert attempt.tip0_G is not None
        drift = tip_estimate_G(st, self.p_tip_V) - attempt.tip0_G
        slip = float(np.linalg.norm(in_plane(drift, self.roof_n_G)))
        pressed_s = None if attempt.press_t is None else t - attempt.press_t
        if slip > c.slip_limit_m and not attempt.late_slip:
            detail = f"tip drift {slip:.4f} m in the roof plane > {c.slip_limit_m} m"
            if (
                pressed_s is None
                or not c.slip_forecast.commit_late
                or not past_no_return(pressed_s, self.tool_hold_s, c.slip_forecast.release_s)
            ):
                return self._failed_attempt(st, Reason.TIP_SLIP, detail, c.on_slip)
            # Past the point of no return an open relay cannot stop a welded tool: go on.
            attempt.late_slip = True
            detail += f" {pressed_s:.3f} s into the press, past its point of no return; pressed on"
            self.machine.transition(S.CONTACT, Reason.LATE_SLIP, detail)
        if pressed_s is not None:
            why = slip_forecast(
                slip, pressed_s, self.tool_hold_s, c.slip_limit_m, c.slip_forecast, self.slope_deg
            )
            if why is not None:
                return self._failed_attempt(st, Reason.TIP_SLIP, why, c.on_slip)
            press = (pressed_s, self.tool_hold_s, attempt.clear0_m)
            room = fire_clearance(
                st, self.deck_of(), press, c.slip_forecast.release_s, c.fire_clearance
            )
            if room is not None:
                return self._failed_attempt(st, Reason.FIRE_CLEARANCE, room, c.on_slip)
        if tau > seg.t_end:
            # The press may complete after the approach's end: the setpoint waits there.
            if attempt.grace_start is None:
                attempt.grace_start = t
            tau = self.cursor.hold_at_end(t, seg)
            if t - attempt.grace_start >= c.press_grace_s:
                detail = f"press not complete {c.press_grace_s} s after the window close"
                return self._failed_attempt(st, Reason.PRESS_TOO_SHORT, detail, c.on_no_contact)
        return self.cursor.plan_setpoint(seg, tau)

    def _failed_attempt(
        self, st: VehicleState, reason: Reason, detail: str, policy: FaultPolicy
    ) -> Setpoint | None:
        """Retract from the actual state after a nail attempt without a counted fire."""
        i = self.machine.nail
        assert i is not None
        book = self.ledger
        if i in book.reported:
            return self.nailer_fired(st, f"{reason.value}: {detail}")
        book.failures[i] += 1
        if policy is FaultPolicy.RETRY and book.failures[i] < self.config.max_attempts_per_nail:
            target, k = self.index.safety_p[i], self.index.retry_resume[i]
            detail += f"; retry (attempt {book.failures[i] + 1})"
        else:
            book.skipped.append(i)
            target, k = self.index.next_p[i], self.index.next_resume[i]
            detail += "; skip"
        nxt = self.cursor.next_in_plan(k)
        lift = self.config.slip_forecast.lift_m
        if lift is not None and self.machine.state is S.CONTACT:
            # The tip is pressed: a climb takes it off the deck without the tilt that a move
            # sideways needs (slip_forecast module); the path is planned (and checked) from
            # the lifted point, where the setpoint steps now.
            p_up = np.asarray(st.p_G, float) + np.array([0.0, 0.0, -lift])
            st = replace(st, p_G=p_up, v_G=np.zeros(3))
            detail += f"; setpoint stepped {lift} m up first (the tip is pressed)"
        return self.cursor.start_local(
            SegmentKind.RETRACT, st, target, S.RETRACT, reason, detail, nxt
        )

    def pressing(self, nail: int | None) -> bool:
        """Whether the relay is closed for a press of ``nail``."""
        m = self.interlock.memory
        return m.relay_closed and m.press_nail == nail

    def nailer_fired(self, st: VehicleState, detail: str) -> Setpoint | None:
        """Handle a fire the nailer reported but the press count did not complete.

        The nail is recorded as fired and never armed again.
        """
        i = self.machine.nail
        assert i is not None
        self.ledger.blocked.add(i)
        self.ledger.confirmed[i] = True  # the report is the confirmation
        t = self.machine.t
        if self.confirm.active:
            # The vehicle's report has its own time (a late one: where the tip was then).
            t = min((ev.t for ev in self.ledger.nailer_fires if ev.nail == i), default=t)
        self.ledger.record_fire(
            i, t, self.interlock.last.press_held_s, FireSource.NAILER_REPORT, st.p_G
        )
        self.machine.transition(S.FIRED, Reason.NAILER_REPORTED_FIRE, detail)
        return self.cursor.last_sp

    def retract_after_fire(self, st: VehicleState) -> Setpoint:
        """Leave FIRED: retract from the estimated state to the next safety point."""
        i = self.machine.nail
        assert i is not None
        k = self.index.next_resume[i]
        return self.cursor.start_local(
            SegmentKind.RETRACT,
            st,
            self.index.next_p[i],
            S.RETRACT,
            Reason.RETRACT_AFTER_FIRE,
            "from the estimated state",
            self.cursor.next_in_plan(k),
        )

    def _tip_on_face(self, st: VehicleState, p_nail_G: np.ndarray | None) -> bool:
        """Return the interlock's tip-on-face gate (True when off or no nail is worked on)."""
        c = self.config
        if c.tip_face_nail_tol_m is None or p_nail_G is None:
            return True
        R_G2R = np.asarray(self.T_R2G.R, float).T
        t_G = np.asarray(self.T_R2G.t, float)
        tip_R = R_G2R @ (tip_estimate_G(st, self.p_tip_V) - t_G)
        nail_R = R_G2R @ (np.asarray(p_nail_G, float) - t_G)
        tol = TipFace(c.tip_face_margin_m, c.tip_face_plane_tol_m, c.tip_face_nail_tol_m)
        return tip_on_face(tip_R, nail_R, self.deck_length_m, self.deck_width_m, tol)

    def update_interlock(self, t: float, st: VehicleState, switch: bool) -> bool:
        """Step the interlock on this tick's readings; returns the relay command."""
        m, book = self.machine, self.ledger
        nail = m.nail
        w = self.index.windows.get(nail) if nail is not None else None
        tau = self.cursor.tau
        in_window = w is not None and m.state in NAILING_STATES and w.t_open <= tau <= w.t_close
        attempt = book.attempt
        if in_window and w is not None and attempt.window_deadline_t is None:
            # Fixed on the autopilot clock at the window's opening; the plan clock may stop.
            t_opened = t - (tau - w.t_open)
            attempt.window_deadline_t = (
                t_opened + (w.t_close - w.t_open) + self.config.window_grace_s
            )
        deadline = attempt.window_deadline_t if attempt.window_deadline_t is not None else np.inf
        was_closed = self.pressing(nail)
        relay = self.interlock.update(
            InterlockInputs(
                t=t,
                state=m.state,
                nail=nail,
                switch_pressed=switch,
                tilt=st.tilt,
                estimate_healthy=bool(st.position_healthy),
                in_window=in_window,
                # A reported fire blocks every later press of the nail; a press under way may
                # still complete its count.
                nail_fired=nail in book.blocked
                or (nail in book.reported and not self.pressing(nail)),
                nailing_enabled=m.nailing_enabled,
                window_deadline_t=float(deadline),
                tip_on_face=self._tip_on_face(st, w.p_nail_G if w is not None else None),
                relay_reported=self.confirm.report,
            )
        )
        if was_closed and not relay and in_window and t > deadline:
            detail = f"relay opened at the window's deadline {deadline:.3f} s (autopilot clock)"
            m.transition(m.state, Reason.WINDOW_DEADLINE, detail)
        if relay:
            book.armed_nail = nail
        reported = self.confirm.report is True
        if relay and was_closed and attempt.vehicle_closed and not reported:
            detail = "the vehicle reports the relay open while commanded closed: count restarts"
            m.transition(m.state, Reason.VEHICLE_RELAY_OPEN, detail)
            attempt.vehicle_open_since = t
        if not relay or reported:
            attempt.vehicle_open_since = None
        attempt.vehicle_closed = relay and reported
        d = self.interlock.last
        if d.fired_nail is not None and self.confirm.counted(d.fired_nail, t, d.press_held_s):
            detail = f"press {d.press_held_s:.3f} s counted; waiting for the vehicle's report"
            m.transition(m.state, Reason.NAIL_COUNTED, detail)
        elif d.fired_nail is not None:
            book.record_fire(d.fired_nail, t, d.press_held_s, FireSource.INTERLOCK_COUNT, st.p_G)
            if self.reports_fires():
                book.await_confirmation(d.fired_nail, t + self.config.fire_confirm_timeout_s)
            if m.state in NAILING_STATES:
                detail = f"press {d.press_held_s:.3f} s >= {self.hold_s:.3f} s"
                m.transition(S.FIRED, Reason.NAIL_FIRED, detail)
        return relay
