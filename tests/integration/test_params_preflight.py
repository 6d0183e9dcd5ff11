"""`aeroroof params push|verify` and `aeroroof preflight` over real UDP.

Parameters: against `aeroroof sitl`'s vehicle presenting either spelling (legacy cm names, or
ArduPilot 4.7's metric ones); the values the vehicle reports are checked against the gain file
through the migration table's factors (closed form), not through the code under test.
Pre-flight: against the sitl vehicle (no script yet: the function test is skipped only when
allowed) and against a pymavlink fake vehicle that implements the script's TEST request.
"""

from __future__ import annotations

import pytest
from tests.support.fake_vehicle import FakeVehicle

from aeroroof.cli import main
from aeroroof.config import load_mission
from aeroroof.config.sim_gains import GainsConfig
from aeroroof.guidance.plan import plan_mission
from aeroroof.mavlink.ground.autopilot import MavlinkAutopilot
from aeroroof.mavlink.ground.config import GcsConfig
from aeroroof.mavlink.ground.nailer import MavlinkNailer
from aeroroof.mavlink.ground.preflight import PreflightOptions, run_preflight
from aeroroof.mavlink.link.ardupilot import mavlink2
from aeroroof.mavlink.link.param_names import ParamFamily
from aeroroof.mavlink.link.url import parse_url
from aeroroof.mavlink.vehicle.kinematic import KinematicNailer, KinematicVehicle
from aeroroof.mavlink.vehicle.params import ParamStore
from aeroroof.mavlink.vehicle.server import SitlConfig, SitlServer
from aeroroof.sim.gains import load_gains

M = mavlink2
SPEEDUP = 2.0


def _sitl(family: ParamFamily, gains: GainsConfig | None = None) -> SitlServer:
    plan = plan_mission(load_mission(None, 30.0, "ideal"))
    veh = KinematicVehicle(plan)
    params = ParamStore(gains or GainsConfig(), None, None, family)
    return SitlServer(
        veh, KinematicNailer(veh, plan), parse_url("udpin:127.0.0.1:0"), params,
        SitlConfig(speedup=SPEEDUP),
    )  # fmt: skip


@pytest.mark.parametrize("family", list(ParamFamily))
def test_push_then_verify_both_families(family: ParamFamily, capsys) -> None:
    set2 = load_gains("set2")
    with _sitl(family) as srv:
        url = f"udpout:127.0.0.1:{srv.local_address[1]}"
        assert main(["params", "verify", "--connect", url, "--gains", "set2"]) == 1  # defaults
        assert main(["params", "push", "--connect", url, "--gains", "set2"]) == 0
        assert main(["params", "verify", "--connect", url, "--gains", "set2"]) == 0
        store = srv.params
        # What the vehicle holds, in its own names and units, against the file by hand:
        if family is ParamFamily.METRIC:
            assert store.get("PSC_POSXY_P") is None
            assert store.get("PSC_NE_POS_P") == pytest.approx(set2.PSC_POSXY_P)
            assert store.get("PSC_D_ACC_P") == pytest.approx(0.1 * set2.PSC_ACCZ_P)
            assert store.get("PSC_D_ACC_IMAX") == pytest.approx(0.001 * set2.PSC_ACCZ_IMAX)
            assert store.get("PSC_NE_VEL_IMAX") == pytest.approx(0.01 * set2.PSC_VELXY_IMAX)
            assert store.get("WP_SPD") == pytest.approx(0.01 * set2.WPNAV_SPEED)
        else:
            assert store.get("PSC_NE_POS_P") is None
            assert store.get("PSC_ACCZ_P") == pytest.approx(set2.PSC_ACCZ_P)
            assert store.get("WPNAV_SPEED") == pytest.approx(set2.WPNAV_SPEED)
        # The simulator's gains are the file's whatever the names (to float32: PARAM_SET's type).
        got = store.gains.model_dump()
        assert got == pytest.approx(set2.model_dump(), rel=1e-6)
    text = capsys.readouterr().out
    probe = "PSC_NE_POS_P" if family is ParamFamily.METRIC else "PSC_POSXY_P"
    assert probe in text and "MISMATCH" in text  # the first verify's table


