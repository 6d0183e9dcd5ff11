"""Monitors that prevent a strike: predicted propeller clearance, geofence, path check.

They keep the rotors off the deck, and every re-planned path too.

:func:`detect_hazard` is pure, like :func:`aeroroof.executive.faults.detect_fault`: it looks
``clearance_horizon_s`` ahead at constant velocity from the ESTIMATE (never the simulator's
truth) with the believed geometry (:class:`~aeroroof.executive.guards.BelievedDeck`) and says
whether a rotor disc would come closer to the deck than ``prop_clearance_margin_m`` or the
vehicle would enter the no-go volume. :func:`path_hazard` samples a path the same way.
"""

from __future__ import annotations

import numpy as np

from aeroroof.executive.config import ExecutiveConfig
from aeroroof.executive.faults import Fault
from aeroroof.executive.guards import BelievedDeck, hubs_G, predict_pose
from aeroroof.executive.roof_decks import RoofDecks
from aeroroof.executive.states import MissionState, Reason
from aeroroof.guidance.segments import Segment
from aeroroof.interfaces import VehicleState

__all__ = ["HAZARD_SCOPE", "PATH_SAMPLE_S", "detect_hazard", "path_hazard"]

S = MissionState

HAZARD_SCOPE = frozenset(
    {S.TAKEOFF, S.HOLD, S.TRANSFER, S.APPROACH, S.CONTACT, S.FIRED, S.RETRACT, S.RETURN}
)
"""Nominal flight: an abort path is already going away (and is itself checked as a path)."""

PATH_SAMPLE_S = 0.02
"""A re-planned path is checked every this long (s): 1 cm at 0.5 m/s."""

CLEARANCE_TOL_M = 1e-3
"""A path may not bring a disc closer than its start by more than this (m): sampling noise."""


def _points(deck: BelievedDeck | RoofDecks, p_G: np.ndarray, R_V2G: np.ndarray) -> np.ndarray:
    # np.vstack of two 2-D blocks is their concatenation on axis 0 (without its dispatch)
    return np.concatenate((np.asarray(p_G, float)[None, :], hubs_G(p_G, R_V2G, deck.hubs_V)))


def _far_from_deck(deck: BelievedDeck, p_G: np.ndarray, config: ExecutiveConfig) -> bool:
    """Whether no point within the rotor span of ``p_G`` can trip either check (exact bound).

    Every hub is ``|hubs_V|`` from the origin and every disc point ``prop_radius_m`` from its
    hub, so all lie within ``span`` of the origin. If the origin is more than ``span`` plus the
    clearance margin in front of the deck's plane (and in front of the geofence's depth), every
    such point has clearance above the margin (over the deck it is -z_R, off it at least
    |min(z_R, 0)|) and none is in the no-go volume; likewise if the origin's in-plane distance
    from the outline exceeds ``span`` plus the larger of the margin and the geofence margin.
    The checks are skipped only then, so the decisions are the same.
    """
    c = config
    margin = c.prop_clearance_margin_m if c.prop_clearance_margin_m is not None else -np.inf
    span = deck.span_m + 1e-9
    q = deck.to_R(p_G)
    depth = c.geofence_depth_m if c.geofence else np.inf
    if q[2] < min(-margin, depth) - span:
        return True
    dx = max(0.0, -q[0], q[0] - deck.length_m)
    dy = max(0.0, -q[1], q[1] - deck.width_m)
    # The clearance: the disc rims are within span of the origin, the deck is the outline.
    far_clear = bool(np.hypot(dx, dy) > margin + span)
    if not c.geofence:
        return far_clear
    # The no-go volume is the outline widened by the margin on every side: a box, so the
    # distance is to the widened box (the origin may be within the margin in x and y at once).
    g = c.geofence_margin_m
    far_fence = bool(np.hypot(max(0.0, dx - g), max(0.0, dy - g)) > span)
    return far_clear and far_fence


