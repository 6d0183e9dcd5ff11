"""The executive flying whole missions against the kinematic test double.

Checks the transition sequences, the fault outcomes of issue 4 item 3, the plan time shifts,
the retract from the actual state, and the interlock invariants on the recorded telemetry.
"""

from __future__ import annotations

import functools
import json
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import pytest
from test_executive_doubles import (
    Faults,
    KinematicAutopilot,
    KinematicWorld,
    make_double,
)

from aeroroof.config.loader import load_mission
from aeroroof.executive.config import ExecutiveConfig
from aeroroof.executive.executive import NailingExecutive
from aeroroof.executive.record import NO_NAIL, TELEMETRY_COLUMNS, ExecutiveResult
from aeroroof.executive.states import ExitReason, FireSource, MissionState, Reason
from aeroroof.guidance.plan import MissionPlan, plan_mission
from aeroroof.interfaces import FlightMode

S = MissionState
MAX_TIME_S = 300.0
SLOPES_DEG = (0.0, 15.0, 30.0)
FAULT_SLOPE_DEG = 30.0
TICK_S = 0.01
TOL = 1e-9

NOMINAL_SEQUENCE = (
    [S.PREFLIGHT, S.ARMING, S.TAKEOFF, S.HOLD, S.TRANSFER]
    + [S.HOLD, S.APPROACH, S.CONTACT, S.FIRED, S.RETRACT] * 4
    + [S.RETURN, S.LAND, S.DONE]
)


@functools.cache
def plan_at(slope_deg: float) -> MissionPlan:
    return plan_mission(load_mission(slope_deg=slope_deg))


@dataclass
class Flight:
    plan: MissionPlan
    result: ExecutiveResult
    world: KinematicWorld
    autopilot: KinematicAutopilot
    executive: NailingExecutive


def fly(slope_deg: float, faults: Faults | None = None, **cfg: Any) -> Flight:
    plan = plan_at(slope_deg)
    world, ap, nailer = make_double(plan, faults)
    ex = NailingExecutive(plan, ap, nailer, ExecutiveConfig(**cfg))
    return Flight(plan, ex.run(MAX_TIME_S), world, ap, ex)


@functools.cache
def nominal(slope_deg: float) -> Flight:
    return fly(slope_deg)


def entered(result: ExecutiveResult, state: MissionState, nail: int | None = None) -> list[float]:
    """Times at which ``state`` was entered (for ``nail``, when given)."""
    return [
        tr.t
        for tr in result.transitions
        if tr.to_state is state and tr.from_state is not state and (nail is None or tr.nail == nail)
    ]


def assert_interlock_held(f: Flight) -> None:
    """Relay closed only in APPROACH/CONTACT of a nail inside its window, switch pressed,
    estimate healthy, tilt within limit; at most one fire per nail; one nailer fire each."""
    c = f.result.telemetry_columns()
    relay = c["relay"]
    assert set(c["state"][relay]) <= {S.APPROACH.value, S.CONTACT.value}
    assert np.all(c["switch"][relay])
    assert np.all(c["est_healthy"][relay])
    tilt = np.arccos(np.cos(c["est_pitch"]) * np.cos(c["est_roll"]))
    assert np.all(tilt[relay] <= f.executive.config.max_tilt + TOL)
    for k in np.flatnonzero(relay):
        w = f.plan.windows[int(c["nail"][k]) - 1]
        assert w.t_open - TOL <= c["plan_t"][k] <= w.t_close + TOL
    nails = [fire.nail for fire in f.result.fires]
    assert len(nails) == len(set(nails))
    for fire in f.result.fires:
        if fire.source is FireSource.INTERLOCK_COUNT:
            assert fire.press_s >= f.executive.hold_s - TOL
    # The double's nailer fires only when the executive let it, once per nail.
    assert len(f.world.all_fires) == len(f.result.fires)


def assert_landed_and_disarmed(f: Flight) -> None:
    assert f.result.landed and not f.result.armed
    assert f.world.p[2] == pytest.approx(f.world.ground_z, abs=2e-3)
    assert not f.world.armed


# ----------------------------------------------------------------------------- nominal


