"""``aeroroof sitl --localisation vision`` + ``aeroroof fly --localisation vision`` over UDP.

Both commands run as their own processes on 127.0.0.1 (as in test_mavlink_sitl_fly.py). The
vehicle runs the companion's side: the camera renders the lab world from the TRUE pose,
detects the shingle and sends fixes (DEBUG_FLOAT_ARRAY ``AR_FIX``); its EKF estimate is
GNSS-grade. The ground re-aims from the fixes it receives. Judged on the vehicle's own record
(the true contact points, mapped onto the believed shingle as ``simulate`` scores them):
every nail placed on the shingle within 1.5 band widths (4.5 cm) of its point, where the GNSS
drift the fixes remove is 0.3-0.4 m (``aim_m``); the band itself is the vision chain's
accuracy, which this test does not own (:data:`NAIL_BOUND_BANDS`). The safety invariant, from
the ground's own ``.tlog``: every fire of the vehicle had a fix with a pose received by the
ground and exposed at most ``max_fix_age_s`` before it (never a press without a fresh fix).

The refusal: a vehicle without a camera node (sitl without --localisation; the kinematic
stand-in, which starts at once) answers IMAGE_START_CAPTURE with UNSUPPORTED and sends no
fixes, so ``fly --localisation vision`` exits 2 with one message and never arms.
"""

from __future__ import annotations

import csv
import json
import os
import signal
import socket
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import yaml
from pymavlink import mavutil

from aeroroof.analysis.errors import NailHitR, nail_results
from aeroroof.cliargs import with_localisation
from aeroroof.config import load_mission
from aeroroof.config.loader import default_mission_text
from aeroroof.guidance.plan import plan_mission
from aeroroof.mavlink.ground.camera_fixes import CHECK_FIXES, MIN_RATE_FRACTION, WARMUP_FIXES
from aeroroof.sim.truth import believed_from_true_R, draw_truth
from aeroroof.vision.fix_link import FIX_NAME, START_CAPTURE
from support.scenarios import ACCEPTANCE_SEEDS

SLOPE_DEG = 0.0
SEED = ACCEPTANCE_SEEDS[1]
SPEEDUP = 2.0
"""The vehicle clock's target. The camera node renders and detects in a process of its own
while the vehicle's clock runs on (a companion is its own computer), so the fixes come at the
configured rate of vehicle time only while a frame costs under 1 / (rate x SPEEDUP) s of wall
time (~50-90 ms of CPU unloaded; 0.3 s seen with a load average of 8 on the 2 cores)."""
FIX_RATE_HZ = 2.0
"""The camera's rate in this flight (the mission's ``sim.localisation.vision.fix_rate_hz``,
default 5 Hz): the pre-flight needs half of it, so a frame may take 0.5 s of wall time at
2x. At 5 Hz, on a load average of 8, the pre-flight measured 1.6 Hz at 2x (0.9 at 3x) and
refused to arm, as it should."""
RENDER_ENV = {"LP_NUM_THREADS": "1", "OMP_NUM_THREADS": "1"}
"""One rendering thread (Mesa's llvmpipe would take every core), as on a small companion."""
NAIL_BOUND_BANDS = 1.5
"""Each nail lands within this many band widths (4.5 cm) of its point. Not the band itself:
that is the vision chain's accuracy, not the link's (``simulate --localisation vision`` on
this seed, 5 Hz: 3 of 4 in band, errors up to 1.6 cm; this flight at 2 Hz: 2 of 4, up to
3.0 cm). What it does check: the GNSS drift the fixes remove is 0.3-0.4 m here."""
FLY_TIMEOUT_S = 400.0
SITL_STOP_TIMEOUT_S = 30.0


def _free_udp_port() -> int:
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


def _cli(*args: str) -> list[str]:
    return [sys.executable, "-m", "aeroroof.mavlink.cli", *args]


