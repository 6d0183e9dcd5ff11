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

from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from aeroroof.config.models import MissionConfig
from aeroroof.geometry.rotations import matrix_from_euler_zyx
from aeroroof.geometry.tool import tooltip_in_vehicle
from aeroroof.geometry.transforms import Transform
from aeroroof.guidance.segments import (
    Segment,
    SegmentKind,
    hold_segment,
    line_segment,
    quintic_segment,
)

__all__ = ["MissionPlan", "NailWindow", "TrajectorySamples", "plan_mission"]


@dataclass(frozen=True)
class NailWindow:
    """When and where nail ``nail`` (from 1) may be fired.

    Attributes
    ----------
    nail : int
        Nail index from 1.
    t_open, t_contact, t_close : float
        The window opens when the planned tip is ``window_lead_m`` from the surface, the planned
        tip crosses the nail point at ``t_contact``, the window closes at the end of the
        approach (s).
    p_nail_R, p_nail_G : ndarray, shape (3,)
        Nail point in R and G (m).
    p_safety_R, p_beyond_R : ndarray, shape (3,)
        Tooltip safety and beyond points in R (m).
    """

    nail: int
    t_open: float
    t_contact: float
    t_close: float
    p_nail_R: np.ndarray
    p_nail_G: np.ndarray
    p_safety_R: np.ndarray
    p_beyond_R: np.ndarray


@dataclass(frozen=True)
class TrajectorySamples:
    """The plan sampled at n times: vehicle state in G and the tooltip in G and R.

    Attributes
    ----------
    t : ndarray, shape (n,)
        Times (s).
    p, v, a : ndarray, shape (n, 3)
        Vehicle position (m), velocity (m/s) and acceleration (m/s^2) in G.
    yaw : ndarray, shape (n,)
        Vehicle yaw (rad), the hover attitude's.
    p_tip_G, p_tip_R : ndarray, shape (n, 3)
        Planned tooltip position in G and in R (m).
    segment_index : ndarray of int, shape (n,)
        Index into :attr:`MissionPlan.segments` of the segment active at each time.
    """

    t: np.ndarray
    p: np.ndarray
    v: np.ndarray
    a: np.ndarray
    yaw: np.ndarray
    p_tip_G: np.ndarray
    p_tip_R: np.ndarray
    segment_index: np.ndarray