def test_sitl_param_names_option_presents_metric_names() -> None:
    from aeroroof.cli import build_parser
    from aeroroof.mavlink.cli import _parse_params  # noqa: F401  (the option's parser exists)

    args = build_parser().parse_args(
        ["sitl", "--mavlink", "udpin:127.0.0.1:0", "--param-names", "metric"]
    )
    assert args.param_names == "metric"


def _autopilot(port: int) -> MavlinkAutopilot:
    return MavlinkAutopilot(f"udpout:127.0.0.1:{port}", GcsConfig(connect_timeout_s=10.0)).connect()


def test_preflight_against_sitl_vehicle_with_the_real_script() -> None:
    """The sitl vehicle runs nail_interlock.lua (lupa): every check passes with set2; the
    function test is the script's own TEST pulse; set1 fails only the parameters."""
    with _sitl(ParamFamily.METRIC, load_gains("set2")) as srv:
        ap = _autopilot(srv.local_address[1])
        try:
            nailer = MavlinkNailer(ap)
            checks = run_preflight(ap, PreflightOptions(gains=load_gains("set2")), nailer)
            strict = run_preflight(ap, PreflightOptions(gains=load_gains("set1")), nailer)
        finally:
            ap.close()
    by = {c.name: c for c in checks}
    assert list(by) == ["ekf", "prearm", "params", "battery", "mocap", "function_test"]
    assert all(c.passed for c in checks), checks
    assert "NAILRLY 1 then 0" in by["function_test"].detail
    failed = {c.name for c in strict if not c.passed}
    assert failed == {"params"}  # set1 differs from the vehicle's set2; the second TEST passes


@pytest.mark.parametrize(
    ("mode", "passes", "needle"),
    [
        ("ok", True, "NAILRLY 1 then 0"),
        ("stuck", False, "not reported open again"),
        ("fires", False, "fire(s) counted"),
    ],
)
def test_function_test_against_a_fake_script(mode: str, passes: bool, needle: str) -> None:
    with FakeVehicle(params={"NAIL_ENABLE": 1.0}, telemetry=True, test_mode=mode) as veh:
        ap = _autopilot(veh.port)
        try:
            checks = run_preflight(ap, PreflightOptions(timeout_s=2.0), MavlinkNailer(ap))
        finally:
            ap.close()
        tests = [
            m for m in veh.of_type("COMMAND_LONG")
            if m.command == M.MAV_CMD_DO_SEND_SCRIPT_MESSAGE and m.param3 == 2
        ]  # fmt: skip
    ft = {c.name: c for c in checks}["function_test"]
    assert ft.passed is passes and needle in ft.detail
    assert len(tests) == 1
    t = tests[0]
    assert (t.param1, t.param3, t.param4) == (20033, 2, 0)
    assert 0 < t.param2 < 2**24 and t.param2 == int(t.param2)


def test_function_test_refused_with_the_tip_pressed() -> None:
    """The TEST closes the relay: with NAILSW pressed no TEST is sent at all."""
    with FakeVehicle(params={"NAIL_ENABLE": 1.0}, telemetry=True) as veh:
        veh.switch = 1.0
        ap = _autopilot(veh.port)
        try:
            checks = run_preflight(ap, PreflightOptions(timeout_s=2.0), MavlinkNailer(ap))
        finally:
            ap.close()
        tests = [
            m for m in veh.of_type("COMMAND_LONG")
            if m.command == M.MAV_CMD_DO_SEND_SCRIPT_MESSAGE and m.param3 == 2
        ]  # fmt: skip
    ft = {c.name: c for c in checks}["function_test"]
    assert not ft.passed and "NAILSW pressed" in ft.detail
    assert tests == []


