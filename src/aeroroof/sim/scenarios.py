"""Scripted test scenarios: the first nail approach recorded tick by tick, and the static
force balance of the vehicle pressing on the roof (used by tests and tuning)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from aeroroof.config import load_mission
from aeroroof.config.models import MissionConfig
from aeroroof.geometry.rotations import matrix_from_euler_zyx
from aeroroof.guidance.plan import MissionPlan, plan_mission
from aeroroof.sim.flight import plan_setpoints
from aeroroof.sim.frames import GRAVITY_M_S2
from aeroroof.sim.world import SimWorld

#: The first approach is flown from t = 0 until this long after the planned contact (s).
AFTER_CONTACT_S = 1.4


__all__ = [
    "Approach",
    "mission_at",
    "fly_first_approach",
    "thrust_direction_G",
    "balance_thrust_direction_G",
]


@dataclass
class Approach:
    """Samples of the first nail approach, every tick from 0.5 s before the planned contact.

    Arrays have one row per tick: ``t`` (s), ``compression`` (m), ``switch``, ``in_contact``,
    ``force_R`` (n, 3) tip force on the roof (N, R), ``p_tip_R`` (n, 3) (m), ``euler``
    (n, 3) true (yaw, pitch, roll) (rad), ``omega`` (n, 3) (rad/s, V), ``v`` (n, 3) (m/s, G).
    """

    world: SimWorld
    plan: MissionPlan
    t: np.ndarray
    compression: np.ndarray
    switch: np.ndarray
    in_contact: np.ndarray
    force_R: np.ndarray
    p_tip_R: np.ndarray
    euler: np.ndarray
    omega: np.ndarray
    v: np.ndarray


def mission_at(slope_deg: float, **sections: dict[str, Any]) -> MissionConfig:
    """The bundled mission at a slope, with section overrides merged one level deep."""
    m = load_mission(slope_deg=slope_deg)
    if not sections:
        return m
    data = m.model_dump()
    for name, values in sections.items():
        merged = dict(data[name])
        for k, v in values.items():
            merged[k] = {**merged[k], **v} if isinstance(merged.get(k), dict) else v
        data[name] = merged
    return MissionConfig.model_validate(data)


def fly_first_approach(
    mission: MissionConfig,
    gains: str = "set2",
    seed: int = 3,
    physics_hz: float | None = None,
    relay: bool = True,
) -> Approach:
    """Follow the plan to AFTER_CONTACT_S past the first planned contact; the relay is
    closed in the first nail window unless ``relay`` is False."""
    plan = plan_mission(mission)
    win = plan.windows[0]
    world = SimWorld(mission, seed=seed, gains=gains, physics_hz=physics_hz)
    sps = plan_setpoints(plan, world.ctrl_hz, win.t_contact + AFTER_CONTACT_S)
    assert world.arm()
    rows: list[tuple[Any, ...]] = []
    t_rec = win.t_contact - 0.5
    for k in range(sps.shape[0]):
        t = k / world.ctrl_hz
        if relay:
            world.set_relay(win.t_open <= t <= win.t_close, 1)
        world.step_array(sps[k])
        if world.t >= t_rec:
            st = world.true_state()
            rows.append(
                (
                    world.t,
                    world.tip_compression_m,
                    world.switch_pressed,
                    world.tip_in_contact,
                    world.tip_force_R,
                    world.p_tip_R,
                    st.euler,
                    st.omega_V,
                    st.v_G,
                )
            )
    cols = list(zip(*rows, strict=True))
    return Approach(world, plan, *(np.array(c) for c in cols))


def thrust_direction_G(world: SimWorld, euler: np.ndarray) -> np.ndarray:
    """Unit direction of the rotors' thrust (upwards, tilted aft) in G for (yaw, pitch, roll)."""
    tilt = np.radians(world.mission.sim.airframe.thrust_axis_tilt_deg)
    t_V = np.array([-np.sin(tilt), 0.0, -np.cos(tilt)])
    return matrix_from_euler_zyx(*euler) @ t_V


def balance_thrust_direction_G(world: SimWorld, force_on_roof_R: np.ndarray) -> np.ndarray:
    """Static force balance: thrust direction that cancels gravity and the contact force."""
    R_R2G = world.R_R2G
    f_contact_on_vehicle_G = -(R_R2G @ force_on_roof_R)
    weight_G = np.array([0.0, 0.0, world.mission.vehicle.mass_kg * GRAVITY_M_S2])
    thrust = -(weight_G + f_contact_on_vehicle_G)
    return thrust / np.linalg.norm(thrust)
