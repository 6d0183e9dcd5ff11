"""Where a vertical descent is clear of the deck: its footprint and the way out of it.

LAND (the autopilot's mode, the executive's last resort when the estimate is lost, and the
vehicle's own EKF failsafe) descends vertically. Next to a sloped roof the deck is below the
vehicle's front rotors, so LAND in place comes down on it (the 10,000-flight benchmark:
mocap jitter, ``abort_land`` and ``abort_return`` strikes). A descent is clear when no
rotor-disc point, widened by a margin, is above the deck's outline seen from above
(:func:`over_footprint`); :func:`clear_point` is the nearest point at the same altitude,
moved horizontally down the slope (away from the roof, towards the eave and the take-off
side), where it is.

Frames: G = NED ground, R = roof (x_R up the slope, y_R along the eave, z_R into the roof).
Uses only the believed geometry (the mission file), never the simulator's truth.
"""

from __future__ import annotations

import numpy as np

from aeroroof.executive.guards import BelievedDeck

__all__ = [
    "FOOTPRINT_MARGIN_M",
    "FOOTPRINT_WAIT_S",
    "HOLD_OUT_MARGIN_M",
    "clear_point",
    "footprint_distance",
    "over_footprint",
    "way_out_G",
]

FOOTPRINT_MARGIN_M = 0.15
"""Margin (m) around the rotor span over the deck's outline: a LAND drifts a few cm a second
in the lab's air (realism.md sec. 6), and the sawhorses stand under the deck's edges; 15 cm
also covers the estimate's error at the loss (a few cm, mocap frames late by 25-50 ms at the
approach's 0.15 m/s)."""

HOLD_OUT_MARGIN_M = 0.4
"""Margin (m) beyond the rotor span of the point an estimate-loss hold steps to: the
vehicle's own EKF failsafe (FS_EKF_ACTION 1) LANDs about 1 s after the loss wherever the
vehicle then is, about 0.5 m on from the deck (simulated 45 deg flights); aiming 25 cm past
the LAND margin gets it across that margin within the second."""

FOOTPRINT_WAIT_S = 2.0
"""How much longer than ``estimate_loss_hold_s`` (s) an estimate-loss hold that is still over
the footprint goes on towards its point off it before the last-resort LAND all the same: the
mocap jitter bursts last 2-3 s, and 0.6 m at the hold's ~0.5 m/s takes about 1.5 s."""

_STEP_M = 0.01
"""Search step along the way out (m)."""
_MAX_OUT_M = 5.0
"""Farthest the way out is searched (m): beyond the deck's diagonal plus the span."""


def _outline_xy(deck: BelievedDeck) -> np.ndarray:
    """Return the deck's outline seen from above: corners' (north, east) in G (m), (4, 2)."""
    L, W = deck.length_m, deck.width_m
    c_R = np.array([[0.0, 0.0, 0.0], [L, 0.0, 0.0], [L, W, 0.0], [0.0, W, 0.0]])
    return (deck.t_R2G + c_R @ deck.R_G2R)[:, :2]


def footprint_distance(p_G: np.ndarray, deck: BelievedDeck) -> float:
    """Signed horizontal distance (m) from ``p_G`` to the deck's outline seen from above.

    Parameters
    ----------
    p_G : ndarray, shape (3,)
        Vehicle origin in G (m); only north and east count.
    deck
        The believed deck.

    Returns
    -------
    float
        Distance to the nearest outline edge, negative inside the outline.
    """
    xy = _outline_xy(deck)
    q = np.asarray(p_G, float)[:2]
    d = np.inf
    signs = []
    for i in range(4):
        a, b = xy[i], xy[(i + 1) % 4]
        e = b - a
        s = float(np.clip(np.dot(q - a, e) / max(float(np.dot(e, e)), 1e-12), 0.0, 1.0))
        d = min(d, float(np.linalg.norm(q - (a + s * e))))
        signs.append(np.sign(e[0] * (q - a)[1] - e[1] * (q - a)[0]))
    inside = all(x >= 0 for x in signs) or all(x <= 0 for x in signs)
    return -d if inside else d


def over_footprint(p_G: np.ndarray, deck: BelievedDeck, margin_m: float) -> bool:
    """Whether a vertical descent from ``p_G`` could bring a rotor disc onto the deck.

    True when the horizontal circle of radius ``deck.span_m + margin_m`` around the vehicle
    origin meets the deck's outline seen from above (whatever the altitude: LAND descends to
    the ground).
    """
    return footprint_distance(p_G, deck) <= deck.span_m + margin_m


def way_out_G(deck: BelievedDeck) -> np.ndarray:
    """Return the unit horizontal vector in G down the slope (-x_R from above), shape (3,).

    For a level deck (x_R horizontal) it is -x_R itself; a roof faces the take-off side, so
    this points from the deck towards where the vehicle came from.
    """
    d = -deck.R_G2R[0, :].copy()
    d[2] = 0.0
    n = float(np.linalg.norm(d))
    return d / n


def clear_point(
    p_G: np.ndarray, deck: BelievedDeck, margin_m: float = FOOTPRINT_MARGIN_M
) -> np.ndarray:
    """Return the nearest point down the slope from ``p_G``, same altitude, off the footprint.

    Parameters
    ----------
    p_G : ndarray, shape (3,)
        Vehicle origin in G (m).
    deck
        The believed deck.
    margin_m
        Margin beyond the rotor span (m).

    Returns
    -------
    ndarray, shape (3,)
        ``p_G`` itself when :func:`over_footprint` is false, else ``p_G + s * way_out_G``
        with the smallest ``s`` (1 cm steps) for which it is false.

    Raises
    ------
    ValueError
        No such point within 5 m (a deck larger than the model's).
    """
    p = np.asarray(p_G, float).copy()
    if not over_footprint(p, deck, margin_m):
        return p
    u = way_out_G(deck)
    for k in range(1, int(_MAX_OUT_M / _STEP_M) + 1):
        q = p + k * _STEP_M * u
        if not over_footprint(q, deck, margin_m):
            return q
    raise ValueError(f"no point off the deck's footprint within {_MAX_OUT_M} m of {p}")
