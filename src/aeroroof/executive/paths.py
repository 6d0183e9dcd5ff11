"""Where the executive goes besides the plan: plan look-ups and paths re-planned in flight.

Re-planned paths (retract after a fire or a failed attempt, abort retract, stop, return,
transfer after a gust) are quintics from the vehicle's **estimated** state, so the commanded
position starts where the vehicle is and the commanded velocity is the vehicle's velocity:
the vehicle is never asked to jump. After a fire this drops the pressing offset (the plan's
setpoint is past the roof surface while the tip is stopped on it): that releases the contact
force without moving the vehicle.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from aeroroof.guidance.plan import MissionPlan, NailWindow
from aeroroof.guidance.segments import Segment, SegmentKind, quintic_segment

__all__ = ["PlanIndex", "index_plan", "path_from_state", "stop_point", "MIN_STOP_DISTANCE_M"]

MIN_STOP_DISTANCE_M = 1e-3
"""A stop shorter than this (m) is a hover in place: the quintic still gets its minimum time."""


@dataclass(frozen=True)
class PlanIndex:
    """Segment indices and vehicle positions (G, NED, m) the executive needs from a plan.

    Attributes
    ----------
    approach : dict[int, int]
        Nail -> index of its approach segment.
    retry_resume : dict[int, int]
        Nail -> segment to resume for another attempt (the hold before its approach, or the
        approach itself when there is no hold).
    next_resume : dict[int, int]
        Nail -> segment after the plan's retract of that nail.
    safety_p : dict[int, ndarray]
        Nail -> vehicle position at its safety point (start of the approach).
    next_p : dict[int, ndarray]
        Nail -> end of the plan's retract of that nail (next safety point).
    windows : dict[int, NailWindow]
        Nail -> its window.
    land : int
        Index of the landing segment.
    waypoint_p : ndarray, shape (3,)
        Hold waypoint (start of the landing).
    nails : tuple[int, ...]
        Nails in flying order.
    """

    approach: dict[int, int]
    retry_resume: dict[int, int]
    next_resume: dict[int, int]
    safety_p: dict[int, np.ndarray]
    next_p: dict[int, np.ndarray]
    windows: dict[int, NailWindow]
    land: int
    waypoint_p: np.ndarray
    nails: tuple[int, ...]


def _nail_of(seg: Segment, kind: SegmentKind, k: int) -> int:
    if seg.nail is None:
        raise ValueError(f"plan segment {k} ({kind.value}) has no nail index")
    return seg.nail


def index_plan(plan: MissionPlan) -> PlanIndex:
    """Index ``plan``'s segments; raises if it lacks the paper's structure.

    The structure is: per nail an approach followed by a retract of the same nail, and one
    landing segment at the end starting at the hold waypoint.
    """
    segs = plan.segments
    approach: dict[int, int] = {}
    retry: dict[int, int] = {}
    nxt: dict[int, int] = {}
    safety: dict[int, np.ndarray] = {}
    next_p: dict[int, np.ndarray] = {}
    for k, seg in enumerate(segs):
        if seg.kind is SegmentKind.APPROACH:
            i = _nail_of(seg, seg.kind, k)
            approach[i] = k
            retry[i] = k - 1 if k > 0 and segs[k - 1].kind is SegmentKind.HOLD else k
            safety[i] = seg.state(seg.t_start)[0]
        elif seg.kind is SegmentKind.RETRACT:
            i = _nail_of(seg, seg.kind, k)
            nxt[i] = k + 1
            next_p[i] = seg.state(seg.t_end)[0]
    lands = [k for k, s in enumerate(segs) if s.kind is SegmentKind.LAND]
    if not lands:
        raise ValueError("plan has no land segment")
    land = lands[-1]
    windows = {w.nail: w for w in plan.windows}
    nails = tuple(sorted(approach, key=approach.__getitem__))
    for i in nails:
        if i not in nxt or i not in windows:
            raise ValueError(f"plan's nail {i} lacks a retract segment or a window")
        if nxt[i] >= len(segs):
            raise ValueError(f"plan's retract of nail {i} is the last segment")
    waypoint = segs[land].state(segs[land].t_start)[0]
    return PlanIndex(approach, retry, nxt, safety, next_p, windows, land, waypoint, nails)


def path_from_state(
    kind: SegmentKind,
    t0: float,
    p0_G: np.ndarray,
    v0_G: np.ndarray,
    pf_G: np.ndarray,
    v_max: float,
    a_max: float,
    t_min: float,
    nail: int | None = None,
) -> Segment:
    """Plan a quintic from the vehicle's state at ``t0`` to rest at ``pf_G``.

    Parameters
    ----------
    kind : SegmentKind
        Segment kind (for the record).
    t0 : float
        Start time on the autopilot clock (s).
    p0_G, v0_G : ndarray, shape (3,)
        Estimated position (m) and velocity (m/s) in G, NED; the acceleration starts at zero.
    pf_G : ndarray, shape (3,)
        Target position in G (m).
    v_max, a_max, t_min : float
        Speed (m/s) and acceleration (m/s^2) limits and shortest duration (s).
    nail : int, optional
        Nail concerned, if any.

    Returns
    -------
    Segment
        One quintic piece from ``t0`` on the autopilot clock.
    """
    return quintic_segment(
        kind,
        t0,
        np.asarray(p0_G, float),
        np.asarray(pf_G, float),
        v_max,
        a_max,
        t_min,
        nail,
        v0=np.asarray(v0_G, float),
        a0=np.zeros(3),
    )


def stop_point(p_G: np.ndarray, v_G: np.ndarray, a_max: float) -> np.ndarray:
    """Where a vehicle stops when it brakes at constant deceleration: ``p + v |v| / (2 a_max)``.

    Parameters
    ----------
    p_G : ndarray, shape (3,)
        Position in G (m).
    v_G : ndarray, shape (3,)
        Velocity in G (m/s).
    a_max : float
        Braking deceleration (m/s^2), positive.

    Returns
    -------
    ndarray, shape (3,)
        Stop point in G (m); ``p_G`` itself when the stopping distance is below
        :data:`MIN_STOP_DISTANCE_M`.
    """
    p, v = np.asarray(p_G, float), np.asarray(v_G, float)
    speed = float(np.linalg.norm(v))
    if speed * speed / (2.0 * a_max) < MIN_STOP_DISTANCE_M:
        return p.copy()
    return p + v * speed / (2.0 * a_max)
