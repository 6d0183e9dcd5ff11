"""Flight-time costs of a sortie: the segments :mod:`aeroroof.guidance.targets_plan` flies.

A sortie file is flown as :func:`aeroroof.guidance.plan_mission` plans it (targets_plan's
module docstring); these are the same segments, vectorised (numpy) over nails, from the same
functions and constants:

- take-off (landed -> hold waypoint, at ``land_v_max``), the waypoint hold, and the landing;
- from the waypoint to the first safety point and back from the last one *over the roof*
  (:func:`~aeroroof.guidance.targets_plan.over_roof`: up to the transit height, level, down;
  via points within ``SAME_POINT_M`` of the one before dropped, as the planner drops them);
- per nail the hold at its safety point (``hold_s``) and the constant-velocity approach to
  its beyond point (:class:`~aeroroof.guidance.ConstantVelocityProfile` over ``d_s + d_b``);
- within a shingle the retract from the beyond point straight to the next nail's safety point
  (one quintic);
- to the next shingle: the retract back to the nail's own safety point, then on the same
  plane one rest-to-rest transfer to the next safety point; on another plane a vertical climb
  to the transit height, the turn hold ``max(hold_s, |dpsi| / PLAN_YAW_RATE_RAD_S)``, a level
  transfer and a vertical descent (four segments).

Every segment between rest points lasts :func:`aeroroof.guidance.quintic.rest_to_rest_duration`
(the start of ``quintic_duration``'s search, which a rest-to-rest quintic meets). The transit
height of a sortie is :func:`~aeroroof.guidance.targets_plan.transit_height_G` of the planes the
sortie file lists (each plane's outline extent as its rectangle, :func:`transit_z_G`).
Vehicle positions are the tooltip points less the tip offset ``R_V2G p_tip_V`` of the plane's
hover attitude (yaw of the plane, the mission's hover pitch and roll, delta from the slope).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property

import numpy as np

from aeroroof.config.models import MissionConfig
from aeroroof.geometry.rotations import matrix_from_euler_zyx
from aeroroof.geometry.tool import tooltip_in_vehicle
from aeroroof.geometry.transforms import Transform
from aeroroof.guidance.profile import ConstantVelocityProfile
from aeroroof.guidance.quintic import PEAK_ACCEL_FACTOR, PEAK_SPEED_FACTOR
from aeroroof.guidance.targets_plan import (
    PLAN_YAW_RATE_RAD_S,
    RIDGE_MARGIN_M,
    SAME_POINT_M,
    reach_below_m,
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


def _norm(v: np.ndarray) -> np.ndarray:
    return np.linalg.norm(v, axis=-1)


@dataclass(frozen=True)
class SegmentCosts:
    """The planner's segment durations for a mission's guidance limits (s).

    Attributes
    ----------
    mission : MissionConfig
        Whose guidance and vehicle set the limits.
    """

    mission: MissionConfig
    _reach: dict[float, float] = field(default_factory=dict, compare=False, repr=False)

    def r2r_s(self, distance: np.ndarray) -> np.ndarray:
        """Rest-to-rest transfer, retract or return over ``distance`` (m) (s), any shape."""
        g = self.mission.guidance
        return rest_to_rest_s(
            distance, g.transfer_v_max_m_s, g.transfer_a_max_m_s2, g.min_segment_s
        )

    @cached_property
    def per_nail_s(self) -> float:
        """Hold at the safety point plus the approach to the beyond point (s)."""
        g = self.mission.guidance
        prof = ConstantVelocityProfile(g.v_f_m_s, g.a_max_m_s2, g.d_s_m + g.d_b_m)
        return (g.hold_s if g.hold_s > 0 else 0.0) + prof.t_f

    @cached_property
    def own_retract_s(self) -> float:
        """The retract from a beyond point back to its own safety point (s)."""
        g = self.mission.guidance
        return float(self.r2r_s(np.array(g.d_s_m + g.d_b_m)))

    def reach_m(self, slope: float) -> float:
        """Return the vehicle's reach below its origin at a plane slope (rad) (m), the planner's."""
        if slope not in self._reach:  # memo: one tooltip per slope
            t = self.mission.tool
            tip = tooltip_in_vehicle(t.w_m, t.l_m, t.h_m, t.delta(slope))
            self._reach[slope] = reach_below_m(self.mission, tip)
        return self._reach[slope]

    def transit_z_G(self, plane_tops_z_G: np.ndarray, slope: float) -> float:
        """Return a sortie's transit height (z_G, m), as ``targets_plan.transit_height_G``.

        Parameters
        ----------
        plane_tops_z_G : ndarray, shape (k,)
            :func:`~aeroroof.guidance.targets_plan.plane_top_z_G` of each plane the sortie
            lists (m).
        slope : float
            The mission's slope, that of its first nail's plane (rad): it sets the mount.

        Returns
        -------
        float
            z_G of the vehicle origin between planes (m).
        """
        return float(np.min(plane_tops_z_G)) - self.reach_m(slope) - RIDGE_MARGIN_M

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
        return 2.0 * one + (g.waypoint_hold_s if g.waypoint_hold_s > 0 else 0.0)

    def over_roof_s(self, a: np.ndarray, b: np.ndarray, z_t: float) -> np.ndarray:
        """Return the duration of the path from ``a`` to ``b`` over the roof, as ``over_roof`` (s).

        Parameters
        ----------
        a, b : ndarray, shape (..., 3)
            Start and end in G (m), broadcast.
        z_t : float
            Transit height z_G (m).

        Returns
        -------
        ndarray, shape (...)
            Durations (s): up (or nowhere), level, down, a via point within ``SAME_POINT_M``
            of the one kept before it dropped.
        """
        a, b = np.broadcast_arrays(np.asarray(a, float), np.asarray(b, float))
        up_a = a.copy()
        up_a[..., 2] = np.minimum(z_t, a[..., 2])
        up_b = b.copy()
        up_b[..., 2] = np.minimum(z_t, b[..., 2])
        total = np.zeros(a.shape[:-1])
        prev = a
        for p in (up_a, up_b, b):
            d = _norm(p - prev)
            keep = d > SAME_POINT_M
            total = total + np.where(keep, self.r2r_s(d), 0.0)
            prev = np.where(keep[..., None], p, prev)
        return total

    def link_s(
        self,
        s_a: np.ndarray,
        s_b: np.ndarray,
        psi_a: np.ndarray | float,
        psi_b: np.ndarray | float,
        same_plane: np.ndarray | bool,
        z_t: float,
    ) -> np.ndarray:
        """From the last nail of a shingle (at its beyond point) to the next shingle's first.

        Parameters
        ----------
        s_a, s_b : ndarray, shape (..., 3)
            Safety points of the two nails in G (m), broadcast.
        psi_a, psi_b : ndarray, shape (...), or float
            Yaw of their planes (rad).
        same_plane : ndarray of bool, shape (...), or bool
            Whether they lie on one plane.
        z_t : float
            Transit height z_G (m).

        Returns
        -------
        ndarray, shape (...)
            The retract to the own safety point plus the transfer (s): one quintic on the same
            plane; climb, turn hold, level, descent to another plane.
        """
        g = self.mission.guidance
        s_a, s_b = np.broadcast_arrays(np.asarray(s_a, float), np.asarray(s_b, float))
        same = self.r2r_s(_norm(s_b - s_a))
        za = np.minimum(z_t, s_a[..., 2])
        zb = np.minimum(z_t, s_b[..., 2])
        climb = self.r2r_s(s_a[..., 2] - za)
        level = self.r2r_s(
            np.sqrt(
                (s_b[..., 0] - s_a[..., 0]) ** 2 + (s_b[..., 1] - s_a[..., 1]) ** 2 + (zb - za) ** 2
            )
        )
        down = self.r2r_s(s_b[..., 2] - zb)
        dpsi = np.asarray(psi_b, float) - np.asarray(psi_a, float)
        turn = np.maximum(
            g.hold_s, np.abs(np.arctan2(np.sin(dpsi), np.cos(dpsi))) / PLAN_YAW_RATE_RAD_S
        )
        other = climb + turn + level + down
        return self.own_retract_s + np.where(same_plane, same, other)

    def inner_s(
        self,
        safety_G: np.ndarray,
        beyond_G: np.ndarray,
        shingle: np.ndarray,
        plane: np.ndarray,
        psi: np.ndarray,
        z_t: float,
    ) -> float:
        """From the first safety point (after arriving) to the last one (retracted) (s).

        Parameters
        ----------
        safety_G, beyond_G : ndarray, shape (n, 3)
            The nails' vehicle points in flight order (m).
        shingle, plane : ndarray of int, shape (n,)
            Each nail's shingle and plane.
        psi : ndarray, shape (n,)
            Yaw of each nail's plane (rad).
        z_t : float
            Transit height z_G (m).

        Returns
        -------
        float
            Holds, approaches, retracts and transfers between shingles (s).
        """
        n = len(safety_G)
        t = n * self.per_nail_s + self.own_retract_s
        if n < 2:
            return t
        same_sh = shingle[1:] == shingle[:-1]
        within = self.r2r_s(_norm(safety_G[1:] - beyond_G[:-1]))
        t += float(np.sum(within[same_sh]))
        cut = ~same_sh
        if cut.any():
            i = np.flatnonzero(cut)
            links = self.link_s(
                safety_G[i], safety_G[i + 1], psi[i], psi[i + 1], plane[i] == plane[i + 1], z_t
            )
            t += float(np.sum(links))
        return t
