"""GUIDED attitude/thrust targets (SET_ATTITUDE_TARGET) as ArduCopter's ModeGuided runs them.

ArduCopter 4.5 ``ModeGuided::angle_control_run``: a SET_ATTITUDE_TARGET puts GUIDED in its
Angle sub-mode; the attitude goes to the angle controller (``input_quaternion``: the same
input shaping, ATC_INPUT_TC and ATC_ACCEL limits, and rate loops as every other mode) and, with
``GUID_OPTIONS`` bit 3 (8, "SetAttitudeTarget interprets Thrust As Thrust"), the thrust goes
to ``set_throttle_out(thrust, true, ...)``: as the throttle, with the angle boost. The position
controller does not run, so its integrators neither run nor wind up (they keep their values).
When no target arrived for GUID_TIMEOUT the vehicle levels, holds its heading and holds zero
climb rate through the z controller (``climb_rate_cms = 0``, ``use_thrust = false``). A
position target afterwards restarts the position controller (``pva_control_start``:
``init_xy_controller`` seeds the velocity integrator with the acceleration of the present
lean, ``init_z_controller`` the acceleration integrator with the present throttle less the
hover throttle), which :func:`reinit_position_loops` does here. The ground decides the mode
and the timeout (:class:`aeroroof.sim.backend.SimAutopilot` writes ``att_mode``); the numba
side only runs it. Hover learning runs as in every mode (``Copter::update_throttle_hover``:
level, not climbing), as ArduCopter does.

State fields (:data:`aeroroof.sim.records.STATE_DTYPE`, block ``sched``): ``att_mode`` (0
position targets, :data:`ATT_THRUST`, :data:`ATT_TIMED_OUT`), ``att_prev``, ``att_rpy``
(rad), ``att_thrust`` (throttle 0..1).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from aeroroof.sim.control import (
    BOOST_COS_MIN,
    HOVER_LEARN_CLIMB_MAX_M_S,
    HOVER_LEARN_TILT_MAX_RAD,
    THR_HOVER_MAX,
    THR_HOVER_MIN,
)
from aeroroof.sim.frames import GRAVITY_M_S2
from aeroroof.sim.nbmath import lpf_alpha
from aeroroof.sim.records import ParamsRecord, StateRecord

__all__ = [
    "ATT_OFF",
    "ATT_THRUST",
    "ATT_TIMED_OUT",
    "guided_attitude_step",
    "reinit_position_loops",
]

ATT_OFF = 0
"""``att_mode``: position targets (the position controller runs)."""
ATT_THRUST = 1
"""``att_mode``: an attitude target with its thrust (GUID_OPTIONS bit 3)."""
ATT_TIMED_OUT = 2
"""``att_mode``: the attitude target timed out (GUID_TIMEOUT): level, zero climb rate."""


@njit(cache=True, nogil=True)
def _boost(S: StateRecord, thr: float, rpy: np.ndarray) -> None:
    """Apply ``set_throttle_out`` with the angle boost (as ``position_control`` does)."""
    cos_tilt = math.cos(rpy[0]) * math.cos(rpy[1])
    inverted = min(max(10.0 * cos_tilt, 0.0), 1.0)
    S.throttle = min(thr * inverted / max(cos_tilt, BOOST_COS_MIN), 1.0)


@njit(cache=True, nogil=True)
def _learn_hover(P: ParamsRecord, S: StateRecord, thr: float, rpy: np.ndarray, dt: float) -> None:
    if (
        P.hover_learn > 0.0
        and S.landed == 0
        and abs(S.v_hat[2]) < HOVER_LEARN_CLIMB_MAX_M_S
        and abs(rpy[0]) < HOVER_LEARN_TILT_MAX_RAD
        and abs(rpy[1]) < HOVER_LEARN_TILT_MAX_RAD
    ):
        S.thr_hover += dt / (dt + P.hover_learn_tc) * (thr - S.thr_hover)
        S.thr_hover = min(max(S.thr_hover, THR_HOVER_MIN), THR_HOVER_MAX)


@njit(cache=True, nogil=True)
def _init_z(S: StateRecord) -> None:
    """``init_z_controller``: the acceleration integrator from the present throttle."""
    S.accz_ef = 0.0
    S.accz_i = S.att_thrust - S.thr_hover


@njit(cache=True, nogil=True)
def reinit_position_loops(S: StateRecord) -> None:
    """Restart the position controller after attitude targets (``pva_control_start``).

    The xy velocity integrator takes the horizontal acceleration of the present lean target
    (``lean_angles_to_accel_xy`` of the shaped attitude target, m/s^2, G), its filters
    restart at zero; the z acceleration integrator takes the last throttle less the hover
    throttle.

    Parameters
    ----------
    S : StateRecord
        State; reads ``rpy_tgt``, ``att_thrust``, ``thr_hover``; writes the position loops.
    """
    r, p, y = S.rpy_tgt[0], S.rpy_tgt[1], S.rpy_tgt[2]
    cr, sr, cp, sp_, cy, sy = (
        math.cos(r),
        math.sin(r),
        math.cos(p),
        math.sin(p),
        math.cos(y),
        math.sin(y),
    )
    den = max(cr * cp, 0.1)
    S.vxy_i[0] = GRAVITY_M_S2 * (-cy * sp_ * cr - sy * sr) / den
    S.vxy_i[1] = GRAVITY_M_S2 * (-sy * sp_ * cr + cy * sr) / den
    for k in range(2):
        S.vxy_ef[k] = 0.0
        S.vxy_ef_prev[k] = 0.0
        S.vxy_df[k] = 0.0
    _init_z(S)


@njit(cache=True, nogil=True)
def guided_attitude_step(P: ParamsRecord, S: StateRecord, rpy: np.ndarray, dt: float) -> float:
    """One tick of GUIDED's Angle sub-mode: lean and throttle targets; returns the heading.

    Parameters
    ----------
    P : ParamsRecord
        Constants (ANGLE_MAX, the z loop's gains, hover learning).
    S : StateRecord
        State; reads ``att_mode``, ``att_rpy``, ``att_thrust``; writes ``roll_cmd``,
        ``pitch_cmd``, ``throttle`` (and in :data:`ATT_TIMED_OUT` the z loop).
    rpy : ndarray, shape (3,)
        Estimated attitude (rad).
    dt : float
        Controller tick (s).

    Returns
    -------
    float
        The heading target for :func:`aeroroof.sim.control.attitude_control` (rad).
    """
    if S.att_mode == ATT_THRUST:
        S.roll_cmd = min(max(S.att_rpy[0], -P.angle_max), P.angle_max)
        S.pitch_cmd = min(max(S.att_rpy[1], -P.angle_max), P.angle_max)
        thr = min(max(S.att_thrust, 0.0), 1.0)
        _learn_hover(P, S, thr, rpy, dt)
        _boost(S, thr, rpy)
        return S.att_rpy[2]
    # timed out: level, hold the heading, zero climb rate through the z controller
    if S.att_prev == ATT_THRUST:
        _init_z(S)
    S.roll_cmd = 0.0
    S.pitch_cmd = 0.0
    az_cmd = P.velz_p * (0.0 - S.v_hat[2])
    S.a_cmd[0], S.a_cmd[1], S.a_cmd[2] = 0.0, 0.0, az_cmd
    err_up = S.a_meas[2] - az_cmd
    S.accz_ef += lpf_alpha(P.accz_flte_hz, dt) * (err_up - S.accz_ef)
    S.accz_i = min(max(S.accz_i + P.accz_i * S.accz_ef * dt, -P.accz_imax), P.accz_imax)
    thr = min(max(S.thr_hover + P.accz_p * S.accz_ef + S.accz_i, 0.0), 1.0)
    S.att_thrust = thr
    _learn_hover(P, S, thr, rpy, dt)
    _boost(S, thr, rpy)
    return S.rpy_tgt[2]
