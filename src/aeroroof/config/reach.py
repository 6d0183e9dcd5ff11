"""Whether a mission can be flown at all: range, propeller clearance, tool stiffness.

These are checks of a whole, schema-valid mission (:func:`aeroroof.config.loader.load_mission`
and a campaign's conditions run them), so that a mission the vehicle cannot fly is refused at
load with the reason, not by the planner, a propeller strike or a physics instability:

- **Range (the geofence).** Every point of the mission (the deck's corners, the hold
  waypoint) lies within :data:`MAX_RANGE_M` horizontally and :data:`MAX_HEIGHT_M` vertically
  of the take-off point: the flights are line-of-sight test flights in a netted facility.
- **Propeller clearance.** With the tooltip on a nail point at the planned hover attitude, the
  rotor discs stay clear of the deck's plane by more than the tooltip's travel (the vehicle
  comes that much closer while pressing). Steep roofs with the mount angle following the slope
  fail this beyond about 50 deg for the paper's vehicle.
- **Tool stiffness.** The tooltip slide (``sim.airframe.tip_mass_kg`` on
  ``tool.spring_k_N_m``) oscillates at ``omega = sqrt(k / m_tip)``; explicit integration at
  ``sim.rates.physics_hz`` needs ``omega dt <= MAX_OMEGA_DT``.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

from aeroroof.geometry.rotations import matrix_from_euler_zyx
from aeroroof.geometry.tool import tooltip_in_vehicle

if TYPE_CHECKING:
    from aeroroof.config.models import MissionConfig

__all__ = ["MAX_HEIGHT_M", "MAX_OMEGA_DT", "MAX_RANGE_M", "flyability_problem"]

MAX_RANGE_M = 50.0
"""Farthest horizontal distance of a mission point from the take-off point (m)."""
MAX_HEIGHT_M = 30.0
"""Farthest vertical distance of a mission point from the take-off point (m)."""
MAX_OMEGA_DT = 1.0
"""Largest tooltip natural frequency times the physics step (rad) (stability bound 2)."""
FIRST_ROTOR_DEG = 22.5
"""Octo-X: the first rotor's angle from forward (deg); the others follow every 360/n deg."""


def _range_problem(m: MissionConfig) -> str | None:
    g = m.guidance
    corners = {}
    for pl in m.plane_frames():
        name = "roof deck" if m.targets is None else f"plane {pl.id!r}"
        for x in (0.0, pl.length_m):
            for y in (0.0, pl.width_m):
                corners[f"{name} corner (x_R, y_R) = ({x:g}, {y:g})"] = pl.T_R2G @ np.array(
                    [x, y, 0.0]
                )
    points = {"guidance.hold_waypoint_G_m": np.asarray(g.hold_waypoint_G_m), **corners}
    p0 = np.asarray(g.takeoff_G_m)
    for name, p in points.items():
        d = p - p0
        horizontal, vertical = math.hypot(d[0], d[1]), abs(d[2])
        if horizontal > MAX_RANGE_M or vertical > MAX_HEIGHT_M:
            return (
                f"{name} at {np.round(p, 3).tolist()} m (G) is {horizontal:.4g} m horizontally "
                f"and {vertical:.4g} m vertically from the take-off point: the mission must stay "
                f"within {MAX_RANGE_M:g} m and {MAX_HEIGHT_M:g} m of it (roof.corner_G_m, "
                "guidance.hold_waypoint_G_m, guidance.takeoff_G_m)"
            )
    return None


def nailing_prop_clearance_m(m: MissionConfig) -> float:
    """Smallest distance of the rotor discs to the deck's plane with the tip on a nail (m).

    Parameters
    ----------
    m : MissionConfig
        The mission (field values already valid).

    Returns
    -------
    float
        Over all nail points, at the planned hover attitude; negative when a disc cuts the
        plane.
    """
    planes = m.plane_frames()
    t = m.tool
    p_tip_V = tooltip_in_vehicle(t.w_m, t.l_m, t.h_m, m.delta)
    n = m.vehicle.rotor_count
    ang = np.radians(FIRST_ROTOR_DEG + 360.0 / n * np.arange(n))
    arm = m.vehicle.arm_radius_m
    hubs_V = np.stack([arm * np.cos(ang), arm * np.sin(ang), np.zeros(n)], axis=1)
    best = math.inf
    for p_nail_R, k in zip(m.nail_points_R(), m.nail_planes(), strict=True):
        # each nail on its own plane, the vehicle facing it (one plane: the deck)
        T, psi = planes[k].T_R2G, planes[k].psi
        R_G2R = T.R.T
        R_V2G = matrix_from_euler_zyx(psi, m.vehicle.hover_pitch, m.vehicle.hover_roll)
        normal_z_R = float((R_G2R @ R_V2G[:, 2])[2])
        reach = m.vehicle.prop_radius_m * math.sqrt(max(0.0, 1.0 - normal_z_R**2))
        p_V_G = T @ p_nail_R - R_V2G @ p_tip_V
        hubs_R = (R_G2R @ (p_V_G + hubs_V @ R_V2G.T - T.t).T).T
        best = min(best, float(-(hubs_R[:, 2].max() + reach)))
    return best


def flyability_problem(m: MissionConfig) -> str | None:
    """Why the mission cannot be flown (module docstring), or None when it can.

    Parameters
    ----------
    m : MissionConfig
        The mission, its fields already valid.

    Returns
    -------
    str or None
        A message naming the fields, their values and what is allowed.
    """
    problem = _range_problem(m)
    if problem is not None:
        return problem
    k, m_tip = m.tool.spring_k_N_m, m.sim.airframe.tip_mass_kg
    k_max = m_tip * (MAX_OMEGA_DT * m.sim.rates.physics_hz) ** 2
    if k > k_max:
        return (
            f"tool.spring_k_N_m: got {k:g}: non-physical for the simulated tooltip "
            f"(sim.airframe.tip_mass_kg {m_tip:g} kg at sim.rates.physics_hz "
            f"{m.sim.rates.physics_hz:g}): at most {k_max:.4g} N/m"
        )
    clearance = nailing_prop_clearance_m(m)
    if clearance <= m.tool.travel_m:
        return (
            f"roof.slope_deg {m.roof.slope_deg:g} with mount angle "
            f"{math.degrees(m.delta):.4g} deg: with the tooltip on a nail the propellers "
            f"would be {clearance:.3g} m from the deck (negative: through it); they need more "
            f"than the tool travel {m.tool.travel_m:g} m (lower the slope or fix "
            "tool.mount_angle_deg)"
        )
    return None
