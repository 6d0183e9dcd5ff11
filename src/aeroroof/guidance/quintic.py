"""Quintic segments from six boundary conditions (paper: 'Quintic Spline Method').

Each axis is ``r(t) = sum_j a_j t^j`` for j = 0..5 with position, velocity and acceleration
given at ``t0`` and ``tf``; the coefficients solve the paper's 6x6 linear system.

Durations. A rest-to-rest quintic over a distance D and duration T is the minimum-jerk
profile ``D (10 u^3 - 15 u^4 + 6 u^5)``, u = t / T. Its peak speed is ``15 D / (8 T)`` (at
u = 1/2) and its peak acceleration ``10 D / (sqrt(3) T^2)`` (at u = (3 - sqrt 3) / 6). So the
shortest T meeting a speed limit v_max and an acceleration limit a_max is
``T = max(T_min, 15 D / (8 v_max), sqrt(10 D / (sqrt(3) a_max)))`` (:func:`rest_to_rest_duration`).
For other boundary conditions no closed form exists; :func:`quintic_duration` starts from that
estimate and lengthens T until the sampled peaks meet the limits.
"""

from __future__ import annotations

import math

import numpy as np

__all__ = [
    "PEAK_ACCEL_FACTOR",
    "PEAK_SPEED_FACTOR",
    "poly_eval",
    "quintic_duration",
    "quintic_matrix",
    "rest_to_rest_duration",
    "solve_quintic",
]

PEAK_SPEED_FACTOR = 15.0 / 8.0
"""Peak speed of a rest-to-rest quintic is this times D / T."""
PEAK_ACCEL_FACTOR = 10.0 / math.sqrt(3.0)
"""Peak acceleration of a rest-to-rest quintic is this times D / T^2."""


def quintic_matrix(t0: float, tf: float) -> np.ndarray:
    """Build the paper's 6x6 matrix mapping coefficients a_0..a_5 to [r, r', r''] at t0, tf.

    Parameters
    ----------
    t0, tf : float
        Boundary times (s).

    Returns
    -------
    ndarray, shape (6, 6)
        Rows: position, velocity, acceleration at ``t0``, then the same at ``tf``; column j
        multiplies a_j (the time variable is t itself, not t - t0).
    """
    rows = []
    for t in (t0, tf):
        rows.append([1.0, t, t**2, t**3, t**4, t**5])
        rows.append([0.0, 1.0, 2 * t, 3 * t**2, 4 * t**3, 5 * t**4])
        rows.append([0.0, 0.0, 2.0, 6 * t, 12 * t**2, 20 * t**3])
    return np.array(rows)


def solve_quintic(
    t0: float,
    tf: float,
    p0: np.ndarray,
    v0: np.ndarray,
    a0: np.ndarray,
    pf: np.ndarray,
    vf: np.ndarray,
    af: np.ndarray,
) -> np.ndarray:
    """Coefficients of a quintic per axis meeting the six boundary conditions.

    Parameters
    ----------
    t0, tf
        Boundary times (s), ``tf > t0``.
    p0, v0, a0, pf, vf, af
        Position (m), velocity (m/s) and acceleration (m/s^2) at t0 and tf, each shape (d,).

    Returns
    -------
    ndarray, shape (6, d)
        Row j holds a_j for every axis, in the time variable t (not t - t0).
    """
    if not tf > t0:
        raise ValueError(f"quintic needs tf > t0, got t0={t0}, tf={tf}")
    rhs = np.vstack([np.atleast_1d(x).astype(float) for x in (p0, v0, a0, pf, vf, af)])
    return np.linalg.solve(quintic_matrix(t0, tf), rhs)


