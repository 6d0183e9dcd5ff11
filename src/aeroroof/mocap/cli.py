"""Subcommands ``aeroroof mocap`` (the bridge) and ``aeroroof register`` (deck registration).

:func:`add_mocap_parser` and :func:`add_register_parser` add them to the main CLI; each sets
``func(args, console) -> int``. Bad input (system, host, body, URL, files) is a ConfigError:
exit code 2 and one message.
"""

from __future__ import annotations

import argparse
import signal
import threading
from pathlib import Path
from typing import Any

import yaml
from rich.console import Console

from aeroroof.cliargs import nonnegative_float, positive_float
from aeroroof.config.errors import ConfigError

__all__ = ["add_mocap_parser", "add_register_parser"]

_SYSTEMS = ("vicon", "optitrack", "qualisys", "vrpn", "mock")
_DEFAULT_AXES = {
    "vicon": "zup",
    "qualisys": "zup",
    "vrpn": "zup",
    "optitrack": "yup",
    "mock": "zup",
}
"""The world frame's axes per system when --frame is not given (module doc of mocap.frames)."""
_VISION_COMPONENT = 197
"""MAV_COMP_ID_VISUAL_INERTIAL_ODOMETRY: the component id the bridge sends as."""
_FIRST_SYSTEM_ID = 1
"""The bridge's system id until the vehicle's HEARTBEAT names it (ArduPilot's SYSID_THISMAV
default). The bridge is a companion of the vehicle, never system 255 (SYSID_MYGCS): its
heartbeats (the first packets a udpout link sends, which the vehicle learns our address from)
would otherwise keep ``gcs:last_seen()`` fresh after ``aeroroof fly`` died, defeating FS_GCS and
the nail script's NAIL_GCS_TMO."""
_BODY_WAIT_S = 3.0
"""Wait this long for a frame with the named body (s, wall)."""
_HEARTBEAT_WAIT_S = 10.0
"""Wait this long for the vehicle's HEARTBEAT before giving up on --connect (s, wall)."""


def _origin(text: str) -> Any:
    from aeroroof.mocap.bridge import GeoOrigin

    parts = text.split(",")
    try:
        lat, lon, alt = (float(p) for p in parts)
    except ValueError:
        lat = lon = alt = float("nan")
    if not (-90.0 <= lat <= 90.0 and -180.0 <= lon <= 180.0 and -500.0 <= alt <= 9000.0):
        raise argparse.ArgumentTypeError(
            f"got {text[:200]!r}: expected LAT_DEG,LON_DEG,ALT_M (lat -90..90, lon -180..180, "
            "alt -500..9000 m)"
        )
    return GeoOrigin(lat, lon, alt)


def _open_link(url_text: str, on_message: Any) -> tuple[Any, int]:
    """Open the vehicle link as the vision component; (link, vehicle system id)."""
    from aeroroof.mavlink.ground.config import GcsConfig
    from aeroroof.mavlink.ground.connection import GcsLink
    from aeroroof.mavlink.link.ardupilot import mavlink2
    from aeroroof.mavlink.link.url import parse_url

    url = parse_url(url_text)
    found = threading.Event()
    target: list[int] = []

    def handle(msg: Any) -> None:
        if (
            not found.is_set()
            and isinstance(msg, mavlink2.MAVLink_heartbeat_message)
            and msg.type != mavlink2.MAV_TYPE_GCS
            and msg.autopilot != mavlink2.MAV_AUTOPILOT_INVALID
        ):
            target.append(msg.get_srcSystem())
            found.set()
        on_message(msg)

    cfg = GcsConfig(
        system_id=_FIRST_SYSTEM_ID,
        component_id=_VISION_COMPONENT,
        connect_timeout_s=_HEARTBEAT_WAIT_S,
    )
    link = GcsLink(url, cfg, None, None, handle, lambda _now: None, lambda: 0.0)
    link.open()
    if not found.wait(_HEARTBEAT_WAIT_S):
        link.close()
        raise ConfigError(f"--connect {url}: no vehicle HEARTBEAT within {_HEARTBEAT_WAIT_S:g} s")
    if target[0] != link.config.system_id:
        link.rebind_as(target[0])  # a companion sends as its vehicle's system
    return link, target[0]


