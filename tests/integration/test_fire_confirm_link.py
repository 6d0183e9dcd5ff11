"""A stalled ENABLE during a press over real UDP: no nail is counted that the vehicle did not fire.

``aeroroof sitl --vehicle kinematic`` (which runs nail_interlock.lua through lupa) and
``aeroroof fly`` run as their own processes; between them a UDP proxy forwards everything but
drops the ground's ENABLEs for nail 1 after its first two, for :data:`DROP_S` of vehicle time
(longer than the script's NAIL_EN_TMO, as a ground stalled or a link hiccup would): the script's
enable times out and it opens the relay mid-press while the ground still commands it closed
(the ground's press count restarts; the vehicle's relay stays open: the ground lifts off).

Invariants (issue 12 item 2): every nail counted placed has a vehicle-reported fire for it (the
sitl's own record of fires, labelled with the nail the ENABLE carried); the number placed equals
the vehicle's fire count; no relay closure nor fire outside a nail window (the vehicle's record
against the executive's ticks and the plan's windows); the stalled nail is pressed again and
placed (the kinematic vehicle fires when the relay is closed with the switch pressed).
"""

from __future__ import annotations

import csv
import json
import os
import selectors
import socket
import subprocess
import sys
import threading
from pathlib import Path

import numpy as np
import pytest
from pymavlink import mavutil

import aeroroof
from aeroroof.analysis.rundir import read_telemetry_parquet
from aeroroof.config import load_mission
from aeroroof.executive.config import ExecutiveConfig
from aeroroof.flight.invariants import unsafe_fire_reasons
from aeroroof.guidance.plan import plan_mission
from aeroroof.mavlink.link.ardupilot import mavlink2
from aeroroof.vehicle_script.protocol import NailRequest

SPEEDUP = 10.0
STALL_NAIL = 1
PASS_ENABLES = 2
"""ENABLEs of the stalled nail let through first (the relay closes: the press is under way)."""
DROP_S = 0.6
"""Vehicle seconds of dropped ENABLEs: twice the script's NAIL_EN_TMO (0.3 s)."""
FLY_TIMEOUT_S = 150.0
CLOCK_RESOLUTION_S = 1e-3
"""The ground's clock is the vehicle's time_boot_ms (whole milliseconds)."""
MAV_CMD_DO_SEND_SCRIPT_MESSAGE = 217

pytestmark = pytest.mark.slow  # about 17 s on an idle 2-core machine, more when loaded


def _free_udp_port() -> int:
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


class EnableDropProxy:
    """Forwards UDP both ways; drops nail ``STALL_NAIL``'s ENABLEs once, for ``DROP_S``."""

    def __init__(self, vehicle: tuple[str, int]) -> None:
        self.vehicle = vehicle
        self.sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self.sock.bind(("127.0.0.1", 0))
        self.up = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self.up.bind(("127.0.0.1", 0))
        self.port = int(self.sock.getsockname()[1])
        self.client: tuple[str, int] | None = None
        self.parser = mavlink2.MAVLink(None)
        self.parser.robust_parsing = True
        self.down_parser = mavlink2.MAVLink(None)
        self.down_parser.robust_parsing = True
        self.vehicle_t = 0.0
        self.passed = 0
        self.drop_from: float | None = None
        self.dropped = 0
        self._stop = threading.Event()
        self.thread = threading.Thread(target=self._run, daemon=True)

    def _drop(self, data: bytes) -> bool:
        drop = False
        for m in self.parser.parse_buffer(data) or []:
            if m.get_type() != "COMMAND_LONG" or m.command != MAV_CMD_DO_SEND_SCRIPT_MESSAGE:
                continue
            if int(m.param3) != NailRequest.ENABLE or int(m.param4) != STALL_NAIL:
                continue
            if self.passed < PASS_ENABLES:
                self.passed += 1
            elif self.drop_from is None:
                self.drop_from = self.vehicle_t
                drop = True
            elif self.vehicle_t < self.drop_from + DROP_S:
                drop = True
        return drop

    def _run(self) -> None:
        sel = selectors.DefaultSelector()
        sel.register(self.sock, selectors.EVENT_READ, "gcs")
        sel.register(self.up, selectors.EVENT_READ, "veh")
        while not self._stop.is_set():
            for key, _ in sel.select(0.05):
                data, addr = key.fileobj.recvfrom(65535)  # type: ignore[union-attr]
                if key.data == "gcs":
                    self.client = addr
                    if self._drop(data):
                        self.dropped += 1
                    else:
                        self.up.sendto(data, self.vehicle)
                elif self.client is not None:
                    for m in self.down_parser.parse_buffer(data) or []:
                        if hasattr(m, "time_boot_ms"):
                            self.vehicle_t = max(self.vehicle_t, m.time_boot_ms / 1e3)
                    self.sock.sendto(data, self.client)
        sel.close()

    def __enter__(self) -> EnableDropProxy:
        self.thread.start()
        return self

    def __exit__(self, *exc: object) -> None:
        self._stop.set()
        self.thread.join(timeout=2.0)
        self.sock.close()
        self.up.close()


