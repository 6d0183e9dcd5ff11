"""The plan of a multi-shingle, multi-plane mission (a sortie): every nail on its own plane.

The sequence is today's (:mod:`aeroroof.guidance.plan`) with the nails of every target in
flight order, each with the safety, beyond and nail points of its own plane and the hover
attitude that faces that plane, ``R_V2G = Rz(psi_R) Ry(theta_V) Rx(phi_V)``:

- nails of one shingle: approach, then the retract straight to the next nail's safety point
  (the paper's pattern, as for a one-shingle mission);
- to the next shingle on the same plane: the retract back out along the plane's normal to
  the nail's own safety point, then a transfer to the next safety point: both lie ``d_s``
  off the plane, so the straight transfer stays ``d_s`` off it (the plane is flat);
- to a shingle on another plane: the retract to the safety point, a vertical climb to the
  transit height (the highest point of every plane of the mission plus the vehicle's reach
  below its origin and :data:`RIDGE_MARGIN_M`), a hover in which the yaw turns smoothly to
  face the new plane (``|dpsi| / PLAN_YAW_RATE_RAD_S``, at least ``guidance.hold_s``), a level
  transfer to above the next safety point and a vertical descent to it. Roof planes of a house
  do not overlap in plan view, so the column above a safety point (which lies ``d_s`` off its
  own plane, over that plane) meets no other plane;
- the first transfer (hold waypoint to the first safety point) and the return go the same way
  over the roof: up (or level) to the transit height, level, then vertically down (or up to
  the waypoint), never straight through a plane of the house;
- the take-off, hold waypoint and first transfer face the first nail's plane, the return and
  landing the last nail's.

One flight has one mount angle (the tool is bolted on): :class:`~aeroroof.config.models.
MissionConfig` refuses planes of different slopes when the mount follows the slope.
"""

from __future__ import annotations

import itertools
import math

import numpy as np

from aeroroof.config.models import MissionConfig
from aeroroof.geometry.rotations import matrix_from_euler_zyx
from aeroroof.geometry.tool import tooltip_in_vehicle
from aeroroof.geometry.transforms import Transform
from aeroroof.guidance.mission_plan import MissionPlan, NailWindow, approach_with_window
from aeroroof.guidance.segments import (
    Segment,
    SegmentKind,
    hold_segment,
    quintic_segment,
)

__all__ = [
    "PLAN_YAW_RATE_RAD_S",
    "RIDGE_MARGIN_M",
    "SAME_POINT_M",
    "over_roof",
    "plan_targets",
    "plane_top_z_G",
    "reach_below_m",
    "transit_height_G",
    "wrap_angle",
]

RIDGE_MARGIN_M = 0.5
"""Clearance of the vehicle's lowest reach (tooltip, rotor discs) over the highest point of the
roof on a transfer between planes (m): a margin for the 1-3 cm EKF/mocap position error
(realism.md sec. 1) and the position tracking of a quintic transfer (a few cm) that is large
enough for an operator to see from the ground."""

SAME_POINT_M = 1e-6
"""Via points closer than this to the previous point are dropped (m): no zero-length quintic."""

PLAN_YAW_RATE_RAD_S = math.radians(15.0)
"""Mean yaw rate of the turn between planes (rad/s); its smooth profile peaks at 1.875 times
it, 28 deg/s, under half of ArduPilot's default ATC_SLEW_YAW 6000 cdeg/s (sim.gains). A yaw
step slewed at the full 60 deg/s costs thrust authority (the octo-X mixer gives roll and pitch
priority over yaw): the MuJoCo vehicle sank 8 cm, which the lost-authority monitor aborted."""


def reach_below_m(mission: MissionConfig, p_tip_V: np.ndarray) -> float:
    """Farthest any part of the vehicle (tip, rotor discs) reaches from its origin (m).

    Parameters
    ----------
    mission : MissionConfig
        Its vehicle's arm and propeller radius.
    p_tip_V : ndarray, shape (3,)
        The tooltip in V (m).

    Returns
    -------
    float
        The reach (m).
    """
    v = mission.vehicle
    # every hub is arm_radius_m from the centre (octo-X ring), a disc reaches prop_radius_m more
    return max(float(np.linalg.norm(p_tip_V)), v.arm_radius_m + v.prop_radius_m)


