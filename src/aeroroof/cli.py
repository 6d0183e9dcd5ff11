"""The ``aeroroof`` command line."""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from rich.console import Console

from aeroroof import __version__
from aeroroof.cliargs import (
    add_localisation_arg,
    add_overwrite_arg,
    add_world_arg,
    finite_float,
    nonnegative_int,
    positive_float,
    with_localisation,
)
from aeroroof.config.loader import ConfigError, default_mission_text, load_mission
from aeroroof.config.sim import BUNDLED_GAIN_SETS, GainSet
from aeroroof.config.worlds import World
from aeroroof.outdir import StagedDir, check_output_file
from aeroroof.runcmd import EXIT_USAGE, run_command

__all__ = ["build_parser", "main"]

PROGRESS_STEP_S = 0.5
"""Sim time between progress-bar updates (s)."""
PIPE_WIDTH = 160
"""Console width when stdout is not a terminal (characters)."""

DESCRIPTION = """\
aeroroof: plan, simulate and fly autonomous roof-nailing missions for a nailgun-equipped
multirotor (after Romano et al., "Nailed It", 2019).

A mission file (YAML) describes the vehicle, the tool, the roof, the shingle and the guidance
parameters; every command that takes one uses the bundled paper mission when none is given.
Write an editable copy with `aeroroof init mission.yaml`.
"""


def _add_mission_args(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "mission",
        nargs="?",
        type=Path,
        help="mission YAML file (default: the bundled paper mission; an empty file is an "
        "error, omit the argument to use the bundled mission)",
    )
    p.add_argument(
        "--slope",
        type=finite_float,
        metavar="DEG",
        help="override the roof slope alpha in degrees, [0, 90); the mount angle follows it "
        "unless the mission fixes tool.mount_angle_deg",
    )


def _add_video_arg(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--video",
        action="store_true",
        help="also replay the flight: DIR/replay.mp4 (chase camera, 640x480, 30 fps), "
        "DIR/replay_poster.gif (the key moments, 320x240) and DIR/replay.mcap (for Foxglove); "
        "see `aeroroof replay`",
    )


def _cmd_init(args: argparse.Namespace, console: Console) -> int:
    path: Path = args.path
    check_output_file(path, "PATH")
    if path.exists() and not args.force:
        raise ConfigError(f"{path}: already exists (use --force to overwrite)")
    tmp = path.with_name(f".{path.name}.partial")
    tmp.write_text(default_mission_text())
    tmp.replace(path)
    console.print(f"wrote the bundled paper mission to {path}; edit it and pass it to any command")
    return 0


def _cmd_plan(args: argparse.Namespace, console: Console) -> int:
    from aeroroof.analysis.plan_plot import plot_plan
    from aeroroof.guidance.export import write_plan_json, write_trajectory_csv
    from aeroroof.guidance.plan import plan_mission
    from aeroroof.guidance.summary import print_plan_summary

    if args.rate_hz < 100:
        raise ConfigError(f"--rate-hz: got {args.rate_hz}: must be at least 100 Hz")
    mission = load_mission(args.mission, args.slope)
    plan = plan_mission(mission)
    out: Path = args.output
    staged = StagedDir(out, args.overwrite)
    tmp = staged.check()
    try:
        rows = write_trajectory_csv(plan, tmp / "trajectory.csv", args.rate_hz)
        write_plan_json(plan, tmp / "plan.json")
        if not args.no_plot:
            plot_plan(plan, tmp / "plan.png")
        staged.commit()
    finally:
        staged.discard()
    print_plan_summary(plan, console)
    console.print(
        f"wrote {out / 'trajectory.csv'} ({rows} rows at {args.rate_hz:g} Hz), "
        f"{out / 'plan.json'}" + ("" if args.no_plot else f", {out / 'plan.png'}")
    )
    return 0


def _warn_endurance(mission: Any, planned_s: float, console: Console) -> None:
    """Warn before flying a plan longer than the world's battery allows (roof/energy.py)."""
    from aeroroof.executive.config import ExecutiveConfig
    from aeroroof.roof.energy import endurance_warning

    text = endurance_warning(mission, planned_s, ExecutiveConfig().min_battery_fraction)
    if text:
        console.print(f"[bold yellow]warning[/bold yellow]: {text}")


