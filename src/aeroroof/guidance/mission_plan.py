"""The mission plan's containers: nail windows, trajectory samples, the plan itself.

:func:`aeroroof.guidance.plan.plan_mission` builds a :class:`MissionPlan`. A one-shingle
mission's plan has one deck plane and one hover attitude; a multi-shingle, multi-plane one
(:mod:`aeroroof.guidance.targets_plan`) carries every plane and, per segment, the yaw that
faces its plane and the plane the tip is measured in (``segment_yaw``, ``segment_plane``).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from aeroroof.config.models import GuidanceConfig, MissionConfig
from aeroroof.config.targets import PlaneFrame
from aeroroof.geometry.rotations import matrix_from_euler_zyx
from aeroroof.geometry.transforms import Transform
from aeroroof.guidance.segments import Segment, SegmentKind, line_segment

__all__ = ["MissionPlan", "NailWindow", "TrajectorySamples", "approach_with_window"]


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
    plane : int
        Index of the nail's plane in :attr:`MissionPlan.planes` (0 for a one-shingle mission);
        ``p_*_R`` are in that plane's R.
    shingle : int
        Roof-wide number of the nail's shingle (0: the one shingle of a one-shingle mission).
    roof_nail : int
        Roof-wide nail number (the layout's; ``nail`` for a one-shingle mission).
    """

    nail: int
    t_open: float
    t_contact: float
    t_close: float
    p_nail_R: np.ndarray
    p_nail_G: np.ndarray
    p_safety_R: np.ndarray
    p_beyond_R: np.ndarray
    plane: int = 0
    shingle: int = 0
    roof_nail: int = 0


