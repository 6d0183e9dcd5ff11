"""The replay's optional dependencies (extras ``replay`` and ``rrd``), checked in one place.

A command that needs one calls :func:`require` before importing it, so a missing package ends
in one message naming the extra to install (exit code 2), not in a traceback.
"""

from __future__ import annotations

import importlib
from types import ModuleType

from aeroroof.config.errors import ConfigError

__all__ = ["ExtraMissingError", "require"]


class ExtraMissingError(ConfigError):
    """A package of an optional extra is not installed."""


def require(module: str, extra: str, what: str) -> ModuleType:
    """Import ``module`` or raise :class:`ExtraMissingError` naming ``extra``.

    Parameters
    ----------
    module : str
        Top-level module name (``"av"``, ``"rerun"``).
    extra : str
        The aeroroof extra that installs it.
    what : str
        What needs it, for the message (``"--rrd"``).

    Returns
    -------
    ModuleType
        The imported module.
    """
    try:
        return importlib.import_module(module)
    except ModuleNotFoundError as err:
        if err.name is None or err.name.partition(".")[0] != module:
            raise
        raise ExtraMissingError(
            f"{what} needs the {module!r} package (not installed); install it with: "
            f"pip install 'aeroroof[{extra}]'"
        ) from None
