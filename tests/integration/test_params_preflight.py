"""`aeroroof params push|verify` and `aeroroof preflight` over real UDP.

Parameters: against `aeroroof sitl`'s vehicle presenting either spelling (legacy cm names, or
ArduPilot 4.7's metric ones); the values the vehicle reports are checked against the gain file
through the migration table's factors (closed form), not through the code under test.
Pre-flight: against the sitl vehicle (no script yet: the function test is skipped only when
allowed) and against a pymavlink fake vehicle that implements the script's TEST request.
"""

from __future__ import annotations

import re

import pytest
from tests.support.fake_vehicle import FakeVehicle

from aeroroof.cli import main
from aeroroof.config import load_mission
from aeroroof.config.sim_gains import GainsConfig
from aeroroof.guidance.plan import plan_mission
from aeroroof.mavlink.ground.autopilot import MavlinkAutopilot
from aeroroof.mavlink.ground.config import GcsConfig
from aeroroof.mavlink.ground.nailer import MavlinkNailer
from aeroroof.mavlink.ground.params import ParamClient
from aeroroof.mavlink.ground.preflight import PreflightOptions, run_preflight
from aeroroof.mavlink.link.ardupilot import mavlink2
from aeroroof.mavlink.link.param_names import ParamFamily
from aeroroof.mavlink.link.url import parse_url
from aeroroof.mavlink.vehicle.kinematic import KinematicNailer, KinematicVehicle
from aeroroof.mavlink.vehicle.params import ParamStore
from aeroroof.mavlink.vehicle.server import SitlConfig, SitlServer
from aeroroof.sim.gains import load_gains
from aeroroof.vehicle_script.site_params import SITE_VEHICLE_PARAMS

M = mavlink2
SPEEDUP = 2.0
SCRIPTED = {
    "NAIL_ENABLE": 1.0, "NAIL_EN_TMO": 0.3, "NAIL_PRESS_TMO": 1.0, "FS_GCS_ENABLE": 1.0,
    "FS_GCS_TIMEOUT": 2.0, "GUID_TIMEOUT": 0.5,
}  # fmt: skip
"""A fake vehicle set up as INSTALL.md says, with the script loaded."""


def _sitl(family: ParamFamily, gains: GainsConfig | None = None, site: bool = True) -> SitlServer:
    """A kinematic sitl vehicle; ``site``: set up as INSTALL.md says (as `aeroroof sitl` boots)."""
    plan = plan_mission(load_mission(None, 30.0, "ideal"))
    veh = KinematicVehicle(plan)
    overrides = dict(SITE_VEHICLE_PARAMS) if site else None
    params = ParamStore(gains or GainsConfig(), None, overrides, family)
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
    assert list(by) == [
        "ekf", "prearm", "params", "safety_params", "battery", "mocap", "function_test"
    ]  # fmt: skip
    assert all(c.passed for c in checks), checks
    assert "NAILRLY 1 then 0" in by["function_test"].detail
    failed = {c.name for c in strict if not c.passed}
    assert failed == {"params"}  # set1 differs from the vehicle's set2; the second TEST passes


def test_safety_params_refuse_a_stock_vehicle_and_a_disabled_watchdog() -> None:
    """Copter's stock GUID_TIMEOUT (3 s) and FS_GCS_TIMEOUT (5 s), and a press watchdog turned
    off (NAIL_PRESS_TMO 0) each fail the pre-flight, named with the value and the bound; set up
    as INSTALL.md says, it passes."""
    with _sitl(ParamFamily.LEGACY, site=False) as srv:
        ap = _autopilot(srv.local_address[1])
        try:
            stock = run_preflight(ap, PreflightOptions(), MavlinkNailer(ap))
            client = ParamClient(ap)
            assert client.write("GUID_TIMEOUT", 0.5) == pytest.approx(0.5)
            assert client.write("FS_GCS_TIMEOUT", 2.0) == pytest.approx(2.0)
            fixed = run_preflight(ap, PreflightOptions(), MavlinkNailer(ap))
            assert client.write("NAIL_PRESS_TMO", 0.0) == pytest.approx(0.0)
            no_watchdog = run_preflight(ap, PreflightOptions(), MavlinkNailer(ap))
        finally:
            ap.close()
    check = {c.name: c for c in stock}["safety_params"]
    pattern = r"GUID_TIMEOUT 3 \(allowed: at most 0\.5 s x the vehicle's clock rate ([\d.]+)\)"
    got = re.search(pattern, check.detail)
    assert not check.passed and got is not None, check.detail
    assert float(got.group(1)) == pytest.approx(SPEEDUP, rel=0.05)  # the sitl's clock, measured
    assert "FS_GCS_TIMEOUT 5 (allowed: above 0 and at most 2 s x" in check.detail
    assert {c.name: c for c in fixed}["safety_params"].passed
    check = {c.name: c for c in no_watchdog}["safety_params"]
    assert not check.passed and "NAIL_PRESS_TMO 0 (allowed: above 0" in check.detail


