"""Subcommand ``aeroroof roof plan``: a whole roof's layout and sorties.

:func:`add_roof_parser` adds it to the main CLI; it sets ``func(args, console) -> int``. Bad
input (the roof file, a mesh, the mission, the output folder) is a ConfigError: exit code 2
and one message.
"""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

from rich.console import Console

__all__ = ["add_roof_parser"]


def _cmd_plan(args: argparse.Namespace, console: Console) -> int:
    from aeroroof.config.errors import ConfigError
    from aeroroof.config.loader import load_mission
    from aeroroof.outdir import StagedDir
    from aeroroof.roof.loader import load_roof
    from aeroroof.roof.output import print_summary, write_outputs
    from aeroroof.roof.plan import plan_roof

    if (args.roof is None) == (args.builtin is None):
        raise ConfigError(
            "give ROOF (a roof file or a mesh) or --builtin NAME, not both or neither"
        )
    roof = load_roof(args.roof, args.builtin)
    # the world's battery sizes the sorties (roof/energy.py): lab by default, as simulate
    mission = load_mission(args.mission, world=args.world)
    staged = StagedDir(args.output, args.overwrite)
    out = staged.check()
    try:
        with console.status("planning the roof") as status:
            plan = plan_roof(roof, mission)
            write_outputs(plan, out, progress=status.update)
        staged.commit()
    except BaseException:
        staged.discard()
        raise
    print_summary(plan, console)
    console.print(f"wrote {args.output}")
    return 0


def add_roof_parser(subparsers: Any) -> argparse.ArgumentParser:
    """Add ``roof`` with its subcommand ``plan``.

    Parameters
    ----------
    subparsers : argparse subparsers action
        The main CLI's subcommands.

    Returns
    -------
    argparse.ArgumentParser
        The ``roof`` parser.
    """
    from aeroroof.cliargs import DEFAULT_WORLD, WORLD_HELP, world_name

    p = subparsers.add_parser(
        "roof",
        help="whole-roof layout and sorties (roof plan)",
        description="Whole roofs: lay out every shingle and nail and split them into sorties.",
    )
    sub = p.add_subparsers(dest="roof_command", metavar="SUBCOMMAND", required=True)
    q = sub.add_parser(
        "plan",
        help="lay out a roof by the trade's rules and split its nails into sorties",
        description=(
            "Read a roof file (planes by outline and pitch, typed edges, obstacles, take-off "
            "sites; README 'Roof files') or a mesh (.obj/.stl/.glb, z up, metres), lay out the "
            "starter strips, courses and cut pieces of every plane with their four or six "
            "nails, and split the nails into sorties by the battery (the simulator's motor "
            "model at the mission's mass), the magazine and the crew's lead; order each "
            "sortie's nails for the least flight time with the planner's segment costs. Writes "
            "layout.svg, layout.png, sorties.json, sortie_001.yaml... and roof_summary.json, "
            "and prints a summary. `aeroroof simulate sortie_001.yaml` flies a sortie file (so do "
            "campaign and fly). Planes too "
            "steep for the vehicle are flagged (drawing, summary) and left to hand nailing."
        ),
    )
    q.add_argument("roof", nargs="?", type=Path, metavar="ROOF", help="roof YAML or mesh file")
    q.add_argument(
        "--builtin", metavar="NAME",
        help="a bundled roof instead of ROOF: gable-house (2,000 sq ft house, 6/12) or hip-house",
    )  # fmt: skip
    q.add_argument(
        "--mission", type=Path, metavar="MISSION.yaml",
        help="vehicle, tool, shingle, guidance and power model (default: the bundled mission; "
        "its roof section is not used)",
    )  # fmt: skip
    q.add_argument(
        "--world", type=world_name, metavar="WORLD",
        help=f"the world whose battery sizes the sorties: {WORLD_HELP} (default: the mission's "
        f"sim.world, else {DEFAULT_WORLD.value}); the ideal world's energy battery allows "
        "576 s a sortie, the lab's and outdoor's LiPo 710 s",
    )  # fmt: skip
    q.add_argument("-o", "--output", type=Path, required=True, metavar="DIR", help="output folder")
    q.add_argument("--overwrite", action="store_true", help="replace an existing DIR")
    q.set_defaults(func=_cmd_plan)
    return p
