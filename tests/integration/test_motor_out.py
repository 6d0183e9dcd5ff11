"""An octocopter that loses one motor still lands: the thrust margin from first principles,
and flights of the reliability mission losing each motor in turn."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.optimize import linprog

from aeroroof.campaign.spec import builtin_campaign, builtin_mission_path
from aeroroof.config import load_mission
from aeroroof.flight.faults import Fault, FaultKind
from aeroroof.flight.simulated import simulate_mission
from aeroroof.sim.frames import GRAVITY_M_S2
from aeroroof.sim.mixer import octo_x_mixer

#: A 1552 prop on a 4114 400 KV motor at full throttle on a full 6S pack: 25-27 N
#: (shared/reference/realism.md sec. 3); the low end.
ROTOR_MAX_THRUST_N = 25.0


def _least_max_thrust(
    out: int, mass_kg: float, arm_m: float, com_V: np.ndarray, kq_kt: float
) -> float:
    """Smallest largest thrust (N) of the 7 remaining rotors that holds a hover: the LP
    min t s.t. sum T = m g, zero roll, pitch and yaw moment about the centre of mass,
    0 <= T_i <= t (the drag torque of a rotor is kq/kt times its thrust)."""
    mix = octo_x_mixer(arm_m)
    keep = [i for i in range(8) if i != out]
    p = mix.p_rotor_V[keep] - com_V  # rotor hubs about the centre of mass (V, FRD)
    spin = mix.spin[keep]
    n = len(keep)
    # variables: T_1..T_7, t; minimise t
    c = np.r_[np.zeros(n), 1.0]
    a_eq = np.vstack([
        np.r_[np.ones(n), 0.0],  # total thrust = weight
        np.r_[p[:, 1], 0.0],  # roll moment of upward thrust at y: zero
        np.r_[p[:, 0], 0.0],  # pitch moment at x: zero
        np.r_[spin * kq_kt, 0.0],  # yaw: the drag torques cancel
    ])  # fmt: skip
    b_eq = np.array([mass_kg * GRAVITY_M_S2, 0.0, 0.0, 0.0])
    a_ub = np.hstack([np.eye(n), -np.ones((n, 1))])
    res = linprog(c, A_ub=a_ub, b_ub=np.zeros(n), A_eq=a_eq, b_eq=b_eq, bounds=(0, None))
    assert res.status == 0, res.message
    return float(res.x[-1])


@pytest.mark.parametrize("motor", range(1, 9))
def test_seven_rotors_can_hold_the_hover_with_margin(motor: int) -> None:
    m = load_mission(world="lab")
    rot = m.sim.rotors.motor
    kq_kt = rot.torque_coeff_N_m_s2 / rot.thrust_coeff_N_s2
    com = np.asarray(m.sim.airframe.com_V_m, float)
    t_max = _least_max_thrust(motor - 1, m.vehicle.mass_kg, m.vehicle.arm_radius_m, com, kq_kt)
    hover = m.vehicle.mass_kg * GRAVITY_M_S2 / 8
    assert t_max > hover  # losing a motor loads the others
    assert t_max < 0.8 * ROTOR_MAX_THRUST_N  # with 20 % left for control


def test_the_reliability_mission_lands_after_losing_any_one_motor() -> None:
    spec = builtin_campaign("reliability")
    mission = load_mission(builtin_mission_path(spec), world="lab", slope_deg=20.0)
    for motor in range(1, 9):
        run = simulate_mission(
            mission,
            seed=2,
            faults=[Fault(FaultKind.MOTOR_LOST, t_s=2.5, motor=motor)],
            truth_telemetry=False,
        )
        inv = run.sim.invariants if run.sim is not None else None
        assert inv is not None
        assert not inv.crashed and inv.strikes == 0, f"motor {motor}: {run.sim.crash}"
        assert inv.landed_safe, f"motor {motor}: {run.result.exit_reason}"
        assert inv.unsafe_fires == 0 and inv.air_shots == 0
