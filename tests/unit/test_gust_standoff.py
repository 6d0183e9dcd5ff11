"""The gust hold's standoff geometry (aeroroof.executive.gust_standoff), against closed forms
and the believed deck's own disc clearance (aeroroof.executive.disc_deck), no flights."""

from __future__ import annotations

import math

import numpy as np
import pytest

from aeroroof.config.loader import load_mission
from aeroroof.executive.config import ExecutiveConfig
from aeroroof.executive.guards import BelievedDeck
from aeroroof.executive.gust_standoff import (
    GustStandoff,
    deck_top_altitude_m,
    leash_anchor,
    standoff_path,
)
from aeroroof.executive.paths import index_plan
from aeroroof.geometry.rotations import matrix_from_euler_zyx
from aeroroof.guidance.plan import plan_mission
from aeroroof.guidance.segments import SegmentKind

SLOPES = (0.0, 10.0, 20.0, 30.0, 45.0)


def _deck(slope: float) -> tuple[BelievedDeck, object]:
    plan = plan_mission(load_mission(slope_deg=slope, world="ideal"))
    return BelievedDeck.from_plan(plan), plan


@pytest.mark.parametrize("slope", SLOPES)
def test_deck_top_is_the_ridge_corner(slope: float) -> None:
    deck, plan = _deck(slope)
    r = plan.mission.roof
    # closed form: eave corner altitude plus the deck's rise up the slope (yaw and roll 0)
    expected = -r.corner_G_m[2] + r.deck_length_m * math.sin(math.radians(slope))
    assert deck_top_altitude_m(deck) == pytest.approx(expected, abs=1e-9)


@pytest.mark.parametrize("slope", SLOPES)
def test_standoff_point_clears_the_deck_by_the_standoff_at_any_allowed_tilt(slope: float) -> None:
    deck, plan = _deck(slope)
    c = ExecutiveConfig()
    assert c.gust_standoff_m is not None
    so = GustStandoff(deck, c)
    index = index_plan(plan)
    starts = [*index.safety_p.values(), index.waypoint_p, index.safety_p[1] + [0.0, 0.0, 0.3]]
    tilt = math.radians(c.gust_tilt_deg)
    for p0 in starts:
        p = so.point(p0)
        # moved along the outward roof normal only, and exactly to the height when moved
        d = p - p0
        away = -deck.R_G2R[2, :]
        assert np.linalg.norm(np.cross(d, away)) < 1e-9 and d @ away >= 0.0
        assert -p[2] >= so.height_m - 1e-9
        # the believed disc clearance, tilted by gust_tilt_deg towards any heading, is at least
        # the standoff (the exact rim-to-deck geometry, independent of the height formula)
        for heading in np.radians(np.arange(0.0, 360.0, 30.0)):
            R = matrix_from_euler_zyx(heading, tilt, 0.0)
            assert deck.disc_clearance(p, R) >= c.gust_standoff_m - 1e-6


def test_standoff_height_is_the_top_plus_standoff_plus_the_rim_dip() -> None:
    deck, _ = _deck(45.0)
    c = ExecutiveConfig(gust_standoff_m=0.4, gust_tilt_deg=20.0)
    so = GustStandoff(deck, c)
    dip = deck.span_m * math.sin(math.radians(20.0))
    assert so.height_m == pytest.approx(deck_top_altitude_m(deck) + 0.4 + dip, abs=1e-12)


def test_off_switch_refuses_the_geometry() -> None:
    deck, _ = _deck(30.0)
    with pytest.raises(ValueError, match="gust_standoff_m"):
        GustStandoff(deck, ExecutiveConfig(gust_standoff_m=None))


def test_leash_gives_way_but_never_lowers_the_anchor() -> None:
    deck, plan = _deck(45.0)
    c = ExecutiveConfig()
    so = GustStandoff(deck, c)
    rng = np.random.default_rng(12_0601)
    anchor = so.point(index_plan(plan).safety_p[1])
    for _ in range(2000):
        p = anchor + rng.normal(0.0, 2.0, 3)
        new = leash_anchor(anchor, p, so, c.gust_leash_m)
        assert new[2] <= anchor[2] + 1e-12  # NED: never lowered
        assert -new[2] >= so.height_m - 1e-9  # so never below the standoff height
        if so.clear_m(p) >= 0.0:
            assert np.hypot(*(new[:2] - p[:2])) <= c.gust_leash_m + 1e-9
        else:  # a vehicle below the height does not drag the anchor sideways
            assert np.array_equal(new[:2], anchor[:2])
        assert new[2] <= p[2] + c.gust_leash_m + 1e-12 or new[2] == anchor[2]
        anchor = new


def test_path_between_standoff_points_stays_above_the_height() -> None:
    deck, plan = _deck(45.0)
    so = GustStandoff(deck, ExecutiveConfig())
    index = index_plan(plan)
    a = so.point(index.safety_p[1]) + np.array([3.0, -2.0, -1.5])  # blown away and up
    b = so.point(index.safety_p[2])
    seg = standoff_path(SegmentKind.TRANSFER, 10.0, a, np.zeros(3), [b, index.safety_p[2]],
                        (1.0, 1.0, 0.5))  # fmt: skip
    ts = np.linspace(seg.t_start, seg.t_end, 2001)
    ps = np.array([seg.state(float(t))[0] for t in ts])
    k = int(np.argmin(np.linalg.norm(ps - b, axis=1)))
    assert np.linalg.norm(ps[k] - b) < 1e-6  # passes the standoff point
    assert np.all(-ps[: k + 1, 2] >= so.height_m - 1e-9)  # above the height until there
    p_end, v_end, _ = seg.state(seg.t_end)
    assert np.allclose(p_end, index.safety_p[2]) and np.allclose(v_end, 0.0)
