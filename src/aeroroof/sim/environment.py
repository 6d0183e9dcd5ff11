"""Wind, airframe drag, ground effect and the battery as pure numba functions.

The wind is the mean wind plus Dryden or Gauss-Markov turbulence plus injected gusts; the
functions work on the records of :mod:`aeroroof.sim.records`.

Dryden turbulence follows MIL-F-8785C (sec. 3.7.2) / MIL-HDBK-1797 (low altitude, h < 1000 ft)
with the spectra

    Phi_u(w) = sigma_u^2 (2 L_u / pi V) / (1 + (L_u w / V)^2)
    Phi_v(w) = sigma_v^2 (L_v / pi V) (1 + 3 (L_v w / V)^2) / (1 + (L_v w / V)^2)^2  (w alike)

realised by the shaping filters H_u = 1 / (1 + T s) and H_v = (1 + sqrt(3) T s) / (1 + T s)^2
(T = L / V) on unit-variance states. Both are discretised exactly at the controller rate for
a zero-order hold of the parameters over one tick: x[k+1] = A_d x[k] + w[k] with A_d = e^(A dt)
and w ~ N(0, Q_d), Q_d the integral of the noise over the tick, so the sampled process has
exactly the continuous variance and autocorrelation. u lies along the mean wind (north in
calm air), v to its right (horizontal), w down.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from aeroroof.sim.records import ParamsRecord, StateRecord
from aeroroof.units import FT_PER_M

__all__ = [
    "wind_step",
    "dryden_scales",
    "aero_force",
    "ground_effect_gain",
    "rotor_surface_distance",
    "rotor_surface_distance_xyz",
    "battery_step",
    "gust_speed_factor",
    "GUST_RAMP",
    "GUST_ONE_MINUS_COSINE",
]

#: Noise columns of the turbulence draws (see :data:`aeroroof.sim.records.NOISE_COLUMNS`).
COL_TURB = 9
#: Injected gusts ramp up and down over this time (s), or a quarter of a short gust.
GUST_RAMP_S = 0.5
GUST_RAMP_FRACTION_MAX = 0.25
#: Gust shape codes (column 5 of a gust row): trapezoid, or the discrete 1-cosine gust
#: v = v_max / 2 (1 - cos(2 pi (t - t0) / duration)) (MIL-F-8785C 3.7.3, FAR 25.341).
GUST_RAMP = 0
GUST_ONE_MINUS_COSINE = 1
#: Exponent of the battery drain in thrust (momentum theory: power ~ thrust^1.5).
POWER_EXPONENT = 1.5
#: Ground effect is evaluated no closer than this fraction of the rotor radius (m/m).
GE_MIN_HEIGHT_RATIO = 0.3
#: Low-altitude Dryden model: scale-length polynomial 0.177 + 0.000823 h (h in ft) and its
#: exponents, the 10 ft floor of its validity and sigma_w = 0.1 W_20 (light turbulence).
DRYDEN_A0 = 0.177
DRYDEN_A1_PER_FT = 0.000823
DRYDEN_L_EXP = 1.2
DRYDEN_SIGMA_EXP = 0.4
DRYDEN_H_MIN_M = 10.0 / FT_PER_M
DRYDEN_SIGMA_W_PER_W20 = 0.1
SQRT3 = math.sqrt(3.0)
#: Below this horizontal mean wind (m/s) the u axis points north.
CALM_WIND_M_S = 1e-9
#: The rotor axis must meet a surface at an angle of at least this cosine to count (-).
GE_AXIS_COS_MIN = 1e-6


@njit(cache=True, nogil=True)
def gust_speed_factor(t: float, t0: float, duration: float, shape: int = GUST_RAMP) -> float:
    """Gust envelope 0..1 at time ``t`` for a gust over ``[t0, t0 + duration]`` (s).

    ``shape`` GUST_RAMP: trapezoid with GUST_RAMP_S ramps (a quarter of a short gust);
    GUST_ONE_MINUS_COSINE: ``(1 - cos(2 pi (t - t0) / duration)) / 2``. Zero outside the
    gust and for ``duration <= 0``.
    """
    if t < t0 or t > t0 + duration or duration <= 0.0:
        return 0.0
    if shape == GUST_ONE_MINUS_COSINE:
        return 0.5 * (1.0 - math.cos(2.0 * math.pi * (t - t0) / duration))
    ramp = min(GUST_RAMP_S, GUST_RAMP_FRACTION_MAX * duration)
    return min(1.0, (t - t0) / ramp, (t0 + duration - t) / ramp)


@njit(cache=True, nogil=True)
def dryden_scales(altitude_m: float, sigma_u: float, w20_m_s: float, out: np.ndarray) -> None:
    """Low-altitude Dryden scales: ``out = (L_u, L_w, sigma_u, sigma_w)`` (m, m, m/s, m/s).

    L_v = L_u and sigma_v = sigma_u.

    Parameters
    ----------
    altitude_m : float
        Height above the ground (m), clamped to 10 ft.
    sigma_u : float
        Horizontal turbulence intensity (m/s); < 0 takes the intensity from ``w20_m_s``
        (sigma_w = 0.1 W_20).
    w20_m_s : float
        Mean wind at 20 ft (m/s).
    out : ndarray, shape (4,)
        Written: L_u (m), L_w (m), sigma_u (m/s), sigma_w (m/s).
    """
    h = max(altitude_m, DRYDEN_H_MIN_M)
    poly = DRYDEN_A0 + DRYDEN_A1_PER_FT * h * FT_PER_M
    ratio = poly ** (-DRYDEN_SIGMA_EXP)  # sigma_u / sigma_w
    out[0] = h / poly**DRYDEN_L_EXP
    out[1] = h
    if sigma_u < 0.0:
        out[3] = DRYDEN_SIGMA_W_PER_W20 * w20_m_s
        out[2] = ratio * out[3]
    else:
        out[2] = sigma_u
        out[3] = sigma_u / ratio


@njit(cache=True, nogil=True)
def _dryden_second_order(x: np.ndarray, i: int, c: float, n1: float, n2: float) -> float:
    """Advance the unit-variance (1 + sqrt3 T s) / (1 + T s)^2 filter in ``x[i:i+2]``.

    The step is ``c = dt / T``; returns the filter's output. States x1' = a (x2 - x1),
    x2' = a (n - x2); output (1 - sqrt3) x1 + sqrt3 x2; stationary covariance
    [[1/4, 1/4], [1/4, 1/2]]. ``n1``, ``n2`` are this step's standard normal draws.
    """
    phi = math.exp(-c)
    e2 = math.exp(-2.0 * c)
    # Q_d = int_0^c e^(-2s) [[s^2, s], [s, 1]] ds (exact)
    q00 = 0.25 - e2 * (2.0 * c * c + 2.0 * c + 1.0) * 0.25
    q01 = 0.25 - e2 * (2.0 * c + 1.0) * 0.25
    q11 = -0.5 * math.expm1(-2.0 * c)
    l00 = math.sqrt(max(q00, 0.0))
    l10 = q01 / l00 if l00 > 0.0 else 0.0
    l11 = math.sqrt(max(q11 - l10 * l10, 0.0))
    x1, x2 = x[i], x[i + 1]
    x[i] = phi * (x1 + c * x2) + l00 * n1
    x[i + 1] = phi * x2 + l10 * n1 + l11 * n2
    return (1.0 - SQRT3) * x[i] + SQRT3 * x[i + 1]


@njit(cache=True, nogil=True)
def _dryden_step(P: ParamsRecord, S: StateRecord, nz: np.ndarray) -> None:
    wx, wy, wz = P.wind_mean[0], P.wind_mean[1], P.wind_mean[2]
    speed = math.sqrt(wx * wx + wy * wy + wz * wz)
    sc = S.scratch4[0]
    dryden_scales(P.ground_z - S.p[2], P.turb_sigma, speed, sc)
    if sc[2] <= 0.0:
        S.turb[0], S.turb[1], S.turb[2] = 0.0, 0.0, 0.0
        return
    v_adv = max(speed, P.turb_v_min)
    x = S.turb_x
    phi = math.exp(-P.dt * v_adv / sc[0])
    x[0] = phi * x[0] + math.sqrt(-math.expm1(-2.0 * P.dt * v_adv / sc[0])) * nz[COL_TURB]
    u = sc[2] * x[0]
    v = sc[2] * _dryden_second_order(x, 1, P.dt * v_adv / sc[0], nz[COL_TURB + 1], nz[COL_TURB + 2])
    w = sc[3] * _dryden_second_order(x, 3, P.dt * v_adv / sc[1], nz[COL_TURB + 3], nz[COL_TURB + 4])
    hz = math.sqrt(wx * wx + wy * wy)
    ux, uy = (wx / hz, wy / hz) if hz > CALM_WIND_M_S else (1.0, 0.0)
    # v along down x u (to the right of the wind, horizontal), w along down
    S.turb[0] = u * ux - v * uy
    S.turb[1] = u * uy + v * ux
    S.turb[2] = w


@njit(cache=True, nogil=True)
def wind_step(P: ParamsRecord, S: StateRecord, nz: np.ndarray, gusts: np.ndarray) -> None:
    """Advance the turbulence and set ``S.wind`` (m/s, G) at ``S.t``.

    Parameters
    ----------
    P : ParamsRecord
        Constants: mean wind ``wind_mean`` (m/s, G), turbulence model and scales.
    S : StateRecord
        State; advances ``turb`` (m/s, G) and ``turb_x``, writes ``wind`` (m/s, G).
    nz : ndarray, shape (15,)
        This tick's standard normal draws (:data:`aeroroof.sim.records.NOISE_COLUMNS`).
    gusts : ndarray, shape (n, 6)
        Injected gusts, rows ``(t0 (s), duration (s), v_G (3, m/s, G), shape)``, shape
        GUST_RAMP or GUST_ONE_MINUS_COSINE.
    """
    if P.turb_model == 1:
        _dryden_step(P, S, nz)
    else:
        phi = math.exp(-P.dt / P.turb_tau)
        drive = max(P.turb_sigma, 0.0) * math.sqrt(1.0 - phi * phi)
        for k in range(3):
            S.turb[k] = phi * S.turb[k] + drive * nz[COL_TURB + k]
    for k in range(3):
        S.wind[k] = P.wind_mean[k] + S.turb[k]
    for g in range(gusts.shape[0]):
        f = gust_speed_factor(S.t, gusts[g, 0], gusts[g, 1], int(gusts[g, 5]))
        if f > 0.0:
            for k in range(3):
                S.wind[k] += f * gusts[g, 2 + k]


@njit(cache=True, nogil=True)
def aero_force(P: ParamsRecord, S: StateRecord, f_G: np.ndarray) -> None:
    """Drag on the airframe from the airspeed ``v - wind``: quadratic plus linear.

    Parameters
    ----------
    P : ParamsRecord
        Constants: ``drag_quad`` (kg/m), ``drag_lin`` (N s/m).
    S : StateRecord
        State; reads the true velocity ``v`` and ``wind`` (m/s, G).
    f_G : ndarray, shape (3,)
        Written: the drag force (N, G).
    """
    vx, vy, vz = S.v[0] - S.wind[0], S.v[1] - S.wind[1], S.v[2] - S.wind[2]
    speed = math.sqrt(vx * vx + vy * vy + vz * vz)
    c = P.drag_quad * speed + P.drag_lin
    f_G[0], f_G[1], f_G[2] = -c * vx, -c * vy, -c * vz


@njit(cache=True, nogil=True)
def ground_effect_gain(P: ParamsRecord, height_m: float) -> float:
    """Cheeseman & Bennett (1955) ground-effect thrust gain ``1 / (1 - (R / 4h)^2)`` (-).

    ``height_m`` (m) is the rotor's distance from a surface along its axis. The gain is
    evaluated no closer than GE_MIN_HEIGHT_RATIO R and capped at ``P.ge_max`` (the formula
    diverges at h = R / 4 and is only validated for h / R >~ 0.5); 1 when ``P.ge_on`` is 0.
    """
    if P.ge_on == 0.0:
        return 1.0
    h = max(height_m, GE_MIN_HEIGHT_RATIO * P.prop_radius)
    x = P.prop_radius / (4.0 * h)
    return min(1.0 / (1.0 - x * x), P.ge_max)


@njit(cache=True, nogil=True)
def rotor_surface_distance(P: ParamsRecord, c_G: np.ndarray, d_G: np.ndarray) -> float:
    """Distance (m) from a rotor hub along its downwash to the roof deck or the ground.

    The nearer of the roof deck's top face (where the axis meets it) and the ground; inf if
    the axis meets neither (pointing up, or the hub beyond the surface).

    Parameters
    ----------
    P : ParamsRecord
        Constants: ground height ``ground_z`` (m, G), roof pose ``R_G2R``, ``t_R2G`` and deck
        size ``deck_len``, ``deck_wid`` (m).
    c_G : ndarray, shape (3,)
        Rotor hub position (m, G).
    d_G : ndarray, shape (3,)
        Unit downwash direction (G).
    """
    return rotor_surface_distance_xyz(P, c_G[0], c_G[1], c_G[2], d_G[0], d_G[1], d_G[2])


@njit(cache=True, nogil=True)
def rotor_surface_distance_xyz(
    P: ParamsRecord, c0: float, c1: float, c2: float, d0: float, d1: float, d2: float
) -> float:
    """Compute :func:`rotor_surface_distance` on scalars (no array in the per-tick loop).

    ``c0, c1, c2`` are the hub position (m, G), ``d0, d1, d2`` the unit downwash (G).
    """
    best = np.inf
    if d2 > GE_AXIS_COS_MIN:  # ground plane z_G = ground_z, below (NED: larger z)
        s = (P.ground_z - c2) / d2
        if s >= 0.0:
            best = s
    A = P.R_G2R
    rx, ry, rz = c0 - P.t_R2G[0], c1 - P.t_R2G[1], c2 - P.t_R2G[2]
    cz = A[2, 0] * rx + A[2, 1] * ry + A[2, 2] * rz
    dz = A[2, 0] * d0 + A[2, 1] * d1 + A[2, 2] * d2
    if dz > GE_AXIS_COS_MIN and cz <= 0.0:  # the deck's top face z_R = 0, from its open side
        s = -cz / dz
        if s < best:
            cx = A[0, 0] * rx + A[0, 1] * ry + A[0, 2] * rz
            cy = A[1, 0] * rx + A[1, 1] * ry + A[1, 2] * rz
            dx = A[0, 0] * d0 + A[0, 1] * d1 + A[0, 2] * d2
            dy = A[1, 0] * d0 + A[1, 1] * d1 + A[1, 2] * d2
            hx, hy = cx + s * dx, cy + s * dy
            if 0.0 <= hx <= P.deck_len and 0.0 <= hy <= P.deck_wid:
                best = s
    return best


@njit(cache=True, nogil=True)
def battery_step(P: ParamsRecord, S: StateRecord, thrust_total_N: float) -> None:
    """Drain the battery fraction ``S.battery``; hover thrust empties it in ``P.endurance`` (s).

    ``thrust_total_N`` is the rotors' total thrust this tick (N); the drain rate scales with
    its ratio to the weight to the power POWER_EXPONENT.
    """
    ratio = thrust_total_N / P.weight
    S.battery = max(0.0, S.battery - P.dt / P.endurance * ratio**POWER_EXPONENT)
