"""The gust hold at a standoff above the deck: where to hold, how the hold gives way, the way back.

A gust beyond the limits (the reliability campaign's 6-12 m/s against the ~5 m/s the vehicle
holds) carries the vehicle metres, and the rotors' translational lift balloons it up metres
too; when the gust stops, the autopilot's wound-up integrators and the distance to its setpoint
fly it back at several m/s. Held 25 cm off a 45 deg deck (the safety point) that return, or
the drift itself, puts a rotor on the deck. So the gust hold here

* holds at a **standoff**: the retract's start moved out along the roof normal until the lowest
  point of a rotor disc, with the vehicle tilted ``gust_tilt_deg``, is ``gust_standoff_m`` above
  the believed deck's highest point. A horizontal drift (the gusts are horizontal) then passes
  over the deck whichever way it goes, and a drop of up to ``gust_standoff_m`` stays off it;
* **gives way**: once the vehicle is at or above the standoff height, its anchor follows it
  horizontally to within ``gust_leash_m``, and upwards (a balloon) to within ``gust_leash_m``;
  never down. The autopilot is thus never asked to sprint back to a point metres away, and the
  anchor stays at the standoff height;
* **goes back from the standoff only**: once calm, a path to the next nail's standoff point
  (its safety point moved out along the normal to the standoff height; a straight line between
  two points above the standoff height stays above it) and in along the normal to the safety
  point, the nominal approach line; the return to the hold waypoint likewise via the waypoint
  raised to the standoff height.

Only the estimate and the believed geometry (:class:`~aeroroof.executive.guards.BelievedDeck`)
are used. Frames: G = NED ground (altitude is ``-z_G``), R = roof (z_R into the roof).
"""

from __future__ import annotations

import math
from itertools import pairwise

import numpy as np

from aeroroof.executive.config import ExecutiveConfig
from aeroroof.executive.guards import BelievedDeck
from aeroroof.guidance.segments import Piece, Segment, SegmentKind, quintic_segment

__all__ = ["GustStandoff", "deck_top_altitude_m", "leash_anchor", "standoff_path"]

_MIN_UP = 1e-6
"""Least upward component (-z_G) of the roof's outward normal (-): a vertical wall has none."""


def deck_top_altitude_m(deck: BelievedDeck) -> float:
    """Altitude (m, ``-z_G``) of the believed deck's highest point (a corner of its top face)."""
    corners_R = np.array(
        [[x, y, 0.0] for x in (0.0, deck.length_m) for y in (0.0, deck.width_m)], float
    )
    corners_G = corners_R @ deck.R_G2R + deck.t_R2G  # R_R2G = R_G2R.T, applied to rows
    return float(np.max(-corners_G[:, 2]))


class GustStandoff:
    """Standoff geometry of the gust hold for one believed deck and one configuration.

    Parameters
    ----------
    deck
        The believed deck and rotor discs.
    config
        ``gust_standoff_m`` (not None), ``gust_tilt_deg``, ``gust_leash_m``.

    Attributes
    ----------
    height_m : float
        Least altitude (m, ``-z_G``) of the vehicle origin at a standoff: deck top +
        ``gust_standoff_m`` + the disc dip ``span_m sin(gust_tilt_deg)``.
    away_G : ndarray, shape (3,)
        Unit outward roof normal (-z_R) in G.
    """

    def __init__(self, deck: BelievedDeck, config: ExecutiveConfig) -> None:
        if config.gust_standoff_m is None:
            raise ValueError("GustStandoff needs gust_standoff_m, got None (the feature is off)")
        self.deck = deck
        self.config = config
        dip = deck.span_m * math.sin(math.radians(config.gust_tilt_deg))
        self.height_m = deck_top_altitude_m(deck) + config.gust_standoff_m + dip
        self.away_G = -np.asarray(deck.R_G2R[2, :], float)
        if -self.away_G[2] < _MIN_UP:
            raise ValueError(
                f"gust standoff: the roof normal has no upward component ({self.away_G}); "
                "a vertical deck cannot be climbed away from"
            )

    def clear_m(self, p_G: np.ndarray) -> float:
        """Height (m) of the vehicle origin at ``p_G`` (G, m, shape (3,)) above the standoff.

        Negative below the standoff height.
        """
        return float(-p_G[2] - self.height_m)

    def point(self, p_G: np.ndarray) -> np.ndarray:
        """``p_G`` (G, m, shape (3,)) moved out along the roof normal to the standoff height.

        A point at or above the height is returned unchanged (a copy), shape (3,).
        """
        p = np.asarray(p_G, float).copy()
        short = -self.clear_m(p)
        if short <= 0.0:
            return p
        return p + self.away_G * (short / -self.away_G[2])


