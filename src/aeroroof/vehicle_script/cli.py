"""``aeroroof vehicle-script -o DIR``: write the interlock script and its install notes."""

from __future__ import annotations

import argparse
import os
from pathlib import Path
from typing import Any

from rich.console import Console

from aeroroof.config.loader import ConfigError
from aeroroof.vehicle_script.runtime import SCRIPT_NAME, script_source

__all__ = ["INSTALL_NAME", "add_vehicle_script_parser", "write_vehicle_script"]

INSTALL_NAME = "INSTALL.md"
"""Install notes shipped beside the script."""


def write_vehicle_script(out: Path) -> list[Path]:
    """Write ``nail_interlock.lua`` and ``INSTALL.md`` into ``out`` (created if missing).

    Raises
    ------
    ConfigError
        ``out`` is a file, its parent folder does not exist, or it is not writable.
    """
    if out.exists() and not out.is_dir():
        raise ConfigError(
            f"-o {out}: is a file; expected a folder (e.g. the SD card's APM/scripts)"
        )
    if not out.exists():
        if not out.parent.is_dir():
            raise ConfigError(f"-o {out}: folder {out.parent} does not exist")
        try:
            out.mkdir()
        except OSError as exc:
            raise ConfigError(f"-o {out}: cannot create it ({exc.strerror})") from exc
    if not os.access(out, os.W_OK):
        raise ConfigError(f"-o {out}: folder is not writable")
    written = []
    for name in (SCRIPT_NAME, INSTALL_NAME):
        path = out / name
        if path.is_dir():
            raise ConfigError(f"-o {out}: {name} there is a folder; expected a file name")
        path.write_text(script_source(name), encoding="utf-8")
        written.append(path)
    return written


def _cmd_vehicle_script(args: argparse.Namespace, console: Console) -> int:
    for path in write_vehicle_script(args.output):
        console.print(f"wrote {path}")
    console.print(f"copy {SCRIPT_NAME} to the SD card's APM/scripts; see {INSTALL_NAME}")
    return 0


def add_vehicle_script_parser(sub: Any) -> None:
    """Add ``vehicle-script`` to the CLI's subcommands."""
    p = sub.add_parser(
        "vehicle-script",
        help="write the vehicle-side nailgun interlock (Lua, ArduPilot 4.5+) and its install notes",
        description=(
            f"Write {SCRIPT_NAME} (the Lua interlock that owns the nailgun's relay on a stock "
            f"ArduPilot 4.5+: closes it only armed, in GUIDED, with the tooltip switch pressed "
            f"and a fresh enable from the ground station) and {INSTALL_NAME} (parameters, "
            "relay and switch wiring, checks) into DIR, created if missing. Copy the script to "
            "the SD card's APM/scripts. A DIR that is a file, or whose folder does not exist, "
            "ends with exit code 2."
        ),
    )
    p.add_argument("-o", "--output", type=Path, required=True, metavar="DIR", help="output folder")
    p.set_defaults(func=_cmd_vehicle_script)