@pytest.mark.parametrize(
    ("name", "value", "ok"),
    [
        ("GUID_TIMEOUT", 3.0, False),  # ArduCopter's default
        ("GUID_TIMEOUT", 0.5, True),
        ("GUID_TIMEOUT", 0.0, False),
        ("FS_GCS_ENABLE", 0.0, False),
        ("FS_GCS_ENABLE", 1.0, True),
        ("FS_GCS_ENABLE", 5.0, True),
        ("FS_GCS_ENABLE", 2.0, False),  # continue the mission: not what the notes allow
        ("FS_GCS_TIMEOUT", 5.0, False),  # ArduCopter's default: too late (INSTALL.md)
        ("FS_GCS_TIMEOUT", 2.0, True),
        ("NAIL_PRESS_TMO", 1.0, True),
        ("NAIL_PRESS_TMO", 1.5, False),  # later than the land detector's 1 s
        ("NAIL_EN_TMO", 0.3, True),
        ("NAIL_ENABLE", 0.0, False),
    ],
)
def test_safety_rules_bounds(name: str, value: float, ok: bool) -> None:
    from aeroroof.vehicle_script.site_params import SAFETY_RULES

    rule = next(r for r in SAFETY_RULES if r.name == name)
    assert rule.admits(value) is ok


def test_guid_timeout_bound_and_sitl_boot_value_follow_the_clock_rate() -> None:
    """0.5 s per unit of clock rate: a 10x simulator boots with 5 s (Copter's maximum) and
    passes; 3 s fails on a real-time vehicle and passes at 10x."""
    from aeroroof.vehicle_script.site_params import SAFETY_RULES, site_params_for

    rule = next(r for r in SAFETY_RULES if r.name == "GUID_TIMEOUT")
    assert site_params_for(1.0) == {
        "FS_GCS_TIMEOUT": 2.0, "GUID_TIMEOUT": 0.5, "NAIL_PRESS_TMO": 1.0,
    }  # fmt: skip
    assert site_params_for(0.5)["GUID_TIMEOUT"] == 0.5  # slower than real time: 0.5 s
    assert site_params_for(4.0) == {
        "FS_GCS_TIMEOUT": 8.0, "GUID_TIMEOUT": 2.0, "NAIL_PRESS_TMO": 4.0,
    }  # fmt: skip
    assert site_params_for(10.0) == {
        "FS_GCS_TIMEOUT": 20.0, "GUID_TIMEOUT": 5.0, "NAIL_PRESS_TMO": 10.0,
    }  # fmt: skip
    assert site_params_for(100.0)["FS_GCS_TIMEOUT"] == 120.0  # ArduCopter's upper bound
    assert site_params_for(40.0)["GUID_TIMEOUT"] == 5.0  # ArduCopter's upper bound
    press = next(r for r in SAFETY_RULES if r.name == "NAIL_PRESS_TMO")
    assert press.admits(10.0, 9.8) and not press.admits(10.0, 1.0)
    assert rule.admits(5.0, 9.6)  # a measured 10x, within the 5 % jitter
    assert not rule.admits(3.0, 1.0) and rule.admits(3.0, 10.0)


@pytest.mark.parametrize(
    ("mode", "passes", "needle"),
    [
        ("ok", True, "NAILRLY 1 then 0"),
        ("stuck", False, "not reported open again"),
        ("fires", False, "fire(s) counted"),
    ],
)
def test_function_test_against_a_fake_script(mode: str, passes: bool, needle: str) -> None:
    with FakeVehicle(params=SCRIPTED, telemetry=True, test_mode=mode) as veh:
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
    with FakeVehicle(params=SCRIPTED, telemetry=True) as veh:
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
        params=SCRIPTED,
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
    with FakeVehicle(
        params=SCRIPTED, telemetry=True, sensors_health_mask=M.MAV_SYS_STATUS_PREARM_CHECK
    ) as veh:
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
    with FakeVehicle(params=SCRIPTED, telemetry=True) as veh:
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