@pytest.mark.parametrize("slope_deg", SLOPES_DEG)
def test_nominal_mission_nails_four_of_four(slope_deg: float) -> None:
    f = nominal(slope_deg)
    r = f.result
    assert r.final_state is S.DONE
    assert r.exit_reason is ExitReason.COMPLETED
    assert r.abort_reason is None
    assert r.nails_fired == (1, 2, 3, 4)
    assert all(fire.source is FireSource.INTERLOCK_COUNT for fire in r.fires)
    assert list(r.states_visited()) == NOMINAL_SEQUENCE
    assert r.attempts == {1: 1, 2: 1, 3: 1, 4: 1}
    assert_landed_and_disarmed(f)
    assert_interlock_held(f)
    # Each counted fire follows the nailer's own fire (0.5 s) by the 50 ms margin, +- a tick.
    for fire, t_nailer in zip(r.fires, f.world.all_fires, strict=True):
        assert fire.t - t_nailer == pytest.approx(0.05, abs=TICK_S + TOL)
        assert fire.press_s == pytest.approx(0.55, abs=TICK_S + TOL)
    # Nailing near the planned contact: the press starts within 0.1 s of the plan's t_contact.
    c = r.telemetry_columns()
    for w in f.plan.windows:
        k = np.flatnonzero((c["nail"] == w.nail) & (c["state"] == S.CONTACT.value))[0]
        assert c["plan_t"][k] == pytest.approx(w.t_contact, abs=0.1)


def test_executive_runs_on_the_autopilot_clock_at_exec_hz() -> None:
    c = nominal(FAULT_SLOPE_DEG).result.telemetry_columns()
    dt = np.diff(c["t"])
    np.testing.assert_allclose(dt, TICK_S, atol=1e-9)


@pytest.mark.parametrize("slope_deg", SLOPES_DEG)
def test_plan_is_time_shifted_after_each_fire(slope_deg: float) -> None:
    f = nominal(slope_deg)
    c = f.result.telemetry_columns()
    offset = c["t"] - c["plan_t"]
    following = np.isin(
        c["state"],
        [s.value for s in (S.TAKEOFF, S.HOLD, S.TRANSFER, S.APPROACH, S.CONTACT, S.RETURN, S.LAND)],
    )
    # Within plan-following stretches the offset is constant; it changes only across a retract.
    idx = np.flatnonzero(following)
    jumps = idx[1:][np.abs(np.diff(offset[idx])) > 1e-6]
    assert len(jumps) == 4
    segs = f.plan.segments
    for nail, k in enumerate(jumps, start=1):
        assert c["state"][k - 1] == S.RETRACT.value
        # The plan resumes exactly at the start of the segment after its retract of this nail.
        retract = next(s for s in segs if s.kind.value == "retract" and s.nail == nail)
        assert c["plan_t"][k] == pytest.approx(retract.t_end, abs=TOL)
        # And the mission got shorter: fire before the window closed, shorter retract.
        assert offset[k] - offset[k - 2] < -1.0
    assert f.result.flight_time_s < f.plan.duration


@pytest.mark.parametrize("slope_deg", SLOPES_DEG)
def test_retract_starts_from_the_actual_state(slope_deg: float) -> None:
    f = nominal(slope_deg)
    c = f.result.telemetry_columns()
    g = f.plan.mission.guidance
    n_G = f.plan.T_R2G.R[:, 2]
    sp_p = np.column_stack([c["sp_x"], c["sp_y"], c["sp_z"]])
    sp_v = np.column_stack([c["sp_vx"], c["sp_vy"], c["sp_vz"]])
    sp_a = np.column_stack([c["sp_ax"], c["sp_ay"], c["sp_az"]])
    est_p = np.column_stack([c["est_x"], c["est_y"], c["est_z"]])
    est_v = np.column_stack([c["est_vx"], c["est_vy"], c["est_vz"]])
    is_retract = c["state"] == S.RETRACT.value
    starts = np.flatnonzero(is_retract[1:] & ~is_retract[:-1]) + 1
    assert len(starts) == 4
    for k in starts:
        assert c["state"][k - 1] == S.FIRED.value
        np.testing.assert_allclose(sp_p[k], est_p[k], atol=1e-12)
        np.testing.assert_allclose(sp_v[k], est_v[k], atol=1e-12)
        # The step from the pressing setpoint is a release along the roof normal only.
        step = sp_p[k] - sp_p[k - 1]
        along = float(step @ n_G)
        assert np.linalg.norm(step - along * n_G) < 1e-3
        assert -g.v_f_m_s * (f.executive.hold_s + 2 * TICK_S) <= along < 0.0
        # Never deeper into the roof than where the vehicle is when the retract starts.
        seg = is_retract & (np.arange(len(is_retract)) >= k)
        seg &= np.cumsum(~is_retract & (np.arange(len(is_retract)) > k)) == 0
        depth = (sp_p[seg] - est_p[k]) @ n_G
        assert depth.max() <= 1e-9
        assert np.linalg.norm(sp_v[seg], axis=1).max() <= g.transfer_v_max_m_s * (1 + 1e-6)
        assert np.linalg.norm(sp_a[seg], axis=1).max() <= g.transfer_a_max_m_s2 * (1 + 1e-6)


