"""The core runs without the simulator: with MuJoCo, numba and llvmlite made unimportable, the
core commands work and the simulator's commands end with exit code 2 and one message naming
the extra to install.

Each command runs in a fresh interpreter whose ``sys.meta_path`` starts with a finder that
refuses the simulator's modules, as in an environment with ``pip install aeroroof`` and no
extras (checked for real once in a bare venv; this keeps it true in CI).
"""

from __future__ import annotations

import os
import socket
import subprocess
import sys
import time
from pathlib import Path

import pytest

import aeroroof
from aeroroof.extras import SIM_INSTALL, SIM_MODULES

BLOCKED_CLI = f"""
import importlib.abc, sys

class _NoSimulator(importlib.abc.MetaPathFinder):
    def find_spec(self, name, path=None, target=None):
        if name.partition(".")[0] in {SIM_MODULES!r}:
            raise ModuleNotFoundError(f"No module named {{name!r}}", name=name)
        return None

sys.meta_path.insert(0, _NoSimulator())
if sys.argv[1:2] == ["--import"]:
    import importlib
    importlib.import_module(sys.argv[2])
    sys.exit(0)
from aeroroof.cli import main
sys.exit(main(sys.argv[1:]))
"""
CLI_TIMEOUT_S = 120.0
"""Limit for one command (s); they take about a second."""
FLY_SPEEDUP = 5.0
"""Vehicle clock / wall clock of the kinematic vehicle in the flight test. At 10 x a loaded
machine (load average 10 on 2 cores) failed it 2 times in 4: the ground's ~0.19 s of wall time
planning a retract is 1.9 s of vehicle time there, and the setpoint jump after it read as a
gust; 5 x halves that."""
FLY_TIMEOUT_S = 180.0
"""Limit for the whole flight (s, wall); it takes about 30 s at 5 x."""


def core_env() -> dict[str, str]:
    """The environment of a command: headless plots, and this test's aeroroof first on the path
    (the commands run in a temporary folder, so a relative PYTHONPATH would not find it)."""
    src = str(Path(aeroroof.__file__).resolve().parents[1])
    path = os.pathsep.join(p for p in (src, os.environ.get("PYTHONPATH", "")) if p)
    return {**os.environ, "MPLBACKEND": "Agg", "PYTHONPATH": path}


def core_cli(*args: str, cwd: Path) -> subprocess.CompletedProcess[str]:
    """Run ``aeroroof ARGS`` with the simulator's modules unimportable."""
    env = core_env()
    return subprocess.run(
        [sys.executable, "-c", BLOCKED_CLI, *args],
        capture_output=True, text=True, cwd=cwd, env=env, timeout=CLI_TIMEOUT_S,
    )  # fmt: skip


def free_udp_port() -> int:
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


@pytest.mark.parametrize("module", SIM_MODULES)
def test_finder_blocks_the_simulator(module: str, tmp_path: Path) -> None:
    r = core_cli("--import", module, cwd=tmp_path)
    assert r.returncode == 1
    assert f"ModuleNotFoundError: No module named '{module}'" in r.stderr


@pytest.mark.parametrize(
    "args",
    [
        ("--help",),
        ("--version",),
        ("init", "mission.yaml"),
        ("plan", "-o", "plan"),
        ("plan", "--slope", "15", "-o", "plan15", "--no-plot"),
        ("fly", "--help"),
        ("params", "--help"),
        ("preflight", "--help"),
        ("mocap", "--help"),
        ("register", "--help"),
        ("analyze", "--help"),
        ("report", "--help"),
        ("sitl", "--help"),
        ("simulate", "--help"),
    ],
    ids=lambda a: " ".join(a),
)
def test_core_commands_run_without_the_simulator(args: tuple[str, ...], tmp_path: Path) -> None:
    r = core_cli(*args, cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    assert "Traceback" not in r.stderr
    if args[0] == "plan":
        out = tmp_path / args[args.index("-o") + 1]
        assert (out / "trajectory.csv").stat().st_size > 0
        assert (out / "plan.json").stat().st_size > 0
        assert (out / "plan.png").exists() == ("--no-plot" not in args)


@pytest.mark.parametrize(
    "args",
    [
        ("simulate", "-o", "run"),
        ("demo", "-o", "demo"),
        ("campaign", "--builtin", "smoke", "-o", "campaign"),
        ("budget", "-o", "budget"),
        ("sitl", "--mavlink", "udpin:127.0.0.1:0", "--duration", "1"),
        ("physics-server", "--bind", "127.0.0.1:0", "--duration", "1"),
    ],
    ids=lambda a: a[0],
)
def test_simulator_commands_say_which_extra(args: tuple[str, ...], tmp_path: Path) -> None:
    r = core_cli(*args, cwd=tmp_path)
    assert r.returncode == 2, r.stderr
    assert r.stderr.splitlines() == [
        f"aeroroof {args[0]}: error: the simulator is not installed (no module named 'mujoco'); "
        f"install it with: {SIM_INSTALL}"
    ]
    assert list(tmp_path.iterdir()) == []  # nothing started, nothing written


@pytest.mark.slow
def test_fly_analyze_report_without_the_simulator(tmp_path: Path) -> None:
    """A whole flight on the core: the kinematic stand-in behind ``aeroroof sitl``, flown by
    ``aeroroof fly``, its tlog analysed and the run reported, all without the simulator."""
    port = free_udp_port()
    env = core_env()
    sitl = subprocess.Popen(
        [sys.executable, "-c", BLOCKED_CLI, "sitl", "--vehicle", "kinematic",
         "--mavlink", f"udpin:127.0.0.1:{port}", "--speedup", str(FLY_SPEEDUP),
         "--duration", "300"],
        stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, cwd=tmp_path, env=env,
    )  # fmt: skip
    try:
        time.sleep(0.5)
        fly = subprocess.run(
            [sys.executable, "-c", BLOCKED_CLI, "fly", "--connect", f"udpout:127.0.0.1:{port}",
             "-o", "fly"],
            capture_output=True, text=True, cwd=tmp_path, env=env, timeout=FLY_TIMEOUT_S,
        )  # fmt: skip
    finally:
        sitl.terminate()
        sitl_out, _ = sitl.communicate(timeout=30)
    assert fly.returncode == 0, fly.stderr + sitl_out
    assert "4/4 nails, final state done" in fly.stdout
    for name in ("telemetry.parquet", "events.jsonl", "nails.csv", "summary.json", "link.tlog"):
        assert (tmp_path / "fly" / name).stat().st_size > 0, name

    analyze = core_cli("analyze", "fly/link.tlog", "-o", "analyzed", cwd=tmp_path)
    assert analyze.returncode == 0, analyze.stderr
    assert (tmp_path / "analyzed" / "telemetry.parquet").stat().st_size > 0

    report = core_cli("report", "fly", cwd=tmp_path)
    assert report.returncode == 0, report.stderr
    assert (tmp_path / "fly" / "report.html").read_text().startswith("<!DOCTYPE html>")