def _simulate_and_write(
    mission_path: Path | None,
    slope: float | None,
    seed: int,
    gains: GainSet,
    wind_spec: str | None,
    out: Path,
    plots: bool,
    console: Console,
    overwrite: bool = False,
    world: World | None = None,
    video: bool = False,
    localisation: str | None = None,
) -> int:
    """Shared by ``simulate`` and ``demo``: fly, write the run directory, print the summary.

    With ``video`` the run directory also gets ``replay.mp4``, ``replay_poster.gif`` and
    ``replay.mcap`` (:func:`aeroroof.replay.cli.render_run_media`), written before it is
    renamed into place.
    """
    from rich.progress import BarColumn, Progress, TextColumn, TimeRemainingColumn

    from aeroroof.config.wind import resolve_wind
    from aeroroof.flight.limits import check_holdable_wind
    from aeroroof.flight.record import RunFile, summary_of, write_run
    from aeroroof.flight.simulated import simulate_mission
    from aeroroof.flight.summary_table import print_run_summary
    from aeroroof.guidance.plan import plan_mission

    if video:  # before flying: a missing encoder or OpenGL fails now, not after the flight
        from aeroroof.replay.deps import require
        from aeroroof.replay.gl import probe

        require("av", "replay", "--video")
        probe()
    mission = load_mission(mission_path, slope, world)
    mission = with_localisation(mission, localisation)
    wind = resolve_wind(wind_spec, mission.sim.wind)
    what = (
        "--wind" if wind_spec else f"sim.wind (the {mission.sim.world} world's under the mission's)"
    )
    check_holdable_wind(mission, wind, gains, what)
    planned = plan_mission(mission).duration
    _warn_endurance(mission, planned, console)
    staged = StagedDir(out, overwrite)
    tmp = staged.check()  # before flying: a path that cannot be written fails now
    with Progress(
        TextColumn("[bold]simulating[/bold] {task.description}"),
        BarColumn(),
        TextColumn("{task.completed:.0f}/{task.total:.0f} sim s"),
        TimeRemainingColumn(),
        console=console,
        transient=False,
    ) as bar:
        task = bar.add_task(
            f"{mission.name} at {mission.roof.slope_deg:g} deg, {mission.sim.world} world, "
            f"{gains}, seed {seed}",
            total=planned,
        )
        last = [0.0]

        def progress(t: float) -> None:
            if t - last[0] >= PROGRESS_STEP_S:
                last[0] = t
                bar.update(task, completed=min(t, planned))

        try:
            run = simulate_mission(mission, seed=seed, gains=gains, wind=wind, progress=progress)
        except BaseException:
            staged.discard()
            raise
        bar.update(task, completed=planned)
    try:
        written = write_run(run, tmp, plots=plots)
        if video:
            from aeroroof.replay.cli import render_run_media

            render_run_media(tmp, console)
        staged.commit()
    finally:
        staged.discard()
    paths = {k: out / v.relative_to(tmp) for k, v in written.items()}
    print_run_summary(summary_of(run), run.nails, console)
    console.print(f"run directory: {out}")
    if plots:
        console.print(
            "plots: "
            + ", ".join(
                str(paths[k])
                for k in (RunFile.TRACKING, RunFile.NAILS_PLOT, RunFile.PATH3D)
                if k in paths
            )
        )
    return 0


def _cmd_simulate(args: argparse.Namespace, console: Console) -> int:
    return _simulate_and_write(
        args.mission, args.slope, args.seed, GainSet(args.gains), args.wind, args.output,
        not args.no_plots, console, args.overwrite, args.world, args.video, args.localisation,
    )  # fmt: skip


def _cmd_demo(args: argparse.Namespace, console: Console) -> int:
    return _simulate_and_write(
        None, args.slope, args.seed, GainSet.SET2, None, args.output, True, console,
        args.overwrite, args.world, args.video,
    )  # fmt: skip


