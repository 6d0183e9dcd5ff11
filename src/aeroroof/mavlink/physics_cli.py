"""Subcommand ``aeroroof physics-server``: the MuJoCo world for ArduPilot SITL's JSON backend.

:func:`add_physics_server_parser` adds it to the main CLI (and to ``python -m
aeroroof.mavlink.cli``); it sets ``func(args, console) -> int``. Bad input raises ConfigError
(exit code 2 with one message).
"""

from __future__ import annotations

import argparse
from typing import Any

from rich.console import Console

from aeroroof.cliargs import add_world_arg, nonnegative_float, positive_float
from aeroroof.config.loader import ConfigError, load_mission
from aeroroof.mavlink.cli_shared import MAX_PORT, mission_args, stop_on_signals

__all__ = ["add_physics_server_parser"]


def _cmd_physics_server(args: argparse.Namespace, console: Console) -> int:
    from aeroroof.sim.physics_server import PhysicsServer, hover_pwm

    mission = load_mission(args.mission, args.slope, args.world)
    host, _, port = args.bind.rpartition(":")
    try:
        port_n = int(port)
    except ValueError:
        port_n = -1
    if not 0 <= port_n <= MAX_PORT:
        raise ConfigError(f"--bind: got {args.bind!r}: expected HOST:PORT, PORT in 0..{MAX_PORT}")
    server = PhysicsServer(mission, host or "127.0.0.1", port_n, args.start_altitude)
    stop_on_signals(server._stop.set)
    console.print(
        f"aeroroof physics-server on {server.address[0]}:{server.address[1]} "
        f"(hover PWM {hover_pwm(mission):.0f} us); start ArduPilot with --model JSON:{host}"
    )
    server.serve(args.duration)
    console.print(f"aeroroof physics-server: {server.frames} frames, {server.bad_packets} bad")
    return 0


def add_physics_server_parser(subparsers: Any) -> argparse.ArgumentParser:
    """Add ``physics-server``: the MuJoCo world for ArduPilot SITL's JSON backend."""
    p = subparsers.add_parser(
        "physics-server",
        help="serve the MuJoCo world to ArduPilot SITL (JSON backend, UDP 9002)",
        description=(
            "Answer ArduPilot SITL's binary servo packets (<HHI16H, magic 18458) with one JSON "
            "state line each, lock-step, so ArduPilot's own controller flies our contact "
            "physics: sim_vehicle.py -v ArduCopter -f octa --model JSON:127.0.0.1"
        ),
    )
    mission_args(p)
    add_world_arg(p)
    p.add_argument("--bind", default="127.0.0.1:9002", metavar="HOST:PORT")
    p.add_argument(
        "--start-altitude",
        type=nonnegative_float,
        default=0.0,
        metavar="M",
        help="start this far above the landed pose (m)",
    )
    p.add_argument("--duration", type=positive_float, metavar="S", help="stop after S s (wall)")
    p.set_defaults(func=_cmd_physics_server)
    return p