def _fixes_in_tlog(path: Path) -> tuple[list[tuple[float, bool]], int]:
    """(exposure (s), has a pose) of every AR_FIX the ground received; its START requests."""
    log = mavutil.mavlink_connection(str(path))
    fixes, starts = [], 0
    while (msg := log.recv_match()) is not None:
        kind = msg.get_type()
        if kind == "DEBUG_FLOAT_ARRAY" and msg.name.rstrip("\x00") == FIX_NAME:
            fixes.append((msg.time_usec / 1e6, msg.data[1] == 1.0))
        elif kind == "COMMAND_LONG" and msg.command == START_CAPTURE:
            starts += 1
    return fixes, starts


SCENE = "lone"
"""The camera's scene in this flight: the lone shingle on a light deck. This test owns the
fixes' carriage, the ground's re-aim from them and the fresh-fix rule, not the detector: in
the default laid-roof scene (dark-on-dark neighbours) the classical detector finds the target
in about 1 frame of 5 (bench/RESULTS.md, vision), and this 2 Hz flight then skips every nail
(safely) and shows nothing of the link."""


def _mission_file(tmp_path: Path) -> Path:
    """The bundled mission with the camera at :data:`FIX_RATE_HZ` in :data:`SCENE`."""
    data = yaml.safe_load(default_mission_text())
    sim = data.setdefault("sim", {})
    vision = sim.setdefault("localisation", {}).setdefault("vision", {})
    vision["fix_rate_hz"] = FIX_RATE_HZ
    vision["scene"] = {"kind": SCENE}
    path = tmp_path / "mission.yaml"
    path.write_text(yaml.safe_dump(data))
    return path


@pytest.mark.slow
def test_sitl_fly_vision_nails_in_band_from_fixes(tmp_path: Path) -> None:
    port = _free_udp_port()
    veh_dir, run_dir = tmp_path / "vehicle", tmp_path / "run"
    mission_path = _mission_file(tmp_path)
    sitl = subprocess.Popen(
        _cli("sitl", str(mission_path), "--slope", str(SLOPE_DEG), "--world", "lab",
             "--localisation", "vision", "--mavlink", f"udpin:127.0.0.1:{port}",
             "--speedup", str(SPEEDUP), "--seed", str(SEED), "--record", str(veh_dir)),
        stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
        env={**os.environ, **RENDER_ENV},
    )  # fmt: skip
    try:
        fly = subprocess.run(
            _cli("fly", str(mission_path), "--slope", str(SLOPE_DEG), "--localisation", "vision",
                 "--connect", f"udpout:127.0.0.1:{port}", "--connect-timeout", "120",
                 "-o", str(run_dir), "--setpoint-hz", "50", "--no-plot"),
            capture_output=True, text=True, timeout=FLY_TIMEOUT_S,
        )  # fmt: skip
    finally:
        sitl.send_signal(signal.SIGTERM)
        sitl_out, _ = sitl.communicate(timeout=SITL_STOP_TIMEOUT_S)
    assert fly.returncode == 0, fly.stdout + fly.stderr
    assert sitl.returncode == 0, sitl_out
    summary = json.loads((run_dir / "summary.json").read_text())
    events = (veh_dir / "vehicle_events.jsonl").read_text().splitlines()
    said = [e for e in events if '"param"' not in e and '"peer"' not in e]
    assert summary["final_state"] == "done", fly.stdout + "\n".join(said)

    mission = with_localisation(load_mission(mission_path, SLOPE_DEG, "lab"), "vision")
    assert mission.sim.localisation.vision.fix_rate_hz == FIX_RATE_HZ
    cfg = mission.sim.localisation.vision
    cam = json.loads((run_dir / "camera_fixes.json").read_text())
    assert cam["check_received"] >= CHECK_FIXES + WARMUP_FIXES
    assert cam["check_last_rate_hz"] >= MIN_RATE_FRACTION * cfg.fix_rate_hz
    assert cam["used"] > 0 and cam["with_pose"] >= cam["used"]

    # Where the nails really went (the vehicle's record), scored as simulate scores them.
    truth = draw_truth(mission, SEED)
    plan = plan_mission(mission)
    with (veh_dir / "vehicle_nails.csv").open() as f:
        rows = list(csv.DictReader(f))
    assert len(rows) == len(plan.windows)
    hits = []
    for k, row in enumerate(rows, start=1):
        assert row["in_contact"] == "True"
        p = believed_from_true_R(
            mission, truth, np.array([float(row["x_R"]), float(row["y_R"]), float(row["z_R"])])
        )
        hits.append(NailHitR(k, float(row["t"]), float(p[0]), float(p[1])))
    targets = np.array([w.p_nail_R[:2] for w in plan.windows])
    nails = nail_results(targets, hits, mission.shingle)
    sh = mission.shingle
    y0 = sh.origin_R_m[1]
    for n in nails:
        assert n.fired and n.x_a is not None and n.y_a is not None
        assert y0 < n.y_a < y0 + sh.length_m, f"nail {n.nail} beside the shingle"
        err = float(np.hypot(n.x_a - n.x_d, n.y_a - n.y_d))
        assert err < NAIL_BOUND_BANDS * sh.band_m, f"nail {n.nail}: {err * 100:.1f} cm off"
    errs = [f"{n.e_h * 100:+.1f}/{n.e_v * 100:+.1f}" for n in nails if n.e_h is not None and n.e_v]
    print(f"in band {sum(n.in_band for n in nails)}/{len(nails)}, e_h/e_v cm {errs}, camera {cam}")

    # Never a press without a fresh fix: each fire has a pose exposed <= max_fix_age_s before.
    fixes, starts = _fixes_in_tlog(run_dir / "link.tlog")
    assert starts >= 2 and len(fixes) == cam["received"] + cam["check_received"]
    posed = np.array([t for t, ok in fixes if ok])
    for h in hits:
        before = posed[posed <= h.t]
        assert before.size and h.t - before.max() <= cfg.max_fix_age_s, f"nail {h.nail}"


