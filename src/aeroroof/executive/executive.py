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

Faults and their outcomes: the table in :mod:`aeroroof.executive.faults`.

Every re-planned path is checked against the believed deck
(:mod:`aeroroof.executive.safe_paths`); the interlock's window is a deadline on the autopilot
clock (``window_grace_s``); counted fires are confirmed by the nailer's reports, and where the
nailer reports the vehicle's relay a nail is placed only on the vehicle's fire report, else
re-pressed (:mod:`aeroroof.executive.fire_confirm`).
"""

from __future__ import annotations

import numpy as np

from aeroroof.executive.aborts import AbortHandler
from aeroroof.executive.aim_hold import AimHold
from aeroroof.executive.config import ExecutiveConfig
from aeroroof.executive.cursor import HoldPurpose, PlanCursor
from aeroroof.executive.fire_confirm import relay_report_of
from aeroroof.executive.ground import GroundSteps
from aeroroof.executive.guards import BelievedDeck
from aeroroof.executive.gust_hold import GustHold
from aeroroof.executive.gust_standoff import GustStandoff
from aeroroof.executive.interlock import Interlock
from aeroroof.executive.ledger import NailLedger
from aeroroof.executive.machine import MissionMachine
from aeroroof.executive.nailing import NailSteps
from aeroroof.executive.override import ModeRecorder
from aeroroof.executive.paths import index_plan
from aeroroof.executive.plan_follow import PlanFollower
from aeroroof.executive.plane_switch import use_plane
from aeroroof.executive.press import ThrustPress
from aeroroof.executive.press import hover_throttle_reader as _hover_throttle_reader
from aeroroof.executive.press_config import PressMode
from aeroroof.executive.reaim import AimGate
from aeroroof.executive.record import ExecutiveResult, NailFire, TelemetryRecorder
from aeroroof.executive.roof_decks import RoofDecks
from aeroroof.executive.safe_paths import PathGuard
from aeroroof.executive.states import (
    ABORT_STATES,
    FLYING_STATES,
    TERMINAL_STATES,
    ExitReason,
    MissionState,
    Reason,
    Transition,
)
from aeroroof.guidance.plan import MissionPlan
from aeroroof.interfaces import (
    Autopilot,
    FireEvent,
    Nailer,
    Setpoint,
    VehicleState,
)

__all__ = ["NailingExecutive"]

S = MissionState


class NailingExecutive:
    """State machine that nails a shingle by following ``plan``.

    The parts it runs each tick share one :class:`~aeroroof.executive.machine.MissionMachine`
    (state, nail, transitions): a :class:`~aeroroof.executive.cursor.PlanCursor` (the
    setpoint source), a :class:`~aeroroof.executive.ledger.NailLedger` (per-nail
    bookkeeping), :class:`~aeroroof.executive.ground.GroundSteps` (PREFLIGHT, ARMING),
    :class:`~aeroroof.executive.nailing.NailSteps` (APPROACH, CONTACT, FIRED and the
    interlock) and an :class:`~aeroroof.executive.aborts.AbortHandler` (fault reactions,
    abort states, landing). The executive itself dispatches the tick, follows the plan
    between nails and records the telemetry.

    Parameters
    ----------
    plan
        The mission plan (:func:`aeroroof.guidance.plan.plan_mission`).
    autopilot, nailer
        Backends implementing the Protocols of :mod:`aeroroof.interfaces`.
    config
        Limits and timings; defaults when None.
    aim
        The camera's aim gate (:mod:`aeroroof.executive.reaim`, ``--localisation vision`` or
        ``both``): no approach without a fresh, converged fix; None: no gate (mocap).
    """

    def __init__(
        self,
        plan: MissionPlan,
        autopilot: Autopilot,
        nailer: Nailer,
        config: ExecutiveConfig | None = None,
        aim: AimGate | None = None,
    ) -> None:
        self.plan = plan
        self.autopilot = autopilot
        self.nailer = nailer
        self.config = ExecutiveConfig() if config is None else config
        self.index = index_plan(plan)
        self.hold_s = self.config.hold_time(plan.mission.tool.fire_hold_s)
        self.interlock = Interlock(self.hold_s, self.config.max_tilt)
        roof_n_G = np.asarray(plan.T_R2G.R[:, 2], float)
        self._machine = MissionMachine()
        self._cursor = PlanCursor(plan, self._machine)
        self._modes = ModeRecorder(autopilot)
        self._ground = GroundSteps(plan, self.config, self._modes, self._machine)
        self._ledger = NailLedger(self.index.nails)
        self._nailing = NailSteps(
            self.index,
            self.config,
            self.hold_s,
            self.interlock,
            plan.p_tip_V,
            roof_n_G,
            self._machine,
            self._cursor,
            self._ledger,
            plan.T_R2G,
            (float(plan.mission.roof.deck_length_m), float(plan.mission.roof.deck_width_m)),
        )
        self._nailing.tool_hold_s = float(plan.mission.tool.fire_hold_s)
        self._nailing.slope_deg = float(plan.mission.roof.slope_deg)
        press = self.config.press
        if press.mode is PressMode.THRUST and plan.mission.roof.slope_deg <= press.max_slope_deg:
            self._nailing.press = ThrustPress(
                press, plan.mission, _hover_throttle_reader(autopilot)
            )
        self._aborts = AbortHandler(
            self.index,
            self.config,
            roof_n_G,
            self._modes,
            self._machine,
            self._cursor,
            self._ledger,
        )
        # SimNailer reports fires; a remote nailer says so (the MAVLink nailer's attribute).
        self._nailing.reports_fires = lambda: bool(
            getattr(nailer, "reports_fires", type(nailer).__name__ == "SimNailer")
        )
        # The vehicle's relay report (the MAVLink nailer's): fires confirmed by the vehicle.
        self._nailing.confirm.relay_report = relay_report_of(nailer)
        self._labels_nails = hasattr(nailer, "relay_reported_closed")
        c = self.config
        if c.prop_clearance_margin_m is not None or c.geofence:
            deck = BelievedDeck.from_plan(plan)
            self._aborts.deck = deck
            if plan.multi:  # the hazard monitors see every plane (executive/roof_decks.py)
                self._aborts.roof_decks = RoofDecks.from_plan(plan)
            self._cursor.guard = PathGuard(deck, c)
            if c.gust_standoff_m is not None:
                standoff = GustStandoff(deck, c)
                self._aborts.gust = GustHold(
                    standoff, self.index, c, self._machine, self._cursor, self._ledger
                )
        self._nailing.deck_of = lambda: self._aborts.deck
        self._cursor.before_path = lambda: self.nailer.set_relay(False)
        self._plane = 0  # the plane of the plan segment under way (multi-plane plans)
        self._nailing.aim = aim
        self._aim = (
            None
            if aim is None
            else AimHold(aim, plan, self.index, self._machine, self._cursor, self._ledger)
        )
        self._follow = PlanFollower(
            plan, c, self._machine, self._cursor, self._ledger, self._nailing, self._aborts,
            self._aim,
        )  # fmt: skip
        self._last_st: VehicleState | None = None
        self._recorder = TelemetryRecorder()
        self._t_first: float | None = None

    def _use_plane(self, k: int) -> None:
        """Point every per-deck part at plane ``k`` (:func:`~.plane_switch.use_plane`)."""
        if k != self._plane:
            self._plane = k
            use_plane(self.plan, k, self._nailing, self._aborts, self._cursor, self.config)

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
        m, cur = self._machine, self._cursor
        t = float(self.autopilot.time_s())
        st = self.autopilot.state()
        switch = bool(self.nailer.switch_pressed())
        m.t = t
        if self._t_first is None:
            self._t_first = t
            m.t_enter = t
        self._ledger.collect_reports(self.nailer)
        self._nailing.confirm.read()
        self._nailing.confirm.settle(t, st)
        for nail in self._ledger.unconfirmed_now(t):
            timeout = self.config.fire_confirm_timeout_s
            detail = f"no fire report for nail {nail} {timeout} s after the count"
            m.transition(m.state, Reason.FIRE_UNCONFIRMED, detail)
        if st.crashed:
            return self._crashed(t, st, switch)
        if m.state is S.PILOT:
            return self._pilot(t, st, switch)
        if self.config.pilot_override and m.state in FLYING_STATES:
            aborts = self._aborts
            land_expected = aborts.land_by_mode or aborts.hold_purpose is HoldPurpose.ESTIMATE
            if self._modes.overridden(st.mode, land_expected and m.state in ABORT_STATES):
                return self._take_over(t, st, switch)
        if self.plan.multi:
            self._use_plane(int(self.plan.segment_plane[cur.k]))
        if m.state in FLYING_STATES:
            self._aborts.check(t, st, switch)
        if self._aim is not None:
            self._aim.note(t)
        sp = self._step(t, st, switch)
        relay = self._nailing.update_interlock(t, st, switch)
        if relay and self._labels_nails:
            # ENABLE carries the plan's nail: the vehicle's fire report names it (NAILNAIL),
            # and the script refuses a second ENABLE for a nail it fired.
            setattr(self.nailer, "nail", m.nail)  # noqa: B010 (not on the Nailer protocol)
        self.nailer.set_relay(relay)
        if sp is not None:
            self.autopilot.send_setpoint(sp)
            cur.last_sp = sp
        self._aborts.note_estimate(st)
        self._last_st = st
        self._recorder.add(
            t,
            cur.tau,
            m.state,
            m.nail,
            sp,
            st,
            relay,
            switch,
            self.interlock.last.inhibit.value,
        )
        return m.state

    def _crashed(self, t: float, st: VehicleState, switch: bool) -> MissionState:
        """End the run in CRASHED: relay open, disarm (the motors are already stopped)."""
        m = self._machine
        m.note_abort(Reason.CRASHED)
        m.nailing_enabled = False
        self.nailer.set_relay(False)
        self.autopilot.disarm()
        m.transition(S.CRASHED, Reason.CRASHED, "the autopilot reports a crash; motors stopped")
        self._last_st = st
        inhibit = self.interlock.last.inhibit.value
        self._recorder.add(t, self._cursor.tau, m.state, m.nail, None, st, False, switch, inhibit)
        return m.state

    def _take_over(self, t: float, st: VehicleState, switch: bool) -> MissionState:
        """Give way to a mode the executive did not command: relay open, no commands."""
        m = self._machine
        m.note_abort(Reason.PILOT_OVERRIDE)
        m.nailing_enabled = False
        self.nailer.set_relay(False)
        self._cursor.drop_local()
        detail = f"mode {st.mode.value} not commanded; setpoints and mode commands stop"
        m.transition(S.PILOT, Reason.PILOT_OVERRIDE, detail)
        return self._pilot(t, st, switch)

    def _pilot(self, t: float, st: VehicleState, switch: bool) -> MissionState:
        """PILOT: relay open, no commands; end once landed and disarmed or out of time."""
        m = self._machine
        self.nailer.set_relay(False)
        assert m.t_enter is not None
        if st.landed and not st.armed:
            m.transition(S.OVERRIDDEN, Reason.PILOT_DONE, "landed and disarmed")
        elif t - m.t_enter >= self.config.pilot_timeout_s:
            detail = f"the pilot's {self.config.pilot_timeout_s} s ran out"
            m.transition(S.OVERRIDDEN, Reason.PILOT_DONE, detail)
        self._last_st = st
        inhibit = self.interlock.last.inhibit.value
        self._recorder.add(t, self._cursor.tau, m.state, m.nail, None, st, False, switch, inhibit)
        return m.state

    def result(self) -> ExecutiveResult:
        """Return the run so far as an :class:`ExecutiveResult`."""
        m = self._machine
        if m.state is S.DONE:
            all_fired = len(self.fires) == len(self.index.nails)
            exit_reason = ExitReason.COMPLETED if all_fired else ExitReason.COMPLETED_WITH_SKIPS
        elif m.state is S.ABORTED:
            exit_reason = ExitReason.ABORTED_LANDED
        elif m.state is S.CRASHED:
            exit_reason = ExitReason.CRASHED
        elif m.state is S.OVERRIDDEN:
            exit_reason = ExitReason.PILOT_OVERRIDE
        elif m.state is S.FAILED and m.failure_exit is not None:
            exit_reason = m.failure_exit
        else:
            exit_reason = ExitReason.TIMED_OUT
        st = self._last_st
        t0 = self._t_first if self._t_first is not None else m.t
        return ExecutiveResult(
            transitions=tuple(self.transitions),
            final_state=m.state,
            exit_reason=exit_reason,
            abort_reason=m.abort_reason,
            fires=tuple(self.fires),
            nailer_fires=tuple(self.nailer_fires),
            skipped=tuple(self.skipped),
            attempts=dict(self.attempts),
            nail_count=len(self.index.nails),
            t_start=t0,
            t_end=m.t,
            landed=bool(st.landed) if st is not None else True,
            armed=bool(st.armed) if st is not None else False,
            fire_confirmed=dict(self._ledger.confirmed),
            _columns=self._recorder.columns(),
        )

    # ----------------------------------------------------------------------------- state
    @property
    def state(self) -> MissionState:
        """Current mission state."""
        return self._machine.state

    @state.setter
    def state(self, value: MissionState) -> None:
        self._machine.state = value

    @property
    def transitions(self) -> list[Transition]:
        """Every change of state so far, in order."""
        return self._machine.transitions

    @property
    def fires(self) -> list[NailFire]:
        """Fires so far, counted by the interlock or reported by the nailer."""
        return self._ledger.fires

    @property
    def nailer_fires(self) -> list[FireEvent]:
        """Fires the nailer reported so far."""
        return self._ledger.nailer_fires

    @property
    def skipped(self) -> list[int]:
        """Nails given up so far."""
        return self._ledger.skipped

    @property
    def attempts(self) -> dict[int, int]:
        """Nail -> approaches begun so far."""
        return self._ledger.attempts

    @property
    def plan_time(self) -> float:
        """Plan time ``tau = t - t_offset`` of the last tick (s), NaN before take-off."""
        return self._cursor.tau

    @property
    def t_offset(self) -> float | None:
        """Current plan time shift (s), None before take-off."""
        return self._cursor.t_offset

    # ----------------------------------------------------------------------------- stepping
    def _step(self, t: float, st: VehicleState, switch: bool) -> Setpoint | None:
        m, cur = self._machine, self._cursor
        if m.state is S.PREFLIGHT:
            self._ground.preflight(t, st, switch)
            return None
        if m.state is S.ARMING:
            if self._ground.arming(t):
                self._follow.resume(0, S.TAKEOFF, Reason.ARMED)
            return None
        if m.state is S.FIRED:
            return self._nailing.retract_after_fire(st)
        if cur.local is not None:
            if t < cur.local.t_end:
                return cur.setpoint(cur.local, t)
            self._follow.finish_local(st)
            if cur.local is not None:
                return cur.setpoint(cur.local, t)
        if self._aborts.land_by_mode:
            return self._aborts.land_tick(t, st)
        if m.state is S.ABORT_HOLD:
            return self._aborts.hold(t, st)
        if m.state in TERMINAL_STATES:
            return None
        return self._follow.step(t, st, switch)
