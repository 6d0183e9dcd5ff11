"""Layout by the trade's rules, against the trade's numbers (roofing.md) and geometry."""

from __future__ import annotations

import math

import numpy as np
import pytest
import shapely

from aeroroof.config.loader import load_mission
from aeroroof.roof.layout import PieceKind, layout_plane
from aeroroof.roof.loader import load_roof
from aeroroof.roof.params import LayoutRules
from aeroroof.roof.plan import plan_roof
from support.roofs import shed_roof

IN = 0.0254
EXPOSURE = 5 * IN  # roofing.md: 5 in for US size
STRIP = 36 * IN


@pytest.fixture(scope="module")
def mission():
    return load_mission()


@pytest.fixture(scope="module")
def plans(mission):
    return {b: plan_roof(load_roof(builtin=b), mission) for b in ("gable-house", "hip-house")}


def test_course_count_is_run_over_exposure(mission):
    for length in (2.0, 3.0, 4.567):
        roof = shed_roof(length_m=length)
        lay = layout_plane(0, roof.planes[0], mission.shingle, roof.rules.layout, False)
        overhang = roof.rules.layout.overhang_m
        assert lay.courses == math.ceil((length + overhang) / EXPOSURE)


def test_gable_house_counts_match_shingles_per_square(plans):
    plan = plans["gable-house"]
    squares = plan.summary()["deck_area_sq_ft"] / 100.0
    assert 2400 < plan.summary()["deck_area_sq_ft"] < 2700  # 2,000 sq ft house at 6/12
    # roofing.md: 80 three-tab shingles a square at 5 in; cut pieces add a few per course.
    laid = [s for s in plan.shingles if s.kind is not PieceKind.STARTER]
    assert 80 * squares <= len(laid) <= 1.12 * 80 * squares
    assert len(plan.shingles) >= 2000
    # 58 courses a plane: ceil((slope length + overhang) / exposure), slope 21.5 ft x sqrt(1.25)
    slope_len = 21.5 * 0.3048 * math.sqrt(1.25)
    assert all(
        lay.courses == math.ceil((slope_len + 5 / 16 * IN) / EXPOSURE) for lay in plan.layouts
    )


@pytest.mark.parametrize("name", ["gable-house", "hip-house"])
def test_exposed_area_tiles_the_roof(plans, name):
    """Each course's exposed band, summed over pieces, covers the region once (no gap, no
    double cover): the area of the deck plus overhangs minus obstacles."""
    plan = plans[name]
    e = plan.mission.shingle.exposure_m
    assert plan.layouts
    for lay in plan.layouts:
        total = 0.0
        for s in lay.shingles:
            if s.kind is PieceKind.STARTER:
                continue
            x0, y0 = s.origin_R
            band = shapely.box(x0, y0, x0 + e, y0 + s.length_m)
            total += s.polygon.intersection(band).area
        # slivers under 1 cm^2 that clipping leaves are not laid: a few cm^2 a plane at most
        assert total == pytest.approx(lay.region.area, abs=5e-4)
        # the pieces laid (shingle area) exceed the region by the headlap only, within cut waste
        area = sum(s.polygon.area for s in lay.shingles if s.kind is not PieceKind.STARTER)
        ratio = area / lay.region.area
        assert 1.0 < ratio < plan.mission.shingle.height_m / e * 1.05


@pytest.mark.parametrize("name", ["gable-house", "hip-house"])
def test_nails_inside_shingle_clear_of_cut_edges_and_obstacles(plans, name):
    plan = plans[name]
    rules: LayoutRules = plan.roof.rules.layout
    sh = plan.mission.shingle
    for lay in plan.layouts:
        obst = shapely.union_all([shapely.Polygon(o.outline_R_m) for o in lay.spec.obstacles])
        for s in lay.shingles:
            if not len(s.nails_R):
                assert s.hand_nail
                continue
            x0, y0 = s.origin_R
            box = shapely.box(x0, y0, x0 + s.height_m, y0 + s.length_m)
            cut = s.polygon.boundary.difference(box.boundary.buffer(1e-9))
            pts = shapely.points(s.nails_R)
            assert shapely.contains(s.polygon, pts).all()
            if not cut.is_empty:
                assert shapely.distance(cut, pts).min() >= rules.cut_edge_margin_m - 1e-9
            if not obst.is_empty:
                assert shapely.distance(obst, pts).min() >= rules.obstacle_clearance_m - 1e-9
            # on the nail line: 5 5/8 in above the butt (roofing.md), starters on their own
            line = (
                rules.starter_nail_above_butt_m
                if s.course == 0
                else sh.exposure_m + sh.nail_above_cutouts_m
            )
            assert np.allclose(s.nails_R[:, 0], x0 + line)
            # never closer than 1 in to the strip's own ends (end nails about 1 in)
            assert s.nails_R[:, 1].min() >= y0 + sh.end_offset_m - 1e-9
            assert s.nails_R[:, 1].max() <= y0 + s.length_m - sh.end_offset_m + 1e-9


