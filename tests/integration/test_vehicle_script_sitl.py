"""The sitl vehicle runs nail_interlock.lua through lupa: over real UDP on 127.0.0.1.

Checked from a ground station: the script's NAMED_VALUE_FLOAT reports arrive and are parsed
(no NAMED_VALUE_INT is sent any more), its NAIL_* parameters are in the parameter protocol,
the pre-flight relay function test passes disarmed and is refused armed, and a stock
MAV_CMD_DO_SET_RELAY latches the relay but the script opens it again.
"""

from __future__ import annotations

import time
from collections.abc import Iterator

import pytest

from aeroroof.config import load_mission
from aeroroof.guidance.plan import plan_mission
from aeroroof.interfaces import FlightMode
from aeroroof.mavlink.ground.autopilot import MavlinkAutopilot
from aeroroof.mavlink.ground.config import GcsConfig
from aeroroof.mavlink.ground.nailer import MavlinkNailer
from aeroroof.mavlink.link.ardupilot import mavlink2
from aeroroof.mavlink.link.url import parse_url
from aeroroof.mavlink.vehicle.kinematic import KinematicNailer, KinematicVehicle
from aeroroof.mavlink.vehicle.server import SitlConfig, SitlServer

M = mavlink2
SPEEDUP = 5.0


@pytest.fixture
def sitl() -> Iterator[tuple[SitlServer, KinematicNailer]]:
    plan = plan_mission(load_mission(None, 30.0, "ideal"))
    veh = KinematicVehicle(plan)
    nailer = KinematicNailer(veh, plan)
    server = SitlServer(
        veh, nailer, parse_url("udpin:127.0.0.1:0"), config=SitlConfig(speedup=SPEEDUP)
    ).start()
    yield server, nailer
    server.stop()


def test_reports_params_function_test_and_stock_relay(
    sitl: tuple[SitlServer, KinematicNailer],
) -> None:
    server, nailer = sitl
    port = server.local_address[1]
    kinds: set[str] = set()
    with MavlinkAutopilot(f"udpout:127.0.0.1:{port}", GcsConfig(connect_timeout_s=10.0)) as ap:
        orig = ap._handle

        def spy(msg: M.MAVLink_message) -> None:
            kinds.add(msg.get_type())
            orig(msg)

        ap._handle = spy  # type: ignore[method-assign]
        nl = MavlinkNailer(ap)
        ap.wait_until(ap.time_s() + 1.0)
        assert "NAMED_VALUE_FLOAT" in kinds and "NAMED_VALUE_INT" not in kinds
        sw = ap.named_value("NAILSW")
        assert sw is not None and sw[1] == 0.0
        assert nl.reports_fires

        # The script's parameters through the parameter protocol.
        values: dict[str, float] = {}

        def on_param(msg: M.MAVLink_message) -> None:
            if msg.get_type() == "PARAM_VALUE":
                values[msg.param_id] = msg.param_value
            spy(msg)

        ap._handle = on_param  # type: ignore[method-assign]
        ap._send(M.MAVLink_param_request_read_message(1, 1, b"NAIL_EN_TMO", -1))
        ap._send(M.MAVLink_param_set_message(1, 1, b"NAIL_HOLD", 0.6, M.MAV_PARAM_TYPE_REAL32))
        end = time.monotonic() + 5.0
        while not {"NAIL_EN_TMO", "NAIL_HOLD"} <= set(values) and time.monotonic() < end:
            time.sleep(0.02)
        assert values["NAIL_EN_TMO"] == pytest.approx(0.3)
        assert values["NAIL_HOLD"] == pytest.approx(0.6)
        assert server.copter.script.params.get("NAIL_HOLD") == pytest.approx(0.6)

        # Pre-flight function test, disarmed, nailer unloaded: pulse seen, no fire.
        res = nl.function_test(timeout_s=5.0)
        assert res.ok, res.detail
        assert res.relay_closed_seen and res.relay_reopened and res.fires_counted == 0

        # Stock DO_SET_RELAY latches; the script opens a relay it did not close.
        assert ap.command(M.MAV_CMD_DO_SET_RELAY, 0, 1) == M.MAV_RESULT_ACCEPTED
        ap.wait_until(ap.time_s() + 0.2)
        assert not nailer.relay_closed()
        details = [e.detail for e in server.events if e.kind == "relay"]
        assert "closed (DO_SET_RELAY)" in details and details[-1] == "open"

        # Armed, the TEST request is refused and the relay never closes.
        assert ap.set_mode(FlightMode.GUIDED) and ap.arm()
        res = nl.function_test(timeout_s=1.0)
        assert not res.ok and not res.relay_closed_seen
        ap.wait_until(ap.time_s() + 0.2)
        assert any("test refused: armed" in e.detail for e in ap.events)


def test_named_value_float_time_is_rounded_like_the_telemetry() -> None:
    """time_boot_ms of the script's reports: the vehicle time rounded to the ms, as every
    other message (11.9996 ms is 12, not the truncated 11)."""
    from types import SimpleNamespace

    from aeroroof.config.sim_gains import GainsConfig
    from aeroroof.mavlink.vehicle.copter import SitlCopter
    from aeroroof.mavlink.vehicle.params import ParamStore

    plan = plan_mission(load_mission(None, 30.0, "ideal"))
    veh = KinematicVehicle(plan)
    sent: list[M.MAVLink_message] = []
    copter = SitlCopter(
        veh, KinematicNailer(veh, plan), ParamStore(GainsConfig()), SitlConfig(), sent.append
    )
    copter.ap = SimpleNamespace(time_s=lambda: 0.0119996)  # type: ignore[assignment]
    copter._named_float("NAILSW", 0.0)
    assert [m.time_boot_ms for m in sent if m.get_type() == "NAMED_VALUE_FLOAT"] == [12]
