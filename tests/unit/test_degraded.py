"""Loss of thrust authority (issue 12, item 6): the sink monitor and the way away from the roof.

References independent of the code: the way out is horizontal, so its height equals the start's
and its distance from the deck's plane grows by exactly ``d sin(alpha)`` (the plane's normal has
a horizontal share sin(alpha)); the rotor discs' clearance (the believed deck's exact
disc-to-deck distance) must grow with it. The physics side: with one rotor of eight gone, the
six that form three opposite pairs balance roll and pitch by symmetry, and at full throttle
they alone lift more than the weight; computed from the motor and pack constants (the motor's
steady state, K_e omega = d V - R_m i, and the pack's sag), not from the simulator's step.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from aeroroof.config.loader import load_mission
from aeroroof.config.sim_rotor import LipoConfig, MotorConfig
from aeroroof.executive.config import ExecutiveConfig
from aeroroof.executive.degraded import MIN_HORIZONTAL_NORMAL, SinkMonitor, away_target
from aeroroof.executive.guards import BelievedDeck
from aeroroof.executive.states import MissionState, Reason
from aeroroof.geometry.rotations import matrix_from_euler_zyx
from aeroroof.interfaces import FlightMode, Setpoint, VehicleState
from aeroroof.sim.gains import load_gains
from aeroroof.sim.mixer import OCTO_X_TABLE

S = MissionState
R_PROP = 0.19
ARM = 0.5225


def deck_at(alpha: float, yaw: float) -> BelievedDeck:
    """A 2 m x 3 m deck at G's origin, sloped by ``alpha``, its eave turned by ``yaw``."""
    R_R2G = matrix_from_euler_zyx(yaw, alpha, 0.0)
    ang = np.radians(22.5 + 45.0 * np.arange(8))
    hubs = np.stack([ARM * np.cos(ang), ARM * np.sin(ang), np.zeros(8)], axis=1)
    return BelievedDeck(R_R2G.T.copy(), np.zeros(3), 2.0, 3.0, hubs, R_PROP)


@pytest.mark.parametrize("alpha_deg", [15.0, 30.0, 45.0])
@pytest.mark.parametrize("yaw_deg", [0.0, 40.0, -120.0])
def test_the_way_out_is_level_and_gains_d_sin_alpha_of_clearance(alpha_deg, yaw_deg) -> None:
    a, y = math.radians(alpha_deg), math.radians(yaw_deg)
    deck = deck_at(a, y)
    n_G = deck.R_G2R.T @ np.array([0.0, 0.0, 1.0])  # z_R in G, into the roof
    d = 1.2
    for p_R in ([0.3, 1.5, -0.35], [1.0, 0.8, -0.5], [-0.2, 1.0, -0.4]):
        p_G = deck.R_G2R.T @ np.array(p_R)
        target = away_target(p_G, n_G, d)
        assert target is not None
        assert target[2] == pytest.approx(p_G[2], abs=1e-12)  # no climb asked
        assert np.hypot(*(target[:2] - p_G[:2])) == pytest.approx(d, abs=1e-12)
        gained = deck.to_R(p_G)[2] - deck.to_R(target)[2]  # z_R falls: further out
        assert gained == pytest.approx(d * math.sin(a), abs=1e-9)
        # a level vehicle's discs: the clearance grows (by at least the plane distance when
        # the nearest disc point stays over the deck; never less than it started)
        R = matrix_from_euler_zyx(y, 0.0, 0.0)
        assert deck.disc_clearance(target, R) > deck.disc_clearance(p_G, R) + 0.1


def test_a_flat_roof_has_no_horizontal_way_out() -> None:
    deck = deck_at(math.radians(5.0), 0.0)
    n_G = deck.R_G2R.T @ np.array([0.0, 0.0, 1.0])
    assert math.hypot(n_G[0], n_G[1]) < MIN_HORIZONTAL_NORMAL
    assert away_target(np.array([1.0, 1.0, -1.0]), n_G, 1.0) is None


def _est(t: float, z: float, vz: float) -> VehicleState:
    return VehicleState(
        t=t,
        p_G=np.array([0.0, 0.0, z]),
        v_G=np.array([0.0, 0.0, vz]),
        euler=np.zeros(3),
        omega_V=np.zeros(3),
        armed=True,
        landed=False,
        position_healthy=True,
        battery_fraction=0.8,
        mode=FlightMode.GUIDED,
    )


def _sp(z: float, vz: float = 0.0) -> Setpoint:
    return Setpoint(np.array([0.0, 0.0, z]), np.array([0.0, 0.0, vz]), np.zeros(3), 0.0)


def _run(state: MissionState, sink: float, low: float, ticks: int, sp_vz: float = 0.0):
    c = ExecutiveConfig()
    mon = SinkMonitor(c)
    out = []
    for k in range(ticks):
        t = k * c.dt
        out.append(mon.check(state, t, _est(t, -1.0 + low, sp_vz + sink), _sp(-1.0, sp_vz)))
    return c, out


