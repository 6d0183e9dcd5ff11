"""The thrust press over MAVLink: SET_ATTITUDE_TARGET from the ground, flown by ``aeroroof sitl``.

Over real UDP on 127.0.0.1:

- the wire: what :class:`MavlinkAutopilot` sends for a setpoint with an attitude, decoded by
  pymavlink's own parser in a fake vehicle, against the ZYX quaternion written out by hand;
  MOT_THST_HOVER read back from the vehicle;
- the vehicle: the sitl's simulated copter follows an attitude target sent with pymavlink's
  encoder (the Angle sub-mode: roll reached, the throttle is the thrust times the angle boost
  1 / (cos roll cos pitch), the position integrators stand still), levels and holds zero
  climb rate after the sitl's GUID_TIMEOUT, and refuses (holding its position) with
  GUID_OPTIONS bit 3 clear; the kinematic stand-in refuses attitude targets by name;
- the pre-flight: a thrust-press gain set needs GUID_OPTIONS bit 3; ``params push --gains
  aeroroof`` ORs it in, keeping the vehicle's other bits.
"""

from __future__ import annotations

import math
import time

import numpy as np
import pytest
from tests.support.fake_vehicle import FakeVehicle

from aeroroof.cli import main
from aeroroof.config import load_mission
from aeroroof.config.sim_gains import GainsConfig
from aeroroof.guidance.plan import plan_mission
from aeroroof.interfaces import AttitudeTarget, FlightMode, Setpoint
from aeroroof.mavlink.ground.autopilot import MavlinkAutopilot
from aeroroof.mavlink.ground.config import GcsConfig
from aeroroof.mavlink.ground.nailer import MavlinkNailer
from aeroroof.mavlink.ground.preflight import PreflightOptions, run_preflight
from aeroroof.mavlink.link.ardupilot import mavlink2
from aeroroof.mavlink.link.url import parse_url
from aeroroof.mavlink.vehicle.kinematic import KinematicNailer, KinematicVehicle
from aeroroof.mavlink.vehicle.params import ParamStore
from aeroroof.mavlink.vehicle.server import SitlConfig, SitlServer
from aeroroof.sim.backend import SimAutopilot, SimNailer
from aeroroof.sim.world import SimWorld

M = mavlink2
G = 9.80665
SCRIPTED = {
    "NAIL_ENABLE": 1.0, "NAIL_EN_TMO": 0.3, "NAIL_PRESS_TMO": 1.0, "FS_GCS_ENABLE": 1.0,
    "GUID_TIMEOUT": 0.5,
}  # fmt: skip


def _quat_zyx(yaw: float, pitch: float, roll: float) -> list[float]:
    """Scalar-first quaternion of R = Rz(yaw) Ry(pitch) Rx(roll), the textbook product."""
    cy, sy = math.cos(yaw / 2), math.sin(yaw / 2)
    cp, sp = math.cos(pitch / 2), math.sin(pitch / 2)
    cr, sr = math.cos(roll / 2), math.sin(roll / 2)
    return [
        cr * cp * cy + sr * sp * sy,
        sr * cp * cy - cr * sp * sy,
        cr * sp * cy + sr * cp * sy,
        cr * cp * sy - sr * sp * cy,
    ]


def _connect(port: int) -> MavlinkAutopilot:
    return MavlinkAutopilot(f"udpout:127.0.0.1:{port}", GcsConfig(connect_timeout_s=60.0)).connect()


def test_set_attitude_target_on_the_wire_and_the_hover_throttle_read() -> None:
    att = AttitudeTarget(roll=0.12, pitch=-0.2, yaw=1.1, thrust=0.47)
    with FakeVehicle(params={"MOT_THST_HOVER": 0.41}, telemetry=True) as veh:
        ap = _connect(veh.port)
        try:
            ap.send_setpoint(Setpoint(p_G=np.zeros(3), yaw=att.yaw, attitude=att))
            hover = ap.hover_throttle()
            end = time.monotonic() + 5.0
            while not veh.of_type("SET_ATTITUDE_TARGET") and time.monotonic() < end:
                time.sleep(0.02)
        finally:
            ap.close()
    msgs = veh.of_type("SET_ATTITUDE_TARGET")
    assert len(msgs) == 1 and not veh.of_type("SET_POSITION_TARGET_LOCAL_NED")
    m = msgs[0]
    # body rates ignored (bits 1-3), throttle and attitude used (bits 7 and 8 clear)
    assert m.type_mask == 0b0000_0111
    assert list(m.q) == pytest.approx(_quat_zyx(att.yaw, att.pitch, att.roll), abs=1e-6)
    assert m.thrust == pytest.approx(att.thrust, abs=1e-6)
    assert (m.target_system, m.target_component) == (1, 1)
    assert hover == pytest.approx(0.41, abs=1e-6)


