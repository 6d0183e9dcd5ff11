"""One controller tick of a world as a pure numba function (crazyflow's ``sim/functional.py``).

``tick`` reads the MuJoCo state, runs the estimator, wind, controller, mixer, rotor model
(the thrust curve, or with ``sim.rotors.model: motor`` the omega dynamics, pack and voltage
compensation of :mod:`aeroroof.sim.rotor`), drag, battery, land detector, clearance and
nailgun, and writes MuJoCo's ``ctrl`` (rotor thrust targets, N) and the vehicle's
``xfrc_applied`` row (drag, W; with the motor model also the rotors' reaction torque). The
caller then advances the physics by one tick.

All numba functions use ``cache=True`` (about 7 s to compile once, then loaded from
``__pycache__``). Numba's cache does not see edits to functions called from *other* modules:
after changing one of the ``aeroroof.sim`` numba modules, delete
``src/aeroroof/sim/__pycache__/*.nbi`` and ``*.nbc`` (fresh checkouts and CI are unaffected).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from aeroroof.sim.clearance import prop_clearance
from aeroroof.sim.control import (
    actuator_to_thrust,
    attitude_control,
    mix,
    position_control,
    rate_control,
)
from aeroroof.sim.environment import (
    aero_force,
    battery_step,
    ground_effect_gain,
    rotor_surface_distance_xyz,
    wind_step,
)
from aeroroof.sim.estimator import estimator_step, mocap_lost
from aeroroof.sim.frames import force_mj_from_ned_nb, state_ned_from_mj_nb
from aeroroof.sim.guided_attitude import ATT_OFF, guided_attitude_step, reinit_position_loops
from aeroroof.sim.nailer import nailer_step, recoil_control
from aeroroof.sim.nbmath import matrix_from_quat_nb, rpy_from_quat
from aeroroof.sim.records import ParamsRecord, StateRecord
from aeroroof.sim.rotor import (
    ROTOR_MOTOR,
    rotor_torque_to_xfrc,
    rotors_step,
    voltage_comp_step,
)
from aeroroof.sim.sensing import SENSING_EKF3, sensing_step

__all__ = ["tick", "tick_record"]

#: The land detector clears once the throttle exceeds this fraction of the hover throttle.
LIFTOFF_THROTTLE_RATIO = 0.8


@njit(cache=True, nogil=True)
def _relax(S: StateRecord, rpy: np.ndarray) -> None:
    """Bring the idle controllers' integrators and filters to rest (disarmed or ground idle).

    The attitude target follows the estimate ``rpy`` (3,) (roll, pitch, yaw, rad).
    """
    for k in range(3):
        S.rpy_tgt[k] = rpy[k]
        S.rpy_rate_tgt[k] = 0.0
        S.rate_tgt[k] = 0.0
        S.rate_i[k] = 0.0
        S.rate_ef[k] = 0.0
        S.rate_df[k] = 0.0
        S.rpy_out[k] = 0.0
    for k in range(2):
        S.vxy_i[k] = 0.0
        S.vxy_ef[k] = 0.0
        S.vxy_df[k] = 0.0
    S.accz_i = 0.0
    S.accz_ef = 0.0
    S.throttle = 0.0


@njit(cache=True, nogil=True)
def _land_detector(P: ParamsRecord, S: StateRecord) -> None:
    """Update ``S.landed`` from the throttle and the estimated speed.

    Landed while disarmed, or after ``P.land_trigger`` (s) of low throttle and low speed;
    cleared when the spooled throttle exceeds LIFTOFF_THROTTLE_RATIO of the hover throttle.
    """
    if S.armed == 0:
        S.landed = 1
        S.land_timer = 0.0
        return
    if S.landed == 1:
        if S.spool == 1 and S.throttle > LIFTOFF_THROTTLE_RATIO * S.thr_hover:
            S.landed = 0
            S.land_timer = 0.0
        return
    speed = math.sqrt(S.v_hat[0] ** 2 + S.v_hat[1] ** 2 + S.v_hat[2] ** 2)
    if S.throttle < P.land_thr_ratio * S.thr_hover and speed < P.land_speed_max:
        S.land_timer += P.dt
        if S.land_timer >= P.land_trigger:
            S.landed = 1
    else:
        S.land_timer = 0.0


@njit(cache=True, nogil=True)
def tick_record(
    P: ParamsRecord,
    S: StateRecord,
    qpos: np.ndarray,
    qvel: np.ndarray,
    sp: np.ndarray,
    nz: np.ndarray,
    gusts: np.ndarray,
    losses: np.ndarray,
    ctrl: np.ndarray,
    xfrc: np.ndarray,
) -> bool:
    """Run one controller tick on one world's records.

    Parameters
    ----------
    P : ParamsRecord
        Constants of the world (:data:`aeroroof.sim.records.PARAMS_DTYPE`).
    S : StateRecord
        State of the world (:data:`aeroroof.sim.records.STATE_DTYPE`), advanced one tick.
    qpos, qvel : ndarray
        MuJoCo state (read; W frame, see :mod:`aeroroof.sim.frames`).
    sp : ndarray, shape (10,)
        Setpoint p_G (m), v_G (m/s), a_G (m/s^2) in NED, yaw (rad).
    nz : ndarray, shape (15,)
        This tick's standard normal draws (:data:`aeroroof.sim.records.NOISE_COLUMNS`).
    gusts : ndarray, shape (n, 6)
        Injected gusts, rows ``(t0 (s), duration (s), v_G (3, m/s, G), shape)``.
    losses : ndarray, shape (m, 2)
        Motion-capture loss windows ``(t_start, t_end)`` (s).
    ctrl : ndarray, shape (8,) or (9,)
        MuJoCo actuator controls (written): rotor thrust targets (N), then the nailer's recoil
        force (N) when the model has its actuator.
    xfrc : ndarray, shape (6,)
        The vehicle's ``xfrc_applied`` row (written): drag force in W, no torque.

    Returns
    -------
    bool
        True when the nailgun fires this tick.
    """
    dt = P.dt
    S.t = S.tick * dt
    state_ned_from_mj_nb(qpos, qvel, S.p, S.v, S.q, S.w)
    R = S.scratch33[0]
    matrix_from_quat_nb(S.q, R)
    if P.sn_mode == SENSING_EKF3:  # --- sensing ---
        sensing_step(P, S, nz, losses, R)
    else:
        estimator_step(P, S, nz, not mocap_lost(S.t, losses), R)
    # the controllers see the estimate only
    rpy = S.scratch3[0]
    rpy_from_quat(S.q_hat, rpy)
    wind_step(P, S, nz, gusts)
    if S.armed == 1 and S.spool == 1:
        yaw_cmd = sp[9]
        if S.att_mode != ATT_OFF:  # GUIDED Angle sub-mode (SET_ATTITUDE_TARGET)
            yaw_cmd = guided_attitude_step(P, S, rpy, dt)
        else:
            if S.att_prev != ATT_OFF:
                reinit_position_loops(S)
            if S.tick % P.pos_div == 0:
                position_control(P, S, sp, rpy, dt * P.pos_div)
        attitude_control(P, S, yaw_cmd, rpy, dt)
        rate_control(P, S, dt)
    else:
        _relax(S, rpy)
    S.att_prev = S.att_mode
    motor = P.rotor_model == ROTOR_MOTOR
    if motor and P.vc_on > 0.0:
        voltage_comp_step(P, S)
    mix(P, S)
    total = 0.0
    dn = P.rotor_down_V
    d0 = R[0, 0] * dn[0] + R[0, 1] * dn[1] + R[0, 2] * dn[2]
    d1 = R[1, 0] * dn[0] + R[1, 1] * dn[1] + R[1, 2] * dn[2]
    d2 = R[2, 0] * dn[0] + R[2, 1] * dn[1] + R[2, 2] * dn[2]
    for i in range(P.rotor_V.shape[0]):
        r = P.rotor_V[i]
        c0 = S.p[0] + R[0, 0] * r[0] + R[0, 1] * r[1] + R[0, 2] * r[2]
        c1 = S.p[1] + R[1, 0] * r[0] + R[1, 1] * r[1] + R[1, 2] * r[2]
        c2 = S.p[2] + R[2, 0] * r[0] + R[2, 1] * r[1] + R[2, 2] * r[2]
        h = rotor_surface_distance_xyz(P, c0, c1, c2, d0, d1, d2)
        gain = ground_effect_gain(P, h)
        S.ge_gain[i] = gain
        if not motor:
            thrust = (
                P.t_max
                * gain
                * actuator_to_thrust(S.actuator[i], P.expo_phys, P.u0_phys, P.u1_phys)
            )
            ctrl[i] = thrust
            total += thrust
    if motor:
        total = rotors_step(P, S, ctrl)
    aero_force(P, S, S.f_aero)
    force_mj_from_ned_nb(S.f_aero, xfrc)
    if motor:
        rotor_torque_to_xfrc(P, S, R, xfrc)
    else:
        battery_step(P, S, total)
    _land_detector(P, S)
    S.clearance = prop_clearance(P, S, R)
    if S.clearance < S.min_clearance:
        S.min_clearance = S.clearance
    if S.clearance <= 0.0:
        S.strike = 1
    fired = nailer_step(P, S, max(qpos[P.tool_q], 0.0))
    recoil_control(P, S, ctrl)
    S.tick += 1
    return fired


@njit(cache=True, nogil=True)
def tick(
    params: np.ndarray,
    state: np.ndarray,
    qpos: np.ndarray,
    qvel: np.ndarray,
    sp: np.ndarray,
    noise: np.ndarray,
    row: int,
    gusts: np.ndarray,
    losses: np.ndarray,
    ctrl: np.ndarray,
    xfrc: np.ndarray,
) -> bool:
    """Run :func:`tick_record` on ``params[0]``, ``state[0]`` with noise row ``noise[row]``.

    ``params`` and ``state`` are shape (1,) arrays of :data:`aeroroof.sim.records.PARAMS_DTYPE`
    and ``STATE_DTYPE``; ``noise`` is (k, 15); the other arguments are as for
    :func:`tick_record`.
    """
    return tick_record(params[0], state[0], qpos, qvel, sp, noise[row], gusts, losses, ctrl, xfrc)
