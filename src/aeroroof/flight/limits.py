"""Checks of a simulated flight's conditions that need the gain set (the wind limit)."""

from __future__ import annotations

import math

from aeroroof.config.errors import ConfigError
from aeroroof.config.models import MissionConfig
from aeroroof.config.sim import GainSet, WindConfig
from aeroroof.config.wind import holdable_wind_m_s, peak_wind_m_s
from aeroroof.units import CDEG_PER_DEG

__all__ = ["check_holdable_wind"]


def check_holdable_wind(
    mission: MissionConfig, wind: WindConfig, gains: GainSet | str, name: str = "--wind"
) -> None:
    """Refuse a wind the vehicle cannot hold (:func:`aeroroof.config.wind.holdable_wind_m_s`).

    The peak wind (:func:`aeroroof.config.wind.peak_wind_m_s`: mean plus three turbulence
    sigmas) of ``wind`` and of the mission's own ``sim.wind`` must not exceed the speed at
    which the airframe's drag takes all of the lean the gain set's ANGLE_MAX allows.

    Parameters
    ----------
    mission : MissionConfig
        Mass, airframe and air density.
    wind : WindConfig
        The flight's wind.
    gains : GainSet or str
        The gain set (its ANGLE_MAX), a bundled name or a YAML path.
    name : str
        What gave ``wind``, for the message.

    Raises
    ------
    ConfigError
        The wind is stronger than the vehicle can hold.
    """
    from aeroroof.sim.gains import load_gains

    angle_max_deg = load_gains(str(gains)).ANGLE_MAX / CDEG_PER_DEG
    for what, w in ((name, wind), ("sim.wind of the mission", mission.sim.wind)):
        limit = holdable_wind_m_s(
            mission.vehicle.mass_kg,
            mission.sim.airframe,
            angle_max_deg,
            mission.vehicle.rotor_count,
            w.air_density_kg_m3,
        )
        peak = peak_wind_m_s(w)
        if peak > limit:
            mean = math.hypot(*w.mean_G_m_s)
            raise ConfigError(
                f"{what}: a peak wind of {peak:.4g} m/s (mean {mean:.4g} m/s plus 3 sigma "
                f"turbulence) is more than this vehicle can hold: at most {limit:.3g} m/s, where "
                f"its drag takes all the lean ANGLE_MAX = {angle_max_deg:g} deg allows"
            )