@pytest.mark.slow  # two flights
def test_same_seed_same_result() -> None:
    a, b = fly(FAULT_SLOPE_DEG), fly(FAULT_SLOPE_DEG)
    ca, cb = a.result.telemetry_columns(), b.result.telemetry_columns()
    for name in TELEMETRY_COLUMNS:
        np.testing.assert_array_equal(ca[name], cb[name])
    assert a.result.events() == b.result.events()


@pytest.mark.slow  # two flights
def test_result_hardly_changes_when_the_executive_rate_doubles() -> None:
    a = nominal(FAULT_SLOPE_DEG).result
    b = fly(FAULT_SLOPE_DEG, exec_hz=200.0).result
    assert b.final_state is S.DONE and b.nails_fired == a.nails_fired
    for fa, fb in zip(a.fires, b.fires, strict=True):
        # Tick quantisation of each press start and retract end adds up: two ticks per nail.
        assert fb.t == pytest.approx(fa.t, abs=2 * TICK_S * fa.nail)
        np.testing.assert_allclose(fb.p_est_G, fa.p_est_G, atol=5e-3)
    assert b.flight_time_s == pytest.approx(a.flight_time_s, abs=0.1)


def test_telemetry_and_events_are_flat_and_json_ready() -> None:
    r = nominal(FAULT_SLOPE_DEG).result
    c = r.telemetry_columns()
    assert tuple(c) == TELEMETRY_COLUMNS
    n = len(c["t"])
    assert all(v.shape == (n,) for v in c.values())
    assert c["nail"].dtype == np.int64 and set(np.unique(c["nail"])) == {NO_NAIL, 1, 2, 3, 4}
    assert np.isnan(c["sp_x"][c["state"] == S.PREFLIGHT.value]).all()
    ev = r.events()
    json.loads(json.dumps(ev))
    assert [e["t"] for e in ev] == sorted(e["t"] for e in ev)
    fires = [e for e in ev if e["type"] == "fire"]
    assert [e["nail"] for e in fires] == [1, 2, 3, 4]
    assert set(fires[0]) == {"t", "type", "nail", "press_s", "attempt", "source", "p_est_G"}
    tr = [e for e in ev if e["type"] == "transition"]
    assert len(tr) == len(r.transitions)
    assert set(tr[0]) == {"t", "type", "nail", "from_state", "to_state", "reason", "detail"}
    assert len([e for e in ev if e["type"] == "nailer_fire"]) == 4


# ----------------------------------------------------------------------------- faults


def times(slope_deg: float = FAULT_SLOPE_DEG) -> dict[str, dict[int, float]]:
    """When the nominal flight entered each nail's hold, approach and contact (s)."""
    r = nominal(slope_deg).result
    holds = entered(r, S.HOLD)  # holds[0] is the waypoint hold, holds[i] the one before nail i
    return {
        "hold": {i: holds[i] for i in range(1, 5)},
        "approach": {i: entered(r, S.APPROACH, i)[0] for i in range(1, 5)},
        "contact": {i: entered(r, S.CONTACT, i)[0] for i in range(1, 5)},
    }


@dataclass(frozen=True)
class FaultCase:
    """A fault injected into a 30 deg flight and its documented outcome."""

    name: str
    faults: Any  # a callable of the nominal times -> Faults
    final: MissionState
    exit: ExitReason
    abort: Reason | None
    fired: tuple[int, ...]
    must_see: tuple[Reason, ...]
    cfg: dict[str, Any] = field(default_factory=dict)
    skipped: tuple[int, ...] = ()
    attempts: dict[int, int] | None = None


