"""The deck angle spreads scale with a plane's extent (aeroroof.sim.truth.deck_angle_scale).

Reference: the far edge of a plane of extent E turned by a small angle a about its corner
moves E * a (arc length); the lab's spreads are set for the 1.2192 m deck, so a larger plane's
angle half-width must be a * 1.2192 / E for its far edge to err by what the deck's does.
"""

from __future__ import annotations

import math

import pytest

from aeroroof.config.loader import load_mission
from aeroroof.sim.truth import SPREAD_DECK_EXTENT_M, deck_angle_scale, draw_truth


def test_the_lab_deck_and_smaller_planes_keep_the_spread_exactly() -> None:
    assert deck_angle_scale(0.6096, 1.2192) == 1.0
    assert deck_angle_scale(0.3, 0.5) == 1.0


@pytest.mark.parametrize(("length_m", "width_m"), [(7.3267, 16.1544), (20.0, 3.0), (1.5, 1.0)])
def test_the_far_edge_errs_as_far_as_the_lab_decks(length_m: float, width_m: float) -> None:
    a = math.radians(1.0)  # the lab's deck_yaw_deg
    far = max(length_m, width_m) * a * deck_angle_scale(length_m, width_m)
    assert far == pytest.approx(SPREAD_DECK_EXTENT_M * a, rel=1e-12)
    assert far == pytest.approx(0.02128, abs=1e-5)  # "1 deg is 21 mm at the far end"


def test_a_house_plane_draws_its_angles_within_the_scaled_half_widths() -> None:
    lab = load_mission(world="lab")
    spread = lab.sim.truth
    assert spread.deck_yaw_deg > 0 and spread.deck_slope_deg > 0 and spread.deck_roll_deg > 0
    big = lab.model_copy(
        update={"roof": lab.roof.model_copy(update={"deck_length_m": 7.3, "deck_width_m": 16.0})}
    )
    k = SPREAD_DECK_EXTENT_M / 16.0
    for seed in range(40):
        t = draw_truth(big, seed)
        assert abs(t.roof_yaw_deg - big.roof.yaw_deg) <= spread.deck_yaw_deg * k + 1e-12
        assert abs(t.roof_slope_deg - big.roof.slope_deg) <= spread.deck_slope_deg * k + 1e-12
        assert abs(t.roof_roll_deg - big.roof.roll_deg) <= spread.deck_roll_deg * k + 1e-12
    # the same seed on the lab deck: the full half-width, and not all draws within the scaled one
    wide = [abs(draw_truth(lab, s).roof_yaw_deg - lab.roof.yaw_deg) for s in range(40)]
    assert max(wide) <= spread.deck_yaw_deg and max(wide) > spread.deck_yaw_deg * k
