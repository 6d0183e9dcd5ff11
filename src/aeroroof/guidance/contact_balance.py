"""Static force and moment balance of the vehicle pressing its tooltip on the roof (no MuJoCo).

With the tip pinned on the deck and the vehicle at rest, three forces act on it: the rotors'
thrust ``T`` along the thrust axis, the weight ``m g`` and the deck's reaction on the tip,
``-F`` where ``F`` is the push of the tool on the roof. They cancel::

    T t_G = -W_G + F_G,        W_G = (0, 0, m g) in G (NED),

which fixes the thrust (magnitude and direction, hence roll and pitch at a given heading).
The reaction acts at the tip, off the centre of mass, so the rotors must also cancel its
moment ``r_tip x (-F)`` about the CoM (the rate loop's integrator supplies it in flight).

The push is chosen inside the friction cone with a margin (:func:`press_force_R`): along the
roof's normal z_R plus, where the slope allows, a down-slope share ``|F_t| / F_n <=
tangential_ratio`` so the lean stays small; a vertical push has ``|F_t| / F_n = tan(alpha)``,
which exceeds a shingle's mu ~0.7 above ~35 deg (the 45 deg slide of the bundled set2; see
``sim/data/set2.yaml``). Frames: G is NED ground, V is FRD vehicle, R is the roof (x_R up the
slope, y_R along the eave, z_R into the roof; :mod:`aeroroof.geometry.roof`).

Used by the executive's thrust press (:mod:`aeroroof.executive.press`); item 3 of issue 13
(aiming with the contact in mind) needs the same balance for the attitude in contact.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from aeroroof.geometry.rotations import matrix_from_euler_zyx

__all__ = [
    "GRAVITY_M_S2",
    "PressBalance",
    "attitude_for_thrust_direction",
    "press_balance",
    "press_force_R",
    "tip_moment_V",
    "thrust_axis_G",
    "thrust_for_normal_force",
    "throttle_for_thrust",
]

GRAVITY_M_S2 = 9.80665
"""Standard gravity (m/s^2), ArduPilot's GRAVITY_MSS (as :mod:`aeroroof.sim.frames`)."""

_NEWTON_ITERS = 20
_NEWTON_TOL = 1e-12


def press_force_R(normal_N: float, slope_rad: float, tangential_ratio: float) -> np.ndarray:
    """Return the tool's push on the roof, in R (N): ``(F_x, 0, F_n)``.

    The push is the vertical one (no lean of the thrust beyond the weight's) while its
    down-slope share ``tan(alpha)`` stays within ``tangential_ratio``; on steeper roofs the
    down-slope share is held at ``tangential_ratio`` (the push leans into the deck).

    Parameters
    ----------
    normal_N : float
        Normal force F_n along z_R (N), > 0.
    slope_rad : float
        Roof slope alpha (rad), in [0, pi/2).
    tangential_ratio : float
        Largest down-slope share ``|F_x| / F_n`` allowed (-), >= 0; keep it below the
        shingle's friction coefficient with a margin.

    Returns
    -------
    ndarray, shape (3,)
        Force on the roof in R (N); ``F_x <= 0`` (down the slope, x_R points up it).
    """
    if not normal_N > 0.0 or not 0.0 <= slope_rad < math.pi / 2 or tangential_ratio < 0.0:
        raise ValueError(
            f"expected normal_N > 0, slope in [0, pi/2), tangential_ratio >= 0; got "
            f"{normal_N}, {slope_rad}, {tangential_ratio}"
        )
    share = min(math.tan(slope_rad), tangential_ratio)
    return np.array([-share * normal_N, 0.0, normal_N])


