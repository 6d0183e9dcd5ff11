"""The mission plan: the paper's nailing sequence as a time-parameterised vehicle trajectory.

Sequence: take-off (landed -> hold waypoint), hold, transfer (-> safety point 1), then per nail
i: hold at safety_i, approach i (safety_i -> beyond_i with the constant-velocity profile),
retract i (beyond_i -> safety_{i+1}; the last one beyond_N -> safety_N); finally return
(safety_N -> hold waypoint) and land (-> landed at the take-off point).

The tooltip trajectory is converted to the vehicle trajectory with the hover attitude
``R_V2G = Rz(psi_R) Ry(theta_V) Rx(phi_V)``: ``t_V^G = r^G - R_V2G r_t^V``. Since that attitude
is constant the vehicle path is the tooltip path shifted by a constant.

Documented discontinuity: at the approach -> retract switch the velocity jumps from v_f (the
planned approach continues to the beyond point) to 0 (the retract starts at rest) and the
acceleration may jump too; the position is continuous. In flight the tip is stopped by the
roof long before the beyond point and the executive re-plans the retract from the actual
state, so the jump is never commanded. Everywhere else position, velocity and acceleration
are continuous.
"""

from __future__ import annotations

import numpy as np

from aeroroof.config.models import MissionConfig
from aeroroof.geometry.rotations import matrix_from_euler_zyx
from aeroroof.geometry.tool import tooltip_in_vehicle
from aeroroof.guidance.mission_plan import (
    MissionPlan,
    NailWindow,
    TrajectorySamples,
    approach_with_window,
)
from aeroroof.guidance.segments import (
    Segment,
    SegmentKind,
    hold_segment,
    quintic_segment,
)
from aeroroof.guidance.targets_plan import plan_targets

__all__ = ["MissionPlan", "NailWindow", "TrajectorySamples", "plan_mission"]


def plan_mission(mission: MissionConfig) -> MissionPlan:
    """Plan the paper's nailing mission for ``mission`` (see the module docstring).

    A mission with ``targets`` (several shingles, possibly several planes) is planned by
    :func:`aeroroof.guidance.targets_plan.plan_targets`.
    """
    if mission.targets is not None:
        return plan_targets(mission)
    g, veh, tool, roof = mission.guidance, mission.vehicle, mission.tool, mission.roof
    T_R2G = roof.T_R2G()
    R_V2G = matrix_from_euler_zyx(roof.psi, veh.hover_pitch, veh.hover_roll)
    p_tip_V = tooltip_in_vehicle(tool.w_m, tool.l_m, tool.h_m, mission.delta)
    tip_offset_G = R_V2G @ p_tip_V

    p_nails_R = mission.shingle.nail_points_R()
    z_R = np.array([0.0, 0.0, 1.0])
    safety_R = p_nails_R - g.d_s_m * z_R
    beyond_R = p_nails_R + g.d_b_m * z_R
    safety_V = (T_R2G @ safety_R) - tip_offset_G  # vehicle positions in G
    beyond_V = (T_R2G @ beyond_R) - tip_offset_G

    takeoff = np.asarray(g.takeoff_G_m, float)
    landed = takeoff - np.array([0.0, 0.0, veh.landed_height_m])
    waypoint = np.asarray(g.hold_waypoint_G_m, float)
    vq, aq, tmin = g.transfer_v_max_m_s, g.transfer_a_max_m_s2, g.min_segment_s

    segs: list[Segment] = []
    windows: list[NailWindow] = []

    def add(seg: Segment) -> float:
        segs.append(seg)
        return seg.t_end

    t = add(quintic_segment(SegmentKind.TAKEOFF, 0.0, landed, waypoint, g.land_v_max_m_s, aq, tmin))
    if g.waypoint_hold_s > 0:
        t = add(hold_segment(t, waypoint, g.waypoint_hold_s))
    t = add(quintic_segment(SegmentKind.TRANSFER, t, waypoint, safety_V[0], vq, aq, tmin))
    n = len(p_nails_R)
    for i in range(n):
        if g.hold_s > 0:
            t = add(hold_segment(t, safety_V[i], g.hold_s))
        appr, window = approach_with_window(
            g, t, i + 1, safety_V[i], beyond_V[i],
            p_nails_R[i], T_R2G @ p_nails_R[i], safety_R[i], beyond_R[i],
        )  # fmt: skip
        windows.append(window)
        t = add(appr)
        nxt = safety_V[min(i + 1, n - 1)]
        t = add(quintic_segment(SegmentKind.RETRACT, t, beyond_V[i], nxt, vq, aq, tmin, i + 1))
    t = add(quintic_segment(SegmentKind.RETURN, t, safety_V[-1], waypoint, vq, aq, tmin))
    add(quintic_segment(SegmentKind.LAND, t, waypoint, landed, g.land_v_max_m_s, aq, tmin))
    return MissionPlan(mission, segs, windows, T_R2G, R_V2G, p_tip_V, roof.psi)
