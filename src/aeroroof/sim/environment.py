"""Wind (mean, Gauss-Markov turbulence, injected gusts), airframe drag, ground effect and the
battery, as pure numba functions on the records of :mod:`aeroroof.sim.records`."""

from __future__ import annotations

import math

import numpy as np
from numba import njit

__all__ = ["wind_step", "aero_force", "ground_effect_gain", "battery_step", "gust_speed_factor"]

#: Noise columns of the turbulence draws (see :data:`aeroroof.sim.records.NOISE_COLUMNS`).
COL_TURB = 9
#: Injected gusts ramp up and down over this time (s), or a quarter of a short gust.
GUST_RAMP_S = 0.5
GUST_RAMP_FRACTION_MAX = 0.25
#: Exponent of the battery drain in thrust (momentum theory: power ~ thrust^1.5).
POWER_EXPONENT = 1.5
#: Ground effect is evaluated no closer than this fraction of the rotor radius (m/m).
GE_MIN_HEIGHT_RATIO = 0.3


@njit(cache=True, nogil=True)
def gust_speed_factor(t: float, t0: float, duration: float) -> float:
    """Trapezoidal gust envelope 0..1 at time ``t`` for a gust ``[t0, t0 + duration]`` (s)."""
    if t < t0 or t > t0 + duration or duration <= 0.0:
        return 0.0
    ramp = min(GUST_RAMP_S, GUST_RAMP_FRACTION_MAX * duration)
    return min(1.0, (t - t0) / ramp, (t0 + duration - t) / ramp)


@njit(cache=True, nogil=True)
def wind_step(P: np.void, S: np.void, nz: np.ndarray, gusts: np.ndarray) -> None:
    """Advance turbulence and set ``S.wind`` (m/s, G); gust rows ``(t0, duration, v_G(3))``."""
    phi = math.exp(-P.dt / P.turb_tau)
    drive = P.turb_std * math.sqrt(1.0 - phi * phi)
    for k in range(3):
        S.turb[k] = phi * S.turb[k] + drive * nz[COL_TURB + k]
        S.wind[k] = P.wind_mean[k] + S.turb[k]
    for g in range(gusts.shape[0]):
        f = gust_speed_factor(S.t, gusts[g, 0], gusts[g, 1])
        if f > 0.0:
            for k in range(3):
                S.wind[k] += f * gusts[g, 2 + k]


@njit(cache=True, nogil=True)
def aero_force(P: np.void, S: np.void, f_G: np.ndarray) -> None:
    """Drag on the airframe from the airspeed ``v - wind``: quadratic plus linear (N, G)."""
    vx, vy, vz = S.v[0] - S.wind[0], S.v[1] - S.wind[1], S.v[2] - S.wind[2]
    speed = math.sqrt(vx * vx + vy * vy + vz * vz)
    c = P.drag_quad * speed + P.drag_lin
    f_G[0], f_G[1], f_G[2] = -c * vx, -c * vy, -c * vz


@njit(cache=True, nogil=True)
def ground_effect_gain(P: np.void, height_m: float) -> float:
    """Cheeseman-Bennett thrust gain ``1 / (1 - (R / 4h)^2)`` for a rotor ``height_m`` up."""
    if P.ge_on == 0.0:
        return 1.0
    h = max(height_m, GE_MIN_HEIGHT_RATIO * P.prop_radius)
    x = P.prop_radius / (4.0 * h)
    return min(1.0 / (1.0 - x * x), P.ge_max)


@njit(cache=True, nogil=True)
def battery_step(P: np.void, S: np.void, thrust_total_N: float) -> None:
    """Drain the battery fraction; hover thrust empties it in ``P.endurance`` seconds."""
    ratio = thrust_total_N / P.weight
    S.battery = max(0.0, S.battery - P.dt / P.endurance * ratio**POWER_EXPONENT)