def leash_anchor(
    anchor_G: np.ndarray, p_G: np.ndarray, standoff: GustStandoff, leash_m: float
) -> np.ndarray:
    """Move the gust hold's anchor for one tick: it gives way to a vehicle blown off it.

    Parameters
    ----------
    anchor_G : ndarray, shape (3,)
        Anchor now (G, m), at or above the standoff height.
    p_G : ndarray, shape (3,)
        Estimated vehicle position (G, m).
    standoff
        The standoff height.
    leash_m : float
        Farthest the anchor stays from the vehicle, horizontally and upwards (m), > 0.

    Returns
    -------
    ndarray, shape (3,)
        The new anchor (G, m): moved horizontally to within ``leash_m`` of the vehicle when the
        vehicle is at or above the standoff height (horizontal motion is then harmless), and
        up to within ``leash_m`` below a vehicle above it; never lowered, so it stays at or
        above the standoff height.
    """
    a = np.asarray(anchor_G, float).copy()
    p = np.asarray(p_G, float)
    if standoff.clear_m(p) >= 0.0:
        d = a[:2] - p[:2]
        n = float(np.hypot(d[0], d[1]))
        if n > leash_m:
            a[:2] = p[:2] + d * (leash_m / n)
    # NED: up is -z; the anchor rises to leash_m below a vehicle that ballooned above it.
    a[2] = min(a[2], p[2] + leash_m)
    return a


def standoff_path(
    kind: SegmentKind,
    t0: float,
    p0_G: np.ndarray,
    v0_G: np.ndarray,
    via_G: list[np.ndarray],
    limits: tuple[float, float, float],
    nail: int | None = None,
) -> Segment:
    """Quintic pieces from the estimated state through ``via_G`` to rest at the last point.

    Each piece starts at rest except the first (from ``v0_G``); each is a straight line in
    space (a rest-to-rest quintic), so a piece between two points above the standoff height
    stays above it.

    Parameters
    ----------
    kind : SegmentKind
        Kind of the path.
    t0 : float
        Start time (s).
    p0_G, v0_G : ndarray, shape (3,)
        Estimated position (m) and velocity (m/s) in G.
    via_G : list of ndarray, each shape (3,)
        Points to pass at rest, the last one the end (G, m); at least one.
    limits : (v_max, a_max, t_min)
        Speed (m/s), acceleration (m/s^2), shortest piece (s).
    nail : int, optional
        Nail the path belongs to.

    Returns
    -------
    Segment
        The path.
    """
    points = [np.asarray(p0_G, float)] + [np.asarray(p, float) for p in via_G]
    pieces: list[Piece] = []
    t, v = t0, np.asarray(v0_G, float)
    for a, b in pairwise(points):
        if pieces and float(np.linalg.norm(b - a)) == 0.0:
            continue  # a via point that is already where the previous piece ends
        seg = quintic_segment(kind, t, a, b, *limits, nail, v0=v, a0=np.zeros(3))
        pieces.extend(seg.pieces)
        t, v = seg.t_end, np.zeros(3)
    return Segment(kind, tuple(pieces), nail)
