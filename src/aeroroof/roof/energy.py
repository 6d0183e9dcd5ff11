"""Hover power and usable battery energy from the simulator's motor model, first principles.

For the mission's mass m on n rotors (``sim.rotors.motor``, ``sim.rotors.lipo``,
config/sim_rotor.py): each rotor carries ``T = m g / n``, spins at ``omega = sqrt(T / k_T)``
and needs the drag torque ``Q = k_Q omega^2``; the motor draws ``i = Q / K_t + I_0`` at the
terminal voltage ``K_e omega + i R_m`` (R_m lumps the ESC and leads), so one rotor takes
``P_rotor = (K_e omega + i R_m) i``. The pack supplies ``n P_rotor`` plus the avionics at the
pack's mean open-circuit voltage ``V``, with ``I^2 (R_pack + R_wiring)`` lost inside it. The
usable energy is ``capacity V (1 - reserve)`` with ``V`` the cells' mean open-circuit voltage
over the charge used. Nailing flights are slow (<= 0.5 m/s), so the hover power is the
flight's power (a documented approximation: the power of the climbs is not counted apart).

The battery is the world's (``sim.rotors.model``): ``motor`` (the lab and outdoor worlds) is
the LiPo above, its charge counted in coulombs (sim/rotor.py), so a sortie may hover
``capacity (f0 - reserve) / I``; ``curve`` (the ideal world) is the energy battery of
``sim.battery`` (config/sim.py, sim/environment.py): its fraction falls by
``dt / hover_endurance_s`` at hover thrust, so a sortie may hover
``hover_endurance_s (f0 - reserve)`` (576 s of the default 720 s to a 20 % reserve), the
hover power above only pricing its energy. ``f0`` is ``sim.battery.initial_fraction``, the
charge at take-off in both models.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from aeroroof.config.errors import ConfigError
from aeroroof.config.models import MissionConfig
from aeroroof.config.sim_rotor import RotorModel

__all__ = ["PowerModel", "endurance_warning", "power_model"]

G_M_S2 = 9.80665
"""Standard gravity (m/s^2)."""


@dataclass(frozen=True)
class PowerModel:
    """Hover power and the energy a sortie may spend.

    Attributes
    ----------
    mass_kg : float
        Flying mass (kg).
    hover_power_W : float
        Electrical power drawn from the pack in hover (W), pack losses included.
    rotor_shaft_power_W : float
        Mechanical power of one rotor in hover (W), ``Q omega``.
    pack_current_A : float
        Pack current in hover (A).
    usable_energy_J : float
        Energy a sortie may spend, the reserve kept (J).
    full_energy_J : float
        Energy from full to empty (J).
    world : str
        The world whose battery this is (``sim.world``).
    battery : str
        ``lipo`` (``sim.rotors.model: motor``) or ``energy`` (``curve``, the ideal world's).
    reserve_fraction : float
        The charge kept (-).
    """

    mass_kg: float
    hover_power_W: float
    rotor_shaft_power_W: float
    pack_current_A: float
    usable_energy_J: float
    full_energy_J: float
    world: str = ""
    battery: str = "lipo"
    reserve_fraction: float = 0.0

    @property
    def endurance_s(self) -> float:
        """Hover time on the usable energy (s)."""
        return self.usable_energy_J / self.hover_power_W


def power_model(mission: MissionConfig, reserve_fraction: float) -> PowerModel:
    """Hover power and usable energy at the mission's mass (module docstring).

    Parameters
    ----------
    mission : MissionConfig
        The mission (vehicle mass and rotor count, ``sim.rotors`` motor and pack).
    reserve_fraction : float
        Fraction of the full energy kept in reserve (-).

    Returns
    -------
    PowerModel
        The figures.

    Raises
    ------
    ConfigError
        When the charge at take-off (``sim.battery.initial_fraction``) is not above the reserve.
    """
    f0 = mission.sim.battery.initial_fraction
    if f0 <= reserve_fraction:
        raise ConfigError(
            f"sim.battery.initial_fraction: got {f0:g}: a sortie needs a charge above the "
            f"reserve {reserve_fraction:g}"
        )
    rot = mission.sim.rotors
    motor, lipo = rot.motor, rot.lipo
    n = mission.vehicle.rotor_count
    thrust = mission.vehicle.mass_kg * G_M_S2 / n
    omega = math.sqrt(thrust / motor.thrust_coeff_N_s2)
    torque = motor.torque_coeff_N_m_s2 * omega**2
    k = motor.ke_V_s
    i_motor = torque / k + motor.no_load_current_A
    p_rotor = (k * omega + i_motor * motor.winding_resistance_ohm) * i_motor
    soc = np.linspace(reserve_fraction, f0, 201)
    ocv = np.interp(soc, np.linspace(0.0, 1.0, len(lipo.cell_ocv_V)), lipo.cell_ocv_V)
    v_pack = lipo.cells * float(np.mean(ocv))
    v_full = lipo.cells * float(
        np.mean(np.interp(np.linspace(0, 1, 201), np.linspace(0, 1, 21), lipo.cell_ocv_V))
    )
    p_load = n * p_rotor + lipo.avionics_current_A * v_pack
    # Solve P_load = (V - I R) I for the pack current; the smaller root is the physical one.
    r = lipo.pack_resistance_ohm + lipo.wiring_resistance_ohm
    current = (
        (v_pack - math.sqrt(v_pack**2 - 4 * r * p_load)) / (2 * r) if r > 0 else p_load / v_pack
    )
    p_hover = v_pack * current
    full = lipo.capacity_Ah * 3600.0 * v_full
    usable = lipo.capacity_Ah * 3600.0 * (f0 - reserve_fraction) * v_pack
    battery = "lipo"
    if rot.model is RotorModel.CURVE:  # the energy battery (module docstring)
        battery = "energy"
        full = p_hover * mission.sim.battery.hover_endurance_s
        usable = full * (f0 - reserve_fraction)
    return PowerModel(
        mass_kg=mission.vehicle.mass_kg,
        hover_power_W=p_hover,
        rotor_shaft_power_W=torque * omega,
        pack_current_A=current,
        usable_energy_J=usable,
        full_energy_J=full,
        world=str(mission.sim.world),
        battery=battery,
        reserve_fraction=reserve_fraction,
    )


def endurance_warning(mission: MissionConfig, planned_s: float, reserve_fraction: float) -> str:
    """Return a warning when a planned flight outlasts the world's usable battery, else "".

    Parameters
    ----------
    mission : MissionConfig
        The mission in its world (its battery model and charge at take-off).
    planned_s : float
        The plan's duration, take-off to touchdown (s).
    reserve_fraction : float
        Charge below which the flight stops (the executive's ``min_battery_fraction``).

    Returns
    -------
    str
        One line naming both times, or "" when the flight fits.
    """
    pm = power_model(mission, reserve_fraction)
    if planned_s <= pm.endurance_s:
        return ""
    return (
        f"the plan lasts {planned_s:.0f} s, more than the {pm.endurance_s:.0f} s the "
        f"{pm.world} world's {pm.battery} battery allows to the {reserve_fraction:.0%} reserve: "
        f"the flight will stop for low battery (plan the roof for this world: "
        f"aeroroof roof plan --world {pm.world})"
    )
