"""Motion capture + IMU position estimate (a stand-in for EKF3 with external navigation).

A second-order observer per axis: predicted with the measured acceleration every tick,
corrected with motion capture at ``mocap_hz``; the latency is compensated by comparing each
measurement with the estimate stored for the same instant (as EKF3 does with
EK3_EXTNAV_DELAY). The attitude estimate is the true attitude (an EKF with IMU and motion
capture holds it to a small fraction of a degree); the rate loops see the gyro with noise and
INS_GYRO_FILTER. The estimate is unhealthy when motion capture is older than the timeout.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from aeroroof.sim.nbmath import lpf_alpha

__all__ = ["estimator_step", "mocap_lost"]

#: Noise columns (see :data:`aeroroof.sim.records.NOISE_COLUMNS`).
COL_GYRO = 0
COL_ACCEL = 3
COL_MOCAP = 6


@njit(cache=True, nogil=True)
def mocap_lost(t: float, losses: np.ndarray) -> bool:
    """True when ``t`` (s) lies in one of the loss windows, rows ``(t_start, t_end)`` (s)."""
    for k in range(losses.shape[0]):
        if losses[k, 0] <= t < losses[k, 1]:
            return True
    return False


@njit(cache=True, nogil=True)
def estimator_step(P: np.void, S: np.void, nz: np.ndarray, mocap_ok: bool) -> None:
    """One estimator tick on the truth in ``S`` (p, v, w) with this tick's noise row ``nz``."""
    dt = P.dt
    buf = S.buf_true.shape[0]
    sig = P.noise_on
    ag = lpf_alpha(P.gyro_filt_hz, dt)
    for k in range(3):
        S.a_meas[k] = (S.v[k] - S.v_prev[k]) / dt + sig * P.accel_sigma * nz[COL_ACCEL + k]
        S.v_prev[k] = S.v[k]
        gyro = S.w[k] + sig * P.gyro_sigma * nz[COL_GYRO + k]
        S.gyro_f[k] += ag * (gyro - S.gyro_f[k])
        S.p_hat[k] += S.v_hat[k] * dt + 0.5 * S.a_meas[k] * dt * dt
        S.v_hat[k] += S.a_meas[k] * dt
    idx = S.tick % buf
    for k in range(3):
        S.buf_true[idx, k] = S.p[k]
        S.buf_hat[idx, k] = S.p_hat[k]
    if mocap_ok and S.tick % P.mocap_div == 0:
        j = (S.tick - P.mocap_delay) % buf
        for k in range(3):
            z = S.buf_true[j, k] + sig * P.mocap_sigma * nz[COL_MOCAP + k]
            e = z - S.buf_hat[j, k]
            S.p_hat[k] += P.est_kp * e
            S.v_hat[k] += P.est_kv * e
        S.mocap_t = S.t
    S.healthy = 1 if S.t - S.mocap_t <= P.mocap_timeout else 0