def transit_height_G(mission: MissionConfig) -> float:
    """z_G (NED, m) of the vehicle origin on a transfer between planes (module docstring).

    Parameters
    ----------
    mission : MissionConfig
        The mission; every plane of :meth:`~aeroroof.config.models.MissionConfig.plane_frames`
        counts, with the outline's extent as its rectangle.

    Returns
    -------
    float
        The highest plane corner's z_G minus the vehicle's reach and :data:`RIDGE_MARGIN_M`.
    """
    p_tip_V = tooltip_in_vehicle(
        mission.tool.w_m, mission.tool.l_m, mission.tool.h_m, mission.delta
    )
    top = min(plane_top_z_G(pl.T_R2G, pl.length_m, pl.width_m) for pl in mission.plane_frames())
    return top - reach_below_m(mission, p_tip_V) - RIDGE_MARGIN_M


def plane_top_z_G(T_R2G: Transform, length_m: float, width_m: float) -> float:
    """z_G (NED, m) of the highest corner of a plane's rectangle ``[0, length] x [0, width]``.

    Parameters
    ----------
    T_R2G : Transform
        The plane's roof frame in G.
    length_m, width_m : float
        The rectangle's extent along x_R and y_R (m).

    Returns
    -------
    float
        The smallest z_G of the four corners (m).
    """
    top = math.inf
    for x in (0.0, length_m):
        for y in (0.0, width_m):
            top = min(top, float((T_R2G @ np.array([x, y, 0.0]))[2]))
    return top


def over_roof(a: np.ndarray, b: np.ndarray, z_transit: float) -> list[np.ndarray]:
    """Return the via points after ``a`` of a path from ``a`` to ``b`` (G, m) over the roof.

    Straight up (or nowhere) from ``a`` to the transit height, level to above ``b``, straight
    down to ``b``: off the verticals through ``a`` and ``b`` the path is at or above the
    transit height. Points that coincide with the one before are dropped.
    """
    up_a = np.array([a[0], a[1], min(z_transit, a[2])])
    up_b = np.array([b[0], b[1], min(z_transit, b[2])])
    out: list[np.ndarray] = []
    for p in (up_a, up_b, np.asarray(b, float)):
        prev = out[-1] if out else np.asarray(a, float)
        if np.linalg.norm(p - prev) > SAME_POINT_M:
            out.append(p)
    return out


def _pairs(points: list[np.ndarray]) -> list[tuple[np.ndarray, np.ndarray]]:
    """Return the consecutive pairs of ``points``."""
    return list(itertools.pairwise(points))


def wrap_angle(a: float) -> float:
    """Angle wrapped to (-pi, pi] (rad)."""
    return math.atan2(math.sin(a), math.cos(a))