def _cmd_mocap(args: argparse.Namespace, console: Console) -> int:
    from aeroroof.mavlink.ground.config import MocapMessage
    from aeroroof.mavlink.link.url import parse_url
    from aeroroof.mocap.bridge import BridgeConfig, MocapBridge, TimeSync, write_stats
    from aeroroof.mocap.frames import MocapAxes
    from aeroroof.mocap.source import DEFAULT_LATENCY_MS, MocapSystem, MotionCaptureSource

    if not args.body.strip():
        raise ConfigError("--body: got an empty name: expected the rigid body's name")
    try:
        parse_url(args.connect)  # a malformed URL is exit 2 before the mocap connects
    except ConfigError as err:
        raise ConfigError(f"--connect: {err}") from None
    if args.stats is not None:
        from aeroroof.outdir import check_output_file

        check_output_file(args.stats, "--stats")
    system = MocapSystem(args.system)
    latency_ms = args.latency_ms if args.latency_ms is not None else DEFAULT_LATENCY_MS[system]
    axes = MocapAxes(args.frame or _DEFAULT_AXES[args.system])
    source = MotionCaptureSource(system, args.host, args.body)
    source.wait_for_body(_BODY_WAIT_S)
    timesync = TimeSync()
    link, target = _open_link(args.connect, timesync.on_message)
    try:
        timesync.measure(link.send)
        cfg = BridgeConfig(
            axes=axes,
            latency_s=latency_ms / 1e3,
            message=MocapMessage(args.message.upper()),
            origin=args.origin,
        )
        bridge = MocapBridge(source, link.send, target, cfg, timesync)
        if threading.current_thread() is threading.main_thread():
            for sig in (signal.SIGINT, signal.SIGTERM):
                signal.signal(sig, lambda _s, _f: bridge.stop())
        bridge.set_origin()
        console.print(
            f"aeroroof mocap: {system.value} at {args.host}, body {args.body!r} ({axes.value}) "
            f"-> {cfg.message.value} to system {target} over {args.connect}; EKF origin set"
        )
        from rich.live import Live
        from rich.text import Text

        with Live(Text("waiting for frames"), console=console, transient=False) as live:

            def on_stats(_stats: Any) -> None:
                live.update(Text(bridge.summary()))
                if args.stats is not None:
                    write_stats(args.stats, bridge.stats)

            bridge.run(duration_s=args.duration, on_stats=on_stats)
    finally:
        link.close()
        source.close()
    console.print(f"aeroroof mocap: {bridge.summary()}")
    return 0


def add_mocap_parser(subparsers: Any) -> argparse.ArgumentParser:
    """Add ``mocap``: the motion-capture bridge to the autopilot's EKF."""
    p = subparsers.add_parser(
        "mocap",
        help="stream motion-capture poses to the autopilot (VISION_POSITION_ESTIMATE/ODOMETRY)",
        description=(
            "Read one rigid body from a Vicon, OptiTrack, Qualisys or VRPN system (the "
            "motioncapture library) and send its pose to the vehicle at the system's frame rate: "
            "NED position and attitude (the world frame converted by --frame), stamped with "
            "the capture time (frame time minus --latency-ms) on the vehicle clock (TIMESYNC). "
            "Sets the EKF origin and home once at start. ArduPilot needs VISO_TYPE 1 and "
            "EK3_SRC1_POSXY/POSZ/YAW 6 (see the README's mocap section); VISO_DELAY_MS is "
            "suggested on the summary line."
        ),
    )
    p.add_argument("--system", choices=_SYSTEMS, required=True, help="mocap system")
    p.add_argument("--host", required=True, help="the system's server (hostname or address)")
    p.add_argument("--body", required=True, metavar="NAME", help="rigid-body name")
    p.add_argument(
        "--connect", required=True, metavar="URL",
        help="vehicle link: udpout:HOST:PORT, udpin:HOST:PORT, tcp:HOST:PORT, serial:DEVICE[:BAUD]",
    )  # fmt: skip
    p.add_argument(
        "--message", choices=("vision_position_estimate", "odometry"),
        default="vision_position_estimate", help="what to send (default VISION_POSITION_ESTIMATE)",
    )  # fmt: skip
    p.add_argument(
        "--frame", choices=("zup", "yup", "ned"),
        help="the mocap world's axes (default: zup for Vicon, Qualisys, VRPN; yup for OptiTrack)",
    )  # fmt: skip
    p.add_argument(
        "--latency-ms", type=nonnegative_float, metavar="MS",
        help="the system's latency (ms; default per system: Vicon 5, OptiTrack 5.6, Qualisys 7, "
        "VRPN 10; the library reports none)",
    )  # fmt: skip
    p.add_argument(
        "--origin", type=_origin, default=_origin("-35.363261,149.165230,584"),
        metavar="LAT,LON,ALT", help="EKF origin and home (deg, deg, m AMSL)",
    )  # fmt: skip
    p.add_argument(
        "--stats", type=Path, metavar="FILE",
        help="write the measured rate and dropouts here every second (for `preflight`)",
    )  # fmt: skip
    p.add_argument(
        "--duration", type=positive_float, metavar="S", help="stop after S s (default: SIGINT)"
    )
    p.set_defaults(func=_cmd_mocap)
    return p


