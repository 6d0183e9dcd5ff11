"""Fire confirmation with a nailer that reports the vehicle's relay (issue 12 item 2).

The interlock rule (pure): with a relay report the press count runs only over reported
closure and restarts when the vehicle opens; without one it is the ground's own count.

The executive, flown in process against the kinematic stand-in (no link) with a fake vehicle
relay that behaves like the vehicle script (it closes only on the ground's command, refuses a
nail it fired, reports its relay at once) and can misbehave: open mid-press (an enable timed
out), lose every fire report, or have a tool that never fires. Invariants: a nail is placed
only with the vehicle's fire for it, never twice; re-presses are bounded and logged; the relay
is only commanded closed inside a nail's window.
"""

from __future__ import annotations

import numpy as np

from aeroroof.config import load_mission
from aeroroof.executive.config import ExecutiveConfig
from aeroroof.executive.executive import NailingExecutive
from aeroroof.executive.interlock import InterlockInputs, InterlockLimits, InterlockMemory
from aeroroof.executive.interlock import interlock_step as step
from aeroroof.executive.record import ExecutiveResult
from aeroroof.executive.states import MissionState, Reason
from aeroroof.flight.invariants import unsafe_fire_reasons
from aeroroof.guidance.plan import MissionPlan, plan_mission
from aeroroof.interfaces import FireEvent
from aeroroof.mavlink.vehicle.kinematic import KinematicNailer, KinematicVehicle

LIM = InterlockLimits(hold_s=0.5, max_tilt=0.5)


def _u(t: float, reported: bool | None) -> InterlockInputs:
    return InterlockInputs(
        t=t,
        state=MissionState.CONTACT,
        nail=1,
        switch_pressed=True,
        tilt=0.0,
        estimate_healthy=True,
        in_window=True,
        relay_reported=reported,
    )


def _run(reports: list[bool | None], dt: float = 0.1) -> list[int | None]:
    """Step the interlock at ``dt`` with these relay reports; the fired nail of each update."""
    mem, out = InterlockMemory(), []
    for k, rep in enumerate(reports):
        mem, d = step(LIM, mem, _u(k * dt, rep))
        assert d.relay_closed or d.fired_nail is not None  # the command is not gated by it
        out.append(d.fired_nail)
        if d.fired_nail is not None:
            break
    return out


def test_count_runs_only_over_reported_closure_and_restarts_on_open() -> None:
    # No report: the ground's count, 0.5 s from the first update (update 5 at 0.5 s).
    assert _run([None] * 10) == [None] * 5 + [1]
    # Reported closed from update 2 (0.2 s): the count starts there, fires at 0.7 s.
    assert _run([False, False] + [True] * 10) == [None] * 7 + [1]
    # Reported open at update 4 (a stalled ground's enable timed out): restart from update 5.
    got = _run([False] + [True] * 3 + [False] + [True] * 10)
    assert got == [None] * 10 + [1]
    # Summed reported closure is 0.8 s, never 0.5 s unbroken: no count at all.
    assert _run(([True] * 4 + [False]) * 2) == [None] * 10


class VehicleRelay:
    """A vehicle-side relay in front of the kinematic nailer, reporting like the script.

    Parameters
    ----------
    physical
        The tool (fires after relay and switch together for the tool's hold).
    open_after_s
        In the first closure of nail 1, the vehicle opens its relay after this long and keeps
        it open until the switch releases (its enable timed out, then its hold ran out).
    silent
        Every fire report is lost (the fires still happen).
    dud
        The tool never fires (a jam, no air).
    delay_s
        Every fire report arrives this long after the fire (s).
    """

    def __init__(
        self,
        physical: KinematicNailer,
        open_after_s: float | None = None,
        silent: bool = False,
        dud: bool = False,
        delay_s: float = 0.0,
    ) -> None:
        self.physical = physical
        self.open_after_s = open_after_s
        self.silent = silent
        self.dud = dud
        self.delay_s = delay_s
        self._late: list[FireEvent] = []
        self.nail: int | None = None
        self.commanded = False
        self.closed = False
        self.held_out = False
        self.close_t: float | None = None
        self.fired_nails: list[int] = []
        self.fire_t: list[float] = []
        self.closures: list[float] = []
        self.stalled = False

    def _update(self) -> None:
        t = self.physical.vehicle.time_s()
        if not self.physical.switch_pressed():
            self.held_out = False
        may_close = self.closed or self.nail not in self.fired_nails  # refuses a fired nail
        closed = self.commanded and not self.held_out and may_close
        if closed and not self.closed:
            self.close_t = t
            self.closures.append(t)
        if closed and self.open_after_s is not None and not self.stalled and self.nail == 1:
            assert self.close_t is not None
            if t - self.close_t >= self.open_after_s:
                self.stalled = self.held_out = True
                closed = False
        self.closed = closed
        self.physical.set_relay(closed)

    def switch_pressed(self) -> bool:
        return self.physical.switch_pressed()

    def set_relay(self, closed: bool) -> None:
        self.commanded = bool(closed)
        self._update()

    def relay_closed(self) -> bool:
        return self.commanded

    def relay_reported_closed(self) -> bool | None:
        return self.commanded and self.closed

    def poll_fired(self) -> list[FireEvent]:
        self._update()
        fires = [] if self.dud else self.physical.poll_fired()
        if self.dud:
            self.physical.poll_fired()  # keeps its press bookkeeping; the fire is lost
        for ev in fires:
            assert self.nail is not None
            self.fired_nails.append(self.nail)
            self.fire_t.append(ev.t)
            self._late.append(FireEvent(ev.t, self.nail))
        t = self.physical.vehicle.time_s()
        out = [ev for ev in self._late if t >= ev.t + self.delay_s]
        self._late = [ev for ev in self._late if t < ev.t + self.delay_s]
        return [] if self.silent else out


