"""The deck's footprint seen from above and the way out of it (executive/deck_footprint.py).

References worked out by hand for the paper mission's deck (yaw 0: the outline seen from
above is the rectangle north from corner_x to corner_x + L cos(slope), east from corner_y to
corner_y + W), so the distances are those of a point to an axis-aligned rectangle.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from aeroroof.config import load_mission
from aeroroof.executive.deck_footprint import (
    FOOTPRINT_MARGIN_M,
    clear_point,
    footprint_distance,
    over_footprint,
    way_out_G,
)
from aeroroof.executive.guards import BelievedDeck
from aeroroof.guidance.plan import plan_mission


def _deck(slope_deg: float) -> tuple[BelievedDeck, float, float, float, float]:
    m = load_mission(world="ideal")
    m = m.model_copy(update={"roof": m.roof.model_copy(update={"slope_deg": slope_deg})})
    deck = BelievedDeck.from_plan(plan_mission(m))
    cx, cy = float(m.roof.corner_G_m[0]), float(m.roof.corner_G_m[1])
    north = cx + m.roof.deck_length_m * math.cos(math.radians(slope_deg))
    return deck, cx, north, cy, cy + m.roof.deck_width_m


@pytest.mark.parametrize("slope", [0.0, 30.0, 45.0])
def test_distance_to_the_outline(slope: float) -> None:
    deck, x0, x1, y0, y1 = _deck(slope)
    ym = 0.5 * (y0 + y1)
    assert footprint_distance(np.array([x0 - 0.7, ym, -1.0]), deck) == pytest.approx(0.7)
    assert footprint_distance(np.array([x1 + 0.2, ym, -1.0]), deck) == pytest.approx(0.2)
    # a corner: the Euclidean distance to it
    d = footprint_distance(np.array([x0 - 0.3, y0 - 0.4, -1.0]), deck)
    assert d == pytest.approx(0.5)
    # inside: negative, the distance to the nearest edge
    inside = footprint_distance(np.array([x0 + 0.1, ym, -1.0]), deck)
    assert inside == pytest.approx(-min(0.1, x1 - x0 - 0.1, ym - y0))


@pytest.mark.parametrize("slope", [0.0, 45.0])
def test_clear_point_is_the_nearest_one_down_the_slope(slope: float) -> None:
    deck, x0, _, y0, y1 = _deck(slope)
    assert np.allclose(way_out_G(deck), [-1.0, 0.0, 0.0])  # roof yaw 0: south
    need = deck.span_m + FOOTPRINT_MARGIN_M
    p = np.array([x0 - 0.2, 0.5 * (y0 + y1), -1.4])  # beside the deck, discs over it
    assert over_footprint(p, deck, FOOTPRINT_MARGIN_M)
    q = clear_point(p, deck)
    assert q[1] == p[1] and q[2] == p[2]  # same altitude, straight down the slope
    assert x0 - need - 0.01 <= q[0] < x0 - need  # 1 cm search steps
    assert not over_footprint(q, deck, FOOTPRINT_MARGIN_M)
    far = np.array([x0 - need - 0.5, p[1], p[2]])
    assert np.array_equal(clear_point(far, deck), far)
