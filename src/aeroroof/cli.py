"""The ``aeroroof`` command line."""

from __future__ import annotations

import argparse
import sys
from collections.abc import Callable, Sequence
from pathlib import Path

from rich.console import Console

from aeroroof import __version__
from aeroroof.config.loader import ConfigError, default_mission_text, load_mission

__all__ = ["build_parser", "main"]

EXIT_USAGE = 2
"""Exit code for bad input (argparse's convention)."""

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
        help="mission YAML file (default: the bundled paper mission)",
    )
    p.add_argument(
        "--slope",
        type=float,
        metavar="DEG",
        help="override the roof slope alpha in degrees, [0, 90); the mount angle follows it "
        "unless the mission fixes tool.mount_angle_deg",
    )


def _cmd_init(args: argparse.Namespace, console: Console) -> int:
    path: Path = args.path
    if path.exists() and not args.force:
        raise ConfigError(f"{path}: already exists (use --force to overwrite)")
    path.write_text(default_mission_text())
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
    out.mkdir(parents=True, exist_ok=True)
    rows = write_trajectory_csv(plan, out / "trajectory.csv", args.rate_hz)
    write_plan_json(plan, out / "plan.json")
    if not args.no_plot:
        plot_plan(plan, out / "plan.png")
    print_plan_summary(plan, console)
    console.print(
        f"wrote {out / 'trajectory.csv'} ({rows} rows at {args.rate_hz:g} Hz), "
        f"{out / 'plan.json'}" + ("" if args.no_plot else f", {out / 'plan.png'}")
    )
    return 0


def _cmd_demo(args: argparse.Namespace, console: Console) -> int:
    from aeroroof.guidance.plan import plan_mission
    from aeroroof.guidance.summary import print_plan_summary

    plan = plan_mission(load_mission(None, args.slope))
    print_plan_summary(plan, console)
    return 0


def build_parser() -> argparse.ArgumentParser:
    """The argument parser with all subcommands."""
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
        "--rate-hz", type=float, default=100.0, help="trajectory.csv sample rate (Hz, >= 100)"
    )
    p.add_argument("--no-plot", action="store_true", help="skip plan.png")
    p.set_defaults(func=_cmd_plan)

    p = sub.add_parser(
        "demo",
        help="run the bundled paper mission end to end and print its summary",
        description="Plan the bundled paper mission and print its summary.",
    )
    p.add_argument("--slope", type=float, default=30.0, metavar="DEG", help="roof slope (deg)")
    p.set_defaults(func=_cmd_demo)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point; returns the exit code (2 for bad input, with one message, no traceback)."""
    parser = build_parser()
    args = parser.parse_args(argv)
    console = Console()
    if args.command is None:
        parser.print_help()
        return EXIT_USAGE
    func: Callable[[argparse.Namespace, Console], int] = args.func
    try:
        return func(args, console)
    except ConfigError as err:
        print(f"aeroroof {args.command}: error: {err}", file=sys.stderr)
        return EXIT_USAGE


if __name__ == "__main__":
    sys.exit(main())
