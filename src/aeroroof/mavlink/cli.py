"""Subcommands ``aeroroof sitl``, ``aeroroof fly`` and ``aeroroof physics-server``.

:func:`add_sitl_parser`, :func:`add_fly_parser` and :func:`add_physics_server_parser` add them
to the main CLI; each sets ``func(args, console) -> int``. Bad input raises ConfigError (exit
code 2 with one message). ``python -m aeroroof.mavlink.cli COMMAND ...`` runs them directly.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from rich.console import Console

from aeroroof.cliargs import (
    add_overwrite_arg,
    add_world_arg,
    nonnegative_int,
    positive_float,
    with_localisation,
)
from aeroroof.config.loader import ConfigError, load_mission
from aeroroof.mavlink.cli_shared import mission_args as _mission_args
from aeroroof.mavlink.cli_shared import signing_key as _key
from aeroroof.mavlink.cli_shared import stop_on_signals as _stop_on_signals
from aeroroof.mavlink.localisation_args import (
    add_fly_localisation_arg,
    add_sitl_localisation_arg,
)
from aeroroof.mavlink.physics_cli import add_physics_server_parser
from aeroroof.mavlink.setup_cli import add_fly_preflight_args
from aeroroof.outdir import StagedDir

__all__ = ["add_fly_parser", "add_physics_server_parser", "add_sitl_parser", "main"]

EXIT_USAGE = 2


# ---------------------------------------------------------------------------------- sitl
def _parse_params(items: Sequence[str]) -> dict[str, float]:
    out = {}
    for item in items:
        name, sep, value = item.partition("=")
        try:
            out[name.strip()] = float(value)
        except ValueError:
            sep = ""
        if not sep or not name.strip() or not math.isfinite(out.get(name.strip(), 0.0)):
            raise ConfigError(f"--param: got {item[:200]!r}: expected NAME=NUMBER (finite)")
    return out


def _cmd_sitl(args: argparse.Namespace, console: Console) -> int:
    from aeroroof.guidance.plan import plan_mission
    from aeroroof.mavlink.link.param_names import ParamFamily, vehicle_name
    from aeroroof.mavlink.link.url import parse_url
    from aeroroof.mavlink.vehicle.params import ParamStore
    from aeroroof.mavlink.vehicle.server import SitlConfig, SitlServer

    if args.speedup <= 0:
        raise ConfigError(f"--speedup: got {args.speedup}: must be positive")
    url = parse_url(args.mavlink)
    mission = with_localisation(load_mission(args.mission, args.slope, args.world),
                                args.localisation)  # fmt: skip
    camera = None
    from aeroroof.vehicle_script.site_params import site_params_for

    site = {} if args.stock_params else site_params_for(args.speedup)
    user = _parse_params(args.param or [])
    # the site's script parameters apply where the vehicle runs the script (not an error where
    # it does not, unlike a user's --param NAIL_*)
    site_script = {k: v for k, v in site.items() if k.startswith("NAIL_") and k not in user}
    overrides = {**{k: v for k, v in site.items() if k not in site_script}, **user}
    world = None
    if args.vehicle == "kinematic":
        from aeroroof.mavlink.vehicle.kinematic import KinematicNailer, KinematicVehicle

        if mission.targets is not None and len(mission.targets.planes) > 1:
            raise ConfigError(
                f"--vehicle kinematic: {args.mission} spans {len(mission.targets.planes)} "
                "roof planes: the point-mass stand-in holds one deck and one yaw; use "
                "--vehicle sim (MuJoCo, the whole house)"
            )

        if mission.sim.localisation.uses_camera:
            raise ConfigError(
                f"--localisation {mission.sim.localisation.mode}: needs --vehicle sim (the "
                "camera renders the MuJoCo world; the kinematic stand-in has none)"
            )
        plan = plan_mission(mission)
        ap: Any = KinematicVehicle(plan)
        nailer: Any = KinematicNailer(ap, plan)
        gains = None
        on_gains = None
    else:
        from aeroroof.flight.limits import check_holdable_wind
        from aeroroof.mavlink.vehicle.sim_vehicle import apply_gains
        from aeroroof.sim.backend import SimAutopilot, SimNailer
        from aeroroof.sim.world import SimWorld

        check_holdable_wind(
            mission, mission.sim.wind, args.gains, f"sim.wind of the {mission.sim.world} world"
        )
        world = SimWorld(mission, seed=args.seed, gains=args.gains)
        from aeroroof.mavlink.vehicle.localised import localised_vehicle

        # the MAVLink link is the command path
        ap, camera = localised_vehicle(
            SimAutopilot(world, command_path=False), world, mission, args.seed
        )
        nailer = SimNailer(world, hold_s=mission.tool.fire_hold_s)
        gains = world.gains

        def on_gains(g: Any) -> None:
            apply_gains(world, g)

    family = ParamFamily(args.param_names)
    gain_params = {vehicle_name(g, family) for g in type(gains).model_fields} if gains else set()
    gain_names = {k: v for k, v in overrides.items() if k in gain_params}
    # NAIL_*: the vehicle script's parameters, set once the server has loaded the script.
    script_params = {k: v for k, v in overrides.items() if k.startswith("NAIL_")}
    vehicle_params = {
        k: v for k, v in overrides.items() if k not in gain_names and k not in script_params
    }
    try:
        params = ParamStore(gains, on_gains, vehicle_params, family)
    except ValueError as err:
        raise ConfigError(f"--param: {err}") from None
    for k, v in gain_names.items():
        if params.set(k, v) is None:
            raise ConfigError(f"--param {k}={v}: outside the allowed range")
    # The record (and the tlogs it holds) is written under a temporary name and renamed when
    # the vehicle stops, so an interrupted or failed serve leaves no finished-looking record.
    record = StagedDir(args.record, args.overwrite, "--record") if args.record else None
    tlog_dir = args.tlog_dir or (record.check() if record is not None else None)
    server = SitlServer(
        ap, nailer, url, params, SitlConfig(speedup=args.speedup), _key(args.signing_key),
        tlog_dir, camera,
    )  # fmt: skip
    for k, v in script_params.items():
        if server.params.set(k, v) is None:
            raise ConfigError(f"--param {k}={v}: not a parameter of the vehicle script (NAIL_*)")
    for k, v in site_script.items():
        server.params.set(k, v)
    _stop_on_signals(server.stop)
    console.print(
        f"aeroroof sitl: {args.vehicle} vehicle on {url} at {args.speedup:g} x real time"
        + (", signing required" if args.signing_key else "")
        + (f", camera fixes ({mission.sim.localisation.mode})" if camera is not None else "")
    )
    try:
        server.serve(args.duration)
        if record is not None:
            from aeroroof.mavlink.vehicle.sim_vehicle import write_vehicle_record

            write_vehicle_record(server, world, record.path)
            record.commit()
    finally:
        if record is not None and record.path.exists():
            record.discard()
    console.print(f"aeroroof sitl: stopped at t = {ap.time_s():.3f} s, {server.fires} fires")
    if camera is not None:
        console.print(
            f"aeroroof sitl: camera node sent {camera.sent} fixes; {camera.busy_ticks} ticks "
            "found the companion busy"
        )
    return 0


def add_sitl_parser(subparsers: Any) -> argparse.ArgumentParser:
    """Add ``sitl``: the simulator behind an ArduPilot-Copter-like MAVLink endpoint."""
    p = subparsers.add_parser(
        "sitl",
        help="serve the simulated vehicle over MAVLink like ArduPilot Copter SITL",
        description=(
            "Run the MuJoCo world and ArduPilot-style controller behind a MAVLink endpoint that "
            "a GCS or `aeroroof fly` can use: HEARTBEAT (octorotor, Copter modes), COMMAND_ACK, "
            "arming checks, GUIDED/LOITER/BRAKE/RTL/LAND, GUID_TIMEOUT, SET_ATTITUDE_TARGET "
            "(thrust as thrust with GUID_OPTIONS bit 3; MOT_THST_HOVER reported), streams, "
            "parameters "
            "(the controller gains), the nailer relay (MAV_CMD_DO_SET_RELAY), GCS failsafe, "
            "lock-step time at N x real time."
        ),
    )
    _mission_args(p)
    add_world_arg(p)
    add_sitl_localisation_arg(p)
    p.add_argument(
        "--mavlink",
        required=True,
        metavar="URL",
        help="where to serve: udpin:HOST:PORT, udpout:HOST:PORT, tcpin:HOST:PORT",
    )
    p.add_argument(
        "--speedup",
        type=positive_float,
        default=1.0,
        metavar="N",
        help="vehicle clock / wall clock (default 1)",
    )
    p.add_argument(
        "--seed", type=nonnegative_int, default=0, help="sensor noise and turbulence seed (>= 0)"
    )
    p.add_argument("--gains", default="set2", help="gain set (set1, set2, steep) or a YAML path")
    p.add_argument(
        "--vehicle",
        choices=("sim", "kinematic"),
        default="sim",
        help="sim: MuJoCo physics; kinematic: point-mass stand-in for link tests",
    )
    p.add_argument(
        "--signing-key",
        type=Path,
        metavar="FILE",
        help="require MAVLink2 signing with this key (hex, raw or passphrase file)",
    )
    p.add_argument("--tlog-dir", type=Path, metavar="DIR", help="one .tlog per peer here")
    p.add_argument(
        "--record",
        type=Path,
        metavar="DIR",
        help="on exit write vehicle_events.jsonl and vehicle_nails.csv (and tlogs) into DIR "
        "(written under a temporary name and renamed when the vehicle stops; a non-empty DIR is "
        "refused unless --overwrite)",
    )
    add_overwrite_arg(p)
    p.add_argument(
        "--duration",
        type=positive_float,
        metavar="S",
        help="stop after S seconds of vehicle time (default: until SIGINT/SIGTERM)",
    )
    p.add_argument(
        "--param",
        action="append",
        metavar="NAME=VALUE",
        help="set a parameter at start (repeatable), e.g. FS_GCS_TIMEOUT=2",
    )
    p.add_argument(
        "--stock-params",
        action="store_true",
        help="boot with ArduCopter's defaults only; without it the vehicle has the settings "
        "the vehicle script's INSTALL.md makes (FS_GCS_TIMEOUT 2 s instead of 5 s, "
        "GUID_TIMEOUT 0.5 s instead of 3 s, and the press watchdog's NAIL_PRESS_TMO 1 s, each "
        "per unit of --speedup: a loaded ground's "
        "wall-clock stalls last N times longer in vehicle time), which `aeroroof preflight` "
        "and `fly` require",
    )
    p.add_argument(
        "--param-names",
        choices=("legacy", "metric"),
        default="legacy",
        help="spell the gain parameters as ArduPilot up to 4.6 (legacy: PSC_POSXY_P, cm units) "
        "or 4.7+ (metric: PSC_NE_POS_P, PSC_D_ACC_P, WP_SPD, m units); default legacy",
    )
    p.set_defaults(func=_cmd_sitl)
    return p


# ---------------------------------------------------------------------------------- fly
def _cmd_fly(args: argparse.Namespace, console: Console) -> int:
    from pydantic import ValidationError

    from aeroroof.config.loader import format_validation_error
    from aeroroof.flight.record import TLOG_NAME, RelayKind, RunFile, write_run
    from aeroroof.mavlink.ground.config import GcsConfig, LinkLossAction
    from aeroroof.mavlink.ground.fly import fly_mission
    from aeroroof.mavlink.link.url import parse_url

    url = parse_url(args.connect)
    mission = with_localisation(load_mission(args.mission, args.slope), args.localisation)
    camera: dict[str, float] | None = {} if mission.sim.localisation.uses_camera else None
    key = _key(args.signing_key)
    if args.require_signed and key is None:
        raise ConfigError("--require-signed needs --signing-key FILE")
    try:
        gcs = GcsConfig(
            system_id=args.system_id,
            setpoint_hz=args.setpoint_hz,
            link_timeout_s=args.link_timeout,
            link_loss_action=LinkLossAction(args.link_loss.upper()),
            require_signed=args.require_signed,
            connect_timeout_s=args.connect_timeout,
        )
    except ValidationError as err:
        raise ConfigError(format_validation_error(err, "fly options")) from None
    relay = RelayKind(args.relay)
    out: Path = args.output
    staged = StagedDir(out, args.overwrite)
    tmp = staged.check()
    gpio = None
    if relay is RelayKind.GPIO:
        from aeroroof.hw.gpio_nailer import GpioNailer, GpioNailerConfig

        gpio = GpioNailer(
            GpioNailerConfig(
                chip=args.gpio_chip, relay_line=args.relay_line, switch_line=args.switch_line
            )
        )
    from aeroroof.mavlink.ground.preflight import PreflightFailedError
    from aeroroof.mavlink.setup_cli import EXIT_FAILED, fly_preflight_options, print_checks

    preflight = fly_preflight_options(args)
    from aeroroof.config.gain_files import read_press

    press = read_press(args.gains) if args.gains else None
    try:
        run = fly_mission(
            mission,
            url,
            gcs,
            key,
            relay,
            gpio,
            None,
            tmp / TLOG_NAME,
            args.max_time,
            preflight,
            press,
            camera,
        )
        written = write_run(run, tmp, plots=not args.no_plot)
        if camera is not None:
            from aeroroof.mavlink.ground.camera_fixes import CAMERA_FIXES_FILE

            (tmp / CAMERA_FIXES_FILE).write_text(json.dumps(camera, indent=2) + "\n")
        summary = json.loads(written[RunFile.SUMMARY].read_text())
        staged.commit()
    except PreflightFailedError as err:
        failed = staged.keep_failed() if any(staged.path.iterdir()) else None
        if failed is None:
            staged.discard()
        print_checks(err.checks, console, "aeroroof fly: pre-flight")
        console.print(
            f"aeroroof fly: {err}; not armed"
            + (f"; the link's log is kept in {failed} (not a run)" if failed else "")
        )
        return EXIT_FAILED
    except BaseException as err:
        # The .tlog of a failed flight is evidence: keep it where no one takes it for a run.
        if not any(staged.path.iterdir()):
            staged.discard()
            raise
        failed = staged.keep_failed()
        if isinstance(err, ConfigError | OSError):
            raise ConfigError(f"{err}; the link's log is kept in {failed} (not a run)") from None
        console.print(f"aeroroof fly: failed; the link's log is kept in {failed} (not a run)")
        raise
    finally:
        if gpio is not None:
            gpio.close()
    from aeroroof.flight.summary_table import print_run_summary

    print_run_summary(summary, run.nails, console)
    fired = sum(n.fired for n in run.nails)
    if camera is not None:
        from aeroroof.mavlink.ground.camera_fixes import camera_line

        console.print(f"aeroroof fly: {camera_line(camera)}")
    console.print(
        f"aeroroof fly: {fired}/{len(run.nails)} nails, final state "
        f"{run.result.final_state.value}; wrote {out}"
    )
    return 0


def add_fly_parser(subparsers: Any) -> argparse.ArgumentParser:
    """Add ``fly``: the executive over MAVLink (ArduPilot in GUIDED or ``aeroroof sitl``)."""
    p = subparsers.add_parser(
        "fly",
        help="fly the nailing mission over MAVLink (ArduPilot GUIDED or aeroroof sitl)",
        description=(
            "Run the nailing executive against a vehicle over MAVLink and write the same run "
            "directory as `aeroroof simulate` (plus link.tlog). Before arming it runs the "
            "pre-flight checks of `aeroroof preflight` and refuses to arm on a failure (exit 1, "
            "preflight_failed, the failed check named); its relay function test must run with "
            "the nailer unloaded or the tip clear (switch released, so the gun cannot fire). "
            "Link loss opens the relay, "
            "stops nailing, commands BRAKE and then RTL or LAND."
        ),
    )
    _mission_args(p)
    p.add_argument(
        "--connect",
        required=True,
        metavar="URL",
        help="vehicle link: udpout:HOST:PORT, udpin:HOST:PORT, tcp:HOST:PORT, serial:DEVICE[:BAUD]",
    )
    p.add_argument("-o", "--output", type=Path, required=True, metavar="DIR", help="run directory")
    add_overwrite_arg(p)
    add_fly_localisation_arg(p)
    p.add_argument("--signing-key", type=Path, metavar="FILE", help="MAVLink2 signing key file")
    p.add_argument("--require-signed", action="store_true", help="drop unsigned telemetry")
    p.add_argument(
        "--relay",
        choices=("mavlink", "gpio"),
        default="mavlink",
        help="who drives the trigger relay (default: the autopilot)",
    )
    p.add_argument("--gpio-chip", default="/dev/gpiochip0", help="GPIO chip (--relay gpio)")
    p.add_argument("--relay-line", type=nonnegative_int, default=17, help="relay line offset")
    p.add_argument(
        "--switch-line", type=nonnegative_int, default=27, help="limit-switch line offset"
    )
    p.add_argument("--system-id", type=int, default=255, help="our GCS system id")
    p.add_argument(
        "--setpoint-hz", type=positive_float, default=20.0, help="setpoint rate (Hz, <= 50)"
    )
    p.add_argument(
        "--link-timeout",
        type=positive_float,
        default=1.5,
        metavar="S",
        help="no heartbeat/position for S s (wall) is a link loss",
    )
    p.add_argument(
        "--link-loss", choices=("rtl", "land"), default="rtl", help="after BRAKE on link loss"
    )
    p.add_argument("--connect-timeout", type=positive_float, default=30.0, metavar="S")
    p.add_argument(
        "--max-time", type=positive_float, metavar="S", help="executive limit (vehicle s)"
    )
    p.add_argument("--no-plot", action="store_true", help="skip the plots")
    add_fly_preflight_args(p)
    p.set_defaults(func=_cmd_fly)
    return p


def main(argv: Sequence[str] | None = None) -> int:
    """``python -m aeroroof.mavlink.cli {sitl,fly,physics-server} ...``."""
    parser = argparse.ArgumentParser(prog="aeroroof")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", required=True)
    add_sitl_parser(sub)
    add_fly_parser(sub)
    add_physics_server_parser(sub)
    args = parser.parse_args(argv)
    from aeroroof.runcmd import run_command

    return run_command(args, Console(stderr=True))


if __name__ == "__main__":
    sys.exit(main())
