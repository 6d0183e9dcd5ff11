"""Gain-set files read without the simulator: for ``params``, ``preflight`` and ``fly --gains``.

:func:`aeroroof.sim.gains.load_gains` reads the same files, but importing it imports the
simulator package (MuJoCo, numba), which a companion computer running ``aeroroof fly`` or
``aeroroof params`` does not have (the core install). This reader takes the bundled sets from
the package's files directly (``aeroroof/sim/data/<set>.yaml``, not importing
``aeroroof.sim``) and validates them into the same
:class:`~aeroroof.config.sim_gains.GainsConfig`.
"""

from __future__ import annotations

from importlib import resources
from pathlib import Path

import yaml
from pydantic import ValidationError

from aeroroof.config.errors import ConfigError
from aeroroof.config.loader import format_validation_error
from aeroroof.config.sim import BUNDLED_GAIN_SETS
from aeroroof.config.sim_gains import GainsConfig
from aeroroof.config.yamlsafe import read_yaml_file
from aeroroof.executive.press_config import PressConfig

__all__ = ["NOT_PARAMETERS", "PRESS_KEY", "read_gain_set", "read_press"]

TUNED_ON_KEY = "tuned_on"
"""A key of a gain file that is not a parameter (:data:`aeroroof.sim.gains.TUNED_ON_KEY`)."""
PRESS_KEY = "press"
"""The other non-parameter key: the executive's press settings that go with the gains
(:class:`aeroroof.executive.press_config.PressConfig`, :func:`read_press`)."""
NOT_PARAMETERS = (TUNED_ON_KEY, PRESS_KEY)
"""Keys of a gain file that are not ArduPilot parameters."""


def _read(name_or_path: str, option: str) -> tuple[str, dict]:
    if name_or_path in BUNDLED_GAIN_SETS:
        source = f"<bundled {name_or_path}.yaml>"
        path = resources.files("aeroroof").joinpath("sim", "data", f"{name_or_path}.yaml")
        data = yaml.safe_load(path.read_text()) or {}
    else:
        p = Path(name_or_path)
        if not p.is_file():
            raise ConfigError(
                f"{option}: got {name_or_path[:200]!r}: expected one of {BUNDLED_GAIN_SETS} or a "
                "YAML file"
            )
        source = str(p)
        data = read_yaml_file(p, "gain set")[1] or {}
    if not isinstance(data, dict):
        raise ConfigError(f"{option} {source}: expected a mapping of ArduPilot parameter names")
    return source, data


def read_gain_set(name_or_path: str, option: str = "--gains") -> GainsConfig:
    """Load a bundled gain set or a YAML file of ArduPilot (legacy) parameter names.

    Raises
    ------
    ConfigError
        Neither a bundled set nor a readable file, or a value the model refuses.
    """
    source, data = _read(name_or_path, option)
    try:
        return GainsConfig.model_validate(
            {k: v for k, v in data.items() if k not in NOT_PARAMETERS}
        )
    except ValidationError as err:
        raise ConfigError(format_validation_error(err, f"{option} {source}")) from None


def read_press(name_or_path: str, option: str = "--gains") -> PressConfig | None:
    """Read the press settings a gain set carries (its :data:`PRESS_KEY` entry; None: none).

    Raises
    ------
    ConfigError
        The file cannot be read, or its entry is not a valid press.
    """
    source, data = _read(name_or_path, option)
    if PRESS_KEY not in data:
        return None
    try:
        return PressConfig.model_validate(data[PRESS_KEY])
    except ValidationError as err:
        raise ConfigError(format_validation_error(err, f"{option} {source} {PRESS_KEY}")) from None