def test_hover_throttle_absent_is_an_error_naming_the_parameter() -> None:
    with FakeVehicle(params={}, telemetry=True) as veh:
        ap = _connect(veh.port)
        try:
            with pytest.raises(ValueError, match="MOT_THST_HOVER"):
                ap.hover_throttle()
        finally:
            ap.close()


def _fake_preflight(guid_options: float | None) -> dict[str, object]:
    params = {**SCRIPTED, "MOT_THST_HOVER": 0.4}
    if guid_options is not None:
        params["GUID_OPTIONS"] = guid_options
    with FakeVehicle(params=params, telemetry=True) as veh:
        ap = _connect(veh.port)
        try:
            opts = PreflightOptions(thrust_press=True, min_battery_fraction=0.5)
            checks = run_preflight(ap, opts, MavlinkNailer(ap))
        finally:
            ap.close()
    return {c.name: c for c in checks}


@pytest.mark.parametrize(("value", "ok"), [(None, False), (0.0, False), (4.0, False), (8.0, True),
                                           (12.0, True)])  # fmt: skip
def test_preflight_requires_guid_options_bit_3_for_the_thrust_press(
    value: float | None, ok: bool
) -> None:
    by = _fake_preflight(value)
    check = by["guided_thrust"]
    assert check.passed is ok, check  # type: ignore[attr-defined]
    if not ok:
        detail = check.detail  # type: ignore[attr-defined]
        assert "GUID_OPTIONS" in detail and "bit 3" in detail
        assert ("not reported" if value is None else f"GUID_OPTIONS {value:g}") in detail


def test_preflight_without_the_thrust_press_has_no_guid_options_check() -> None:
    with FakeVehicle(params={**SCRIPTED}, telemetry=True) as veh:
        ap = _connect(veh.port)
        try:
            checks = run_preflight(ap, PreflightOptions(min_battery_fraction=0.5))
        finally:
            ap.close()
    assert "guided_thrust" not in {c.name for c in checks}


def test_params_push_aeroroof_ors_in_guid_options_bit_3(capsys) -> None:
    plan = plan_mission(load_mission(None, 0.0, "ideal"))
    veh = KinematicVehicle(plan)
    params = ParamStore(GainsConfig(), None, {"GUID_TIMEOUT": 0.5, "GUID_OPTIONS": 16})
    srv = SitlServer(
        veh, KinematicNailer(veh, plan), parse_url("udpin:127.0.0.1:0"), params,
        SitlConfig(speedup=2.0),
    )  # fmt: skip
    with srv:
        url = f"udpout:127.0.0.1:{srv.local_address[1]}"
        assert main(["params", "verify", "--connect", url, "--gains", "aeroroof"]) == 1
        assert main(["params", "push", "--connect", url, "--gains", "aeroroof"]) == 0
        assert main(["params", "verify", "--connect", url, "--gains", "aeroroof"]) == 0
        assert srv.params.get("GUID_OPTIONS") == 16 + 8  # its own bit 4 kept
        assert main(["params", "verify", "--connect", url, "--gains", "set2"]) == 0
    assert "GUID_OPTIONS" in capsys.readouterr().out


def _attitude_msg(roll: float, pitch: float, yaw: float, thrust: float) -> M.MAVLink_message:
    """Built with pymavlink's own constructor (not the ground's builder)."""
    return M.MAVLink_set_attitude_target_message(
        0, 1, 1, 0b111, _quat_zyx(yaw, pitch, roll), 0.0, 0.0, 0.0, thrust
    )


def _stream(ap: MavlinkAutopilot, msg: M.MAVLink_message, duration_s: float) -> None:
    """Send ``msg`` at 20 Hz of vehicle time for ``duration_s`` (s)."""
    t_end = ap.time_s() + duration_s
    while ap.time_s() < t_end:
        ap.send(msg)
        ap.wait_until(ap.time_s() + 0.05)