class MissionPlan:
    """Ordered segments, nail windows and the frames they were planned with.

    Parameters
    ----------
    mission : MissionConfig
        The mission planned.
    segments : list of Segment
        The segments in time order, tiling [0, duration].
    windows : list of NailWindow
        One per nail, in nail order.
    T_R2G : Transform
        Roof frame R to ground frame G.
    R_V2G : ndarray, shape (3, 3)
        Hover attitude: vehicle frame V to G.
    p_tip_V : ndarray, shape (3,)
        Tooltip in V (m).
    yaw : float
        Hover yaw (rad).
    """

    def __init__(
        self,
        mission: MissionConfig,
        segments: list[Segment],
        windows: list[NailWindow],
        T_R2G: Transform,
        R_V2G: np.ndarray,
        p_tip_V: np.ndarray,
        yaw: float,
    ) -> None:
        self.mission = mission
        self.segments = tuple(segments)
        self.windows = tuple(windows)
        self.T_R2G = T_R2G
        self.R_V2G = np.asarray(R_V2G, float)
        self.p_tip_V = np.asarray(p_tip_V, float)
        self.yaw = float(yaw)
        pieces = [pc for seg in self.segments for pc in seg.pieces]
        self._starts = np.array([pc.t_start for pc in pieces])
        self._durs = np.array([pc.t_end - pc.t_start for pc in pieces])
        self._coeffs = np.stack([pc.coeffs for pc in pieces])
        self._seg_of_piece = np.array(
            [k for k, seg in enumerate(self.segments) for _ in seg.pieces], dtype=int
        )
        self._tip_offset_G = self.R_V2G @ self.p_tip_V
        self._T_G2R = T_R2G.inverse()

    @property
    def duration(self) -> float:
        """Total planned time from take-off to touchdown (s)."""
        return self.segments[-1].t_end

    @property
    def nail_count(self) -> int:
        """Number of nails."""
        return len(self.windows)

    @property
    def time_per_nail(self) -> float:
        """From the first hold at safety_1 to the end of the last retract, per nail (s)."""
        first = next(k for k, s in enumerate(self.segments) if s.kind is SegmentKind.APPROACH)
        t0 = self.segments[first - 1].t_start if first > 0 else self.segments[first].t_start
        t1 = max(s.t_end for s in self.segments if s.kind is SegmentKind.RETRACT)
        return (t1 - t0) / max(1, self.nail_count)

    def tip_from_vehicle(self, p_G: np.ndarray) -> np.ndarray:
        """Planned tooltip position for vehicle positions, under the hover attitude.

        Parameters
        ----------
        p_G : ndarray, shape (3,) or (n, 3)
            Vehicle positions in G (m).

        Returns
        -------
        ndarray, shape of ``p_G``
            Tooltip positions in G (m).
        """
        return np.asarray(p_G, float) + self._tip_offset_G

    def vehicle_from_tip(self, p_tip_G: np.ndarray) -> np.ndarray:
        """Vehicle position that puts the tooltip at ``p_tip_G``, under the hover attitude.

        Parameters
        ----------
        p_tip_G : ndarray, shape (3,) or (n, 3)
            Tooltip positions in G (m).

        Returns
        -------
        ndarray, shape of ``p_tip_G``
            Vehicle positions in G (m).
        """
        return np.asarray(p_tip_G, float) - self._tip_offset_G

    def segment_at(self, t: float) -> Segment:
        """Return the segment active at time ``t`` (s): the first before 0, the last after."""
        k = int(np.clip(np.searchsorted(self._starts, t, side="right") - 1, 0, None))
        return self.segments[self._seg_of_piece[k]]

    def sample(self, t: npt.ArrayLike) -> TrajectorySamples:
        """Sample the plan, held at its ends.

        Parameters
        ----------
        t : float or array_like, shape (n,)
            Times (s), in any order.

        Returns
        -------
        TrajectorySamples
            The samples in the order of ``t`` (n = 1 for a scalar).
        """
        t = np.atleast_1d(np.asarray(t, float))
        order = None if np.all(np.diff(t) >= 0) else np.argsort(t, kind="stable")
        ts = t if order is None else t[order]
        k = np.clip(np.searchsorted(self._starts, ts, side="right") - 1, 0, len(self._starts) - 1)
        p = np.empty((t.size, 3))
        v = np.empty((t.size, 3))
        a = np.empty((t.size, 3))
        # Times are sorted, so each piece owns one contiguous slice: evaluate slice by slice.
        bounds = np.searchsorted(k, np.arange(len(self._starts) + 1))
        for j in range(len(self._starts)):
            lo, hi = bounds[j], bounds[j + 1]
            if lo == hi:
                continue
            c = self._coeffs[j]
            tau = np.clip(ts[lo:hi] - self._starts[j], 0.0, self._durs[j])[:, None]
            p[lo:hi] = ((((c[5] * tau + c[4]) * tau + c[3]) * tau + c[2]) * tau + c[1]) * tau + c[0]
            v[lo:hi] = (((5 * c[5] * tau + 4 * c[4]) * tau + 3 * c[3]) * tau + 2 * c[2]) * tau + c[
                1
            ]
            a[lo:hi] = ((20 * c[5] * tau + 12 * c[4]) * tau + 6 * c[3]) * tau + 2 * c[2]
        seg = self._seg_of_piece[k]
        if order is not None:
            inv = np.empty_like(order)
            inv[order] = np.arange(order.size)
            p, v, a, seg = p[inv], v[inv], a[inv], seg[inv]
        p_tip_G = p + self._tip_offset_G
        return TrajectorySamples(
            t=t,
            p=p,
            v=v,
            a=a,
            yaw=np.full(t.size, self.yaw),
            p_tip_G=p_tip_G,
            p_tip_R=self._T_G2R @ p_tip_G,
            segment_index=seg,
        )


def plan_mission(mission: MissionConfig) -> MissionPlan:
    """Plan the paper's nailing mission for ``mission`` (see the module docstring)."""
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
        appr = line_segment(
            SegmentKind.APPROACH, t, safety_V[i], beyond_V[i], g.v_f_m_s, g.a_max_m_s2, i + 1
        )
        prof = appr.profile
        assert prof is not None
        windows.append(
            NailWindow(
                nail=i + 1,
                t_open=t + prof.time_at(g.d_s_m - min(g.window_lead_m, g.d_s_m)),
                t_contact=t + prof.time_at(g.d_s_m),
                t_close=appr.t_end,
                p_nail_R=p_nails_R[i],
                p_nail_G=T_R2G @ p_nails_R[i],
                p_safety_R=safety_R[i],
                p_beyond_R=beyond_R[i],
            )
        )
        t = add(appr)
        nxt = safety_V[min(i + 1, n - 1)]
        t = add(quintic_segment(SegmentKind.RETRACT, t, beyond_V[i], nxt, vq, aq, tmin, i + 1))
    t = add(quintic_segment(SegmentKind.RETURN, t, safety_V[-1], waypoint, vq, aq, tmin))
    add(quintic_segment(SegmentKind.LAND, t, waypoint, landed, g.land_v_max_m_s, aq, tmin))
    return MissionPlan(mission, segs, windows, T_R2G, R_V2G, p_tip_V, roof.psi)
