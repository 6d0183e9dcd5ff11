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
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from aeroroof.config.models import MissionConfig

__all__ = ["PowerModel", "power_model"]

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
    """

    mass_kg: float
    hover_power_W: float
    rotor_shaft_power_W: float
    pack_current_A: float
    usable_energy_J: float
    full_energy_J: float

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
    """
    rot = mission.sim.rotors
    motor, lipo = rot.motor, rot.lipo
    n = mission.vehicle.rotor_count
    thrust = mission.vehicle.mass_kg * G_M_S2 / n
    omega = math.sqrt(thrust / motor.thrust_coeff_N_s2)
    torque = motor.torque_coeff_N_m_s2 * omega**2
    k = motor.ke_V_s
    i_motor = torque / k + motor.no_load_current_A
    p_rotor = (k * omega + i_motor * motor.winding_resistance_ohm) * i_motor
    soc = np.linspace(reserve_fraction, 1.0, 201)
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
    usable = lipo.capacity_Ah * 3600.0 * (1.0 - reserve_fraction) * v_pack
    return PowerModel(
        mass_kg=mission.vehicle.mass_kg,
        hover_power_W=p_hover,
        rotor_shaft_power_W=torque * omega,
        pack_current_A=current,
        usable_energy_J=usable,
        full_energy_J=full,
    )
