"""The executive's pure parts: config, plan index, re-planned paths, fault detection, records."""

from __future__ import annotations

import functools
import math

import numpy as np
import pytest
from pydantic import ValidationError

from aeroroof.config.loader import load_mission
from aeroroof.executive.config import ExecutiveConfig, FaultPolicy
from aeroroof.executive.faults import (
    BATTERY_SCOPE,
    FAULT_OUTCOMES,
    GUST_SCOPE,
    NOMINAL_FLIGHT,
    STUCK_SCOPE,
    FaultOutcome,
    detect_fault,
)
from aeroroof.executive.monitors import in_plane, tip_estimate_G, tracking_error
from aeroroof.executive.paths import index_plan, path_from_state, stop_point
from aeroroof.executive.record import TELEMETRY_COLUMNS, TelemetryRecorder
from aeroroof.executive.states import (
    FLYING_STATES,
    TERMINAL_STATES,
    MissionState,
    Reason,
)
from aeroroof.guidance.plan import MissionPlan, plan_mission
from aeroroof.guidance.segments import SegmentKind
from aeroroof.interfaces import FlightMode, Setpoint, VehicleState

S = MissionState
CFG = ExecutiveConfig()
N_UP = np.array([0.0, 0.0, -1.0])


@functools.cache
def plan30() -> MissionPlan:
    return plan_mission(load_mission(slope_deg=30.0))


def vs(**kw: object) -> VehicleState:
    base: dict[str, object] = dict(
        t=10.0,
        p_G=np.zeros(3),
        v_G=np.zeros(3),
        euler=np.array([0.0, math.radians(-2.0), 0.0]),
        omega_V=np.zeros(3),
        armed=True,
        landed=False,
        position_healthy=True,
        battery_fraction=0.9,
        mode=FlightMode.GUIDED,
    )
    base.update(kw)
    return VehicleState(**base)  # type: ignore[arg-type]


# ----------------------------------------------------------------------------- config


def test_config_defaults_and_hold_time() -> None:
    assert CFG.exec_hz == 100.0 and CFG.dt == pytest.approx(0.01)
    assert CFG.hold_time(0.5) == pytest.approx(0.55)  # tool hold + 50 ms margin
    assert ExecutiveConfig(fire_hold_s=0.7).hold_time(0.5) == pytest.approx(0.7)
    assert CFG.max_tilt == pytest.approx(math.radians(15.0))
    assert ExecutiveConfig(on_no_contact="skip").on_no_contact is FaultPolicy.SKIP


def test_config_rejects_bad_values_by_name() -> None:
    with pytest.raises(ValidationError, match="takeoff_battery_fraction"):
        ExecutiveConfig(min_battery_fraction=0.5, takeoff_battery_fraction=0.4)
    with pytest.raises(ValidationError, match="exec_hz"):
        ExecutiveConfig(exec_hz=0.0)
    with pytest.raises(ValidationError, match="extra"):
        ExecutiveConfig(exec_rate=50.0)  # type: ignore[call-arg]
    with pytest.raises(ValidationError, match="frozen"):
        CFG.exec_hz = 10.0  # type: ignore[misc]


# ----------------------------------------------------------------------------- plan index


def test_plan_index_matches_the_plan() -> None:
    plan = plan30()
    idx = index_plan(plan)
    segs = plan.segments
    assert idx.nails == (1, 2, 3, 4)
    for i in idx.nails:
        assert (
            segs[idx.approach[i]].kind is SegmentKind.APPROACH and segs[idx.approach[i]].nail == i
        )
        assert segs[idx.retry_resume[i]].kind is SegmentKind.HOLD
        assert idx.retry_resume[i] == idx.approach[i] - 1
        assert segs[idx.next_resume[i] - 1].kind is SegmentKind.RETRACT
        w = idx.windows[i]
        np.testing.assert_allclose(
            idx.safety_p[i], plan.vehicle_from_tip(plan.T_R2G @ w.p_safety_R), atol=1e-12
        )
    assert segs[idx.next_resume[4]].kind is SegmentKind.RETURN
    np.testing.assert_allclose(idx.next_p[4], idx.safety_p[4], atol=1e-12)
    np.testing.assert_allclose(idx.next_p[1], idx.safety_p[2], atol=1e-12)
    np.testing.assert_allclose(idx.waypoint_p, plan.mission.guidance.hold_waypoint_G_m)
    assert segs[idx.land].kind is SegmentKind.LAND