# ---------------------------------------------------------------------------------- register
def _cmd_register(args: argparse.Namespace, console: Console) -> int:
    from aeroroof.config.loader import load_mission, mission_from_dict, read_mission_mapping
    from aeroroof.mocap.frames import MocapAxes
    from aeroroof.mocap.register import CORNERS, check_fit, fit_deck, read_markers

    if args.output is not None:
        from aeroroof.outdir import check_output_file

        check_output_file(args.output, "-o")
    mission = load_mission(args.mission)
    p_G = read_markers(args.markers, MocapAxes(args.frame))
    roof = mission.roof
    fit = fit_deck(p_G, roof.deck_length_m, roof.deck_width_m)
    for name, r in zip(CORNERS, fit.corner_residuals_m, strict=True):
        console.print(f"  {name:12s} residual {r * 1e3:6.2f} mm")
    console.print(f"  plane residual {fit.plane_residual_m * 1e3:.2f} mm")
    check_fit(fit, args.max_plane_mm / 1e3, args.max_corner_mm / 1e3, f"--markers {args.markers}")
    fields = {
        "corner_G_m": [round(float(x), 5) for x in fit.corner_G_m],
        "yaw_deg": round(fit.yaw_deg, 3),
        "slope_deg": round(fit.slope_deg, 3),
        "roll_deg": round(fit.roll_deg, 3),
    }
    data, source = read_mission_mapping(args.mission)
    data = dict(data)
    data["roof"] = {**(data.get("roof") or {}), **fields}
    mission_from_dict(data, f"{source} with the registered roof")  # refuses an unflyable pose
    text = yaml.safe_dump({"roof": data["roof"]}, sort_keys=False)
    if args.output is None:
        console.print(text.rstrip())
    else:
        args.output.write_text(yaml.safe_dump(data, sort_keys=False))
        console.print(f"aeroroof register: wrote {args.output}")
    console.print(
        f"aeroroof register: slope {fit.slope_deg:.2f} deg, yaw {fit.yaw_deg:.2f} deg, roll "
        f"{fit.roll_deg:.2f} deg, worst corner residual {fit.corner_residuals_m.max() * 1e3:.1f} mm"
    )
    return 0


def add_register_parser(subparsers: Any) -> argparse.ArgumentParser:
    """Add ``register``: deck-corner markers -> the mission's roof pose."""
    p = subparsers.add_parser(
        "register",
        help="fit the roof pose of a mission to deck-corner markers measured by the mocap",
        description=(
            "Read the four deck corners (lower_left, lower_right, upper_left, upper_right; "
            "mocap world frame, m; CSV name,x,y,z or YAML name: [x, y, z]), fit the mission's "
            "deck to them (least squares) and set roof.corner_G_m, yaw_deg, slope_deg and "
            "roll_deg. Prints each corner's residual; refuses (exit 2) markers that are not "
            "planar or do not match the mission's deck size."
        ),
    )
    p.add_argument("--markers", type=Path, required=True, metavar="FILE", help="corner markers")
    p.add_argument(
        "--mission", type=Path, required=True, metavar="MISSION.yaml", help="mission file"
    )
    p.add_argument(
        "-o", "--output", type=Path, metavar="OUT.yaml",
        help="write the mission with the registered roof here (default: print the roof block)",
    )  # fmt: skip
    p.add_argument(
        "--frame", choices=("zup", "yup", "ned"), default="zup",
        help="the mocap world's axes (default zup: Vicon, Qualisys; OptiTrack is yup)",
    )  # fmt: skip
    p.add_argument(
        "--max-plane-mm", type=positive_float, default=5.0, metavar="MM",
        help="largest marker distance from the best plane (mm, default 5: plywood sheets lie "
        "flat to a few mm; mocap markers are sub-millimetre, realism.md sec. 1)",
    )  # fmt: skip
    p.add_argument(
        "--max-corner-mm", type=positive_float, default=10.0, metavar="MM",
        help="largest corner residual of the fit to the mission's deck size (mm, default 10)",
    )  # fmt: skip
    p.set_defaults(func=_cmd_register)
    return p
