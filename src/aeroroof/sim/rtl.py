"""ArduCopter's RTL for the simulated vehicle: climb, return, loiter above home, land.

The model of ArduCopter/mode_rtl.cpp (4.5; ``ModeRTL::build_path``,
``compute_return_target``, ``climb_start``, ``return_start``, ``loiterathome_start``,
``land_start``; shared/reference/ardupilot.md), used when ``sim.rtl.enabled``:

1. INITIAL_CLIMB: straight up from where RTL starts to the return altitude
   (:func:`return_altitude`) at WPNAV_SPEED_UP / WPNAV_ACCEL_Z;
2. RETURN_HOME: a straight line at that altitude to above home at WPNAV_SPEED / WPNAV_ACCEL
   (RTL_SPEED 0: WPNAV_SPEED);
3. LOITER_AT_HOME: hover above home for RTL_LOIT_TIME;
4. LAND (RTL_ALT_FINAL 0): descend at LAND_SPEED holding x/y until the land detector
   disarms (the backend's LAND target).

Simplification: ArduCopter starts the climb from its position controller's stopping point;
here it starts from the estimate with the target at rest (the executive's setpoints end at
rest, and the backend's other modes also start there). Frames: G = NED ground.
"""

from __future__ import annotations

from collections.abc import Callable
from enum import IntEnum

import numpy as np

from aeroroof.config.sim_rtl import RTL_ALT_MIN_M, RTL_MIN_CONE_SLOPE, RtlConfig
from aeroroof.interfaces import Setpoint
from aeroroof.sim.ramp import LineRamp

__all__ = ["RtlPhase", "RtlFlight", "return_altitude", "stopping_distance", "stopping_offset"]


class RtlPhase(IntEnum):
    """The sub-modes of ArduCopter's RTL that the model flies (mode_rtl.h ``SubMode``)."""

    CLIMB = 0
    RETURN = 1
    LOITER = 2
    LAND = 3


def return_altitude(alt_m: float, dist_m: float, cfg: RtlConfig) -> float:
    """Return altitude above home (m) of ArduCopter's ``compute_return_target``.

    Parameters
    ----------
    alt_m
        Altitude above home where RTL starts (m, up positive).
    dist_m
        Horizontal distance from there to home (m).
    cfg
        RTL_ALT, RTL_CLIMB_MIN, RTL_CONE_SLOPE.

    Returns
    -------
    float
        ``max(cone(max(RTL_ALT, min_alt)), alt_m)`` with ``min_alt = max(RTL_ALT_MIN, alt_m +
        RTL_CLIMB_MIN)`` and the cone ``min(., max(dist * slope, min_alt))`` when the slope is
        at least RTL_MIN_CONE_SLOPE (no fence altitude and no rally points are modelled).
    """
    min_alt = max(RTL_ALT_MIN_M, alt_m + max(0.0, cfg.rtl_climb_min_m))
    target = max(cfg.rtl_alt_m, min_alt)
    if cfg.rtl_cone_slope >= RTL_MIN_CONE_SLOPE:
        target = min(target, max(dist_m * cfg.rtl_cone_slope, min_alt))
    return max(target, alt_m)  # "ensure we do not descend"