def test_path_from_state_meets_its_boundary_conditions() -> None:
    p0, v0, pf = np.array([1.0, 0.2, -1.5]), np.array([0.0, 0.0, 0.15]), np.array([1.4, 0.4, -2.3])
    seg = path_from_state(SegmentKind.RETRACT, 30.0, p0, v0, pf, 0.5, 0.3, 1.0, nail=2)
    assert seg.t_start == 30.0 and seg.nail == 2
    p, v, a = seg.state(30.0)
    np.testing.assert_allclose(p, p0, atol=1e-12)
    np.testing.assert_allclose(v, v0, atol=1e-12)
    np.testing.assert_allclose(a, 0.0, atol=1e-12)
    p, v, a = seg.state(seg.t_end)
    np.testing.assert_allclose(p, pf, atol=1e-9)
    np.testing.assert_allclose(v, 0.0, atol=1e-9)
    np.testing.assert_allclose(a, 0.0, atol=1e-9)
    ts = np.linspace(seg.t_start, seg.t_end, 201)
    assert max(np.linalg.norm(seg.state(t)[1]) for t in ts) <= 0.5 * (1 + 1e-6)
    assert max(np.linalg.norm(seg.state(t)[2]) for t in ts) <= 0.3 * (1 + 1e-6)


def test_stop_point_is_the_braking_distance() -> None:
    p = np.array([1.0, 2.0, -3.0])
    # |v|^2 / (2 a) = 0.09 / 0.6 = 0.15 m along v
    np.testing.assert_allclose(stop_point(p, np.array([0.3, 0.0, 0.0]), 0.3), [1.15, 2.0, -3.0])
    np.testing.assert_array_equal(stop_point(p, np.array([0.0, 0.01, 0.0]), 0.3), p)


# ----------------------------------------------------------------------------- monitors


def test_tracking_error_in_the_roof_plane_ignores_the_normal() -> None:
    n = np.array([0.0, math.sin(0.5), math.cos(0.5)])
    sp = Setpoint(np.array([0.0, 0.0, 0.0]) + 0.2 * n, 0.15 * n)
    est = vs(p_G=np.array([0.03, 0.0, 0.0]))
    ep, ev = tracking_error(sp, est, n)
    assert ep == pytest.approx(0.03) and ev == pytest.approx(0.0, abs=1e-15)
    ep_full, ev_full = tracking_error(sp, est)
    assert ep_full == pytest.approx(math.hypot(0.2, 0.03)) and ev_full == pytest.approx(0.15)
    np.testing.assert_allclose(in_plane(n, n), 0.0, atol=1e-15)


def test_tip_estimate_uses_the_estimated_attitude() -> None:
    p_tip_V = np.array([0.3, 0.0, 0.5])
    level = tip_estimate_G(vs(euler=np.zeros(3)), p_tip_V)
    np.testing.assert_allclose(level, p_tip_V)
    pitched = tip_estimate_G(vs(euler=np.array([0.0, math.radians(10.0), 0.0])), p_tip_V)
    c, s_ = math.cos(math.radians(10.0)), math.sin(math.radians(10.0))
    np.testing.assert_allclose(pitched, [c * 0.3 + s_ * 0.5, 0.0, -s_ * 0.3 + c * 0.5])


# ----------------------------------------------------------------------------- faults


def detect(state: MissionState, **kw: object):  # type: ignore[no-untyped-def]
    args: dict[str, object] = dict(
        t=10.0,
        est=vs(),
        switch_pressed=False,
        last_sp=Setpoint(np.zeros(3)),
        config=CFG,
        roof_normal_G=N_UP,
        gust_since=None,
    )
    args.update(kw)
    return detect_fault(state, **args)  # type: ignore[arg-type]


@pytest.mark.parametrize("state", sorted(FLYING_STATES, key=lambda s: s.value))
def test_nominal_readings_show_no_fault(state: MissionState) -> None:
    assert detect(state) == (None, None)