CASES = [
    FaultCase(
        "no_contact_retry_once",
        lambda T: Faults(roof_offset_m=0.5),
        S.DONE,
        ExitReason.COMPLETED_WITH_SKIPS,
        None,
        (),
        (Reason.NO_CONTACT,),
        skipped=(1, 2, 3, 4),
        attempts={1: 2, 2: 2, 3: 2, 4: 2},
    ),
    FaultCase(
        "no_contact_skip",
        lambda T: Faults(roof_offset_m=0.5),
        S.DONE,
        ExitReason.COMPLETED_WITH_SKIPS,
        None,
        (),
        (Reason.NO_CONTACT,),
        cfg={"on_no_contact": "skip"},
        skipped=(1, 2, 3, 4),
        attempts={1: 1, 2: 1, 3: 1, 4: 1},
    ),
    FaultCase(
        "stuck_switch_in_transfer",
        lambda T: Faults(stuck_switch_from=15.0),
        S.ABORTED,
        ExitReason.ABORTED_LANDED,
        Reason.STUCK_SWITCH,
        (),
        (Reason.STUCK_SWITCH,),
    ),
    FaultCase(
        "stuck_switch_between_nails",
        lambda T: Faults(stuck_switch_from=T["hold"][2] + 0.5),
        S.ABORTED,
        ExitReason.ABORTED_LANDED,
        Reason.STUCK_SWITCH,
        (1,),
        (Reason.STUCK_SWITCH,),
    ),
    FaultCase(
        "tip_slip_then_retry_succeeds",
        lambda T: Faults(
            slip_velocity_R=(0.0, 0.3),
            slip_from=T["contact"][1] - 1.0,
            slip_until=T["contact"][1] + 2.0,
        ),
        S.DONE,
        ExitReason.COMPLETED,
        None,
        (1, 2, 3, 4),
        (Reason.TIP_SLIP,),
        attempts={1: 2, 2: 1, 3: 1, 4: 1},
    ),
    FaultCase(
        "tip_slip_skip",
        lambda T: Faults(slip_velocity_R=(0.3, 0.0)),
        S.DONE,
        ExitReason.COMPLETED_WITH_SKIPS,
        None,
        (),
        (Reason.TIP_SLIP,),
        cfg={"on_slip": "skip"},
        skipped=(1, 2, 3, 4),
        attempts={1: 1, 2: 1, 3: 1, 4: 1},
    ),
    FaultCase(
        "excessive_tilt_in_contact",
        lambda T: Faults(tilt_from=T["contact"][1] + 0.2, tilt_until=T["contact"][1] + 0.7),
        S.ABORTED,
        ExitReason.ABORTED_LANDED,
        Reason.EXCESSIVE_TILT,
        (),
        (Reason.EXCESSIVE_TILT, Reason.CALM),  # near the deck: the gust standoff, then home
    ),
    FaultCase(
        "estimate_lost_in_contact",
        lambda T: Faults(estimate_lost_from=T["contact"][2] + 0.2),
        S.ABORTED,
        ExitReason.ABORTED_LANDED,
        Reason.ESTIMATE_LOST,
        (1,),
        (Reason.ESTIMATE_LOST, Reason.HOLD_DONE),
    ),
    FaultCase(
        "low_battery_between_nails",
        lambda T: Faults(battery_drain_per_s=0.8 / (T["hold"][3] - 1.0)),
        S.ABORTED,
        ExitReason.ABORTED_LANDED,
        Reason.LOW_BATTERY,
        (1, 2),
        (Reason.LOW_BATTERY,),
    ),
    FaultCase(
        "gust_then_calm_continues",
        lambda T: Faults(gust_from=T["approach"][2] + 3.0, gust_until=T["approach"][2] + 5.0),
        S.DONE,
        ExitReason.COMPLETED,
        Reason.GUST,
        (1, 2, 3, 4),
        (Reason.GUST, Reason.CALM),
    ),
    FaultCase(
        "gust_not_calm_returns",
        lambda T: Faults(gust_from=T["approach"][2] + 3.0, gust_until=T["approach"][2] + 60.0),
        S.ABORTED,
        ExitReason.ABORTED_LANDED,
        Reason.GUST,
        (1,),
        (Reason.GUST, Reason.HOLD_TIMEOUT),
    ),
    FaultCase(
        "press_breaks_every_0_3_s",
        lambda T: Faults(switch_dropout_every_s=0.3),
        S.DONE,
        ExitReason.COMPLETED_WITH_SKIPS,
        None,
        (),
        (Reason.SWITCH_RELEASED, Reason.PRESS_TOO_SHORT),
        skipped=(1, 2, 3, 4),
    ),
    FaultCase(
        "nailer_fires_before_the_count",
        lambda T: Faults(switch_dropout_every_s=0.6),
        S.DONE,
        ExitReason.COMPLETED,
        None,
        (1, 2, 3, 4),
        (Reason.NAILER_REPORTED_FIRE,),
        cfg={"fire_hold_s": 0.8},
    ),
]


