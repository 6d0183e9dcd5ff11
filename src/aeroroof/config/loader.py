"""Loading mission files: YAML in, a validated :class:`MissionConfig` out.

Every problem (missing file, malformed YAML, unknown field, wrong type, value out of range)
becomes a :class:`ConfigError` whose message names the file, the field, the value and what
is allowed, so the CLI can print one line and exit with code 2.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from importlib import resources
from pathlib import Path
from typing import Any

from pydantic import ValidationError

from aeroroof.config.errors import ConfigError
from aeroroof.config.messages import format_validation_error
from aeroroof.config.models import MissionConfig, RoofConfig
from aeroroof.config.reach import flyability_problem
from aeroroof.config.sortie_mission import is_sortie, mission_data_from_sortie
from aeroroof.config.worlds import World, apply_world
from aeroroof.config.yamlsafe import parse_yaml, read_yaml_file

__all__ = [
    "DEFAULT_MISSION_NAME",
    "ConfigError",
    "check_flyable",
    "default_mission_text",
    "format_validation_error",
    "load_mission",
    "mission_from_dict",
    "read_mission_mapping",
]

DEFAULT_MISSION_NAME = "paper_default.yaml"
EMPTY_MISSION_MESSAGE = "empty mission file; omit the argument to use the bundled mission"
"""An empty file is refused rather than read as "all defaults" (the bundled mission)."""


def default_mission_text() -> str:
    """Text of the bundled default mission (the paper's setup)."""
    return resources.files("aeroroof.config.data").joinpath(DEFAULT_MISSION_NAME).read_text()


def _apply_overrides(data: dict[str, Any], slope_deg: float | None) -> dict[str, Any]:
    if slope_deg is None:
        return data
    data = dict(data)
    roof = dict(data.get("roof") or {})
    roof["slope_deg"] = slope_deg
    data["roof"] = roof
    # delta follows alpha unless the file fixes mount_angle_deg: nothing else to change.
    return data


def _check_slope_option(slope_deg: float) -> None:
    try:
        RoofConfig(slope_deg=slope_deg)
    except ValidationError as err:
        msg = err.errors()[0]["msg"].removeprefix("Value error, ")
        raise ConfigError(f"--slope (roof.slope_deg): got {slope_deg!r}: {msg} (deg)") from None


def mission_from_dict(
    data: dict[str, Any],
    source: str = "<mission>",
    slope_deg: float | None = None,
    world: World | str | None = None,
    without: Iterable[str] = (),
    fragments: Mapping[str, Mapping[str, Any]] | None = None,
) -> MissionConfig:
    """Validate a mission given as a mapping, flown in a world.

    Parameters
    ----------
    data : dict
        The mission file's mapping, or a sortie file's (``format: aeroroof-sortie/1``,
        converted by :func:`aeroroof.config.sortie_mission.mission_data_from_sortie`).
    source : str
        Where it came from, for messages.
    slope_deg : float, optional
        Overrides ``roof.slope_deg`` (deg).
    world : World or str, optional
        The world whose fragments are merged under ``data``
        (:func:`aeroroof.config.worlds.apply_world`); None: the one ``data`` names in
        ``sim.world``, else the default world (lab). ``ideal`` merges nothing.
    without : iterable of str
        Error sources of the world left out (``aeroroof budget``).
    fragments : mapping, optional
        Source to fragment, used instead of the world's bundled fragments (synthetic worlds).

    Returns
    -------
    MissionConfig
        The validated mission; ``sim.world`` and ``sim.world_sources`` say what was merged.
    """
    if not isinstance(data, dict):
        raise ConfigError(
            f"{source}: expected a mapping of sections at the top level, got {type(data).__name__}"
        )
    if is_sortie(data):
        if slope_deg is not None:
            raise ConfigError(
                f"--slope: got {slope_deg:g}: {source} is a sortie file, whose planes fix their "
                "slopes; omit --slope"
            )
        data = mission_data_from_sortie(data, source)
    data = apply_world(data, world, without, fragments, source)
    if slope_deg is not None:
        _check_slope_option(slope_deg)
        source = f"{source} with --slope {slope_deg:g}"
    try:
        return MissionConfig.model_validate(_apply_overrides(data, slope_deg))
    except ValidationError as err:
        raise ConfigError(format_validation_error(err, source)) from None


def load_mission(
    path: str | Path | None = None,
    slope_deg: float | None = None,
    world: World | str | None = None,
    without: Iterable[str] = (),
    fragments: Mapping[str, Mapping[str, Any]] | None = None,
) -> MissionConfig:
    """Load and validate a mission file; the bundled default when ``path`` is None.

    Besides the schema, the mission must be flyable (:func:`check_flyable`).

    Parameters
    ----------
    path
        YAML mission file, or None for the bundled paper mission.
    slope_deg
        Optional override of the roof slope alpha (deg); the mount angle follows it when the
        mission leaves ``tool.mount_angle_deg`` unset.
    world
        The world it is flown in (:func:`mission_from_dict`); None: the file's ``sim.world``,
        else the default world (lab). Physics unit tests pin ``ideal``.
    without
        Error sources of the world left out (``aeroroof budget``).
    fragments
        Source to fragment instead of the world's bundled ones (synthetic worlds, tests).
    """
    data, source = read_mission_mapping(path)
    mission = mission_from_dict(data, source, slope_deg, world, without, fragments)
    check_flyable(mission, source if slope_deg is None else f"{source} with --slope {slope_deg:g}")
    return mission


def read_mission_mapping(path: str | Path | None = None) -> tuple[dict[str, Any], str]:
    """Read the raw mapping of a mission file (the bundled one when ``path`` is None).

    Parameters
    ----------
    path : str or Path, optional
        YAML mission file.

    Returns
    -------
    data : dict
        The file's mapping as parsed (with the YAML limits of :mod:`aeroroof.config.yamlsafe`).
    source : str
        The name for messages.

    Raises
    ------
    ConfigError
        A missing, unreadable, empty or malformed file.
    """
    if path is None:
        source = f"<bundled {DEFAULT_MISSION_NAME}>"
        data = parse_yaml(default_mission_text(), source)
    else:
        source = str(path)
        _, data = read_yaml_file(Path(path), "mission")
        if data is None:
            raise ConfigError(f"{source}: {EMPTY_MISSION_MESSAGE}")
    if not isinstance(data, dict):
        raise ConfigError(
            f"{source}: expected a mapping of sections at the top level, got {type(data).__name__}"
        )
    return data, source


def check_flyable(mission: MissionConfig, source: str = "<mission>") -> None:
    """Refuse a valid mission that cannot be flown (:mod:`aeroroof.config.reach`).

    :func:`load_mission` runs it; :func:`mission_from_dict` checks the schema only, so that
    the planner's geometry can be studied on any valid mission.

    Parameters
    ----------
    mission : MissionConfig
        A validated mission.
    source : str
        Where it came from, for the message.

    Raises
    ------
    ConfigError
        Out of range of the take-off point, propellers into the deck at a nail, or a tooltip
        spring too stiff to integrate; the message names the fields and the limit.
    """
    problem = flyability_problem(mission)
    if problem is not None:
        raise ConfigError(f"{source}: {problem}")