@pytest.mark.parametrize("state", list(MissionState))
def test_estimate_and_link_loss_are_checked_in_every_state(state: MissionState) -> None:
    fault, _ = detect(state, est=vs(position_healthy=False))
    assert fault is not None and fault.reason is Reason.ESTIMATE_LOST
    fault, _ = detect(state, t=10.0 + CFG.max_state_age_s + 0.01)
    assert fault is not None and fault.reason is Reason.LINK_LOST
    assert fault.outcome is FaultOutcome.HOLD_THEN_LAND_MODE


@pytest.mark.parametrize("state", list(MissionState))
def test_tilt_battery_and_stuck_switch_scopes(state: MissionState) -> None:
    tilted = vs(euler=np.array([0.0, 0.0, math.radians(15.5)]))
    fault, _ = detect(state, est=tilted)
    assert (fault is not None and fault.reason is Reason.EXCESSIVE_TILT) == (
        state in NOMINAL_FLIGHT
    )
    fault, _ = detect(state, est=vs(battery_fraction=0.19))
    assert (fault is not None and fault.reason is Reason.LOW_BATTERY) == (state in BATTERY_SCOPE)
    fault, _ = detect(state, switch_pressed=True)
    assert (fault is not None and fault.reason is Reason.STUCK_SWITCH) == (state in STUCK_SCOPE)


@pytest.mark.parametrize("state", sorted(GUST_SCOPE - {S.APPROACH}, key=lambda s: s.value))
def test_gust_needs_to_persist(state: MissionState) -> None:
    off = vs(p_G=np.array([0.51, 0.0, 0.0]))
    fault, since = detect(state, est=off)
    assert fault is None and since == 10.0
    fault, since = detect(state, est=off, t=10.0 + 0.19, gust_since=10.0)
    assert fault is None and since == 10.0
    fault, since = detect(
        state, est=vs(t=10.25, p_G=np.array([0.51, 0, 0])), t=10.25, gust_since=10.0
    )
    assert fault is not None and fault.reason is Reason.GUST and since is None
    assert fault.outcome is FaultOutcome.RETRACT_HOLD_UNTIL_CALM
    # Back within limits: the persistence clock resets.
    assert detect(state, gust_since=10.0) == (None, None)


def test_gust_in_approach_ignores_the_error_along_the_roof_normal() -> None:
    along_normal = vs(p_G=np.array([0.0, 0.0, 0.6]))
    assert detect(S.APPROACH, est=along_normal, gust_since=9.0) == (None, None)
    across = vs(p_G=np.array([0.6, 0.0, 0.0]))
    fault, _ = detect(S.APPROACH, est=across, gust_since=9.0)
    assert fault is not None and fault.reason is Reason.GUST


def test_every_in_flight_fault_has_an_outcome() -> None:
    assert set(FAULT_OUTCOMES) == {
        Reason.LINK_LOST,
        Reason.ESTIMATE_LOST,
        Reason.EXCESSIVE_TILT,
        Reason.LOW_BATTERY,
        Reason.STUCK_SWITCH,
        Reason.GUST,
        Reason.NOT_SETTLED,
    }
    assert not (TERMINAL_STATES & FLYING_STATES)


# ----------------------------------------------------------------------------- records


def test_empty_recorder_gives_empty_columns() -> None:
    cols = TelemetryRecorder().columns()
    assert tuple(cols) == TELEMETRY_COLUMNS
    assert all(v.shape == (0,) for v in cols.values())


def test_recorder_row_units_and_nan_setpoint() -> None:
    rec = TelemetryRecorder()
    est = vs(euler=np.array([0.1, 0.2, 0.3]), p_G=np.array([1.0, 2.0, -3.0]))
    rec.add(1.0, float("nan"), S.PREFLIGHT, None, None, est, False, False, "none")
    sp = Setpoint(np.array([1.0, 2.0, -3.5]), np.array([0.0, 0.0, -0.1]), np.zeros(3), 0.25)
    rec.add(1.01, 0.0, S.TAKEOFF, 2, sp, est, True, True, "none")
    c = rec.columns()
    assert np.isnan(c["sp_x"][0]) and not c["sp_valid"][0] and c["nail"][0] == 0
    assert c["sp_z"][1] == -3.5 and c["sp_vz"][1] == -0.1 and c["sp_yaw"][1] == 0.25
    assert (c["est_yaw"][1], c["est_pitch"][1], c["est_roll"][1]) == (0.1, 0.2, 0.3)
    assert list(c["state"]) == ["preflight", "takeoff"] and c["relay"].tolist() == [False, True]
