"""`aeroroof init` and `aeroroof plan` as a user runs them: the installed console script."""

import csv
import json
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from aeroroof.guidance.export import TRAJECTORY_COLUMNS

EXE = shutil.which("aeroroof") or str(Path(sys.executable).with_name("aeroroof"))


def run(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([EXE, *args], capture_output=True, text=True, timeout=120)


def test_help_explains_commands():
    r = run("--help")
    assert r.returncode == 0
    for word in ("init", "plan", "demo", "mission"):
        assert word in r.stdout
    r = run("plan", "--help")
    assert r.returncode == 0 and "--slope" in r.stdout and "trajectory.csv" in r.stdout


def test_init_then_plan(tmp_path):
    mfile = tmp_path / "mission.yaml"
    assert run("init", str(mfile)).returncode == 0
    assert mfile.read_text().startswith("# aeroroof mission")
    again = run("init", str(mfile))
    assert again.returncode == 2 and "exists" in again.stderr

    out = tmp_path / "plan"
    r = run("plan", str(mfile), "--slope", "15", "-o", str(out))
    assert r.returncode == 0, r.stderr
    assert "total" in r.stdout and "per nail" in r.stdout

    with (out / "trajectory.csv").open() as f:
        rows = list(csv.reader(f))
    header = rows[0]
    assert tuple(header[: len(TRAJECTORY_COLUMNS)]) == TRAJECTORY_COLUMNS
    assert header[:11] == ["t", "x", "y", "z", "vx", "vy", "vz", "ax", "ay", "az", "yaw"]
    data = rows[1:]
    t = np.array([float(r[0]) for r in data])
    assert np.diff(t).max() <= 0.01 + 1e-9  # 100 Hz or finer
    kinds = {r[header.index("segment")] for r in data}
    assert kinds >= {"takeoff", "transfer", "approach", "retract", "return", "land"}
    for r_ in data:
        seg, nail = r_[header.index("segment")], r_[header.index("nail")]
        assert (nail != "") == (seg in ("approach", "retract"))
    nails = {r_[header.index("nail")] for r_ in data} - {""}
    assert nails == {"1", "2", "3", "4"}

    plan = json.loads((out / "plan.json").read_text())
    assert plan["slope_rad"] == pytest.approx(np.radians(15))
    assert len(plan["nails"]) == 4
    assert {"p_nail_R", "p_nail_G", "window"} <= set(plan["nails"][0])
    seg0 = plan["segments"][0]
    assert {"kind", "duration", "p0", "v0", "a0", "pf", "vf", "af"} <= set(seg0)
    approach = next(s for s in plan["segments"] if s["kind"] == "approach")
    assert approach["profile"]["t1"] == pytest.approx(2.25)

    png = (out / "plan.png").read_bytes()
    assert png[:8] == b"\x89PNG\r\n\x1a\n" and len(png) > 20_000


def test_plan_tip_crosses_nail_in_csv(tmp_path):
    out = tmp_path / "p"
    assert run("plan", "-o", str(out), "--rate-hz", "1000", "--no-plot").returncode == 0
    plan = json.loads((out / "plan.json").read_text())
    arr = np.genfromtxt(out / "trajectory.csv", delimiter=",", skip_header=1, usecols=range(17))
    for nail in plan["nails"]:
        tc = nail["window"]["t_contact"]
        k = np.argmin(np.abs(arr[:, 0] - tc))
        # within one 1 ms sample at 0.15 m/s: 0.15 mm
        np.testing.assert_allclose(arr[k, 14:17], nail["p_nail_R"], atol=2e-4)


def test_bad_rate(tmp_path):
    r = run("plan", "-o", str(tmp_path), "--rate-hz", "10")
    assert r.returncode == 2 and "rate-hz" in r.stderr and "Traceback" not in r.stderr