def test_sitl_flies_attitude_targets_with_thrust_and_times_them_out() -> None:
    mission = load_mission(None, 0.0, "ideal")
    world = SimWorld(mission, seed=0)
    ap_sim = SimAutopilot(world, command_path=False)
    params = ParamStore(world.gains, None, {"GUID_TIMEOUT": 0.5, "GUID_OPTIONS": 8})
    srv = SitlServer(
        ap_sim, SimNailer(world), parse_url("udpin:127.0.0.1:0"), params, SitlConfig(speedup=4.0)
    )
    with srv:
        ap = _connect(srv.local_address[1])
        try:
            assert ap.set_mode(FlightMode.GUIDED) and ap.arm() and ap.takeoff(1.5)
            ap.wait_until(ap.time_s() + 5.0)
            st = ap.state()
            yaw, hover = float(st.euler[0]), ap.hover_throttle()
            assert 0.2 < hover < 0.8
            S = world._S
            # 1. a 5 deg roll at the hover throttle: reached, and leaning right moves right
            roll = math.radians(5.0)
            _stream(ap, _attitude_msg(roll, 0.0, yaw, hover), 1.0)
            st = ap.state()
            assert int(S["att_mode"]) == 1  # GUIDED's Angle sub-mode, thrust as thrust
            assert abs(float(st.euler[2]) - roll) < math.radians(1.0)
            assert float(st.v_G[1]) > 0.4  # g tan 5 deg = 0.86 m/s^2 for 1 s, less the lag
            # 2. level at 0.9 x hover: the throttle is the thrust (with the angle boost), the
            # position loops' integrators stand still (the flight physics of it:
            # tests/integration/test_guided_attitude_sim.py)
            vxy_i = np.array(S["vxy_i"])
            _stream(ap, _attitude_msg(0.0, 0.0, yaw, 0.9 * hover), 0.4)
            _, pitch, roll_now = ap.state().euler
            boost = 1.0 / (math.cos(roll_now) * math.cos(pitch))
            assert float(S["throttle"]) == pytest.approx(0.9 * hover * boost, rel=0.02)
            assert np.array_equal(np.array(S["vxy_i"]), vxy_i)
            # 3. silence: the sitl's GUID_TIMEOUT (0.5 s, not the mission's 3 s) later it levels
            # and holds zero climb rate
            ap.wait_until(ap.time_s() + 1.0)
            assert int(S["att_mode"]) == 2
            ap.wait_until(ap.time_s() + 2.0)
            st = ap.state()
            assert abs(float(st.euler[2])) < math.radians(1.0)
            assert abs(float(st.euler[1])) < math.radians(1.0)
            assert abs(float(st.v_G[2])) < 0.15
            # 4. bit 3 clear: refused (said once), GUIDED holds its position, no roll
            ap.send(
                M.MAVLink_param_set_message(1, 1, b"GUID_OPTIONS", 0.0, M.MAV_PARAM_TYPE_REAL32)
            )
            ap.send_setpoint(Setpoint(p_G=ap.state().p_G.copy(), yaw=yaw))
            ap.wait_until(ap.time_s() + 1.0)
            _stream(ap, _attitude_msg(roll, 0.0, yaw, hover), 1.0)
            assert int(S["att_mode"]) == 0
            assert abs(float(ap.state().euler[2])) < math.radians(1.0)
        finally:
            ap.close()
    kinds = [(e.kind, e.detail) for e in srv.events]
    assert any(k == "guided" and "attitude target" in d for k, d in kinds)
    refused = [d for k, d in kinds if k == "statustext" and "SET_ATTITUDE_TARGET refused" in d]
    assert len(refused) == 1 and "GUID_OPTIONS 0" in refused[0]


def test_kinematic_sitl_refuses_attitude_targets_clearly() -> None:
    plan = plan_mission(load_mission(None, 0.0, "ideal"))
    veh = KinematicVehicle(plan)
    params = ParamStore(None, None, {"GUID_OPTIONS": 8})
    with SitlServer(
        veh, KinematicNailer(veh, plan), parse_url("udpin:127.0.0.1:0"), params,
        SitlConfig(speedup=4.0),
    ) as srv:  # fmt: skip
        ap = _connect(srv.local_address[1])
        try:
            assert ap.set_mode(FlightMode.GUIDED)
            _stream(ap, _attitude_msg(0.1, 0.0, 0.0, 0.5), 0.5)
            assert params.get("MOT_THST_HOVER") is None  # no learned hover throttle
        finally:
            ap.close()
    texts = [e.detail for e in srv.events if e.kind == "statustext"]
    assert any("kinematic vehicle flies no attitude/thrust targets" in t for t in texts)


def test_preflight_cli_refuses_the_aeroroof_gains_without_bit_3(capsys) -> None:
    from aeroroof.sim.gains import load_gains

    plan = plan_mission(load_mission(None, 0.0, "ideal"))
    veh = KinematicVehicle(plan)
    params = ParamStore(load_gains("aeroroof"), None, {"GUID_TIMEOUT": 0.5})
    with SitlServer(
        veh, KinematicNailer(veh, plan), parse_url("udpin:127.0.0.1:0"), params,
        SitlConfig(speedup=2.0),
    ) as srv:  # fmt: skip
        url = f"udpout:127.0.0.1:{srv.local_address[1]}"
        code = main(["preflight", "--connect", url, "--gains", "aeroroof"])
    out = capsys.readouterr().out
    assert code == 1
    assert "guided_thrust" in out and "GUID_OPTIONS 0" in out