def test_four_nails_and_six_in_high_wind_or_steep(mission):
    for kw, want in (({}, 4), ({"high_wind": True}, 6), ({"pitch": "24/12"}, 6)):
        roof = shed_roof(**kw)
        plan = plan_roof(roof, mission)
        full = [s for s in plan.shingles if s.kind is PieceKind.FULL]
        assert full and all(len(s.nails_R) == want for s in full), kw
        # six-nail pattern: the end nails plus one 1 in either side of each cutout
        if want == 6:
            y = full[0].nails_R[:, 1] - full[0].origin_R[1]
            cut = [STRIP / 3, 2 * STRIP / 3]
            ref = [IN, cut[0] - IN, cut[0] + IN, cut[1] - IN, cut[1] + IN, STRIP - IN]
            assert np.allclose(y, ref)


def test_course_offsets_and_numbering(plans):
    plan = plans["gable-house"]
    off = plan.roof.rules.layout.course_offset_m
    lay = plan.layouts[0]
    starts = {}
    for s in lay.shingles:
        if s.course >= 1:
            starts.setdefault(s.course, s.origin_R[1])
    for k in range(1, 10):
        shift = (starts[k] - starts[k + 1]) % STRIP
        assert shift == pytest.approx(off % STRIP)
    # nails numbered 1..N in lay order, each shingle's consecutively
    counts = [len(s.nails_R) for s in plan.shingles]
    assert plan.first_nail[0] == 1
    assert plan.first_nail[-1] + counts[-1] - 1 == plan.nail_count


def test_obstacle_gets_no_shingle(mission):
    ob = {"id": "chimney", "kind": "chimney", "outline_R_m": [[1, 1], [1, 2], [2, 2], [2, 1]]}
    roof = shed_roof(obstacles=[ob])
    plan = plan_roof(roof, mission)
    chimney = shapely.Polygon(ob["outline_R_m"])
    assert max(s.polygon.intersection(chimney).area for s in plan.shingles) < 1e-9
    assert any("obstacle" in s.cut_by for s in plan.shingles)


def test_hip_cuts_along_the_hips(plans):
    plan = plans["hip-house"]
    cut = [s for s in plan.shingles if "hip" in s.cut_by]
    assert len(cut) > 100


def test_long_roofs_start_at_the_centre(plans, mission):
    """roofing.md: on roofs longer than 30 ft start at the centre from a vertical chalk line."""
    lay = plans["gable-house"].layouts[0]  # 53 ft along the eave
    _, ymin, _, ymax = lay.region.bounds
    centre = 0.5 * (ymin + ymax)
    joints = [s.origin_R[1] for s in lay.shingles if s.course == 1]
    assert min(abs(j - centre) for j in joints) < 1e-9
    short = shed_roof(width_m=4.0)  # 13 ft: from the left end (the rake, less the overhang)
    lay = layout_plane(0, short.planes[0], mission.shingle, short.rules.layout, False)
    first = min(s.origin_R[1] for s in lay.shingles if s.course == 1)
    assert first == pytest.approx(-short.rules.layout.overhang_m)


def test_low_pitch_note_and_short_pieces_flagged(mission):
    plan = plan_roof(shed_roof(pitch="3/12"), mission)
    assert any("double underlayment" in n for n in plan.summary()["notes"])
    rules = plan.roof.rules.layout
    for s in plan.shingles:
        if s.kind is PieceKind.CUT:
            assert s.hand_nail == (len(s.nails_R) < rules.min_nails_per_piece)
    assert plan.summary()["hand_nail_shingles"] == [
        i + 1 for i, s in enumerate(plan.shingles) if s.hand_nail
    ]
