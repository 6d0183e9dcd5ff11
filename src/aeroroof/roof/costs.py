"""Flight-time costs of a sortie with the planner's own segments (aeroroof.guidance).

A sortie is flown as :func:`aeroroof.guidance.plan_mission` flies a mission: take-off (landed
-> hold waypoint, at ``land_v_max``), a waypoint hold, transfer to the first safety point, then
per nail a hold at its safety point, the constant-velocity approach to its beyond point and a
retract to the next nail's safety point (the last one back to its own), return to the
waypoint and land. Every segment between rest points is a quintic of duration
:func:`aeroroof.guidance.quintic.rest_to_rest_duration` (what ``quintic_segment`` gives from
rest), the approach :class:`aeroroof.guidance.ConstantVelocityProfile` over ``d_s + d_b``.
Vehicle positions are the tooltip points less the tip offset ``R_V2G p_tip_V`` of the plane's
hover attitude (yaw of the plane, the mission's hover pitch and roll, delta from the slope).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property

import numpy as np

from aeroroof.config.models import MissionConfig
from aeroroof.geometry.rotations import matrix_from_euler_zyx
from aeroroof.geometry.tool import tooltip_in_vehicle
from aeroroof.geometry.transforms import Transform
from aeroroof.guidance.profile import ConstantVelocityProfile
from aeroroof.guidance.quintic import (
    PEAK_ACCEL_FACTOR,
    PEAK_SPEED_FACTOR,
    rest_to_rest_duration,
)

__all__ = ["SegmentCosts", "rest_to_rest_s", "vehicle_points_G"]


def rest_to_rest_s(distance: np.ndarray, v_max: float, a_max: float, t_min: float) -> np.ndarray:
    """Vectorised :func:`aeroroof.guidance.quintic.rest_to_rest_duration` (s).

    Parameters
    ----------
    distance : ndarray, any shape
        Distances between rest points (m).
    v_max, a_max, t_min : float
        Speed (m/s) and acceleration (m/s^2) limits and the shortest duration (s).

    Returns
    -------
    ndarray, shape of ``distance``
        Durations (s).
    """
    d = np.abs(np.asarray(distance, float))
    return np.maximum(
        t_min,
        np.maximum(PEAK_SPEED_FACTOR * d / v_max, np.sqrt(PEAK_ACCEL_FACTOR * d / a_max)),
    )


def vehicle_points_G(
    mission: MissionConfig, T_R2G: Transform, yaw: float, slope: float, nails_R: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Vehicle positions at the safety and beyond points of nails on one plane.

    Parameters
    ----------
    mission : MissionConfig
        Vehicle, tool and guidance.
    T_R2G : Transform
        The plane's roof frame in G.
    yaw, slope : float
        The plane's yaw psi_R and slope alpha (rad).
    nails_R : ndarray, shape (n, 2)
        Nail points (x_R, y_R) on the deck surface (m).

    Returns
    -------
    safety_G, beyond_G : ndarray, shape (n, 3)
        Vehicle positions in G (NED, m).
    """
    g, veh = mission.guidance, mission.vehicle
    R_V2G = matrix_from_euler_zyx(yaw, veh.hover_pitch, veh.hover_roll)
    tip = tooltip_in_vehicle(
        mission.tool.w_m, mission.tool.l_m, mission.tool.h_m, mission.tool.delta(slope)
    )
    off = R_V2G @ tip
    p = np.column_stack([nails_R, np.zeros(len(nails_R))])
    z = np.array([0.0, 0.0, 1.0])
    return T_R2G @ (p - g.d_s_m * z) - off, T_R2G @ (p + g.d_b_m * z) - off


@dataclass(frozen=True)
class SegmentCosts:
    """The planner's segment durations for a mission's guidance limits (s).

    Attributes
    ----------
    mission : MissionConfig
        Whose guidance and vehicle set the limits.
    """

    mission: MissionConfig

    @cached_property
    def per_nail_s(self) -> float:
        """Hold at the safety point plus the approach to the beyond point (s)."""
        g = self.mission.guidance
        prof = ConstantVelocityProfile(g.v_f_m_s, g.a_max_m_s2, g.d_s_m + g.d_b_m)
        return g.hold_s + prof.t_f

    def transfer_s(self, a: np.ndarray, b: np.ndarray) -> np.ndarray:
        """Rest-to-rest transfer or retract between vehicle points (s).

        Parameters
        ----------
        a, b : ndarray, shape (..., 3)
            Start and end points in G (m), broadcast.

        Returns
        -------
        ndarray, shape (...)
            Durations (s).
        """
        g = self.mission.guidance
        d = np.linalg.norm(np.asarray(b, float) - np.asarray(a, float), axis=-1)
        return rest_to_rest_s(d, g.transfer_v_max_m_s, g.transfer_a_max_m_s2, g.min_segment_s)

    def transfer_one_s(self, a: np.ndarray, b: np.ndarray) -> float:
        """One rest-to-rest transfer (s), :func:`rest_to_rest_duration` itself.

        Parameters
        ----------
        a, b : ndarray, shape (3,)
            Start and end points in G (m).

        Returns
        -------
        float
            The duration (s).
        """
        g = self.mission.guidance
        return rest_to_rest_duration(
            math.dist(a, b), g.transfer_v_max_m_s, g.transfer_a_max_m_s2, g.min_segment_s
        )

    def takeoff_land_s(self, site_G: np.ndarray, waypoint_G: np.ndarray) -> float:
        """Take-off (landed -> waypoint), waypoint hold and landing together (s).

        Parameters
        ----------
        site_G : ndarray, shape (3,)
            Take-off site on the ground in G (m).
        waypoint_G : ndarray, shape (3,)
            Hold waypoint in G (m).

        Returns
        -------
        float
            The duration (s).
        """
        g, veh = self.mission.guidance, self.mission.vehicle
        landed = np.asarray(site_G, float) - np.array([0.0, 0.0, veh.landed_height_m])
        d = float(np.linalg.norm(np.asarray(waypoint_G, float) - landed))
        one = float(
            rest_to_rest_s(np.array(d), g.land_v_max_m_s, g.transfer_a_max_m_s2, g.min_segment_s)
        )
        return 2.0 * one + g.waypoint_hold_s

    def last_retract_s(self) -> float:
        """Return the last nail's retract, beyond point back to its own safety point (s)."""
        g = self.mission.guidance
        return float(
            rest_to_rest_s(
                np.array(g.d_s_m + g.d_b_m),
                g.transfer_v_max_m_s,
                g.transfer_a_max_m_s2,
                g.min_segment_s,
            )
        )