def test_a_lasting_sink_below_the_setpoint_is_lost_authority() -> None:
    c = ExecutiveConfig()
    n = math.ceil(c.degraded_persist_s / c.dt) + 2
    _, out = _run(S.TRANSFER, c.degraded_sink_m_s + 0.05, c.degraded_low_m + 0.02, n)
    first = next(k for k, f in enumerate(out) if f is not None)
    assert out[first].reason is Reason.LOST_AUTHORITY
    # not before the persistence time has passed
    assert first * c.dt >= c.degraded_persist_s - 1e-9
    assert (first - 1) * c.dt < c.degraded_persist_s + c.dt


@pytest.mark.parametrize(
    ("state", "sink", "low"),
    [
        (S.TRANSFER, 0.10, 0.2),  # sinking slower than the limit
        (S.TRANSFER, 0.40, 0.02),  # fast, but not below the setpoint by the limit
        (S.CONTACT, 0.40, 0.2),  # pressed: the deck pushes back
        (S.TAKEOFF, 0.40, 0.2),  # leaving the ground
        (S.ABORT_RETRACT, 0.40, 0.2),  # already the way out
        (S.RETRACT, 0.40, 0.2),  # after a press the wound-down integrator sags
    ],
)
def test_no_lost_authority_outside_its_conditions(state, sink, low) -> None:
    _, out = _run(state, sink, low, 100)
    assert all(f is None for f in out)


def test_a_planned_descent_is_not_a_sink() -> None:
    # the setpoint descends at 0.5 m/s and the vehicle follows it: relative sink 0
    _, out = _run(S.APPROACH, 0.0, 0.2, 100, sp_vz=0.5)
    assert all(f is None for f in out)


def test_the_monitor_can_be_switched_off() -> None:
    c = ExecutiveConfig(degraded_monitor=False)
    mon = SinkMonitor(c)
    assert all(
        mon.check(S.TRANSFER, k * c.dt, _est(k * c.dt, -0.5, 1.0), _sp(-1.0)) is None
        for k in range(100)
    )


def _full_throttle_rotor_thrust(n_running: int, cell_v: float) -> float:
    """Steady thrust (N) of each of ``n_running`` rotors at MOT_SPIN_MAX on the sagging pack."""
    mc, lc = MotorConfig(), LipoConfig()
    ke = 60.0 / (2.0 * math.pi * mc.kv_rpm_per_V)
    u = load_gains("set2").MOT_SPIN_MAX
    duty = (u - mc.esc_duty_zero) / (mc.esc_duty_full - mc.esc_duty_zero)
    voc = cell_v * lc.cells
    r_pack = lc.pack_resistance_ohm + lc.wiring_resistance_ohm
    v = voc
    for _ in range(100):  # fixed point of the pack voltage under the rotors' current
        # steady state: K_e i = k_Q w^2 + K_e I_0 and i = (d V - K_e w) / R_m
        a = mc.winding_resistance_ohm * mc.torque_coeff_N_m_s2 / ke
        c = duty * v - mc.winding_resistance_ohm * mc.no_load_current_A
        w = (-ke + math.sqrt(ke * ke + 4.0 * a * c)) / (2.0 * a)
        i = (duty * v - ke * w) / mc.winding_resistance_ohm
        v = voc - r_pack * (n_running * duty * i + lc.avionics_current_A)
    return mc.thrust_coeff_N_s2 * w * w


@pytest.mark.parametrize(("cell_v", "min_ratio"), [(4.2, 1.6), (3.73, 1.3)])
def test_one_motor_lost_leaves_more_thrust_than_the_weight(cell_v: float, min_ratio: float) -> None:
    # full pack, and the 15 % charge of the low-battery fault (3.73 V per cell rested)
    weight = load_mission(world="lab").vehicle.mass_kg * 9.80665
    angles = {num: math.radians(a) for num, a, _ in OCTO_X_TABLE}
    spins = {num: s for num, _, s in OCTO_X_TABLE}
    for lost in angles:
        partner = min(angles, key=lambda k: abs(math.cos(angles[k] - angles[lost]) + 1.0))
        assert spins[partner] == spins[lost]  # opposite rotors turn the same way (octo X)
        six = [k for k in angles if k not in (lost, partner)]
        # the remaining six are three opposite pairs: equal thrusts cancel roll and pitch
        moment = sum(np.array([math.cos(angles[k]), math.sin(angles[k])]) for k in six)
        assert np.allclose(moment, 0.0, atol=1e-12)
        t_each = _full_throttle_rotor_thrust(8, cell_v)  # the most sag: as if eight drew
        assert 6 * t_each / weight > min_ratio