def test_preflight_cli_fails_on_unhealthy_prearm_and_names_it(capsys) -> None:
    with FakeVehicle(
        params={"NAIL_ENABLE": 1.0},
        telemetry=True,
        sensors_health_mask=M.MAV_SYS_STATUS_PREARM_CHECK,
    ) as veh:
        rc = main(["preflight", "--connect", f"udpout:127.0.0.1:{veh.port}"])
    text = capsys.readouterr().out
    assert rc == 1
    assert "prearm" in text and "FAIL" in text and "FAILED: prearm" in text


def test_gain_files_load_without_the_simulator() -> None:
    """`params`/`preflight`/`fly --gains` run on the core: reading a set imports no simulator."""
    import subprocess
    import sys

    code = (
        "import sys; from aeroroof.config.gain_files import read_gain_set; "
        "g = read_gain_set('set2'); "
        "print(g.PSC_ACCZ_P, 'aeroroof.sim' in sys.modules, 'mujoco' in sys.modules)"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    value, sim, mujoco = out.stdout.split()
    assert (sim, mujoco) == ("False", "False"), out.stderr
    assert float(value) == pytest.approx(load_gains("set2").PSC_ACCZ_P)


def test_fly_refuses_to_arm_on_a_failed_preflight(tmp_path, capsys) -> None:
    """`aeroroof fly` runs the pre-flight first: pre-arm failing -> exit 1, never an arm."""
    out = tmp_path / "fly"
    with FakeVehicle(telemetry=True, sensors_health_mask=M.MAV_SYS_STATUS_PREARM_CHECK) as veh:
        rc = main(["fly", "--connect", f"udpout:127.0.0.1:{veh.port}", "-o", str(out)])
        arms = [
            m for m in veh.of_type("COMMAND_LONG")
            if m.command == M.MAV_CMD_COMPONENT_ARM_DISARM and m.param1 == 1
        ]  # fmt: skip
    text = " ".join(capsys.readouterr().out.split())  # the console wraps long lines
    assert rc == 1 and arms == []
    assert "preflight_failed: prearm" in text and "not armed" in text
    assert not out.exists() and (tmp_path / "fly.failed" / "link.tlog").is_file()


@pytest.mark.parametrize("operator_presses", [True, False])
def test_operator_press_and_release_is_followed(operator_presses: bool) -> None:
    with FakeVehicle(params={"NAIL_ENABLE": 1.0}, telemetry=True) as veh:
        prompts: list[str] = []

        def prompt(line: str) -> None:
            prompts.append(line)
            if operator_presses:
                veh.press_by_hand()

        ap = _autopilot(veh.port)
        try:
            opts = PreflightOptions(operator=True, prompt=prompt, timeout_s=0.5)
            ft = {c.name: c for c in run_preflight(ap, opts, MavlinkNailer(ap))}["function_test"]
        finally:
            ap.close()
    assert len(prompts) == 1 and "press" in prompts[0]
    assert ft.passed is operator_presses
    assert ("followed the operator" in ft.detail) is operator_presses


def test_a_second_ground_session_is_not_ignored_as_stale() -> None:
    """`aeroroof preflight`, then `aeroroof fly`: two ground sessions on one script boot. The
    script keeps its last accepted sequence number; the second session must number above it."""
    with _sitl(ParamFamily.LEGACY) as srv:
        results = []
        for _session in range(2):
            ap = _autopilot(srv.local_address[1])
            try:
                nailer = MavlinkNailer(ap)
                checks = run_preflight(ap, PreflightOptions(), nailer)
                results.append({c.name: c for c in checks}["function_test"])
                last = nailer.last_sequence
                # The script pulses at most once a second (a TEST flood cannot hold the relay
                # closed): a person starts the next session later than this anyway.
                ap.wait_until(ap.time_s() + 1.1)
            finally:
                ap.close()
        assert all(r.passed for r in results), results
        assert last >= 2  # the second session's TEST was numbered after the first's