def plan_targets(mission: MissionConfig) -> MissionPlan:
    """Plan a mission with ``targets`` (module docstring).

    Parameters
    ----------
    mission : MissionConfig
        A mission whose ``targets`` is set.

    Returns
    -------
    MissionPlan
        With ``planes``, ``segment_yaw`` and ``segment_plane``; the windows carry each nail's
        plane, shingle and roof-wide number.
    """
    tg = mission.targets
    assert tg is not None
    g, veh, tool = mission.guidance, mission.vehicle, mission.tool
    planes = mission.plane_frames()
    p_tip_V = tooltip_in_vehicle(tool.w_m, tool.l_m, tool.h_m, mission.delta)
    R_V2G_of = [matrix_from_euler_zyx(pl.psi, veh.hover_pitch, veh.hover_roll) for pl in planes]
    p_nails_R = mission.nail_points_R()
    plane_of = mission.nail_planes()
    shingle_of = tg.nail_shingles()
    numbers = [n.nail for s in tg.shingles for n in s.nails]
    z_R = np.array([0.0, 0.0, 1.0])
    safety_R = p_nails_R - g.d_s_m * z_R
    beyond_R = p_nails_R + g.d_b_m * z_R
    safety_V = np.stack(
        [planes[k].T_R2G @ safety_R[i] - R_V2G_of[k] @ p_tip_V for i, k in enumerate(plane_of)]
    )
    beyond_V = np.stack(
        [planes[k].T_R2G @ beyond_R[i] - R_V2G_of[k] @ p_tip_V for i, k in enumerate(plane_of)]
    )
    z_transit = transit_height_G(mission)

    takeoff = np.asarray(g.takeoff_G_m, float)
    landed = takeoff - np.array([0.0, 0.0, veh.landed_height_m])
    waypoint = np.asarray(g.hold_waypoint_G_m, float)
    vq, aq, tmin = g.transfer_v_max_m_s, g.transfer_a_max_m_s2, g.min_segment_s

    segs: list[Segment] = []
    seg_yaw: list[float] = []
    seg_plane: list[int] = []
    windows: list[NailWindow] = []

    seg_yaw0: list[float] = []

    def add(seg: Segment, k: int, yaw_start: float | None = None) -> float:
        segs.append(seg)
        seg_yaw.append(planes[k].psi)
        seg_yaw0.append(planes[k].psi if yaw_start is None else yaw_start)
        seg_plane.append(k)
        return seg.t_end

    k0 = plane_of[0]
    t = add(
        quintic_segment(SegmentKind.TAKEOFF, 0.0, landed, waypoint, g.land_v_max_m_s, aq, tmin), k0
    )
    if g.waypoint_hold_s > 0:
        t = add(hold_segment(t, waypoint, g.waypoint_hold_s), k0)
    # from the hold waypoint over the roof (never through it) down to the first safety point
    for a, b in _pairs([waypoint, *over_roof(waypoint, safety_V[0], z_transit)]):
        t = add(quintic_segment(SegmentKind.TRANSFER, t, a, b, vq, aq, tmin), k0)
    n = len(p_nails_R)
    for i in range(n):
        k = plane_of[i]
        if g.hold_s > 0:
            t = add(hold_segment(t, safety_V[i], g.hold_s), k)
        appr, window = approach_with_window(
            g, t, i + 1, safety_V[i], beyond_V[i],
            p_nails_R[i], planes[k].T_R2G @ p_nails_R[i], safety_R[i], beyond_R[i],
            plane=k, shingle=shingle_of[i].number, roof_nail=numbers[i],
        )  # fmt: skip
        windows.append(window)
        t = add(appr, k)
        last = i == n - 1
        same_shingle = not last and shingle_of[i + 1] is shingle_of[i]
        nxt = safety_V[i + 1] if same_shingle else safety_V[i]
        t = add(quintic_segment(SegmentKind.RETRACT, t, beyond_V[i], nxt, vq, aq, tmin, i + 1), k)
        if last or same_shingle:
            continue
        k1 = plane_of[i + 1]
        if k1 == k:
            t = add(
                quintic_segment(
                    SegmentKind.TRANSFER, t, safety_V[i], safety_V[i + 1], vq, aq, tmin
                ),
                k,
            )
            continue
        down = safety_V[i + 1]
        up0 = np.array([safety_V[i][0], safety_V[i][1], min(z_transit, safety_V[i][2])])
        up1 = np.array([down[0], down[1], min(z_transit, down[2])])
        t = add(quintic_segment(SegmentKind.TRANSFER, t, safety_V[i], up0, vq, aq, tmin), k)
        turn_s = max(
            g.hold_s, abs(wrap_angle(planes[k1].psi - planes[k].psi)) / PLAN_YAW_RATE_RAD_S
        )
        t = add(hold_segment(t, up0, turn_s), k1, yaw_start=planes[k].psi)
        t = add(quintic_segment(SegmentKind.TRANSFER, t, up0, up1, vq, aq, tmin), k1)
        t = add(quintic_segment(SegmentKind.TRANSFER, t, up1, down, vq, aq, tmin), k1)
    k_last = plane_of[-1]
    for a, b in _pairs([safety_V[-1], *over_roof(safety_V[-1], waypoint, z_transit)]):
        t = add(quintic_segment(SegmentKind.RETURN, t, a, b, vq, aq, tmin), k_last)
    add(quintic_segment(SegmentKind.LAND, t, waypoint, landed, g.land_v_max_m_s, aq, tmin), k_last)
    return MissionPlan(
        mission,
        segs,
        windows,
        planes[k0].T_R2G,
        R_V2G_of[k0],
        p_tip_V,
        planes[k0].psi,
        planes=planes,
        segment_yaw=seg_yaw,
        segment_plane=seg_plane,
        segment_yaw_start=seg_yaw0,
    )