def build_parser() -> argparse.ArgumentParser:
    """Build the argument parser with all subcommands."""
    parser = argparse.ArgumentParser(
        prog="aeroroof",
        description=DESCRIPTION,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    parser.add_argument("--version", action="version", version=f"aeroroof {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")

    p = sub.add_parser(
        "init",
        help="write the bundled default mission file for editing",
        description="Write the bundled paper mission (with its documented assumptions) to PATH.",
    )
    p.add_argument("path", type=Path, help="where to write the mission YAML")
    p.add_argument("--force", action="store_true", help="overwrite PATH if it exists")
    p.set_defaults(func=_cmd_init)

    p = sub.add_parser(
        "plan",
        help="plan a nailing mission and write trajectory.csv, plan.json and plan.png",
        description=(
            "Plan the paper's nailing sequence (take-off, hold waypoint, per nail a hold at the "
            "safety point, a constant-velocity approach through the nail point to the beyond "
            "point and a quintic retract to the next safety point, return, land) and write "
            "DIR/trajectory.csv (vehicle and tooltip, SI units, NED), DIR/plan.json (segments "
            "with boundary conditions and durations, nail points in R and G, nail windows) and "
            "DIR/plan.png (3D view and the 1D nailing profile)."
        ),
    )
    _add_mission_args(p)
    p.add_argument("-o", "--output", type=Path, required=True, metavar="DIR", help="output folder")
    p.add_argument(
        "--rate-hz", type=positive_float, default=100.0,
        help="trajectory.csv sample rate (Hz, >= 100)",
    )  # fmt: skip
    p.add_argument("--no-plot", action="store_true", help="skip plan.png")
    add_overwrite_arg(p)
    p.set_defaults(func=_cmd_plan)

    p = sub.add_parser(
        "simulate",
        help="fly a mission in the MuJoCo simulator with the nailing executive",
        description=(
            "Simulate the mission end to end (take-off, the four-nail sequence, landing) with the "
            "nailing executive and interlock flying an ArduPilot-style controlled octocopter in "
            "MuJoCo, and write the run directory DIR: telemetry.parquet, events.jsonl, nails.csv, "
            "summary.json, mission.yaml, plan.json and the plots tracking.png, nails.png, "
            "path3d.png. DIR is written as a temporary sibling and renamed into place when "
            "complete (summary.json status: complete); a non-empty DIR is refused unless "
            "--overwrite. Bad input ends with exit code 2 and one message, before flying."
        ),
    )
    _add_mission_args(p)
    p.add_argument(
        "--seed", type=nonnegative_int, default=0,
        help="seed of sensor noise, turbulence and the world's draws (>= 0)",
    )  # fmt: skip
    p.add_argument(
        "--gains", choices=BUNDLED_GAIN_SETS, default=GainSet.SET2.value,
        help="controller gains: set1 = ArduPilot defaults, set2 = tuned for this vehicle "
        "(default), steep = set2 rebalanced to press into 45 deg roofs",
    )  # fmt: skip
    p.add_argument(
        "--wind",
        metavar="SPEC",
        help="'world' (default: the world's wind, under what the mission's sim.wind sets), "
        "'calm', 'windy', or SPEED_M_S[,FROM_DEG[,TURB_M_S]]: mean wind blowing from FROM_DEG "
        "(clockwise from north) with turbulence of TURB_M_S (1 sigma); replaces the world's",
    )
    add_world_arg(p)
    add_localisation_arg(p)
    p.add_argument("-o", "--output", type=Path, required=True, metavar="DIR", help="run directory")
    p.add_argument("--no-plots", action="store_true", help="skip the PNG plots")
    _add_video_arg(p)
    add_overwrite_arg(p)
    p.set_defaults(func=_cmd_simulate)

    p = sub.add_parser(
        "demo",
        help="simulate the bundled paper mission at 30 deg end to end and print its summary",
        description=(
            "The main job: the bundled paper mission at 30 deg, gains set2, in the lab world "
            "(--world), simulated end to end. Prints the summary (nails deployed/attempted, "
            "errors, time per nail, total time) and writes the run directory with its plots."
        ),
    )
    p.add_argument(
        "--slope", type=finite_float, default=30.0, metavar="DEG", help="roof slope (deg)"
    )
    p.add_argument("--seed", type=nonnegative_int, default=0, help="seed of sensor noise (>= 0)")
    add_world_arg(p)
    p.add_argument(
        "-o", "--output", type=Path, default=Path("runs/demo"), metavar="DIR",
        help="run directory (default: runs/demo)",
    )  # fmt: skip
    _add_video_arg(p)
    add_overwrite_arg(p)
    p.set_defaults(func=_cmd_demo)

    from aeroroof.analysis.analyze import add_analyze_parser
    from aeroroof.budget.cli import add_budget_parser
    from aeroroof.campaign.cli import add_campaign_parser
    from aeroroof.mavlink.cli import add_fly_parser, add_physics_server_parser, add_sitl_parser
    from aeroroof.mavlink.setup_cli import add_params_parser, add_preflight_parser
    from aeroroof.mocap.cli import add_mocap_parser, add_register_parser
    from aeroroof.replay.cli import add_replay_parser
    from aeroroof.report import add_report_parser
    from aeroroof.roof.cli import add_roof_parser
    from aeroroof.vehicle_script.cli import add_vehicle_script_parser
    from aeroroof.vision.cli import add_vision_parsers

    add_campaign_parser(sub)
    add_budget_parser(sub)
    add_analyze_parser(sub)
    add_report_parser(sub)
    add_replay_parser(sub)
    add_sitl_parser(sub)
    add_fly_parser(sub)
    add_physics_server_parser(sub)
    add_params_parser(sub)
    add_preflight_parser(sub)
    add_mocap_parser(sub)
    add_register_parser(sub)
    add_vehicle_script_parser(sub)
    add_roof_parser(sub)
    add_vision_parsers(sub)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point; returns the exit code.

    Anything caused by the input (files, paths, permissions, values, logs, links) ends with
    exit code 2 and one message naming it; only an internal error (a bug) prints a traceback,
    with exit code 1 and a line saying how to report it.

    Parameters
    ----------
    argv : sequence of str, optional
        The arguments (default: ``sys.argv[1:]``).

    Returns
    -------
    int
        0, 1 (a bug), 2 (bad input) or 130 (interrupted).
    """
    parser = build_parser()
    args = parser.parse_args(argv)
    # Tables are wide; when the output is a file or a pipe (logs, CI) do not squeeze them to
    # 80 columns.
    console = Console() if sys.stdout.isatty() else Console(width=PIPE_WIDTH)
    if args.command is None:
        parser.print_help()
        return EXIT_USAGE
    return run_command(args, console)


if __name__ == "__main__":
    sys.exit(main())
