"""Acceptance: ``aeroroof sitl --speedup 5`` + ``aeroroof fly`` over UDP on 127.0.0.1.

Both commands run as their own processes (``python -m aeroroof.mavlink.cli``, the same
functions the ``aeroroof`` CLI wires). The flight must deploy 4 of 4 nails at 30 deg, land
where ``aeroroof simulate`` (same mission, seed and gains) puts them within 1 cm per nail,
and leave a ``.tlog`` that pymavlink reads back.

Like is compared with like: ``fly``'s nails.csv is where the ground station's estimate put
the tip at each fire (a real flight has no tip sensor), so it is checked against the same
estimate-based nails of the simulated flight; the vehicle's own record (the true contact
points) is checked against simulate's true nails. The two differ by the estimator's error
(on seed 2 about 8 mm along the slope, from its drawn IMU biases), which is no link error.
"""

from __future__ import annotations

import csv
import json
import signal
import socket
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from pymavlink import mavutil

from aeroroof.analysis.rundir import read_nails_csv
from aeroroof.config import load_mission
from aeroroof.flight.simulated import simulate_mission
from aeroroof.mavlink.ground.fly import nail_hits_from_estimate
from support.scenarios import ACCEPTANCE_SEEDS

SLOPE_DEG = 30.0
#: An acceptance seed (it asserts 4 nails deployed): not seed 0, which set2's tuning flew.
SEED = ACCEPTANCE_SEEDS[0]
GAINS = "set2"
SPEEDUP = 5.0
"""5x, not 10x: at 10x a loaded machine (a second suite beside this one) stretched the ground's
wall-clock stalls into vehicle time far enough that one press's timing differed from
simulate's (the vehicle counted 3 fires where the ground saw 4), or the measured clock rate
fell to 6x and pre-flight refused the 10x site timeouts, as it should."""
NAIL_MATCH_M = 0.01
"""Per-nail agreement with ``aeroroof simulate`` (m)."""
FLY_TIMEOUT_S = 180.0
SITL_STOP_TIMEOUT_S = 20.0

pytestmark = pytest.mark.slow


def _free_udp_port() -> int:
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


def _cli(*args: str) -> list[str]:
    return [sys.executable, "-m", "aeroroof.mavlink.cli", *args]


def test_sitl_fly_matches_simulate(tmp_path: Path) -> None:
    port = _free_udp_port()
    veh_dir, run_dir = tmp_path / "vehicle", tmp_path / "run"
    sitl = subprocess.Popen(
        _cli("sitl", "--slope", str(SLOPE_DEG), "--world", "ideal",
             "--mavlink", f"udpin:127.0.0.1:{port}",
             "--speedup", str(SPEEDUP), "--seed", str(SEED), "--gains", GAINS,
             "--record", str(veh_dir)),
        stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
    )  # fmt: skip
    try:
        fly = subprocess.run(
            _cli("fly", "--slope", str(SLOPE_DEG), "--connect", f"udpout:127.0.0.1:{port}",
                 "-o", str(run_dir), "--setpoint-hz", "50", "--no-plot"),
            capture_output=True, text=True, timeout=FLY_TIMEOUT_S,
        )  # fmt: skip
    finally:
        sitl.send_signal(signal.SIGTERM)
        sitl_out, _ = sitl.communicate(timeout=SITL_STOP_TIMEOUT_S)
    assert fly.returncode == 0, fly.stdout + fly.stderr
    assert sitl.returncode == 0, sitl_out

    summary = json.loads((run_dir / "summary.json").read_text())
    assert summary["nails_deployed"] == 4
    assert summary["final_state"] == "done"
    assert summary["backend"] == "mavlink"
    flown = read_nails_csv(run_dir / "nails.csv")
    assert [n.fired for n in flown] == [True] * 4

    sim = simulate_mission(load_mission(None, SLOPE_DEG, "ideal"), seed=SEED, gains=GAINS)
    assert [n.fired for n in sim.nails] == [True] * 4
    sim_est = nail_hits_from_estimate(sim.result, sim.plan)
    assert len(sim_est) == 4
    for a, b in zip(flown, sim_est, strict=True):
        assert a.x_a is not None and a.y_a is not None
        err = float(np.hypot(a.x_a - b.x_R, a.y_a - b.y_R))
        assert err < NAIL_MATCH_M, f"nail {a.nail}: fly vs simulate {err * 100:.2f} cm"

    # The vehicle's own record: the true contact points agree with simulate too.
    with (veh_dir / "vehicle_nails.csv").open() as f:
        truth = list(csv.DictReader(f))
    assert len(truth) == 4
    for row, b in zip(truth, sim.nails, strict=True):
        err = float(np.hypot(float(row["x_R"]) - b.x_a, float(row["y_R"]) - b.y_a))
        assert err < NAIL_MATCH_M

    # The .tlog of the link reads back with pymavlink, both directions present.
    log = mavutil.mavlink_connection(str(run_dir / "link.tlog"))
    kinds: dict[tuple[int, str], int] = {}
    while (msg := log.recv_match()) is not None:
        key = (msg.get_srcSystem(), msg.get_type())
        kinds[key] = kinds.get(key, 0) + 1
    assert kinds.get((1, "HEARTBEAT"), 0) > 10
    assert kinds.get((1, "LOCAL_POSITION_NED"), 0) > 1000
    assert kinds.get((255, "SET_POSITION_TARGET_LOCAL_NED"), 0) > 1000
    assert kinds.get((255, "HEARTBEAT"), 0) > 10
    assert any(p.suffix == ".tlog" for p in veh_dir.iterdir())