def poly_eval(coeffs: np.ndarray, t: np.ndarray | float, order: int = 0) -> np.ndarray:
    """Evaluate a polynomial per axis, or its derivative of ``order``.

    Parameters
    ----------
    coeffs : ndarray, shape (k, d)
        Row j holds the coefficient of t^j for each of the d axes (k = 6 for a quintic);
        units: m/s^j for positions in m.
    t : float or ndarray, shape (n,)
        Times (s), in the time variable of ``coeffs``.
    order : int
        0 for the value, 1 for the first derivative (m/s), 2 for the second (m/s^2).

    Returns
    -------
    ndarray, shape (d,) or (n, d)
        The value or derivative at each time: shape (d,) for a scalar ``t``.
    """
    c = np.asarray(coeffs, dtype=float)
    for _ in range(order):
        c = c[1:] * np.arange(1, c.shape[0])[:, None]
    t = np.asarray(t, dtype=float)
    out = np.zeros(t.shape + c.shape[1:])
    for row in c[::-1]:
        out = out * t[..., None] + row
    return out


def rest_to_rest_duration(distance: float, v_max: float, a_max: float, t_min: float) -> float:
    """Shortest rest-to-rest quintic duration (s) meeting ``v_max`` and ``a_max``.

    ``T = max(t_min, 15 D / (8 v_max), sqrt(10 D / (sqrt(3) a_max)))`` for distance D (m).

    Parameters
    ----------
    distance : float
        Distance D between the end points (m); its sign is ignored.
    v_max : float
        Speed limit (m/s), positive.
    a_max : float
        Acceleration limit (m/s^2), positive.
    t_min : float
        Shortest allowed duration (s).

    Returns
    -------
    float
        The duration T (s).
    """
    if v_max <= 0 or a_max <= 0:
        raise ValueError(f"limits must be positive, got v_max={v_max}, a_max={a_max}")
    d = abs(distance)
    return max(t_min, PEAK_SPEED_FACTOR * d / v_max, math.sqrt(PEAK_ACCEL_FACTOR * d / a_max))


def quintic_duration(
    p0: np.ndarray,
    v0: np.ndarray,
    a0: np.ndarray,
    pf: np.ndarray,
    vf: np.ndarray,
    af: np.ndarray,
    v_max: float,
    a_max: float,
    t_min: float,
    samples: int = 101,
    growth: float = 1.05,
    t_cap: float = 600.0,
) -> float:
    """Duration (s) of a quintic with general boundary conditions within ``v_max``, ``a_max``.

    Starts at the rest-to-rest estimate and grows it by ``growth`` until the speed and
    acceleration norms sampled at ``samples`` points are within the limits (or the limits at
    the boundaries themselves, which no duration can lower).

    Parameters
    ----------
    p0, v0, a0 : ndarray, shape (d,)
        Position (m), velocity (m/s) and acceleration (m/s^2) at the start.
    pf, vf, af : ndarray, shape (d,)
        The same at the end.
    v_max : float
        Limit on the speed (norm of the velocity, m/s).
    a_max : float
        Limit on the norm of the acceleration (m/s^2).
    t_min : float
        Shortest allowed duration (s).
    samples : int
        Points, evenly spaced in time, at which the limits are checked.
    growth : float
        Factor by which the duration grows per try (> 1).
    t_cap : float
        Longest duration tried (s).

    Returns
    -------
    float
        The duration (s).

    Raises
    ------
    ValueError
        When no duration up to ``t_cap`` meets the limits.
    """
    p0, pf = np.asarray(p0, float), np.asarray(pf, float)
    v_lim = max(v_max, float(np.linalg.norm(v0)), float(np.linalg.norm(vf))) * (1 + 1e-9)
    a_lim = max(a_max, float(np.linalg.norm(a0)), float(np.linalg.norm(af))) * (1 + 1e-9)
    T = rest_to_rest_duration(float(np.linalg.norm(pf - p0)), v_max, a_max, t_min)
    ts = np.linspace(0.0, 1.0, samples)
    while T <= t_cap:
        c = solve_quintic(0.0, T, p0, v0, a0, pf, vf, af)
        v = np.linalg.norm(poly_eval(c, ts * T, 1), axis=1).max()
        a = np.linalg.norm(poly_eval(c, ts * T, 2), axis=1).max()
        if v <= v_lim and a <= a_lim:
            return T
        T *= growth
    raise ValueError(f"no quintic duration up to {t_cap} s meets v_max={v_max}, a_max={a_max}")