def _jsonl(path: Path) -> list[dict]:
    return [json.loads(line) for line in path.read_text().splitlines() if line.strip()]


def _reported_fires(tlog: Path) -> list[int]:
    """The nails of the vehicle's fire reports in the ground's tlog: NAILNAIL at each NAILFIRE
    increment (the script sends NAILNAIL first)."""
    log = mavutil.mavlink_connection(str(tlog))
    count: int | None = None
    nail, out = 0, []
    while (msg := log.recv_match(type="NAMED_VALUE_FLOAT")) is not None:
        name = msg.name.rstrip("\x00") if isinstance(msg.name, str) else msg.name.decode()
        if name == "NAILNAIL":
            nail = int(msg.value)
        elif name == "NAILFIRE":
            if count is not None and int(msg.value) > count:
                out += [nail] * (int(msg.value) - count)
            count = int(msg.value)
    return out


def test_enable_drop_mid_press_is_re_pressed_never_counted(tmp_path: Path) -> None:
    src = str(Path(aeroroof.__file__).resolve().parents[1])
    path = os.pathsep.join(p for p in (src, os.environ.get("PYTHONPATH", "")) if p)
    env = {**os.environ, "MPLBACKEND": "Agg", "PYTHONPATH": path}
    cli = "import sys; from aeroroof.cli import main; sys.exit(main(sys.argv[1:]))"
    port = _free_udp_port()
    veh_dir, run_dir = tmp_path / "vehicle", tmp_path / "run"
    sitl = subprocess.Popen(
        [sys.executable, "-c", cli, "sitl", "--vehicle", "kinematic", "--slope", "30",
         "--mavlink", f"udpin:127.0.0.1:{port}", "--speedup", str(SPEEDUP),
         "--duration", "600", "--record", str(veh_dir)],
        stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, cwd=tmp_path, env=env,
    )  # fmt: skip
    try:
        with EnableDropProxy(("127.0.0.1", port)) as proxy:
            fly = subprocess.run(
                [sys.executable, "-c", cli, "fly", "--slope", "30", "--connect",
                 f"udpout:127.0.0.1:{proxy.port}", "-o", str(run_dir), "--no-plot"],
                capture_output=True, text=True, cwd=tmp_path, env=env, timeout=FLY_TIMEOUT_S,
            )  # fmt: skip
    finally:
        sitl.terminate()
        sitl_out, _ = sitl.communicate(timeout=30)
    assert fly.returncode == 0, fly.stdout + fly.stderr + sitl_out
    assert proxy.drop_from is not None and proxy.dropped > 0  # the stall happened

    plan = plan_mission(load_mission(None, 30.0))
    vehicle = _jsonl(veh_dir / "vehicle_events.jsonl")
    t_armed = next(e["t"] for e in vehicle if e["kind"] == "armed")
    fires = [e for e in vehicle if e["kind"] == "fire"]
    reported = _reported_fires(run_dir / "link.tlog")
    summary = json.loads((run_dir / "summary.json").read_text())
    with (run_dir / "nails.csv").open() as f:
        rows = list(csv.DictReader(f))
    placed = sorted(int(r["nail"]) for r in rows if r["fired"] == "true")

    # Placed only with the vehicle's fire report for that nail, each nail once, and as many as
    # the vehicle's tool fired.
    assert placed == sorted(reported) == sorted(set(reported))
    assert summary["nails_deployed"] == len(fires) == len(placed)
    assert summary["fires_unconfirmed"] == 0
    # The stalled nail was pressed again (a second approach) and placed.
    events = _jsonl(run_dir / "events.jsonl")
    nail1 = [e for e in events if e.get("nail") == STALL_NAIL]
    approaches = [e for e in nail1 if e.get("to_state") == "approach" and e["reason"] == "settled"]
    assert len(approaches) >= 2, nail1
    # ... because the ground saw the vehicle open its relay mid-press and lifted off.
    assert any(e.get("reason") == "vehicle_relay_open" for e in nail1), nail1
    assert STALL_NAIL in placed and len(placed) == plan.nail_count

    # No relay closure and no fire outside a window.
    windows = {w.nail: (w.t_open, w.t_close) for w in plan.windows}
    tel = read_telemetry_parquet(run_dir / "telemetry.parquet")
    closed = [e["t"] for e in vehicle if e["kind"] == "relay" and e["detail"] == "closed"]
    closed = [t for t in closed if t > t_armed]
    # A fire is judged against the ground's command 1 ms before it: the ground clock is the
    # newest time_boot_ms (whole ms), so a tick stamped with the fire's ms can be the ground's
    # reaction to the fire's report (the press ends on it), not the command the fire met.
    fire_t = [e["t"] - CLOCK_RESOLUTION_S for e in fires]
    why = unsafe_fire_reasons(
        closed + fire_t, np.asarray(tel["t"]), np.asarray(tel["relay"], bool),
        np.asarray(tel["nail"], int), np.asarray(tel["plan_t"]), windows,
        ExecutiveConfig().window_grace_s,
    )  # fmt: skip
    assert why == []