def attitude_for_thrust_direction(
    t_G: ArrayLike, yaw: float, thrust_tilt_rad: float = 0.0
) -> tuple[float, float]:
    """Roll and pitch (rad) at heading ``yaw`` that point the thrust axis along ``t_G``.

    The thrust axis in V is ``(-sin tau, 0, -cos tau)`` (tilted aft by ``thrust_tilt_rad``,
    the airframe's ``thrust_axis_tilt_deg``); attitude is ZYX Euler ``R_V2G = Rz(yaw)
    Ry(pitch) Rx(roll)``. With tau = 0 the closed form is ``roll = asin(d_y)``, ``pitch =
    atan2(-d_x, -d_z)`` for ``d = Rz(yaw)^T t_G``; with tau != 0 Newton's method refines it.

    Parameters
    ----------
    t_G : array_like, shape (3,)
        Wanted thrust direction in G (any length > 0; up is -z).
    yaw : float
        Heading (rad).
    thrust_tilt_rad : float
        Aft tilt of the thrust axis in V (rad).

    Returns
    -------
    (float, float)
        ``(roll, pitch)`` (rad).
    """
    t = np.asarray(t_G, float)
    d = matrix_from_euler_zyx(yaw, 0.0, 0.0).T @ (t / np.linalg.norm(t))
    roll = math.asin(max(-1.0, min(1.0, float(d[1]))))
    pitch = math.atan2(-float(d[0]), -float(d[2]))
    if thrust_tilt_rad == 0.0:
        return roll, pitch
    t_V = np.array([-math.sin(thrust_tilt_rad), 0.0, -math.cos(thrust_tilt_rad)])
    x = np.array([roll, pitch])
    for _ in range(_NEWTON_ITERS):
        f = matrix_from_euler_zyx(0.0, x[1], x[0]) @ t_V - d
        h = 1e-7
        J = np.empty((3, 2))
        for k in range(2):
            xk = x.copy()
            xk[k] += h
            J[:, k] = (matrix_from_euler_zyx(0.0, xk[1], xk[0]) @ t_V - d - f) / h
        step = np.linalg.lstsq(J, -f, rcond=None)[0]
        x = x + step
        if float(np.abs(step).max()) < _NEWTON_TOL:
            break
    return float(x[0]), float(x[1])


@dataclass(frozen=True)
class PressBalance:
    """The static balance of a press (see the module docstring).

    Attributes
    ----------
    thrust_N : float
        Thrust magnitude (N).
    thrust_G : ndarray, shape (3,)
        Thrust force in G (N).
    roll, pitch, yaw : float
        Attitude (rad) that points the thrust axis along ``thrust_G``.
    force_on_roof_G : ndarray, shape (3,)
        The tool's push on the roof in G (N); the deck pushes back on the tip with minus it.
    tilt : float
        Angle of the thrust from vertical (rad).
    """

    thrust_N: float
    thrust_G: np.ndarray
    roll: float
    pitch: float
    yaw: float
    force_on_roof_G: np.ndarray
    tilt: float

    @property
    def vertical_thrust_N(self) -> float:
        """Upward component of the thrust (N)."""
        return float(-self.thrust_G[2])


def press_balance(
    mass_kg: float,
    R_R2G: ArrayLike,
    force_on_roof_R: ArrayLike,
    yaw: float,
    thrust_tilt_rad: float = 0.0,
) -> PressBalance:
    """Solve the force balance of a press: thrust and attitude for a push on the roof.

    Parameters
    ----------
    mass_kg : float
        Vehicle mass m (kg).
    R_R2G : array_like, shape (3, 3)
        Roof rotation (R to G).
    force_on_roof_R : array_like, shape (3,)
        The tool's push on the roof in R (N) (:func:`press_force_R`).
    yaw : float
        Heading held while pressing (rad).
    thrust_tilt_rad : float
        Aft tilt of the thrust axis in V (rad).

    Returns
    -------
    PressBalance
        Thrust and attitude; ``T t_G + W_G - F_G = 0``.
    """
    F_G = np.asarray(R_R2G, float) @ np.asarray(force_on_roof_R, float)
    thrust_G = np.array([0.0, 0.0, -mass_kg * GRAVITY_M_S2]) + F_G
    T = float(np.linalg.norm(thrust_G))
    roll, pitch = attitude_for_thrust_direction(thrust_G, yaw, thrust_tilt_rad)
    tilt = math.acos(min(1.0, -float(thrust_G[2]) / T))
    return PressBalance(T, thrust_G, roll, pitch, yaw, F_G, tilt)