def _fly(relay_kw: dict, max_time_s: float) -> tuple[ExecutiveResult, VehicleRelay, MissionPlan]:
    plan = plan_mission(load_mission(None, 30.0, "ideal"))
    veh = KinematicVehicle(plan)
    relay = VehicleRelay(KinematicNailer(veh, plan), **relay_kw)
    ex = NailingExecutive(plan, veh, relay, ExecutiveConfig())
    return ex.run(max_time_s), relay, plan


def _reasons(r: ExecutiveResult, nail: int) -> list[Reason]:
    return [tr.reason for tr in r.transitions if tr.nail == nail]


def _closed_only_in_windows(r: ExecutiveResult, relay: VehicleRelay, plan: MissionPlan) -> None:
    cols = r.telemetry_columns()
    windows = {w.nail: (w.t_open, w.t_close) for w in plan.windows}
    why = unsafe_fire_reasons(
        relay.closures,
        np.asarray(cols["t"]),
        np.asarray(cols["relay"], bool),
        np.asarray(cols["nail"], int),
        np.asarray(cols["plan_t"]),
        windows,
        ExecutiveConfig().window_grace_s,
    )
    assert why == []


def test_vehicle_opening_mid_press_is_not_a_fire_and_the_nail_is_pressed_again() -> None:
    r, relay, plan = _fly({"open_after_s": 0.2}, 75.0)
    assert relay.stalled
    reasons = _reasons(r, 1)
    # Logged at the open, then the lift (the vehicle stays open: its hold ran out).
    assert reasons.count(Reason.VEHICLE_RELAY_OPEN) == 2
    # No fire counted in the stalled press: the first record of nail 1 is the re-press's.
    fires1 = [f for f in r.fires if f.nail == 1]
    assert len(fires1) == 1 and fires1[0].attempt == 2
    assert sorted(f.nail for f in r.fires) == sorted(relay.fired_nails)
    assert r.fire_confirmed.get(1) is True
    _closed_only_in_windows(r, relay, plan)


def test_lost_reports_never_count_a_nail_nor_fire_it_twice() -> None:
    r, relay, plan = _fly({"silent": True}, 75.0)
    # The vehicle fired nail 1 once; the ground never heard: not placed, re-pressed, refused by
    # the vehicle (a fired nail), given up.
    assert relay.fired_nails.count(1) == 1
    assert not any(f.nail == 1 for f in r.fires)
    assert Reason.FIRE_REPRESS in _reasons(r, 1)
    assert r.fire_confirmed.get(1) is False
    assert 1 in r.skipped
    _closed_only_in_windows(r, relay, plan)


def test_a_tool_that_never_fires_is_re_pressed_at_most_the_bound_then_given_up() -> None:
    most = ExecutiveConfig().fire_confirm_represses
    r, relay, plan = _fly({"dud": True}, 95.0)
    reasons = _reasons(r, 1)
    assert reasons.count(Reason.NAIL_COUNTED) == most + 1
    assert reasons.count(Reason.FIRE_REPRESS) == most
    assert reasons.count(Reason.FIRE_GIVEN_UP) == 1
    assert not r.fires and 1 in r.skipped and r.fire_confirmed.get(1) is False
    assert r.attempts[1] == most + 1
    _closed_only_in_windows(r, relay, plan)


def test_a_late_report_is_placed_once_and_the_re_press_sets_no_second_nail() -> None:
    # Reports 3 s late: past the 0.5 s wait, so the nail is lifted for a re-press; the report
    # comes during it and the re-approach takes it (the vehicle refuses a second ENABLE).
    r, relay, plan = _fly({"delay_s": 3.0}, 50.0)
    assert relay.fired_nails.count(1) == 1
    assert [f.nail for f in r.fires].count(1) == 1
    assert _reasons(r, 1).count(Reason.FIRE_REPRESS) == 1
    # Recorded at the vehicle's fire (where the tip was), not at the re-approach that took it.
    assert next(f.t for f in r.fires if f.nail == 1) == relay.fire_t[relay.fired_nails.index(1)]
    assert r.fire_confirmed.get(1) is True
    _closed_only_in_windows(r, relay, plan)