class RtlFlight:
    """One RTL from ``p0_G`` to home: the target of every controller tick.

    Parameters
    ----------
    p0_G : ndarray, shape (3,)
        Where RTL starts (estimate), G (m).
    home_G : ndarray, shape (3,)
        Home (where the vehicle armed), G (m).
    yaw : float
        Yaw held (rad).
    cfg
        The RTL parameters.
    climb : (speed, accel)
        WPNAV_SPEED_UP (m/s), WPNAV_ACCEL_Z (m/s^2).
    cruise : (speed, accel)
        WPNAV_SPEED (m/s), WPNAV_ACCEL (m/s^2).
    land
        Makes the LAND target when the final descent starts.
    t0
        Sim time of the mode change (s).

    Attributes
    ----------
    phase : RtlPhase
        The sub-mode flown now.
    alt_m : float
        The return altitude above home (m).
    """

    def __init__(
        self,
        p0_G: np.ndarray,
        home_G: np.ndarray,
        yaw: float,
        cfg: RtlConfig,
        climb: tuple[float, float],
        cruise: tuple[float, float],
        land: Callable[[], Callable[[float], Setpoint]],
        t0: float,
    ) -> None:
        p0 = np.asarray(p0_G, float).copy()
        self.home_G = np.asarray(home_G, float).copy()
        self.yaw = float(yaw)
        self.cfg = cfg
        self._cruise = cruise
        self._make_land = land
        self._land: Callable[[float], Setpoint] | None = None
        dist = float(np.linalg.norm(p0[:2] - self.home_G[:2]))
        self.alt_m = return_altitude(float(self.home_G[2] - p0[2]), dist, cfg)
        top = np.array([p0[0], p0[1], self.home_G[2] - self.alt_m])
        self._ramp = LineRamp(p0, top, climb[0], climb[1], t0)
        self._loiter_until = 0.0
        self.phase = RtlPhase.CLIMB

    def target(self, t: float) -> Setpoint:
        """Return the RTL target at sim time ``t`` (s), advancing the sub-mode when one is done."""
        if self.phase is RtlPhase.CLIMB and t >= self._ramp.t_end:
            above = np.array([self.home_G[0], self.home_G[1], self._ramp.p1[2]])
            self._ramp = LineRamp(self._ramp.p1, above, *self._cruise, t)
            self.phase = RtlPhase.RETURN
        if self.phase is RtlPhase.RETURN and t >= self._ramp.t_end:
            self._loiter_until = t + self.cfg.rtl_loit_time_s
            self.phase = RtlPhase.LOITER
        if self.phase is RtlPhase.LOITER and t >= self._loiter_until:
            self._land = self._make_land()
            self.phase = RtlPhase.LAND
        if self._land is not None:
            return self._land(t)
        p, v, a = self._ramp.at(t)
        return Setpoint(p_G=p, v_G=v, a_G=a, yaw=self.yaw)


def stopping_distance(speed: float, p: float, accel_max: float) -> float:
    """Distance to stop from ``speed`` under a sqrt controller (AP_Math ``stopping_distance``).

    Below ``accel_max / p`` the controller is linear (``speed / p``); above it the distance is
    ``accel_max / (2 p^2) + speed^2 / (2 accel_max)``.

    Parameters
    ----------
    speed : float
        Horizontal speed (m/s, >= 0).
    p : float
        Position gain PSC_POSXY_P (1/s).
    accel_max : float
        Horizontal acceleration limit (m/s^2).

    Returns
    -------
    float
        Stopping distance (m); ``speed^2 / (2 accel_max)`` when ``p`` is 0.
    """
    if accel_max <= 0.0:
        return 0.0
    if p <= 0.0:
        return speed * speed / (2.0 * accel_max)
    if speed < accel_max / p:
        return speed / p
    return accel_max / (2.0 * p * p) + speed * speed / (2.0 * accel_max)


def stopping_offset(v_xy: np.ndarray, p: float, accel_max: float, v_max: float) -> np.ndarray:
    """Offset of AC_PosControl's stopping point from the position (m), shape (2,).

    ``get_stopping_point_xy_cm``: the stopping distance of the speed (capped at ``v_max``)
    along the velocity.

    Parameters
    ----------
    v_xy : ndarray, shape (2,)
        Horizontal velocity in G (m/s).
    p, accel_max, v_max : float
        PSC_POSXY_P (1/s), acceleration limit (m/s^2), speed limit (m/s).
    """
    v = np.asarray(v_xy, float)
    speed = float(np.hypot(v[0], v[1]))
    if speed <= 0.0:
        return np.zeros(2)
    d = stopping_distance(min(speed, v_max), p, accel_max)
    return v * (d / speed)
