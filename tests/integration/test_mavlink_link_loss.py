"""Acceptance: the link is cut during an approach by dropping packets at the socket.

A UDP proxy between ``aeroroof fly``'s backend and ``aeroroof sitl`` forwards everything until
the executive streams a setpoint half-way down the first approach, then drops every packet in
both directions. Required: the relay opens within 100 ms of the detection (the GCS side
commands it at detection, the vehicle opens it by itself on its GCS failsafe), no nail fires
afterwards, and the vehicle ends in RTL or LAND.
"""

from __future__ import annotations

import json
import signal
import socket
import subprocess
import sys
import threading
import time
from pathlib import Path

import numpy as np
import pytest

from aeroroof.config import load_mission
from aeroroof.executive.executive import NailingExecutive
from aeroroof.guidance.plan import plan_mission
from aeroroof.interfaces import FlightMode
from aeroroof.mavlink.ground.autopilot import MavlinkAutopilot
from aeroroof.mavlink.ground.config import GcsConfig
from aeroroof.mavlink.ground.nailer import MavlinkNailer
from aeroroof.mavlink.link.ardupilot import mavlink2

pytestmark = pytest.mark.slow

SPEEDUP = 5.0
"""Lower than the fly test: the proxy, the executive and its link share one process here."""
RELAY_OPEN_WITHIN_S = 0.1
CUT_BEFORE_CONTACT_S = 1.0
"""Cut when the setpoint is this far (plan time) before the first nail's contact (s)."""
CUT_TOL_M = 0.02
"""Setpoint distance from the approach line that still counts as on it (m)."""
CUT_AHEAD_M = 0.3
"""A setpoint at most this far past the cut point along the approach triggers the cut (m)."""
LINK_TIMEOUT_S = 0.5
FS_GCS_TIMEOUT_S = 2.0
MONITOR_SYSID = 250
END_WAIT_S = 60.0
SITL_STOP_TIMEOUT_S = 20.0


def _free_udp_port() -> int:
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


class CuttingProxy:
    """Forwards UDP both ways; after :meth:`cut` (or the trigger) drops everything."""

    def __init__(self, vehicle: tuple[str, int], p_cut_G: np.ndarray, u_G: np.ndarray) -> None:
        self.vehicle = vehicle
        self.p_cut_G = p_cut_G
        self.u_G = u_G / np.linalg.norm(u_G)
        self.sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self.sock.bind(("127.0.0.1", 0))
        self.up = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self.up.bind(("127.0.0.1", 0))
        self.port = self.sock.getsockname()[1]
        self.client: tuple[str, int] | None = None
        self.parser = mavlink2.MAVLink(None)
        self.parser.robust_parsing = True
        self.down_parser = mavlink2.MAVLink(None)
        self.down_parser.robust_parsing = True
        self.cut_wall: float | None = None
        self.last_vehicle_t = 0.0
        self.dropped = 0
        self._stop = threading.Event()
        self.thread = threading.Thread(target=self._run, daemon=True)

    def _run(self) -> None:
        import selectors

        sel = selectors.DefaultSelector()
        sel.register(self.sock, selectors.EVENT_READ, "gcs")
        sel.register(self.up, selectors.EVENT_READ, "veh")
        while not self._stop.is_set():
            for key, _ in sel.select(0.05):
                sock = key.fileobj
                data, addr = sock.recvfrom(65535)  # type: ignore[union-attr]
                if self.cut_wall is not None:
                    self.dropped += 1
                    continue
                if key.data == "gcs":
                    self.client = addr
                    for m in self.parser.parse_buffer(data) or []:
                        if m.get_type() == "SET_POSITION_TARGET_LOCAL_NED":
                            # Cut at the first setpoint past the cut point along the approach
                            # (setpoints are paced on the wall clock, so at N x speed-up they
                            # are N times as far apart: a proximity test could step over it).
                            d = np.array([m.x, m.y, m.z]) - self.p_cut_G
                            along = float(d @ self.u_G)
                            lateral = float(np.linalg.norm(d - along * self.u_G))
                            if 0.0 <= along < CUT_AHEAD_M and lateral < CUT_TOL_M:
                                self.cut_wall = time.monotonic()
                    if self.cut_wall is None:
                        self.up.sendto(data, self.vehicle)
                elif self.client is not None:
                    for m in self.down_parser.parse_buffer(data) or []:
                        if hasattr(m, "time_boot_ms"):
                            self.last_vehicle_t = max(self.last_vehicle_t, m.time_boot_ms / 1e3)
                    self.sock.sendto(data, self.client)
        sel.close()

    def start(self) -> CuttingProxy:
        self.thread.start()
        return self

    def stop(self) -> None:
        self._stop.set()
        self.thread.join(timeout=2.0)
        self.sock.close()
        self.up.close()


