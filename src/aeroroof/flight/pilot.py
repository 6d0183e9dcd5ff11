"""The simulated pilot of the ``pilot_mode_change`` fault: which modes it selects, and when.

A pilot who takes over next to a roof flies away from it before coming down: LAND descends
vertically, and next to a sloped roof the deck is below the vehicle (a propeller strike).
The model: at ``t_s`` the pilot selects the fault's ``mode`` (LOITER, BRAKE, LAND or RTL); a
LAND is taken only where the vehicle is well clear of the deck (no part of its rotor span,
plus :data:`PILOT_LAND_MARGIN_M`, above the deck's outline), else the pilot takes RTL
instead (ArduCopter's RTL climbs to RTL_ALT first, then returns and lands at home). With
``duration_s`` > 0 the pilot then ends the take-over ``duration_s`` later with LAND where
well clear of the deck, else with RTL (climb, return, land), by the same rule.

Frames: G = NED ground, R = roof (x_R up the slope, y_R along the eave, z_R into the roof).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from aeroroof.config.loader import ConfigError
from aeroroof.config.models import MissionConfig
from aeroroof.flight.faults import Fault, FaultKind
from aeroroof.interfaces import FlightMode

__all__ = ["PILOT_LAND_MARGIN_M", "PILOT_MODES", "over_deck", "pilot_mode", "pilot_switches"]

PILOT_LAND_MARGIN_M = 0.5
"""How far (m) beyond the rotor span from the deck's outline a pilot wants a LAND to come
down before taking it rather than RTL. A pilot judges the landing point by eye from the
ground, several metres away, with the vehicle still moving; the deck's supports (the
sawhorses, 9 cm deep, centred on the hinge) stand out of its outline, and LAND's
position hold drifts with the estimate and the controller's tracking while it descends.
Half a metre is a pilot's judgement of "well clear", not a figure from a source; without
it a LAND judged clear by 1 cm of the outline came down on a sawhorse (reliability seed 760,
issue 12)."""

PILOT_MODES = (FlightMode.LOITER, FlightMode.BRAKE, FlightMode.LAND, FlightMode.RTL)
"""Modes a simulated pilot may select: those the in-process autopilot flies by itself (it
has no stick input, so STABILIZE cannot be flown)."""


def pilot_switches(faults: Sequence[Fault]) -> list[tuple[float, FlightMode]]:
    """(sim time (s), mode) of every radio mode switch the pilot faults make.

    The mode is the one the pilot means; :func:`pilot_mode` turns a LAND over the deck into
    RTL at the time of the switch.
    """
    out: list[tuple[float, FlightMode]] = []
    for f in faults:
        if f.kind is not FaultKind.PILOT_MODE_CHANGE:
            continue
        try:
            mode = FlightMode(f.mode)
        except ValueError:
            mode = None
        if mode not in PILOT_MODES:
            allowed = ", ".join(m.value for m in PILOT_MODES)
            raise ConfigError(f"pilot_mode_change mode: got {f.mode!r}: expected one of {allowed}")
        assert mode is not None
        out.append((f.t_s, mode))
        if f.duration_s > 0.0:
            out.append((f.t_s + f.duration_s, FlightMode.LAND))
    return out


def _cross(a: np.ndarray, b: np.ndarray) -> float:
    """Return the z component of the cross product of two 2-vectors."""
    return float(a[0] * b[1] - a[1] * b[0])


def over_deck(p_G: np.ndarray, mission: MissionConfig, margin_m: float = 0.0) -> bool:
    """Whether any part of the vehicle's rotor span (plus ``margin_m``) is above the deck.

    Parameters
    ----------
    p_G : ndarray, shape (3,)
        Vehicle position in G (m).
    mission
        Its roof pose and deck outline, and the vehicle's arm and propeller radii.
    margin_m
        Added to the rotor span (m, >= 0).

    Returns
    -------
    bool
        The vertical line through some point of the disc of radius ``arm_radius_m +
        prop_radius_m + margin_m`` around ``p_G`` (horizontal) meets the deck's top face below the
        vehicle: the horizontal offset of ``p_G`` from the deck's outline, projected to the
        horizontal plane, is at most that radius, and the deck there is below (+z_G).
    """
    T = mission.roof.T_R2G()
    R, c = np.asarray(T.R, float), np.asarray(T.t, float)
    L, W = float(mission.roof.deck_length_m), float(mission.roof.deck_width_m)
    span = float(mission.vehicle.arm_radius_m + mission.vehicle.prop_radius_m) + margin_m
    corners_G = c + np.array([[0.0, 0.0, 0.0], [L, 0.0, 0.0], [L, W, 0.0], [0.0, W, 0.0]]) @ R.T
    p = np.asarray(p_G, float)
    # Deck outline projected to the horizontal plane (a convex quadrilateral).
    xy = corners_G[:, :2]
    q = p[:2]
    inside = True
    dist = np.inf
    turn = np.sign(_cross(xy[1] - xy[0], xy[2] - xy[1]))
    for i in range(4):
        a, b = xy[i], xy[(i + 1) % 4]
        e = b - a
        if turn * _cross(e, q - a) < 0.0:
            inside = False
        s = float(np.clip(np.dot(q - a, e) / max(float(np.dot(e, e)), 1e-12), 0.0, 1.0))
        dist = min(dist, float(np.linalg.norm(q - (a + s * e))))
    near = inside or dist <= span
    below = float(np.max(corners_G[:, 2])) > p[2]  # some of the deck is below (NED: +z down)
    return bool(near and below)


def pilot_mode(mode: FlightMode, p_G: np.ndarray, mission: MissionConfig) -> FlightMode:
    """Return the mode the pilot selects: ``mode``, but RTL instead of a LAND near the deck.

    "Near": :func:`over_deck` with :data:`PILOT_LAND_MARGIN_M` beyond the rotor span.

    Parameters
    ----------
    mode
        The mode the pilot means.
    p_G : ndarray, shape (3,)
        Where a LAND taken now would come down, as the pilot sees it (true, G, m): the
        vehicle's position, or the stopping point where LAND holds it.
    mission
        The true mission (roof pose, deck, vehicle).

    Returns
    -------
    FlightMode
        The mode switched to.
    """
    if mode is FlightMode.LAND and over_deck(p_G, mission, PILOT_LAND_MARGIN_M):
        return FlightMode.RTL
    return mode
