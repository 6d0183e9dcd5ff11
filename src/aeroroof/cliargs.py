"""Checked ``type=`` converters for command-line options, and the output-directory option.

argparse reports a converter's ``ArgumentTypeError`` as ``argument --name: <message>`` with
exit code 2, so every option's error names the option, the value and what is allowed.
"""

from __future__ import annotations

import argparse
import math
from typing import TYPE_CHECKING

from aeroroof.config.sim_localisation import LocalisationMode
from aeroroof.config.worlds import DEFAULT_WORLD, World, not_a_world

if TYPE_CHECKING:
    from aeroroof.config.models import MissionConfig

__all__ = [
    "WORLD_HELP",
    "add_overwrite_arg",
    "add_world_arg",
    "finite_float",
    "nonnegative_float",
    "nonnegative_int",
    "positive_float",
    "world_name",
    "localisation_mode",
    "LOCALISATION_HELP",
    "add_localisation_arg",
    "with_localisation",
]


ECHO_CHARS = 200
"""An option's value is echoed in an error message up to this many characters."""


def _echo(text: str) -> str:
    return repr(text if len(text) <= ECHO_CHARS else text[:ECHO_CHARS] + "...")


def _number(text: str) -> float:
    try:
        x = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"got {_echo(text)}: expected a number") from None
    if not math.isfinite(x):
        raise argparse.ArgumentTypeError(f"got {_echo(text)}: expected a finite number")
    return x


def finite_float(text: str) -> float:
    """Parse a finite number (no NaN, no infinity).

    Parameters
    ----------
    text : str
        The option's value.

    Returns
    -------
    float
        The number.

    Raises
    ------
    argparse.ArgumentTypeError
        Not a number, or not finite.
    """
    return _number(text)


def positive_float(text: str) -> float:
    """Parse a finite number > 0 (rates, speed-ups, time-outs).

    Parameters
    ----------
    text : str
        The option's value.

    Returns
    -------
    float
        The number.

    Raises
    ------
    argparse.ArgumentTypeError
        Not a finite number, or not positive.
    """
    x = _number(text)
    if x <= 0.0:
        raise argparse.ArgumentTypeError(f"got {_echo(text)}: must be positive")
    return x


def nonnegative_float(text: str) -> float:
    """Parse a finite number >= 0 (altitudes, durations).

    Parameters
    ----------
    text : str
        The option's value.

    Returns
    -------
    float
        The number.

    Raises
    ------
    argparse.ArgumentTypeError
        Not a finite number, or negative.
    """
    x = _number(text)
    if x < 0.0:
        raise argparse.ArgumentTypeError(f"got {_echo(text)}: must be >= 0")
    return x


def nonnegative_int(text: str) -> int:
    """Parse a whole number >= 0 (seeds).

    Parameters
    ----------
    text : str
        The option's value.

    Returns
    -------
    int
        The number.

    Raises
    ------
    argparse.ArgumentTypeError
        Not a whole number, or negative.
    """
    try:
        n = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"got {_echo(text)}: expected a whole number") from None
    if n < 0:
        raise argparse.ArgumentTypeError(f"got {_echo(text)}: must be >= 0")
    return n


def add_overwrite_arg(p: argparse.ArgumentParser) -> None:
    """Add ``--overwrite``: replace an existing non-empty output directory whole.

    Parameters
    ----------
    p : argparse.ArgumentParser
        A command that writes an output directory.
    """
    p.add_argument(
        "--overwrite",
        action="store_true",
        help="replace an existing non-empty output directory (default: refuse it); the new "
        "one is written beside it and swapped in only when complete",
    )


WORLD_HELP = (
    "the world flown in: ideal (the model defaults: exact rotors, sensing and command path, "
    "rigid, calm; kept for physics tests), lab (an indoor motion-capture lab: the default), "
    "outdoor (a netted outdoor facility with light, gusty wind); its fragments "
    "(aeroroof/config/data/worlds/WORLD/*.yaml) go under the mission's sim: section, whose "
    "own values win. A mission that names sim.world (a run's mission.yaml) flies in that world"
)
"""The help of ``--world`` (also quoted by commands that explain it)."""


def world_name(text: str) -> World:
    """Parse a world preset's name (``--world``).

    Parameters
    ----------
    text : str
        The option's value.

    Returns
    -------
    World
        The world.

    Raises
    ------
    argparse.ArgumentTypeError
        Not a world's name; the message lists the allowed names.
    """
    try:
        return World(text)
    except ValueError:
        raise argparse.ArgumentTypeError(not_a_world(text)) from None


def add_world_arg(p: argparse.ArgumentParser) -> None:
    """Add ``--world WORLD`` (default None: the mission's ``sim.world``, else lab).

    Parameters
    ----------
    p : argparse.ArgumentParser
        A command that flies the simulator.
    """
    p.add_argument(
        "--world",
        type=world_name,
        metavar="WORLD",
        help=f"{WORLD_HELP} (default: {DEFAULT_WORLD.value})",
    )


LOCALISATION_HELP = (
    "what localises the final approach: mocap (default: the motion-capture estimate, today's "
    "flight), vision (a GNSS-grade estimate and the onboard camera's fixes of the shingle) or "
    "both (mocap estimate, nail points updated from the camera)"
)
"""Help text of ``--localisation``."""


def localisation_mode(text: str) -> LocalisationMode:
    """Parse ``--localisation`` (mocap, vision, both).

    Parameters
    ----------
    text : str
        The option's value.

    Returns
    -------
    LocalisationMode
        The mode.

    Raises
    ------
    argparse.ArgumentTypeError
        Not a mode.
    """
    try:
        return LocalisationMode(text)
    except ValueError:
        allowed = ", ".join(m.value for m in LocalisationMode)
        raise argparse.ArgumentTypeError(f"got {_echo(text)}: expected one of {allowed}") from None


def add_localisation_arg(p: argparse.ArgumentParser) -> None:
    """Add ``--localisation MODE`` (default None: the mission's ``sim.localisation.mode``).

    Parameters
    ----------
    p : argparse.ArgumentParser
        A command that flies.
    """
    p.add_argument(
        "--localisation", type=localisation_mode, metavar="MODE",
        help=f"{LOCALISATION_HELP} (default: the mission's sim.localisation.mode, mocap)",
    )  # fmt: skip


def with_localisation(mission: MissionConfig, mode: LocalisationMode | str | None) -> MissionConfig:
    """Return ``mission`` flying ``mode`` (itself when None).

    Parameters
    ----------
    mission : MissionConfig
        The loaded mission.
    mode : LocalisationMode or None
        ``--localisation``'s value.

    Returns
    -------
    MissionConfig
    """
    if mode is None:
        return mission
    if mission.targets is not None:
        from aeroroof.config.errors import ConfigError
        from aeroroof.config.models import check_sortie_localisation

        try:
            check_sortie_localisation(LocalisationMode(mode).value, "--localisation")
        except ValueError as e:
            raise ConfigError(str(e)) from None
    loc = mission.sim.localisation.model_copy(update={"mode": LocalisationMode(mode)})
    return mission.model_copy(update={"sim": mission.sim.model_copy(update={"localisation": loc})})