def test_fly_vision_refused_without_camera_fixes(tmp_path: Path) -> None:
    port = _free_udp_port()
    sitl = subprocess.Popen(
        _cli("sitl", "--slope", str(SLOPE_DEG), "--vehicle", "kinematic",
             "--mavlink", f"udpin:127.0.0.1:{port}", "--speedup", str(SPEEDUP)),
        stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
    )  # fmt: skip
    try:
        fly = subprocess.run(
            _cli("fly", "--slope", str(SLOPE_DEG), "--localisation", "vision",
                 "--connect", f"udpout:127.0.0.1:{port}", "-o", str(tmp_path / "run"),
                 "--no-plot"),
            capture_output=True, text=True, timeout=120,
        )  # fmt: skip
    finally:
        sitl.send_signal(signal.SIGTERM)
        sitl_out, _ = sitl.communicate(timeout=SITL_STOP_TIMEOUT_S)
    out = fly.stdout + fly.stderr
    assert fly.returncode == 2, out
    assert "Traceback" not in out
    lines = [ln for ln in fly.stderr.splitlines() if "--localisation vision" in ln]
    assert len(lines) == 1 and "0 camera fixes" in lines[0]
    assert "MAV_RESULT_UNSUPPORTED" in out.replace("\n", " ")
    assert not (tmp_path / "run").exists()
    # never asked to arm: the link's log (kept beside, not a run) has no ARM command
    log = mavutil.mavlink_connection(str(tmp_path / "run.failed" / "link.tlog"))
    arms = starts = 0
    while (msg := log.recv_match(type="COMMAND_LONG")) is not None:
        arms += msg.command == mavutil.mavlink.MAV_CMD_COMPONENT_ARM_DISARM and msg.param1 == 1
        starts += msg.command == START_CAPTURE
    assert arms == 0 and starts >= 1, sitl_out
