"""Deck-edge hand nails: the roof planner gives the vehicle no nail its executive refuses.

The executive's last relay gate (``executive/tip_face.py``) never fires with the tip within
``ExecutiveConfig.tip_face_margin_m`` of the deck outline. The layout's cut-edge margin is
measured from the grown outline (deck plus overhang), so rake-end nails sit ~17 mm inside the
deck; the planner keeps those as hand nails (``rules.layout.deck_edge_margin_m``). The checks
here are geometry with shapely points and rings, one nail at a time, not the layout's
vectorised path.
"""

from __future__ import annotations

import numpy as np
import pytest
import shapely
from shapely import Point, Polygon

from aeroroof.config.loader import load_mission
from aeroroof.executive.config import ExecutiveConfig
from aeroroof.roof.loader import load_roof
from aeroroof.roof.output import sortie_file
from aeroroof.roof.params import LayoutRules
from aeroroof.roof.plan import plan_roof
from support.roofs import shed_roof

HOUSES = ("gable-house", "hip-house")
ROUND_M = 1e-4
"""The sortie file's outline is rounded to 0.1 mm (roof/output.py ``_r``)."""


@pytest.fixture(scope="module")
def mission():
    return load_mission()


@pytest.fixture(scope="module")
def plans(mission):
    return {b: plan_roof(load_roof(builtin=b), mission) for b in HOUSES}


def test_default_margin_is_the_executives_tip_face_margin():
    assert LayoutRules().deck_edge_margin_m == ExecutiveConfig().tip_face_margin_m


@pytest.mark.parametrize("name", HOUSES)
def test_every_flown_nail_is_the_margin_inside_its_planes_outline(plans, name):
    plan = plans[name]
    m = plan.roof.rules.layout.deck_edge_margin_m
    gate = ExecutiveConfig().tip_face_margin_m
    flown = 0
    for s in plan.sorties:
        sf = sortie_file(plan, s)
        planes = {p.id: p for p in sf.planes}
        for sh in sf.shingles:
            p = planes[sh.plane]
            deck = Polygon(p.outline_R_m)
            for n in sh.nails:
                pt = Point(n.p_R_m)
                assert deck.contains(pt), (name, sh.number, n.nail)
                assert deck.exterior.distance(pt) >= m - ROUND_M, (name, sh.number, n.nail)
                # and inside the rectangle the executive's own gate shrinks (tip_face.py)
                x, y = n.p_R_m
                assert gate <= x <= p.length_m - gate and gate <= y <= p.width_m - gate
                flown += 1
    s = plan.summary()
    steep = sum(r["nails"] for r in s["steep_regions"])
    assert flown == s["nails_by_vehicle"]
    assert s["nails"] == flown + s["hand_nails"] + steep


@pytest.mark.parametrize("name", HOUSES)
def test_hand_nails_are_exactly_those_within_the_margin(plans, name):
    plan = plans[name]
    m = plan.roof.rules.layout.deck_edge_margin_m
    hand = 0
    for lay in plan.layouts:
        deck = Polygon(lay.spec.outline_R_m)
        ring = shapely.LinearRing(lay.spec.outline_R_m)
        for s in lay.shingles:
            assert s.vehicle_nail.shape == (len(s.nails_R),)
            want = [deck.contains(Point(p)) and ring.distance(Point(p)) >= m for p in s.nails_R]
            assert s.vehicle_nail.tolist() == want
            hand += len(want) - sum(want)
            if len(s.nails_R) and not any(want):
                assert s.hand_nail  # a piece the vehicle sets no nail of is flagged
    assert 0 < hand == plan.summary()["hand_nails"]


def test_the_rake_end_nail_of_the_issue_is_a_hand_nail(plans):
    """Gable house, south plane, starter shingle 1: its left nail 17.5 mm in from the rake."""
    plan = plans["gable-house"]
    first = plan.shingles[0]
    assert plan.layouts[first.plane].spec.id == "south" and first.course == 0
    y = first.nails_R[:, 1]
    assert y[0] == pytest.approx(0.0174625, abs=1e-6)
    assert not first.vehicle_nail[0] and first.vehicle_nail[1:].all()
    assert plan.table_nail_numbers[0] == plan.first_nail[0] + 1  # the hand nail has no row


def test_margin_zero_flies_every_nail_and_a_wider_margin_hands_more(mission):
    counts = {}
    for margin in (0.0, 0.03, 0.2):
        plan = plan_roof(shed_roof(layout={"deck_edge_margin_m": margin}), mission)
        s = plan.summary()
        assert s["nails"] == s["nails_by_vehicle"] + s["hand_nails"]
        counts[margin] = s["hand_nails"]
        # a nail's flag follows its distance from the 3 m x 4 m deck's edges, closed form
        for sh in plan.shingles:
            x, y = sh.nails_R[:, 0], sh.nails_R[:, 1]
            d = np.minimum.reduce([x, 3.0 - x, y, 4.0 - y])
            assert np.array_equal(sh.vehicle_nail, d >= margin)
    assert counts[0.0] == 0 < counts[0.03] < counts[0.2]
