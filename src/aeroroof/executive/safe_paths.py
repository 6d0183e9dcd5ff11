"""Re-planned paths that stay off the deck: back off along the roof normal, then go.

A re-planned path (:func:`aeroroof.executive.paths.path_from_state`) is a quintic from the
vehicle's estimated state, so it keeps the vehicle's velocity: one moving into the roof
carries on into it before it turns (issue 12: one carried the tip 38 cm through the deck's
plane). :func:`constrained_path` keeps that quintic when its samples pass
:func:`aeroroof.executive.hazards.path_hazard` (every nominal retract does: it leaves the deck
along the approach line), and otherwise flies first to rest at a point ``path_backoff_m``
away from the roof along its normal (-z_R), then to the target, inserting a waypoint
``path_backoff_m`` off the roof above the target when the straight way still fails.
"""

from __future__ import annotations

from dataclasses import dataclass
from itertools import pairwise

import numpy as np

from aeroroof.executive.config import ExecutiveConfig
from aeroroof.executive.guards import BelievedDeck
from aeroroof.executive.hazards import path_hazard
from aeroroof.executive.paths import path_from_state
from aeroroof.geometry.rotations import matrix_from_euler_zyx
from aeroroof.guidance.segments import Piece, Segment, SegmentKind, quintic_segment

__all__ = ["PathGuard", "constrained_path"]


@dataclass(frozen=True)
class PathGuard:
    """What :func:`constrained_path` needs besides the path: the deck, the limits.

    Attributes
    ----------
    deck : BelievedDeck
        Believed deck and rotors.
    config : ExecutiveConfig
        Margins, geofence, ``path_backoff_m``.
    """

    deck: BelievedDeck
    config: ExecutiveConfig

    @property
    def away_G(self) -> np.ndarray:
        """Unit vector away from the roof (-z_R) in G, shape (3,)."""
        return -self.deck.R_G2R[2, :]


def _chain(
    kind: SegmentKind,
    t0: float,
    points: list[np.ndarray],
    v0: np.ndarray,
    limits: tuple[float, float, float],
    nail: int | None,
) -> Segment:
    pieces: list[Piece] = []
    t, v = t0, v0
    for a, b in pairwise(points):
        seg = quintic_segment(kind, t, a, b, *limits, nail, v0=v, a0=np.zeros(3))
        pieces.extend(seg.pieces)
        t, v = seg.t_end, np.zeros(3)
    return Segment(kind, tuple(pieces), nail)


def constrained_path(
    kind: SegmentKind,
    t0: float,
    p0_G: np.ndarray,
    v0_G: np.ndarray,
    euler: np.ndarray,
    pf_G: np.ndarray,
    limits: tuple[float, float, float],
    guard: PathGuard,
    nail: int | None = None,
) -> tuple[Segment, str]:
    """Plan a path from the estimated state to rest at ``pf_G`` that keeps the rotors off the deck.

    Parameters
    ----------
    kind, t0, nail
        As :func:`~aeroroof.executive.paths.path_from_state`.
    p0_G, v0_G : ndarray, shape (3,)
        Estimated position (m) and velocity (m/s) in G.
    euler : ndarray, shape (3,)
        Estimated ZYX attitude (rad), held along the check.
    pf_G : ndarray, shape (3,)
        Target, vehicle in G (m).
    limits : (v_max, a_max, t_min)
        Speed (m/s), acceleration (m/s^2), shortest piece (s).
    guard
        Deck and limits.

    Returns
    -------
    (Segment, str)
        The path, and "" for the direct quintic or what made it back off (for the log).
    """
    p0, v0, pf = (np.asarray(x, float) for x in (p0_G, v0_G, pf_G))
    direct = path_from_state(kind, t0, p0, v0, pf, *limits, nail)
    yaw, pitch, roll = (float(a) for a in euler)
    R = matrix_from_euler_zyx(yaw, pitch, roll)
    why = path_hazard(direct, R, guard.deck, guard.config)
    if why is None:
        return direct, ""
    away = guard.away_G * guard.config.path_backoff_m
    back = p0 + away
    seg = _chain(kind, t0, [p0, back, pf], v0, limits, nail)
    if path_hazard(seg, R, guard.deck, guard.config) is None:
        return seg, f"direct path {why}; back off {guard.config.path_backoff_m} m first"
    seg = _chain(kind, t0, [p0, back, pf + away, pf], v0, limits, nail)
    how = f"direct path {why}; back off, then via a waypoint off the roof above the target"
    still = path_hazard(seg, R, guard.deck, guard.config)
    if still is not None:
        # No candidate passes: fly the one that backs off first, and say so (never silently).
        how += f"; that path too fails the check ({still}): flown as the least bad"
    return seg, how