def thrust_axis_G(
    roll: float, pitch: float, yaw: float, thrust_tilt_rad: float = 0.0
) -> np.ndarray:
    """Return the unit thrust direction in G (up is -z) of an attitude (rad).

    The thrust axis is tilted aft by ``thrust_tilt_rad``.

    Returns
    -------
    ndarray, shape (3,)
        ``R_V2G (-sin tau, 0, -cos tau)``.
    """
    t_V = np.array([-math.sin(thrust_tilt_rad), 0.0, -math.cos(thrust_tilt_rad)])
    return matrix_from_euler_zyx(yaw, pitch, roll) @ t_V


def thrust_for_normal_force(
    mass_kg: float, n_G: ArrayLike, t_G: ArrayLike, normal_N: float
) -> float:
    """Thrust (N) along the unit direction ``t_G`` that, at rest, pushes ``normal_N`` on the roof.

    From the balance ``F_G = T t_G + W_G`` projected on the roof's inward normal ``n_G``
    (z_R in G): ``T = (n . W - F_n) / (-n . t)``. The tangential share is then whatever the
    attitude leaves (:func:`press_balance` picks the attitude for a wanted share).

    Parameters
    ----------
    mass_kg : float
        Vehicle mass (kg).
    n_G, t_G : array_like, shape (3,)
        Roof inward normal and thrust direction in G (unit).
    normal_N : float
        Normal force wanted (N).

    Returns
    -------
    float
        Thrust magnitude (N); raises ValueError when the thrust does not face the roof.
    """
    n, t = np.asarray(n_G, float), np.asarray(t_G, float)
    den = -float(n @ t)
    if den <= 0.0:
        raise ValueError(f"thrust direction {t} does not push towards the roof (n . t = {-den})")
    w = mass_kg * GRAVITY_M_S2 * float(n[2])
    T = (w - normal_N) / den
    if T <= 0.0:
        raise ValueError(f"normal force {normal_N} N needs no thrust (weight share {w:.1f} N)")
    return T


def tip_moment_V(
    R_V2G: ArrayLike, p_tip_V: ArrayLike, com_V: ArrayLike, force_on_roof_G: ArrayLike
) -> np.ndarray:
    """Moment (N m, V) about the CoM of the deck's reaction on the tip.

    Parameters
    ----------
    R_V2G : array_like, shape (3, 3)
        Vehicle attitude (V to G).
    p_tip_V, com_V : array_like, shape (3,)
        Tooltip and centre of mass in V (m).
    force_on_roof_G : array_like, shape (3,)
        The tool's push on the roof in G (N); the reaction on the tip is minus it.

    Returns
    -------
    ndarray, shape (3,)
        ``(p_tip - com) x (R^T (-F_G))`` in V (N m); the rotors must supply minus it.
    """
    R = np.asarray(R_V2G, float)
    r = np.asarray(p_tip_V, float) - np.asarray(com_V, float)
    return np.cross(r, R.T @ (-np.asarray(force_on_roof_G, float)))


def throttle_for_thrust(vertical_thrust_N: float, weight_N: float, hover_throttle: float) -> float:
    """ArduPilot throttle (0..1) for an upward thrust, from the learned hover throttle.

    ArduPilot's throttle is a thrust fraction (MOT_THST_EXPO linearises the rotors), and the
    learned MOT_THST_HOVER is the fraction that carries the weight, so a throttle scales the
    thrust in proportion: ``thr = hover * T_up / (m g)``. A SET_ATTITUDE_TARGET thrust goes
    through ``set_throttle_out`` with the angle boost (``1 / cos(tilt)``), so the value sent
    is the one for the *upward* component; the boost restores the tilted magnitude.

    Parameters
    ----------
    vertical_thrust_N : float
        Upward thrust wanted (N).
    weight_N : float
        m g (N), > 0.
    hover_throttle : float
        The vehicle's learned hover throttle (MOT_THST_HOVER, read in flight), in (0, 1).

    Returns
    -------
    float
        Throttle (thrust fraction, -); not clamped (the caller checks it is within 0..1).
    """
    if not weight_N > 0.0 or not 0.0 < hover_throttle < 1.0:
        raise ValueError(
            f"expected weight > 0 and hover in (0, 1), got {weight_N}, {hover_throttle}"
        )
    return hover_throttle * vertical_thrust_N / weight_N
