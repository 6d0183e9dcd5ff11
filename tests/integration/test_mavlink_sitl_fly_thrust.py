"""Acceptance of the thrust press over MAVLink: sitl + fly --gains aeroroof.

Both run as their own processes over UDP on 127.0.0.1 (lab world, 0 deg, an acceptance seed).
The vehicle boots with GUID_OPTIONS 8 (bit 3: SET_ATTITUDE_TARGET thrust as thrust), as
``params push --gains aeroroof`` leaves it. The flight must deploy its nails with the press
engaged for each (the vehicle's own record: an attitude target took GUIDED into its Angle
sub-mode before every fire, and the ground's SET_ATTITUDE_TARGETs are in the link's .tlog),
and no relay closure nor fire outside a nail window (judged on the vehicle's record of the
relay against the executive's ticks and the plan's windows, planned here from the mission).
"""

from __future__ import annotations

import json
import signal
import socket
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from pymavlink import mavutil

from aeroroof.analysis.rundir import read_telemetry_parquet
from aeroroof.config import load_mission
from aeroroof.executive.config import ExecutiveConfig
from aeroroof.flight.invariants import unsafe_fire_reasons
from aeroroof.guidance.plan import plan_mission
from support.scenarios import ACCEPTANCE_SEEDS

SLOPE_DEG = 0.0
SEED = ACCEPTANCE_SEEDS[1]
SPEEDUP = 4.0
"""Below what the lab world sustains on a loaded 2-core machine (~8x): the site timeouts scale
with --speedup and the pre-flight judges them against the measured clock rate."""
FLY_TIMEOUT_S = 290.0
SITL_STOP_TIMEOUT_S = 20.0
CLOCK_RESOLUTION_S = 1e-3
"""The ground's clock is the vehicle's time_boot_ms (whole milliseconds)."""

pytestmark = pytest.mark.slow


def _free_udp_port() -> int:
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


def _cli(*args: str) -> list[str]:
    return [sys.executable, "-m", "aeroroof.mavlink.cli", *args]


def test_fly_aeroroof_presses_with_thrust_against_sitl(tmp_path: Path) -> None:
    port = _free_udp_port()
    veh_dir, run_dir = tmp_path / "vehicle", tmp_path / "run"
    sitl = subprocess.Popen(
        _cli("sitl", "--slope", str(SLOPE_DEG), "--world", "lab",
             "--mavlink", f"udpin:127.0.0.1:{port}", "--speedup", str(SPEEDUP),
             "--seed", str(SEED), "--gains", "aeroroof", "--param", "GUID_OPTIONS=8",
             "--record", str(veh_dir)),
        stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
    )  # fmt: skip
    try:
        fly = subprocess.run(
            _cli("fly", "--slope", str(SLOPE_DEG), "--connect", f"udpout:127.0.0.1:{port}",
                 "-o", str(run_dir), "--setpoint-hz", "50", "--no-plot", "--gains", "aeroroof"),
            capture_output=True, text=True, timeout=FLY_TIMEOUT_S,
        )  # fmt: skip
    finally:
        sitl.send_signal(signal.SIGTERM)
        sitl_out, _ = sitl.communicate(timeout=SITL_STOP_TIMEOUT_S)
    assert fly.returncode == 0, fly.stdout + fly.stderr
    assert sitl.returncode == 0, sitl_out
    summary = json.loads((run_dir / "summary.json").read_text())
    assert summary["nails_deployed"] >= 3 and summary["final_state"] == "done"

    events = [
        json.loads(line)
        for line in (veh_dir / "vehicle_events.jsonl").read_text().split("\n")
        if line
    ]
    t_armed = next(e["t"] for e in events if e["kind"] == "armed")
    fires = [e["t"] for e in events if e["kind"] == "fire"]
    assert len(fires) == summary["nails_deployed"]
    # The press engaged before every fire: the last GUIDED change before it was an attitude
    # target (the Angle sub-mode), not position targets.
    for t in fires:
        last = [e["detail"] for e in events if e["kind"] == "guided" and e["t"] <= t][-1]
        assert last.startswith("attitude target"), (t, last)
    refused = [e for e in events if "SET_ATTITUDE_TARGET refused" in e.get("detail", "")]
    assert not refused

    # No relay closure and no fire outside a window (the executive's command in force and
    # its plan time against the windows of the plan).
    plan = plan_mission(load_mission(None, SLOPE_DEG, "lab"))
    windows = {w.nail: (w.t_open, w.t_close) for w in plan.windows}
    tel = read_telemetry_parquet(run_dir / "telemetry.parquet")
    closed = [e["t"] for e in events if e["kind"] == "relay" and e["detail"].startswith("closed")]
    closed = [t for t in closed if t > t_armed]  # the disarmed function test is not a press
    assert closed
    grace = ExecutiveConfig().window_grace_s
    # A closure or fire is judged against the ground's command 1 ms before it: the ground's
    # clock is the newest time_boot_ms (whole ms), so a tick stamped with the fire's own ms ran
    # after the vehicle reached it and is the ground's reaction to the fire's report (the press
    # ends on it), not the command the fire met; its OPEN reaches the vehicle later still (one
    # failure in five fresh-clone runs: a fire at 88.545 s against the tick of 88.545 s).
    events_t = [t - CLOCK_RESOLUTION_S for t in closed + fires]
    why = unsafe_fire_reasons(
        events_t, np.asarray(tel["t"]), np.asarray(tel["relay"], bool),
        np.asarray(tel["nail"], int), np.asarray(tel["plan_t"]), windows, grace,
    )  # fmt: skip
    assert why == []

    log = mavutil.mavlink_connection(str(run_dir / "link.tlog"))
    kinds: dict[tuple[int, str], int] = {}
    while (msg := log.recv_match()) is not None:
        key = (msg.get_srcSystem(), msg.get_type())
        kinds[key] = kinds.get(key, 0) + 1
    assert kinds.get((255, "SET_ATTITUDE_TARGET"), 0) >= len(fires)
    assert kinds.get((255, "PARAM_REQUEST_READ"), 0) > 0  # MOT_THST_HOVER, among others
