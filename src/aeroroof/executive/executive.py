"""The nailing executive: flies a :class:`MissionPlan` through an Autopilot and a Nailer.

Clock and rate. The executive reads only :meth:`Autopilot.time_s` and advances with
:meth:`Autopilot.wait_until` on a fixed grid of ``1 / exec_hz``; it never reads wall time.

Plan time. Setpoints come from the plan at ``tau = t - t_offset``. ``t_offset`` is set when
the take-off starts and changes whenever a phase takes longer or shorter than planned: a hold
extended until the vehicle settles, a press completing after the approach's end (the setpoint
waits there), and every re-planned path (retract after a fire or a failed attempt, transfer
after a gust), after which the plan resumes at the start of the segment that follows.
Setpoints are never sampled across a segment boundary into a retract of the plan: a retract
is always re-planned from the vehicle's estimated state (:mod:`aeroroof.executive.paths`).

Faults and their outcomes (limits in :class:`ExecutiveConfig`):

=====================  ===================================================================
fault                  outcome
=====================  ===================================================================
no contact by window   relay stays open; retract from the actual state; retry the nail
close (or press too    once (``on_no_contact: retry``) or skip it (``skip``)
short, early contact)
stuck switch (pressed  nailing disabled; ABORT_RETURN, ABORT_LAND, ABORTED
before the approach)
tip slip while         relay opens; retract; retry or skip (``on_slip``)
pressed
excessive tilt         relay opens, nailing disabled; ABORT_RETRACT (away from the roof, or
                       a stop), ABORT_HOLD ``abort_hold_s``, ABORT_RETURN, ABORT_LAND
estimate lost / link   relay opens, nailing disabled; ABORT_HOLD at the last good position
lost                   ``estimate_loss_hold_s``, then ABORT_LAND in the autopilot's LAND mode
low battery            nailing disabled; ABORT_RETRACT if near the roof; ABORT_RETURN,
                       ABORT_LAND
gust (tracking error   relay opens; ABORT_RETRACT (or stop), ABORT_HOLD until calm for
beyond limits)         ``calm_s``, then continue with the first unfinished nail; if not calm
                       within ``gust_hold_timeout_s`` (or resumes used up), ABORT_RETURN
=====================  ===================================================================
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import Enum

import numpy as np

from aeroroof.executive.config import ExecutiveConfig, FaultPolicy
from aeroroof.executive.faults import FaultOutcome, detect_fault
from aeroroof.executive.interlock import Interlock, InterlockInputs
from aeroroof.executive.monitors import in_plane, tip_estimate_G, tracking_error
from aeroroof.executive.paths import index_plan, path_from_state, stop_point
from aeroroof.executive.protocols import (
    Autopilot,
    FireEvent,
    FlightMode,
    Nailer,
    Setpoint,
    VehicleState,
)
from aeroroof.executive.record import ExecutiveResult, NailFire, TelemetryRecorder
from aeroroof.executive.states import (
    FLYING_STATES,
    NAILING_STATES,
    TERMINAL_STATES,
    ExitReason,
    FireSource,
    MissionState,
    Reason,
    Transition,
)
from aeroroof.guidance.plan import MissionPlan
from aeroroof.guidance.segments import Segment, SegmentKind

__all__ = ["NailingExecutive"]

S = MissionState

_STATE_OF_KIND = {
    SegmentKind.TAKEOFF: S.TAKEOFF,
    SegmentKind.HOLD: S.HOLD,
    SegmentKind.TRANSFER: S.TRANSFER,
    SegmentKind.APPROACH: S.APPROACH,
    SegmentKind.RETRACT: S.RETRACT,
    SegmentKind.RETURN: S.RETURN,
    SegmentKind.LAND: S.LAND,
}
_NEAR_ROOF = frozenset({S.APPROACH, S.CONTACT, S.FIRED, S.RETRACT})


class _HoldPurpose(str, Enum):
    GUST = "gust"
    TILT = "tilt"
    ESTIMATE = "estimate"


@dataclass(frozen=True)
class _Next:
    """What follows the re-planned path under way."""

    state: MissionState
    plan_index: int | None = None
    hold: _HoldPurpose | None = None


def _state_of(seg: Segment) -> MissionState:
    return _STATE_OF_KIND[seg.kind]


@dataclass
class _Attempt:
    """Contact bookkeeping of one approach."""

    tip0_G: np.ndarray | None = None
    pressed: bool = False
    grace_start: float | None = None


class NailingExecutive:
    """State machine that nails a shingle by following ``plan``.

    Parameters
    ----------
    plan
        The mission plan (:func:`aeroroof.guidance.plan.plan_mission`).
    autopilot, nailer
        Backends implementing the Protocols of :mod:`aeroroof.executive.protocols`.
    config
        Limits and timings; defaults when None.
    """

    def __init__(
        self,
        plan: MissionPlan,
        autopilot: Autopilot,
        nailer: Nailer,
        config: ExecutiveConfig | None = None,
    ) -> None:
        self.plan = plan
        self.autopilot = autopilot
        self.nailer = nailer
        self.config = ExecutiveConfig() if config is None else config
        g = plan.mission.guidance
        self._v_max, self._a_max, self._t_min = (
            g.transfer_v_max_m_s,
            g.transfer_a_max_m_s2,
            g.min_segment_s,
        )
        self._takeoff_alt_m = float(g.takeoff_G_m[2] - g.hold_waypoint_G_m[2])
        self.index = index_plan(plan)
        self.hold_s = self.config.hold_time(plan.mission.tool.fire_hold_s)
        self.interlock = Interlock(self.hold_s, self.config.max_tilt)
        self._roof_n_G = np.asarray(plan.T_R2G.R[:, 2], float)
        self.state = S.PREFLIGHT
        self._t = 0.0
        self._t_enter: float | None = None
        self._t_offset: float | None = None
        self._tau = float("nan")
        self._k = 0
        self._local: Segment | None = None
        self._next: _Next | None = None
        self._nail: int | None = None
        self._attempt = _Attempt()
        self._nailing_enabled = True
        self._hold_p: np.ndarray | None = None
        self._hold_purpose: _HoldPurpose | None = None
        self._calm_since: float | None = None
        self._gust_since: float | None = None
        self._settle_since: float | None = None
        self._gust_resumes = 0
        self._land_end_t: float | None = None
        self._land_by_mode = False
        self._land_mode_sent = False
        self._arm_ok = False
        self._armed_nail: int | None = None
        self._blocked: set[int] = set()
        self._reported: set[int] = set()
        self._last_sp: Setpoint | None = None
        self._last_good_p: np.ndarray | None = None
        self._last_st: VehicleState | None = None
        self._st: VehicleState
        self._abort_reason: Reason | None = None
        self._failure_exit: ExitReason | None = None
        self.transitions: list[Transition] = []
        self.fires: list[NailFire] = []
        self.nailer_fires: list[FireEvent] = []
        self.skipped: list[int] = []
        self.attempts: dict[int, int] = dict.fromkeys(self.index.nails, 0)
        self._failures: dict[int, int] = dict.fromkeys(self.index.nails, 0)
        self._recorder = TelemetryRecorder()
        self._t_first: float | None = None

    # ----------------------------------------------------------------------------- running
    def run(self, max_time_s: float) -> ExecutiveResult:
        """Tick at ``exec_hz`` on the autopilot clock until a terminal state or ``max_time_s``.

        The relay is commanded open when the run ends.
        """
        dt = self.config.dt
        t0 = float(self.autopilot.time_s())
        t_stop = t0 + max_time_s
        k = 0
        while self.tick() not in TERMINAL_STATES:
            now = float(self.autopilot.time_s())
            # Stay on the grid t0 + k dt; skip grid points a slow backend has already passed.
            k = max(k + 1, int(np.floor((now - t0) / dt)) + 1)
            t_next = t0 + k * dt
            if t_next > t_stop:
                break
            self.autopilot.wait_until(t_next)
        self.nailer.set_relay(False)
        # The disarm of the last tick shows only in a fresh report, which a remote autopilot
        # sends with some latency: wait for it (bounded) so the result says what happened.
        st = self.autopilot.state()
        t_give_up = float(self.autopilot.time_s()) + self.config.disarm_confirm_s
        while (
            st.armed
            and self.state in (MissionState.DONE, MissionState.ABORTED)
            and float(self.autopilot.time_s()) < t_give_up
        ):
            self.autopilot.wait_until(float(self.autopilot.time_s()) + dt)
            st = self.autopilot.state()
        self._last_st = st
        return self.result()

    def tick(self) -> MissionState:
        """One executive step: read, check faults, step the state, interlock, command, record."""
        if self.state in TERMINAL_STATES:
            return self.state
        t = float(self.autopilot.time_s())
        st = self.autopilot.state()
        switch = bool(self.nailer.switch_pressed())
        self._t = t
        self._st = st
        if self._t_first is None:
            self._t_first = t
            self._t_enter = t
        self._collect_nailer_fires()
        if self.state in FLYING_STATES:
            self._check_faults(t, st, switch)
        sp = self._step(t, st, switch)
        relay = self._update_interlock(t, st, switch)
        self.nailer.set_relay(relay)
        if sp is not None:
            self.autopilot.send_setpoint(sp)
            self._last_sp = sp
        if st.position_healthy:
            self._last_good_p = np.array(st.p_G, float)
        self._last_st = st
        self._recorder.add(
            t,
            self._tau,
            self.state,
            self._nail,
            sp,
            st,
            relay,
            switch,
            self.interlock.last.inhibit.value,
        )
        return self.state

    def result(self) -> ExecutiveResult:
        """The run so far as an :class:`ExecutiveResult`."""
        if self.state is S.DONE:
            all_fired = len(self.fires) == len(self.index.nails)
            exit_reason = ExitReason.COMPLETED if all_fired else ExitReason.COMPLETED_WITH_SKIPS
        elif self.state is S.ABORTED:
            exit_reason = ExitReason.ABORTED_LANDED
        elif self.state is S.FAILED and self._failure_exit is not None:
            exit_reason = self._failure_exit
        else:
            exit_reason = ExitReason.TIMED_OUT
        st = self._last_st
        t0 = self._t_first if self._t_first is not None else self._t
        return ExecutiveResult(
            transitions=tuple(self.transitions),
            final_state=self.state,
            exit_reason=exit_reason,
            abort_reason=self._abort_reason,
            fires=tuple(self.fires),
            nailer_fires=tuple(self.nailer_fires),
            skipped=tuple(self.skipped),
            attempts=dict(self.attempts),
            nail_count=len(self.index.nails),
            t_start=t0,
            t_end=self._t,
            landed=bool(st.landed) if st is not None else True,
            armed=bool(st.armed) if st is not None else False,
            _columns=self._recorder.columns(),
        )

    @property
    def plan_time(self) -> float:
        """Plan time ``tau = t - t_offset`` of the last tick (s), NaN before take-off."""
        return self._tau

    @property
    def t_offset(self) -> float | None:
        """Current plan time shift (s), None before take-off."""
        return self._t_offset

    # ----------------------------------------------------------------------------- helpers
    def _transition(self, to: MissionState, reason: Reason, detail: str = "") -> None:
        self.transitions.append(Transition(self._t, self.state, to, reason, self._nail, detail))
        self.state = to
        self._t_enter = self._t

    def _setpoint(self, seg: Segment, t: float) -> Setpoint:
        tc = min(max(t, seg.t_start), seg.t_end)
        p, v, a = seg.state(tc)
        return Setpoint(p, v, a, self.plan.yaw)

    def _start_local(
        self,
        kind: SegmentKind,
        st: VehicleState,
        target_G: np.ndarray,
        state: MissionState,
        reason: Reason,
        detail: str,
        nxt: _Next,
    ) -> Setpoint:
        """Begin a re-planned path from the estimated state; returns its first setpoint."""
        self._local = path_from_state(
            kind,
            self._t,
            st.p_G,
            st.v_G,
            target_G,
            self._v_max,
            self._a_max,
            self._t_min,
            self._nail,
        )
        self._next = nxt
        self._transition(state, reason, detail)
        return self._setpoint(self._local, self._t)

    def _resume_plan(self, k: int, state: MissionState, reason: Reason, detail: str = "") -> None:
        seg = self.plan.segments[k]
        self._k = k
        self._t_offset = self._t - seg.t_start
        self._tau = seg.t_start
        self._local = None
        self._next = None
        self._settle_since = None
        self._land_end_t = None
        self._nail = seg.nail
        if state is S.APPROACH:
            self._begin_approach()
        self._transition(state, reason, detail)

    def _begin_approach(self) -> None:
        if self._nail is not None:
            self.attempts[self._nail] += 1
        self._attempt = _Attempt()

    def _record_fire(self, nail: int, t: float, press_s: float, source: FireSource) -> None:
        p = np.array(self._st.p_G, float)
        self.fires.append(NailFire(nail, t, press_s, self.attempts.get(nail, 0), source, p))

    def _fired_or_given_up(self) -> set[int]:
        return {f.nail for f in self.fires} | set(self.skipped)

    def _collect_nailer_fires(self) -> None:
        for ev in self.nailer.poll_fired():
            nail = ev.nail if ev.nail is not None else self._armed_nail
            self.nailer_fires.append(FireEvent(ev.t, nail))
            if nail is not None:
                self._reported.add(nail)

    # ----------------------------------------------------------------------------- faults
    def _check_faults(self, t: float, st: VehicleState, switch: bool) -> None:
        s = self.state
        if self._land_by_mode or (
            s is S.ABORT_HOLD and self._hold_purpose is _HoldPurpose.ESTIMATE
        ):
            return
        fault, self._gust_since = detect_fault(
            s, t, st, switch, self._last_sp, self.config, self._roof_n_G, self._gust_since
        )
        if fault is None:
            return
        outcome = fault.outcome
        if outcome is FaultOutcome.HOLD_THEN_LAND_MODE:
            self._lost_abort(fault.reason, fault.detail)
        elif outcome is FaultOutcome.RETRACT_HOLD_RETURN:
            self._abort(
                fault.reason, fault.detail, st, _Next(S.ABORT_HOLD, None, _HoldPurpose.TILT)
            )
        elif outcome is FaultOutcome.RETRACT_RETURN:
            self._abort(fault.reason, fault.detail, st, _Next(S.ABORT_RETURN))
        else:
            self._abort(
                fault.reason, fault.detail, st, _Next(S.ABORT_HOLD, None, _HoldPurpose.GUST)
            )

    def _abort(self, reason: Reason, detail: str, st: VehicleState, nxt: _Next) -> None:
        """Leave nominal flight: retract or stop from the actual state, then ``nxt``."""
        if nxt.hold is not _HoldPurpose.GUST:
            self._nailing_enabled = False
        if self._abort_reason is None:
            self._abort_reason = reason
        s = self.state
        if nxt.state is S.ABORT_RETURN and s not in _NEAR_ROOF:
            self._start_return(st, reason, detail)
            return
        if s in _NEAR_ROOF:
            if s is S.RETRACT and self._local is not None:
                target = self._local.state(self._local.t_end)[0]
            elif self._nail is not None:
                target = self.index.safety_p[self._nail]
            else:
                target = stop_point(st.p_G, st.v_G, self._a_max)
            detail += "; retract to the safety point"
        else:
            target = stop_point(st.p_G, st.v_G, self._a_max)
            detail += "; stop"
        self._start_local(SegmentKind.RETRACT, st, target, S.ABORT_RETRACT, reason, detail, nxt)

    def _start_return(self, st: VehicleState, reason: Reason, detail: str) -> Setpoint:
        return self._start_local(
            SegmentKind.RETURN,
            st,
            self.index.waypoint_p,
            S.ABORT_RETURN,
            reason,
            detail,
            _Next(S.ABORT_LAND, self.index.land),
        )

    def _lost_abort(self, reason: Reason, detail: str) -> None:
        self._nailing_enabled = False
        if self._abort_reason is None:
            self._abort_reason = reason
        self._local = None
        self._next = None
        if self._last_good_p is not None:
            self._hold_p = self._last_good_p.copy()
        elif self._last_sp is not None:
            self._hold_p = np.array(self._last_sp.p_G, float)
        else:
            self._hold_p = np.array(self._st.p_G, float)
        self._hold_purpose = _HoldPurpose.ESTIMATE
        self._transition(S.ABORT_HOLD, reason, detail + "; hold the last good position")

    # ----------------------------------------------------------------------------- stepping
    def _step(self, t: float, st: VehicleState, switch: bool) -> Setpoint | None:
        if self.state is S.PREFLIGHT:
            self._preflight(t, st, switch)
            return None
        if self.state is S.ARMING:
            self._arming(t)
            return None
        if self.state is S.FIRED:
            return self._retract_after_fire(st)
        if self._local is not None:
            if t < self._local.t_end:
                return self._setpoint(self._local, t)
            self._finish_local(st)
            if self._local is not None:
                return self._setpoint(self._local, t)
        if self._land_by_mode:
            self._mode_land(st)
            return None
        if self.state is S.ABORT_HOLD:
            return self._abort_hold(t, st)
        if self.state in TERMINAL_STATES:
            return None
        return self._follow_plan(t, st, switch)

    def _preflight(self, t: float, st: VehicleState, switch: bool) -> None:
        c = self.config
        fail: tuple[Reason, str] | None = None
        if t - st.t > c.max_state_age_s:
            fail = (Reason.LINK_LOST, f"state age {t - st.t:.3f} s > {c.max_state_age_s} s")
        elif not st.position_healthy:
            fail = (Reason.ESTIMATE_LOST, "position estimate unhealthy")
        elif st.battery_fraction < c.takeoff_battery_fraction:
            fail = (
                Reason.LOW_BATTERY,
                f"battery {st.battery_fraction:.3f} < {c.takeoff_battery_fraction} for take-off",
            )
        elif switch:
            fail = (Reason.STUCK_SWITCH, "switch pressed on the ground")
        elif st.mode is not FlightMode.GUIDED and not self.autopilot.set_mode(FlightMode.GUIDED):
            fail = (Reason.MODE_REJECTED, f"GUIDED refused in {st.mode.value}")
        if fail is None:
            self._transition(S.ARMING, Reason.PREFLIGHT_OK)
            return
        assert self._t_enter is not None
        if t - self._t_enter >= c.preflight_timeout_s:
            self._abort_reason = fail[0]
            self._failure_exit = ExitReason.PREFLIGHT_FAILED
            self._transition(S.FAILED, fail[0], fail[1])

    def _arming(self, t: float) -> None:
        if not self._arm_ok:
            self._arm_ok = bool(self.autopilot.arm())
        took_off = self._arm_ok and (
            not self.config.use_takeoff_command or self.autopilot.takeoff(self._takeoff_alt_m)
        )
        if took_off:
            self._resume_plan(0, S.TAKEOFF, Reason.ARMED)
            return
        assert self._t_enter is not None
        if t - self._t_enter >= self.config.arming_timeout_s:
            if self._arm_ok:
                self.autopilot.disarm()
            self._abort_reason = Reason.ARMING_REJECTED
            self._failure_exit = ExitReason.ARMING_FAILED
            what = "take-off" if self._arm_ok else "arming"
            self._transition(S.FAILED, Reason.ARMING_REJECTED, f"{what} refused")

    def _finish_local(self, st: VehicleState) -> None:
        nxt = self._next
        assert self._local is not None and nxt is not None
        end = self._local.state(self._local.t_end)[0]
        self._local = None
        self._next = None
        if nxt.plan_index is not None:
            self._resume_plan(nxt.plan_index, nxt.state, Reason.PLAN_SEGMENT_DONE)
        elif nxt.state is S.ABORT_HOLD:
            self._hold_p = end
            self._hold_purpose = nxt.hold
            self._calm_since = None
            self._transition(S.ABORT_HOLD, Reason.PLAN_SEGMENT_DONE)
        else:
            self._start_return(st, Reason.PLAN_SEGMENT_DONE, "")

    def _follow_plan(self, t: float, st: VehicleState, switch: bool) -> Setpoint | None:
        assert self._t_offset is not None
        seg = self.plan.segments[self._k]
        tau = t - self._t_offset
        nail = self._nail
        if self.state in NAILING_STATES and nail in self._reported and not self._pressing(nail):
            return self._nailer_fired("the nailer reported a fire and the press ended")
        if self.state is S.APPROACH:
            return self._approach(t, st, switch, seg, tau)
        if self.state is S.CONTACT:
            return self._contact(t, st, switch, seg, tau)
        if tau >= seg.t_end:
            if seg.kind is SegmentKind.LAND:
                return self._landing(t, st, seg)
            if seg.kind is SegmentKind.HOLD and not self._settled(seg, st):
                tau = self._extend_hold(t, st, seg)
                if self.state is not S.HOLD:
                    return self._setpoint(self._local, t) if self._local is not None else None
            else:
                detail = "settled" if seg.kind is SegmentKind.HOLD else ""
                nxt = self.plan.segments[self._k + 1]
                self._advance(_state_of(nxt), detail)
                seg = nxt
        self._tau = tau
        return self._setpoint(seg, tau)

    def _advance(self, state: MissionState, detail: str) -> None:
        """Move to the next plan segment without changing the plan time."""
        self._k += 1
        self._settle_since = None
        self._nail = self.plan.segments[self._k].nail
        if state is S.APPROACH:
            self._begin_approach()
        reason = Reason.SETTLED if detail == "settled" else Reason.PLAN_SEGMENT_DONE
        self._transition(state, reason, detail)

    def _settled(self, seg: Segment, st: VehicleState) -> bool:
        sp = self._setpoint(seg, seg.t_end)
        ep, ev = tracking_error(sp, st)
        c = self.config
        return ep <= c.settle_position_tol_m and ev <= c.settle_velocity_tol_m_s

    def _extend_hold(self, t: float, st: VehicleState, seg: Segment) -> float:
        """Wait at the hold's end (plan time frozen) until settled; a gust hold if too long."""
        if self._settle_since is None:
            self._settle_since = t
        self._t_offset = t - seg.t_end
        waited = t - self._settle_since
        if waited > self.config.max_settle_extension_s:
            sp = self._setpoint(seg, seg.t_end)
            ep, ev = tracking_error(sp, st)
            detail = f"not settled after {waited:.2f} s: error {ep:.3f} m, {ev:.3f} m/s"
            self._abort(
                Reason.NOT_SETTLED, detail, st, _Next(S.ABORT_HOLD, None, _HoldPurpose.GUST)
            )
        return seg.t_end

    def _approach(
        self, t: float, st: VehicleState, switch: bool, seg: Segment, tau: float
    ) -> Setpoint | None:
        assert self._nail is not None
        w = self.index.windows[self._nail]
        if switch:
            if tau < w.t_open:
                detail = (
                    f"switch pressed at plan time {tau:.3f} s before the window {w.t_open:.3f} s"
                )
                return self._failed_attempt(
                    st, Reason.EARLY_CONTACT, detail, self.config.on_no_contact
                )
            self._attempt.pressed = True
            # Slip is drift while pressed: measured from the start of each press.
            self._attempt.tip0_G = tip_estimate_G(st, self.plan.p_tip_V)
            self._transition(S.CONTACT, Reason.SWITCH_PRESSED, f"plan time {tau:.3f} s")
            return self._contact(t, st, switch, seg, tau)
        if tau >= seg.t_end:
            if self._attempt.pressed:
                reason, detail = Reason.PRESS_TOO_SHORT, f"press under {self.hold_s:.3f} s"
            else:
                reason, detail = (
                    Reason.NO_CONTACT,
                    f"no press by the window close {w.t_close:.3f} s",
                )
            return self._failed_attempt(st, reason, detail, self.config.on_no_contact)
        self._tau = tau
        return self._setpoint(seg, tau)

    def _contact(
        self, t: float, st: VehicleState, switch: bool, seg: Segment, tau: float
    ) -> Setpoint | None:
        c = self.config
        if not switch:
            self._transition(S.APPROACH, Reason.SWITCH_RELEASED)
            return self._approach(t, st, switch, seg, tau)
        assert self._attempt.tip0_G is not None
        drift = tip_estimate_G(st, self.plan.p_tip_V) - self._attempt.tip0_G
        slip = float(np.linalg.norm(in_plane(drift, self._roof_n_G)))
        if slip > c.slip_limit_m:
            detail = f"tip drift {slip:.4f} m in the roof plane > {c.slip_limit_m} m"
            return self._failed_attempt(st, Reason.TIP_SLIP, detail, c.on_slip)
        if tau > seg.t_end:
            if self._attempt.grace_start is None:
                self._attempt.grace_start = t
            self._t_offset = t - seg.t_end
            tau = seg.t_end
            if t - self._attempt.grace_start >= c.press_grace_s:
                detail = f"press not complete {c.press_grace_s} s after the window close"
                return self._failed_attempt(st, Reason.PRESS_TOO_SHORT, detail, c.on_no_contact)
        self._tau = tau
        return self._setpoint(seg, tau)

    def _failed_attempt(
        self, st: VehicleState, reason: Reason, detail: str, policy: FaultPolicy
    ) -> Setpoint | None:
        """Retract from the actual state after a nail attempt without a counted fire."""
        i = self._nail
        assert i is not None
        if i in self._reported:
            return self._nailer_fired(f"{reason.value}: {detail}")
        self._failures[i] += 1
        if policy is FaultPolicy.RETRY and self._failures[i] < self.config.max_attempts_per_nail:
            target, k = self.index.safety_p[i], self.index.retry_resume[i]
            detail += f"; retry (attempt {self._failures[i] + 1})"
        else:
            self.skipped.append(i)
            target, k = self.index.next_p[i], self.index.next_resume[i]
            detail += "; skip"
        nxt = _Next(_state_of(self.plan.segments[k]), k)
        return self._start_local(SegmentKind.RETRACT, st, target, S.RETRACT, reason, detail, nxt)

    def _pressing(self, nail: int | None) -> bool:
        m = self.interlock.memory
        return m.relay_closed and m.press_nail == nail

    def _nailer_fired(self, detail: str) -> Setpoint | None:
        """The nailer reported a fire the count did not complete: never arm the nail again."""
        i = self._nail
        assert i is not None
        self._blocked.add(i)
        self._record_fire(i, self._t, self.interlock.last.press_held_s, FireSource.NAILER_REPORT)
        self._transition(S.FIRED, Reason.NAILER_REPORTED_FIRE, detail)
        return self._last_sp

    def _retract_after_fire(self, st: VehicleState) -> Setpoint:
        i = self._nail
        assert i is not None
        k = self.index.next_resume[i]
        nxt = _Next(_state_of(self.plan.segments[k]), k)
        return self._start_local(
            SegmentKind.RETRACT,
            st,
            self.index.next_p[i],
            S.RETRACT,
            Reason.RETRACT_AFTER_FIRE,
            "from the estimated state",
            nxt,
        )

    def _abort_hold(self, t: float, st: VehicleState) -> Setpoint | None:
        assert self._hold_p is not None and self._t_enter is not None
        c = self.config
        sp = Setpoint(self._hold_p.copy(), np.zeros(3), np.zeros(3), self.plan.yaw)
        held = t - self._t_enter
        if self._hold_purpose is _HoldPurpose.ESTIMATE:
            if held >= c.estimate_loss_hold_s:
                self._land_by_mode = True
                self._transition(S.ABORT_LAND, Reason.HOLD_DONE, "LAND mode")
                self._mode_land(st)
                return None
            return sp
        if self._hold_purpose is _HoldPurpose.TILT:
            if held >= c.abort_hold_s:
                return self._start_return(st, Reason.HOLD_DONE, f"held {held:.2f} s")
            return sp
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
            return self._start_return(
                st, Reason.CALM, f"calm, but {c.max_gust_resumes} gust resumes used"
            )
        if held >= c.gust_hold_timeout_s:
            return self._start_return(st, Reason.HOLD_TIMEOUT, f"not calm after {held:.2f} s")
        return sp

    def _resume_after_gust(self, st: VehicleState) -> Setpoint:
        done = self._fired_or_given_up()
        remaining = [i for i in self.index.nails if i not in done]
        detail = f"calm for {self.config.calm_s} s"
        if remaining and self._nailing_enabled:
            j = remaining[0]
            k = self.index.retry_resume[j]
            self._nail = None
            nxt = _Next(_state_of(self.plan.segments[k]), k)
            return self._start_local(
                SegmentKind.TRANSFER,
                st,
                self.index.safety_p[j],
                S.TRANSFER,
                Reason.CALM,
                detail + f"; continue with nail {j}",
                nxt,
            )
        self._nail = None
        return self._start_local(
            SegmentKind.RETURN,
            st,
            self.index.waypoint_p,
            S.RETURN,
            Reason.CALM,
            detail + "; no nails left",
            _Next(S.LAND, self.index.land),
        )

    def _landing(self, t: float, st: VehicleState, seg: Segment) -> Setpoint | None:
        if self._land_end_t is None:
            self._land_end_t = t
        if st.landed:
            self._finish_landed()
            return None
        if t - self._land_end_t >= self.config.land_timeout_s:
            self._land_by_mode = True
            detail = f"no touchdown {self.config.land_timeout_s} s after the descent; LAND mode"
            self._transition(self.state, Reason.LAND_TIMEOUT, detail)
            self._mode_land(st)
            return None
        self._tau = seg.t_end
        return self._setpoint(seg, seg.t_end)

    def _mode_land(self, st: VehicleState) -> None:
        if not self._land_mode_sent:
            self._land_mode_sent = bool(self.autopilot.set_mode(FlightMode.LAND))
        if st.landed:
            self._finish_landed()

    def _finish_landed(self) -> None:
        self.autopilot.disarm()
        to = S.DONE if self.state is S.LAND else S.ABORTED
        self._transition(to, Reason.LANDED_DISARMED)

    # ----------------------------------------------------------------------------- interlock
    def _update_interlock(self, t: float, st: VehicleState, switch: bool) -> bool:
        nail = self._nail
        w = self.index.windows.get(nail) if nail is not None else None
        in_window = (
            w is not None and self.state in NAILING_STATES and w.t_open <= self._tau <= w.t_close
        )
        relay = self.interlock.update(
            InterlockInputs(
                t=t,
                state=self.state,
                nail=nail,
                switch_pressed=switch,
                tilt=st.tilt,
                estimate_healthy=bool(st.position_healthy),
                in_window=in_window,
                # A reported fire blocks every later press of the nail; a press under way may
                # still complete its count.
                nail_fired=nail in self._blocked
                or (nail in self._reported and not self._pressing(nail)),
                nailing_enabled=self._nailing_enabled,
            )
        )
        if relay:
            self._armed_nail = nail
        d = self.interlock.last
        if d.fired_nail is not None:
            self._record_fire(d.fired_nail, t, d.press_held_s, FireSource.INTERLOCK_COUNT)
            if self.state in NAILING_STATES:
                detail = f"press {d.press_held_s:.3f} s >= {self.hold_s:.3f} s"
                self._transition(S.FIRED, Reason.NAIL_FIRED, detail)
        return relay
