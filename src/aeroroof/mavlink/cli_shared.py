"""Argument helpers shared by the MAVLink subcommands.

Used by :mod:`aeroroof.mavlink.cli` and :mod:`aeroroof.mavlink.physics_cli`: the mission
argument, the signing key, signal handling.
"""

from __future__ import annotations

import argparse
import signal
import threading
from pathlib import Path
from typing import Any

from aeroroof.cliargs import finite_float

__all__ = ["MAX_PORT", "mission_args", "signing_key", "stop_on_signals"]

MAX_PORT = 65535
"""Largest UDP/TCP port number."""


def mission_args(p: argparse.ArgumentParser) -> None:
    """Add the optional mission file and ``--slope`` to ``p``."""
    p.add_argument(
        "mission", nargs="?", type=Path,
        help="mission YAML (default: bundled; an empty file is an error)",
    )  # fmt: skip
    p.add_argument(
        "--slope", type=finite_float, metavar="DEG", help="override the roof slope (deg)"
    )


def signing_key(path: Path | None) -> Any:
    """Return the MAVLink2 signing key read from ``path`` (None without a path)."""
    if path is None:
        return None
    from aeroroof.mavlink.link.signing import load_signing_key

    return load_signing_key(path)


def stop_on_signals(stop: Any) -> None:
    """Call ``stop()`` on SIGINT and SIGTERM (only from the main thread, where Python allows it)."""
    if threading.current_thread() is not threading.main_thread():
        return
    for sig in (signal.SIGINT, signal.SIGTERM):
        signal.signal(sig, lambda _s, _f: stop())
