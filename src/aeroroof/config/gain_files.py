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

__all__ = ["read_gain_set"]

TUNED_ON_KEY = "tuned_on"
"""The one key of a gain file that is not a parameter (:data:`aeroroof.sim.gains.TUNED_ON_KEY`)."""


def read_gain_set(name_or_path: str, option: str = "--gains") -> GainsConfig:
    """Load a bundled gain set or a YAML file of ArduPilot (legacy) parameter names.

    Raises
    ------
    ConfigError
        Neither a bundled set nor a readable file, or a value the model refuses.
    """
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
    try:
        return GainsConfig.model_validate({k: v for k, v in data.items() if k != TUNED_ON_KEY})
    except ValidationError as err:
        raise ConfigError(format_validation_error(err, f"{option} {source}")) from None