def _far(deck: BelievedDeck | RoofDecks, p_G: np.ndarray, config: ExecutiveConfig) -> bool:
    """:func:`_far_from_deck` of one deck, or of every plane of a multi-plane roof."""
    if isinstance(deck, RoofDecks):
        return all(_far_from_deck(d, p_G, config) for d in deck.decks)
    return _far_from_deck(deck, p_G, config)


def detect_hazard(
    state: MissionState,
    est: VehicleState,
    deck: BelievedDeck | RoofDecks,
    config: ExecutiveConfig,
) -> Fault | None:
    """Find the predicted strike or geofence entry on this tick's estimate, if any.

    Parameters
    ----------
    state
        Executive state before this tick's step; only :data:`HAZARD_SCOPE` is checked.
    est
        The autopilot's estimate (a lost estimate is :func:`detect_fault`'s).
    deck
        Believed deck and rotors; every plane of a multi-plane plan
        (:class:`~aeroroof.executive.roof_decks.RoofDecks`: the nearest plane counts).
    config
        ``prop_clearance_margin_m``, ``clearance_horizon_s``, the geofence fields.

    Returns
    -------
    Fault | None
        Reason PROP_CLEARANCE or GEOFENCE with the numbers.
    """
    c = config
    if state not in HAZARD_SCOPE or not est.position_healthy:
        return None
    for h in (0.0, c.clearance_horizon_s):
        if _far(deck, np.asarray(est.p_G, float) + h * np.asarray(est.v_G, float), c):
            continue  # the same origin predict_pose gives; its attitude is not needed then
        p, R = predict_pose(est.p_G, est.v_G, est.euler, h)
        if c.prop_clearance_margin_m is not None:
            d = deck.disc_clearance(p, R)
            if d < c.prop_clearance_margin_m:
                detail = (
                    f"predicted disc clearance {d:.3f} m in {h:.2f} s "
                    f"< {c.prop_clearance_margin_m} m"
                )
                return Fault(Reason.PROP_CLEARANCE, detail)
        if c.geofence and deck.in_no_go(
            _points(deck, p, R), c.geofence_depth_m, c.geofence_margin_m
        ):
            return Fault(Reason.GEOFENCE, f"predicted inside the no-go volume in {h:.2f} s")
    return None


def path_hazard(
    seg: Segment, R_V2G: np.ndarray, deck: BelievedDeck, config: ExecutiveConfig
) -> str | None:
    """Whether the path ``seg`` would bring the rotors onto the deck or into the no-go volume.

    Sampled every :data:`PATH_SAMPLE_S` at the attitude ``R_V2G`` (the estimate's, held):
    within ``path_clearance_floor_m`` of the deck no disc may come closer to it than it starts
    (less :data:`CLEARANCE_TOL_M`); further out, not closer than ``path_clearance_floor_m``;
    and no sample of the origin or a hub may be in the no-go volume
    unless the start already is (then it must not go deeper).

    Returns
    -------
    str | None
        What is wrong, None when the path is clear.
    """
    c = config
    n = max(2, int(np.ceil(seg.duration / PATH_SAMPLE_S)) + 1)
    ts = np.linspace(seg.t_start, seg.t_end, n)
    p0 = seg.state(seg.t_start)[0]
    d0 = deck.disc_clearance(p0, R_V2G)
    floor = min(d0 - CLEARANCE_TOL_M, c.path_clearance_floor_m)
    fenced0 = c.geofence and deck.in_no_go(
        _points(deck, p0, R_V2G), c.geofence_depth_m, c.geofence_margin_m
    )
    for t in ts:
        p = seg.state(float(t))[0]
        d = deck.disc_clearance(p, R_V2G)
        if d < floor:
            return f"disc clearance {d:.3f} m at t {t - seg.t_start:.2f} s < {floor:.3f} m"
        pts = _points(deck, p, R_V2G)
        if (
            c.geofence
            and not fenced0
            and deck.in_no_go(pts, c.geofence_depth_m, c.geofence_margin_m)
        ):
            return f"enters the no-go volume at t {t - seg.t_start:.2f} s"
    return None