@functools.cache
def fly_case(name: str) -> Flight:
    case = next(c for c in CASES if c.name == name)
    return fly(FAULT_SLOPE_DEG, case.faults(times()), **case.cfg)


@pytest.mark.parametrize("case", CASES, ids=[c.name for c in CASES])
def test_fault_outcome(case: FaultCase) -> None:
    f = fly_case(case.name)
    r = f.result
    assert r.final_state is case.final, [
        (t.t, t.to_state.value, t.reason.value) for t in r.transitions
    ]
    assert r.exit_reason is case.exit
    assert r.abort_reason is case.abort
    assert r.nails_fired == case.fired
    assert r.skipped == case.skipped
    reasons = r.reasons()
    for reason in case.must_see:
        assert reason in reasons
    if case.attempts is not None:
        assert r.attempts == case.attempts
    assert_interlock_held(f)
    assert_landed_and_disarmed(f)
    if case.abort is not None and case.final is S.ABORTED:
        # Nailing stopped at the fault: no relay closed after it.
        t_fault = next(tr.t for tr in r.transitions if tr.reason is case.abort)
        c = r.telemetry_columns()
        assert not c["relay"][c["t"] >= t_fault].any()
        assert all(fire.t < t_fault for fire in r.fires)


def test_no_contact_retry_replays_hold_and_approach_of_the_same_nail() -> None:
    r = fly_case("no_contact_retry_once").result
    seq = [s for s in r.states_visited() if s in (S.HOLD, S.APPROACH, S.RETRACT)]
    # waypoint hold, then per nail twice (hold, approach, retract)
    assert seq == [S.HOLD] + [S.HOLD, S.APPROACH, S.RETRACT] * 8
    approaches = [tr.nail for tr in r.transitions if tr.to_state is S.APPROACH]
    assert approaches == [1, 1, 2, 2, 3, 3, 4, 4]
    assert r.flight_time_s > nominal(FAULT_SLOPE_DEG).result.flight_time_s + 4 * 10.0


def test_no_contact_retract_has_no_setpoint_jump() -> None:
    """Without contact the vehicle still moves at v_f: the retract starts at that velocity."""
    f = fly_case("no_contact_skip")
    c = f.result.telemetry_columns()
    sp_p = np.column_stack([c["sp_x"], c["sp_y"], c["sp_z"]])
    sp_v = np.column_stack([c["sp_vx"], c["sp_vy"], c["sp_vz"]])
    is_retract = c["state"] == S.RETRACT.value
    starts = np.flatnonzero(is_retract[1:] & ~is_retract[:-1]) + 1
    assert len(starts) == 4
    v_f = f.plan.mission.guidance.v_f_m_s
    for k in starts:
        assert c["state"][k - 1] == S.APPROACH.value
        assert np.linalg.norm(sp_p[k] - sp_p[k - 1]) < 2 * v_f * TICK_S
        assert np.linalg.norm(sp_v[k]) == pytest.approx(v_f, rel=0.05)
        assert np.linalg.norm(sp_v[k] - sp_v[k - 1]) < 0.01


def test_tilt_opens_the_relay_on_the_same_tick() -> None:
    r = fly_case("excessive_tilt_in_contact").result
    c = r.telemetry_columns()
    t_fault = next(tr.t for tr in r.transitions if tr.reason is Reason.EXCESSIVE_TILT)
    k = int(np.flatnonzero(c["t"] == t_fault)[0])
    assert c["relay"][k - 1] and not c["relay"][k]
    assert c["state"][k] == S.ABORT_RETRACT.value
    seq = r.states_visited()
    tail = seq[seq.index(S.ABORT_RETRACT) :]
    assert list(tail) == [S.ABORT_RETRACT, S.ABORT_HOLD, S.ABORT_RETURN, S.ABORT_LAND, S.ABORTED]


def test_estimate_loss_lands_in_autopilot_land_mode() -> None:
    f = fly_case("estimate_lost_in_contact")
    r = f.result
    seq = r.states_visited()
    assert list(seq[seq.index(S.ABORT_HOLD) :]) == [S.ABORT_HOLD, S.ABORT_LAND, S.ABORTED]
    assert f.autopilot.modes[-1] is FlightMode.LAND
    t_hold = entered(r, S.ABORT_HOLD)[0]
    t_land = entered(r, S.ABORT_LAND)[0]
    assert t_land - t_hold == pytest.approx(1.0, abs=TICK_S + TOL)
    # In LAND mode the executive stops streaming setpoints.
    assert max(t for t, _ in f.autopilot.setpoints) < t_land