def approach_with_window(
    g: GuidanceConfig,
    t: float,
    nail: int,
    safety_V: np.ndarray,
    beyond_V: np.ndarray,
    p_nail_R: np.ndarray,
    p_nail_G: np.ndarray,
    p_safety_R: np.ndarray,
    p_beyond_R: np.ndarray,
    plane: int = 0,
    shingle: int = 0,
    roof_nail: int = 0,
) -> tuple[Segment, NailWindow]:
    """Return the approach of nail ``nail`` from its safety point at ``t`` and its window.

    Parameters
    ----------
    g : GuidanceConfig
        v_f, a_max, d_s and the window lead.
    t : float
        Start of the approach (s).
    nail : int
        Nail index in the plan (from 1).
    safety_V, beyond_V : ndarray, shape (3,)
        Vehicle positions at the safety and beyond points, G (m).
    p_nail_R, p_nail_G, p_safety_R, p_beyond_R : ndarray, shape (3,)
        The nail point in R and G, the tooltip's safety and beyond points in R (m).
    plane, shingle, roof_nail : int
        The window's labels (:class:`NailWindow`).

    Returns
    -------
    (Segment, NailWindow)
        The constant-velocity approach to the beyond point; the window opens where the
        planned tip is ``window_lead_m`` from the surface, ``t_contact`` at ``d_s`` along,
        closes at the approach's end.
    """
    appr = line_segment(SegmentKind.APPROACH, t, safety_V, beyond_V, g.v_f_m_s, g.a_max_m_s2, nail)
    prof = appr.profile
    assert prof is not None
    window = NailWindow(
        nail=nail,
        t_open=t + prof.time_at(g.d_s_m - min(g.window_lead_m, g.d_s_m)),
        t_contact=t + prof.time_at(g.d_s_m),
        t_close=appr.t_end,
        p_nail_R=p_nail_R,
        p_nail_G=p_nail_G,
        p_safety_R=p_safety_R,
        p_beyond_R=p_beyond_R,
        plane=plane,
        shingle=shingle,
        roof_nail=roof_nail,
    )
    return appr, window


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
    planes : sequence of PlaneFrame, optional
        Every deck plane (multi-plane plans); None: the one plane ``T_R2G``.
    segment_yaw : sequence of float, optional
        Per segment, the yaw held on it (rad), at its end; None: ``yaw`` throughout.
    segment_yaw_start : sequence of float, optional
        Per segment, the yaw at its start (rad); a segment whose start and end yaw differ (the
        turn between planes) turns smoothly, ``s(tau) = 10 tau^3 - 15 tau^4 + 6 tau^5`` of the
        wrapped difference over its duration. None: ``segment_yaw``.
    segment_plane : sequence of int, optional
        Per segment, the index of the plane its tip is measured in; None: plane 0.

    With ``planes`` the attributes ``T_R2G``, ``R_V2G`` and ``yaw`` are those of the first
    nail's plane; :meth:`yaw_at`, :meth:`plane_at` and :meth:`sample` give the segment's.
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
        planes: Sequence[PlaneFrame] | None = None,
        segment_yaw: Sequence[float] | None = None,
        segment_plane: Sequence[int] | None = None,
        segment_yaw_start: Sequence[float] | None = None,
    ) -> None:
        self.mission = mission
        self.segments = tuple(segments)
        self.windows = tuple(windows)
        self.T_R2G = T_R2G
        self.R_V2G = np.asarray(R_V2G, float)
        self.p_tip_V = np.asarray(p_tip_V, float)
        self.yaw = float(yaw)
        self._pitch_roll = (
            float(mission.vehicle.hover_pitch),
            float(mission.vehicle.hover_roll),
        )
        pieces = [pc for seg in self.segments for pc in seg.pieces]
        self._starts = np.array([pc.t_start for pc in pieces])
        self._durs = np.array([pc.t_end - pc.t_start for pc in pieces])
        self._coeffs = np.stack([pc.coeffs for pc in pieces])
        self._seg_of_piece = np.array(
            [k for k, seg in enumerate(self.segments) for _ in seg.pieces], dtype=int
        )
        self._tip_offset_G = self.R_V2G @ self.p_tip_V
        self._T_G2R = T_R2G.inverse()
        self.multi = segment_yaw is not None
        self.planes: tuple[PlaneFrame, ...] = (
            tuple(planes)
            if planes is not None
            else (PlaneFrame("roof", T_R2G, float("nan"), float("nan"), self.yaw),)
        )
        n_seg = len(self.segments)
        self.segment_yaw = np.asarray(
            segment_yaw if segment_yaw is not None else [self.yaw] * n_seg, float
        )
        self.segment_yaw_start = np.asarray(
            segment_yaw_start if segment_yaw_start is not None else self.segment_yaw, float
        )
        self.segment_plane = np.asarray(
            segment_plane if segment_plane is not None else [0] * n_seg, int
        )
        self._seg_index = {id(seg): k for k, seg in enumerate(self.segments)}
        # per segment: the tip's offset from the vehicle in G under that segment's hover yaw
        self._seg_tip_offset_G = np.stack(
            [
                matrix_from_euler_zyx(float(y), self._pitch_roll[0], self._pitch_roll[1])
                @ self.p_tip_V
                for y in self.segment_yaw
            ]
        )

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

    def segment_index_at(self, t: float) -> int:
        """Index of the segment active at time ``t`` (s): the first before 0, the last after."""
        k = int(np.clip(np.searchsorted(self._starts, t, side="right") - 1, 0, None))
        return int(self._seg_of_piece[k])

    def yaw_at(self, t: float) -> float:
        """Planned yaw at time ``t`` (rad): the hover yaw of the plane of the segment."""
        if not self.multi:
            return self.yaw
        return self._yaw_in(self.segment_index_at(t), t)

    def _yaw_in(self, k: int, t: float) -> float:
        """Yaw on segment ``k`` at time ``t`` (rad): constant, or the turn (class docstring)."""
        y0, y1 = float(self.segment_yaw_start[k]), float(self.segment_yaw[k])
        if y0 == y1:
            return y1
        seg = self.segments[k]
        tau = min(max((t - seg.t_start) / max(seg.t_end - seg.t_start, 1e-9), 0.0), 1.0)
        dy = math.atan2(math.sin(y1 - y0), math.cos(y1 - y0))
        return y0 + dy * tau**3 * (10.0 - 15.0 * tau + 6.0 * tau**2)

    def yaw_of(self, seg: Segment, t: float, default: float | None = None) -> float:
        """Planned yaw on plan segment ``seg`` at time ``t`` (rad).

        ``default`` (else :attr:`yaw`) for a segment that is not one of the plan's (a path
        re-planned from the state).
        """
        if not self.multi:
            return self.yaw
        k = self._seg_index.get(id(seg))
        if k is None or self.segments[k] is not seg:
            return self.yaw if default is None else default
        return self._yaw_in(k, t)

    def plane_at(self, t: float) -> PlaneFrame:
        """Return the plane the tip is measured in at time ``t`` (s)."""
        return self.planes[int(self.segment_plane[self.segment_index_at(t)])]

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
        if self.multi:
            return self._sample_multi(t, p, v, a, seg)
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

    def _sample_multi(
        self, t: np.ndarray, p: np.ndarray, v: np.ndarray, a: np.ndarray, seg: np.ndarray
    ) -> TrajectorySamples:
        """Sample a multi-plane plan: yaw and tip offset per segment, tip in its plane's R."""
        p_tip_G = p + self._seg_tip_offset_G[seg]
        yaw = self.segment_yaw[seg].copy()
        for i in np.flatnonzero(self.segment_yaw_start[seg] != self.segment_yaw[seg]):
            # a turn: the yaw and the tip's offset of the instant
            yaw[i] = self._yaw_in(int(seg[i]), float(t[i]))
            R = matrix_from_euler_zyx(float(yaw[i]), self._pitch_roll[0], self._pitch_roll[1])
            p_tip_G[i] = p[i] + R @ self.p_tip_V
        p_tip_R = np.empty_like(p_tip_G)
        planes = self.segment_plane[seg]
        for j, pl in enumerate(self.planes):
            sel = planes == j
            if np.any(sel):
                p_tip_R[sel] = pl.T_R2G.inverse() @ p_tip_G[sel]
        return TrajectorySamples(
            t=t,
            p=p,
            v=v,
            a=a,
            yaw=yaw,
            p_tip_G=p_tip_G,
            p_tip_R=p_tip_R,
            segment_index=seg,
        )