def _events(path: Path) -> list[dict]:
    return [json.loads(line) for line in path.read_text().splitlines() if line.strip()]


def test_link_cut_during_approach(tmp_path: Path) -> None:
    mission = load_mission(None, 30.0)
    plan = plan_mission(mission)
    w1 = plan.windows[0]
    cut = plan.sample(np.array([w1.t_contact - CUT_BEFORE_CONTACT_S]))
    p_cut, u_cut = cut.p[0], cut.v[0]  # the approach moves along its velocity
    port = _free_udp_port()
    rec = tmp_path / "vehicle"
    sitl = subprocess.Popen(
        [sys.executable, "-m", "aeroroof.mavlink.cli", "sitl", "--slope", "30",
         "--mavlink", f"udpin:127.0.0.1:{port}", "--speedup", str(SPEEDUP),
         "--param", f"FS_GCS_TIMEOUT={FS_GCS_TIMEOUT_S}", "--record", str(rec)],
        stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
    )  # fmt: skip
    proxy = CuttingProxy(("127.0.0.1", port), p_cut, u_cut).start()
    monitor = None
    try:
        cfg = GcsConfig(link_timeout_s=LINK_TIMEOUT_S, setpoint_hz=50.0, connect_timeout_s=20.0)
        ap = MavlinkAutopilot(
            f"udpout:127.0.0.1:{proxy.port}", cfg, tlog_path=tmp_path / "link.tlog"
        ).connect()
        nailer = MavlinkNailer(ap)
        result = NailingExecutive(plan, ap, nailer).run(plan.duration)
        ap.close()
        path = [(round(tr.t, 2), tr.to_state.value, tr.detail) for tr in result.transitions]
        assert proxy.cut_wall is not None, f"the approach never reached the cut point: {path}"
        lost = [e for e in ap.events if e.kind == "link_lost"]
        assert len(lost) == 1
        # GCS side: the relay command goes out at the detection.
        assert nailer.link_loss_open_wall is not None
        assert 0.0 <= nailer.link_loss_open_wall - lost[0].wall_s <= RELAY_OPEN_WITHIN_S
        assert not nailer.relay_closed()
        assert all(f.t < lost[0].vehicle_s for f in result.fires)

        # Watch the vehicle directly (another GCS id, so its heartbeats do not count).
        monitor = MavlinkAutopilot(
            f"udpout:127.0.0.1:{port}", GcsConfig(system_id=MONITOR_SYSID)
        ).connect()
        deadline = time.monotonic() + END_WAIT_S
        while time.monotonic() < deadline:
            st = monitor.state()
            if st.mode in (FlightMode.RTL, FlightMode.LAND) and not st.armed:
                break
            time.sleep(0.1)
        st = monitor.state()
        assert st.mode in (FlightMode.RTL, FlightMode.LAND)
        assert not st.armed and st.landed
    finally:
        if monitor is not None:
            monitor.close()
        proxy.stop()
        sitl.send_signal(signal.SIGTERM)
        out, _ = sitl.communicate(timeout=SITL_STOP_TIMEOUT_S)
    assert sitl.returncode == 0, out
    events = _events(rec / "vehicle_events.jsonl")
    t_cut = proxy.last_vehicle_t
    fs = [e for e in events if e["kind"] == "gcs_failsafe"]
    assert len(fs) == 1  # the failsafe is stock (RTL/LAND); the relay is the script's
    assert fs[0]["t"] - t_cut <= FS_GCS_TIMEOUT_S + 1.0
    assert not any(e["kind"] == "relay" and e["detail"] == "closed" and e["t"] > t_cut
                   for e in events)  # fmt: skip
    modes = [e["detail"] for e in events if e["kind"] == "mode"]
    assert modes[-1].split(" -> ")[1] in ("RTL", "LAND")
    nails = (rec / "vehicle_nails.csv").read_text().splitlines()[1:]
    assert all(float(row.split(",")[1]) < t_cut for row in nails)
