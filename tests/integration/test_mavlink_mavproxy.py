"""Acceptance: MAVProxy (non-interactive) connects to ``aeroroof sitl`` and reads mode, arming
state and position, while our executive link arms the vehicle and takes off.

MAVProxy runs headless (``--non-interactive``) with a tiny probe module written here that
dumps ``master.flightmode``, ``master.motors_armed()`` and LOCAL_POSITION_NED to a JSON file.
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
import time
from pathlib import Path

import pytest

from aeroroof.config import load_mission
from aeroroof.guidance.plan import plan_mission
from aeroroof.interfaces import FlightMode
from aeroroof.mavlink.ground.autopilot import MavlinkAutopilot
from aeroroof.mavlink.ground.config import GcsConfig
from aeroroof.mavlink.link.url import parse_url
from aeroroof.mavlink.vehicle.kinematic import KinematicNailer, KinematicVehicle
from aeroroof.mavlink.vehicle.server import SitlConfig, SitlServer

MAVPROXY = shutil.which("mavproxy.py") or str(Path(sys.executable).with_name("mavproxy.py"))
TAKEOFF_ALT_M = 2.0
WAIT_S = 30.0
OUR_SYSID = 254

PROBE = """
import json, os, time
from MAVProxy.modules.lib import mp_module
class Probe(mp_module.MPModule):
    def __init__(self, mpstate):
        super().__init__(mpstate, "aeroprobe", "dump mode, arming, position")
        self.path = os.environ["AEROPROBE_OUT"]
    def idle_task(self):
        m = self.master
        if m is None:
            return
        lp = m.messages.get("LOCAL_POSITION_NED")
        out = {"mode": m.flightmode, "armed": bool(m.motors_armed()),
               "pos": None if lp is None else [lp.x, lp.y, lp.z]}
        with open(self.path + ".tmp", "w") as f:
            json.dump(out, f)
        os.replace(self.path + ".tmp", self.path)
def init(mpstate):
    return Probe(mpstate)
"""


def _read(path: Path) -> dict | None:
    try:
        return json.loads(path.read_text())
    except (OSError, ValueError):
        return None


def _wait_for(path: Path, ok: object, timeout_s: float) -> dict | None:
    end = time.monotonic() + timeout_s
    last = None
    while time.monotonic() < end:
        last = _read(path)
        if last is not None and ok(last):  # type: ignore[operator]
            return last
        time.sleep(0.1)
    return last


@pytest.mark.skipif(not Path(MAVPROXY).exists(), reason="MAVProxy (pip install mavproxy) missing")
def test_mavproxy_reads_mode_arming_position(tmp_path: Path) -> None:
    plan = plan_mission(load_mission(None, 30.0))
    veh = KinematicVehicle(plan)
    server = SitlServer(
        veh,
        KinematicNailer(veh, plan),
        parse_url("udpin:127.0.0.1:0"),
        config=SitlConfig(speedup=1.0),
    ).start()
    port = server.local_address[1]
    (tmp_path / "mavproxy_aeroprobe.py").write_text(PROBE)
    out = tmp_path / "probe.json"
    env = {**os.environ, "PYTHONPATH": str(tmp_path), "AEROPROBE_OUT": str(out)}
    proc = subprocess.Popen(
        [
            MAVPROXY,
            f"--master=udpout:127.0.0.1:{port}",
            "--non-interactive",
            "--default-modules=link",
            "--load-module=mavproxy_aeroprobe",
            f"--state-basedir={tmp_path}",
        ],
        cwd=tmp_path,
        env=env,
        stdin=subprocess.DEVNULL,
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
    )
    try:
        first = _wait_for(out, lambda s: s["pos"] is not None, WAIT_S)
        assert first is not None, "MAVProxy wrote no state"
        assert first["mode"] == "STABILIZE" and first["armed"] is False
        assert abs(first["pos"][2]) < 0.01

        cfg = GcsConfig(system_id=OUR_SYSID, connect_timeout_s=10.0)
        with MavlinkAutopilot(f"udpout:127.0.0.1:{port}", cfg) as ap:
            assert ap.set_mode(FlightMode.GUIDED) and ap.arm() and ap.takeoff(TAKEOFF_ALT_M)
            flying = _wait_for(
                out,
                lambda s: (
                    s["armed"] and s["mode"] == "GUIDED" and s["pos"][2] < -0.9 * TAKEOFF_ALT_M
                ),
                WAIT_S,
            )
            assert flying is not None and flying["mode"] == "GUIDED" and flying["armed"]
            assert flying["pos"][2] < -0.9 * TAKEOFF_ALT_M
            assert abs(flying["pos"][2] - veh.p[2]) < 0.2
            assert ap.set_mode(FlightMode.LAND)
            landing = _wait_for(out, lambda s: s["mode"] == "LAND", WAIT_S)
            assert landing is not None and landing["mode"] == "LAND"
    finally:
        proc.terminate()
        try:
            proc.communicate(timeout=10)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.communicate()
        server.stop()
