"""``--localisation`` of ``aeroroof sitl`` and ``aeroroof fly`` (issue 16, item 3).

The camera modes over MAVLink: the vehicle runs the companion's camera node and sends fixes
(:mod:`aeroroof.mavlink.vehicle.camera_node`, :mod:`aeroroof.vision.fix_link`); the ground
re-aims from them (:mod:`aeroroof.mavlink.ground.camera_fixes`).
"""

from __future__ import annotations

import argparse

from aeroroof.cliargs import LOCALISATION_HELP, localisation_mode

__all__ = ["add_fly_localisation_arg", "add_sitl_localisation_arg"]


def add_sitl_localisation_arg(p: argparse.ArgumentParser) -> None:
    """Add ``sitl --localisation MODE``."""
    p.add_argument(
        "--localisation", type=localisation_mode, metavar="MODE",
        help=f"{LOCALISATION_HELP}; vision and both (--vehicle sim only) run the companion's "
        "camera node on the vehicle: frames rendered from the true pose, detected there, and "
        "each fix sent as a DEBUG_FLOAT_ARRAY (aeroroof.vision.fix_link) while the ground asks "
        "(IMAGE_START_CAPTURE); vision also makes the vehicle's estimate GNSS-grade "
        "(default: the mission's sim.localisation.mode, mocap)",
    )  # fmt: skip


def add_fly_localisation_arg(p: argparse.ArgumentParser) -> None:
    """Add ``fly --localisation MODE``."""
    p.add_argument(
        "--localisation", type=localisation_mode, metavar="MODE",
        help=f"{LOCALISATION_HELP}. With vision or both the vehicle's camera node (the "
        "companion computer; `aeroroof sitl --localisation`) sends its fixes over the link "
        "(aeroroof.vision.fix_link), the executive re-aims from them as `simulate` does and "
        "never presses without a fresh one; before arming the camera must answer with 8 fixes, "
        "the last 6 at half its rate or more, else exit code 2; with vision the mocap check is "
        "skipped (the vehicle's EKF is its own). The fixes' counts go to camera_fixes.json. "
        "Sorties refuse vision and both (default: the mission's sim.localisation.mode, mocap)",
    )  # fmt: skip
