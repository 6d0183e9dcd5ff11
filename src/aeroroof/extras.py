"""Optional parts of aeroroof and the extras that install them.

The core (mission files, planning, flying over MAVLink, analysing logs, reports) needs neither
MuJoCo nor numba. The simulator, and so every command that flies it (``simulate``, ``demo``,
``campaign``, ``sitl`` with the simulated vehicle, ``physics-server``), is the ``sim`` extra.
:func:`require_simulator` is the one check for it: a command that needs the simulator calls it
before importing :mod:`aeroroof.sim`, and a missing simulator ends in one message that says
what to install, not in a traceback.
"""

from __future__ import annotations

import importlib

from aeroroof.config.loader import ConfigError

__all__ = ["SIM_INSTALL", "SIM_MODULES", "SimulatorNotInstalledError", "require_simulator"]

SIM_MODULES = ("mujoco", "numba", "llvmlite")
"""Top-level modules the simulator imports that the core does not (the ``sim`` extra)."""
SIM_INSTALL = "pip install 'aeroroof[sim]'"
"""The command that installs the simulator."""


class SimulatorNotInstalledError(ConfigError):
    """The simulator's dependencies (the ``sim`` extra) are not installed."""


def require_simulator() -> None:
    """Import the simulator's dependencies, or say which extra installs them.

    Raises
    ------
    SimulatorNotInstalledError
        When one of :data:`SIM_MODULES` is not installed. A module that is installed but fails
        to import (a broken installation, a missing shared library) raises its own error.
    """
    for name in SIM_MODULES:
        try:
            importlib.import_module(name)
        except ModuleNotFoundError as err:
            if err.name is None or err.name.partition(".")[0] != name:
                raise
            raise SimulatorNotInstalledError(
                f"the simulator is not installed (no module named {name!r}); "
                f"install it with: {SIM_INSTALL}"
            ) from None