def test_a_link_that_never_returns_holds_and_commands_no_land_in_place() -> None:
    T = times()
    f = fly(FAULT_SLOPE_DEG, Faults(link_lost_from=T["hold"][3] + 0.5))
    r = f.result
    assert r.abort_reason is Reason.LINK_LOST
    # LAND in place next to a sloped roof puts the deck under the rotors; over a dead link it
    # would not arrive anyway. The executive holds (the vehicle's GCS failsafe would act).
    assert r.final_state is S.ABORT_HOLD and r.exit_reason is ExitReason.TIMED_OUT
    assert FlightMode.LAND not in f.autopilot.modes
    assert f.world.p[2] < f.world.ground_z - 0.5  # still in the air, not landed where it was
    assert r.nails_fired == (1, 2)
    assert_interlock_held(f)


@pytest.mark.parametrize("kind", ["estimate", "link"])
def test_a_loss_that_ends_returns_and_lands_at_home(kind: str) -> None:
    T = times()
    t0 = T["contact"][2] + 0.2
    # Shorter than the 1 s hold; the link's loss shows once its state is 0.5 s old.
    dur = 0.5 if kind == "estimate" else 0.9
    if kind == "estimate":
        faults = Faults(estimate_lost_from=t0, estimate_lost_until=t0 + dur)
    else:
        faults = Faults(link_lost_from=t0, link_lost_until=t0 + dur)
    f = fly(FAULT_SLOPE_DEG, faults)
    r = f.result
    assert r.abort_reason is (Reason.ESTIMATE_LOST if kind == "estimate" else Reason.LINK_LOST)
    seq = r.states_visited()
    tail = list(seq[seq.index(S.ABORT_HOLD) :])
    assert tail == [S.ABORT_HOLD, S.ABORT_RETURN, S.ABORT_LAND, S.ABORTED]
    back = next(tr for tr in r.transitions if tr.reason is Reason.ESTIMATE_BACK)
    # The return starts within a tick or two of the loss's end, not at the hold's timeout.
    assert t0 + dur - TOL <= back.t <= t0 + dur + 2 * TICK_S + TOL
    assert FlightMode.LAND not in f.autopilot.modes
    # Landed at home: where the plan's landing ends, horizontally (the double tracks exactly).
    last = f.plan.segments[-1].pieces[-1]
    home = last.eval(last.t_end)
    assert np.linalg.norm(f.world.p[:2] - home[:2]) < 0.05
    assert f.world.p[2] == pytest.approx(f.world.ground_z, abs=2e-3)
    assert r.exit_reason is ExitReason.ABORTED_LANDED
    assert_interlock_held(f)


def test_gust_resume_continues_with_the_interrupted_nail() -> None:
    r = fly_case("gust_then_calm_continues").result
    seq = r.states_visited()
    i = seq.index(S.ABORT_RETRACT)
    assert list(seq[i : i + 5]) == [S.ABORT_RETRACT, S.ABORT_HOLD, S.TRANSFER, S.HOLD, S.APPROACH]
    calm = next(tr for tr in r.transitions if tr.reason is Reason.CALM)
    assert "nail 2" in calm.detail
    assert r.attempts[2] == 2


@pytest.mark.parametrize(
    ("faults", "reason"),
    [
        (Faults(stuck_switch_from=0.0), Reason.STUCK_SWITCH),
        (Faults(estimate_lost_from=0.0), Reason.ESTIMATE_LOST),
        (Faults(battery_start=0.3), Reason.LOW_BATTERY),
    ],
)
def test_preflight_failure_never_arms(faults: Faults, reason: Reason) -> None:
    f = fly(FAULT_SLOPE_DEG, faults)
    r = f.result
    assert r.final_state is S.FAILED
    assert r.exit_reason is ExitReason.PREFLIGHT_FAILED
    assert r.abort_reason is reason
    assert r.transitions[-1].t == pytest.approx(5.0, abs=TICK_S)  # preflight_timeout_s
    assert not f.world.armed and not f.autopilot.setpoints


def test_arming_refused_fails_on_the_ground() -> None:
    f = fly(FAULT_SLOPE_DEG, Faults(arm_refused=True))
    assert f.result.final_state is S.FAILED
    assert f.result.exit_reason is ExitReason.ARMING_FAILED
    assert not f.autopilot.setpoints
