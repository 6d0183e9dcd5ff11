"""Wind conditions by name or by numbers: the ``--wind`` option and campaign ``matrix.wind``.

A spec is a preset (:class:`WindPreset`) or ``SPEED_M_S[,FROM_DEG[,TURB_M_S]]``: a mean wind
of SPEED m/s blowing from FROM_DEG (clockwise from north, as weather reports give it) with a
turbulence intensity of TURB m/s (1 sigma). :func:`parse_wind` turns either into a
:class:`~aeroroof.config.sim.WindConfig`.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from enum import StrEnum

from aeroroof.config.loader import ConfigError
from aeroroof.config.sim import WindConfig

__all__ = ["WIND_PRESETS", "WindPreset", "parse_wind"]


class WindPreset(StrEnum):
    """Named wind conditions; the values are what ``--wind`` and campaign files spell."""

    CALM = "calm"
    """No mean wind and no turbulence."""
    WINDY = "windy"
    """Outdoor netted facility on a breezy day: 2.5 m/s from the north-west, gusty."""


WIND_PRESETS: Mapping[WindPreset, WindConfig] = {
    WindPreset.CALM: WindConfig(),
    WindPreset.WINDY: WindConfig(
        mean_G_m_s=[-2.5 * math.cos(math.radians(315.0)), -2.5 * math.sin(math.radians(315.0)), 0],
        turbulence_std_m_s=0.7,
    ),
}
"""The wind of each preset (a str spec such as ``"windy"`` looks up the same entry)."""

_FROM_TO_DEG = 180.0
"""The air moves towards the direction opposite to where it comes from (deg)."""


def parse_wind(spec: str | None) -> WindConfig:
    """Parse a ``--wind`` spec into a wind.

    Parameters
    ----------
    spec
        A :class:`WindPreset` value (``calm``, ``windy``), or ``SPEED_M_S[,FROM_DEG[,TURB_M_S]]``
        with SPEED >= 0 and TURB >= 0 (FROM_DEG defaults to 0, north; TURB to 0). None is calm.

    Returns
    -------
    WindConfig
        Mean wind in G, NED (m/s) and turbulence intensity.

    Raises
    ------
    ConfigError
        When ``spec`` is neither a preset nor valid numbers; the message names the spec.
    """
    if spec is None:
        return WIND_PRESETS[WindPreset.CALM]
    if spec in WIND_PRESETS:
        return WIND_PRESETS[WindPreset(spec)]
    parts = spec.split(",")
    try:
        nums = [float(p) for p in parts]
    except ValueError:
        nums = []
    if not 1 <= len(nums) <= 3 or nums[0] < 0 or (len(nums) == 3 and nums[2] < 0):
        presets = "', '".join(WindPreset)
        raise ConfigError(
            f"--wind: got {spec!r}: expected '{presets}' or SPEED_M_S[,FROM_DEG[,TURB_M_S]] "
            "with SPEED >= 0 and TURB >= 0"
        )
    speed, from_deg = nums[0], (nums[1] if len(nums) > 1 else 0.0)
    turb = nums[2] if len(nums) > 2 else 0.0
    to = math.radians(from_deg + _FROM_TO_DEG)
    return WindConfig(
        mean_G_m_s=[speed * math.cos(to), speed * math.sin(to), 0.0], turbulence_std_m_s=turb
    )
