"""Sortie files as missions: loading (good and bad) and the multi-shingle, multi-plane plan.

The plan is checked against the geometry rebuilt here from the sortie file's numbers (each
plane's up-slope and eave directions from its yaw and slope, its outline's extent, the house
block under it), not against the planner's own transforms.
"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
import yaml

from aeroroof.cli import main
from aeroroof.config.errors import ConfigError
from aeroroof.config.loader import load_mission, mission_from_dict, read_mission_mapping
from aeroroof.guidance.plan import plan_mission
from aeroroof.guidance.segments import SegmentKind
from support.sorties import plan_builtin, spanning_sortie, trimmed

MISSION_SECTIONS = {"name", "vehicle", "tool", "roof", "shingle", "guidance", "sim"}


@pytest.fixture(scope="module")
def gable(tmp_path_factory):
    return plan_builtin("gable-house", tmp_path_factory.mktemp("gable"))


@pytest.fixture(scope="module")
def hip(tmp_path_factory):
    return plan_builtin("hip-house", tmp_path_factory.mktemp("hip"))


def _edit(src, dst, change):
    data = yaml.safe_load(src.read_text())
    change(data)
    dst.write_text(yaml.safe_dump(data, sort_keys=False))
    return dst


def test_sortie_loads_as_a_mission_of_its_shingles_in_flight_order(gable):
    path = gable / "sortie_001.yaml"
    raw = yaml.safe_load(path.read_text())
    m = load_mission(path, world="ideal")
    assert m.targets is not None
    assert [s.number for s in m.targets.shingles] == [s["number"] for s in raw["shingles"]]
    by_order = sorted(
        (n["order"], n["nail"], n["p_R_m"]) for s in raw["shingles"] for n in s["nails"]
    )
    pts = m.nail_points_R()
    assert len(pts) == raw["estimate"]["nails"] == len(by_order)
    for (_, _, p), q in zip(by_order, pts, strict=True):
        assert q.tolist() == [p[0], p[1], 0.0]
    first = next(p for p in raw["planes"] if p["id"] == raw["shingles"][0]["plane"])
    assert m.roof.corner_G_m == first["corner_G_m"]
    assert (m.roof.deck_length_m, m.roof.deck_width_m) == (first["length_m"], first["width_m"])
    assert m.guidance.hold_waypoint_G_m == raw["guidance"]["hold_waypoint_G_m"]
    plan = plan_mission(m)
    assert [w.roof_nail for w in plan.windows] == [n for _, n, _ in by_order]


def test_a_one_shingle_mission_dumps_without_targets():
    data, _ = read_mission_mapping(None)
    m = mission_from_dict(data, world="ideal")
    assert set(m.model_dump(mode="json")) == MISSION_SECTIONS
    assert m.targets is None and len(m.nail_points_R()) == 4


def test_each_nail_is_judged_by_its_own_shingle(gable):
    m = load_mission(gable / "sortie_001.yaml", world="ideal")
    assert m.targets is not None
    lines = m.nail_lines_x_m()
    for s, (line, tar) in zip(m.targets.nail_shingles(), lines, strict=True):
        if s.kind == "starter":  # no cutouts: the band is centred on the nail line
            x = s.nails[0].p_R_m[0]
            assert line == pytest.approx(x - 0.015) and tar == pytest.approx(x + 0.015)
        else:  # 5 in exposure and the 3 cm band above the shingle's own butt
            assert line == pytest.approx(s.origin_R_m[0] + 0.127)
            assert tar == pytest.approx(s.origin_R_m[0] + 0.157)


def _bad_plane(d):
    d["shingles"][1]["plane"] = "attic"


def _nail_off_plane(d):
    d["shingles"][0]["nails"][0]["p_R_m"] = [40.0, 1.0]


def _bad_format(d):
    d["format"] = "aeroroof-sortie/9"


def _interleaved(d):
    a, b = d["shingles"][0]["nails"][0], d["shingles"][1]["nails"][0]
    a["order"], b["order"] = b["order"], a["order"]


@pytest.mark.parametrize(
    ("change", "expected"),
    [
        (_bad_plane, "not in planes"),
        (_nail_off_plane, "off plane"),
        (_bad_format, "field 'format'"),
        (_interleaved, "must follow one another"),
    ],
)
def test_bad_sortie_files_are_refused_naming_the_field(gable, tmp_path, change, expected):
    bad = _edit(gable / "sortie_001.yaml", tmp_path / "bad.yaml", change)
    with pytest.raises(ConfigError, match=expected) as err:
        load_mission(bad, world="ideal")
    assert str(bad) in str(err.value)


def test_simulate_answers_a_bad_sortie_with_exit_2_and_one_message(gable, tmp_path, capsys):
    bad = _edit(gable / "sortie_001.yaml", tmp_path / "bad.yaml", _bad_plane)
    assert main(["simulate", str(bad), "-o", str(tmp_path / "run")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "attic" in err[0] and "Traceback" not in err[0]
    assert not (tmp_path / "run").exists()


@pytest.mark.parametrize("mode", ["vision", "both"])
def test_camera_localisation_is_refused_for_a_sortie(gable, tmp_path, capsys, mode):
    """The in-flight camera's scene is one shingle on one deck: simulate and campaign refuse a
    sortie with it (exit 2, one message naming the option and the value), and so does the model."""
    sortie = gable / "sortie_001.yaml"
    out = tmp_path / "run"
    assert main(["simulate", str(sortie), "--localisation", mode, "-o", str(out)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "--localisation" in err[0] and repr(mode) in err[0]
    assert not out.exists()
    camp = tmp_path / "camp.yaml"
    camp.write_text(f"name: s\nmission: {sortie}\nseeds: [1]\nmatrix:\n  localisation: [{mode}]\n")
    assert main(["campaign", str(camp), "-o", str(out)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "mocap only" in err[0] and not out.exists()
    data = load_mission(sortie, world="ideal").model_dump()
    data["sim"]["localisation"]["mode"] = mode
    with pytest.raises(ValueError, match="mocap only"):
        type(load_mission(sortie, world="ideal")).model_validate(data)


def test_slope_option_is_refused_for_a_sortie(gable):
    with pytest.raises(ConfigError, match="--slope"):
        load_mission(gable / "sortie_001.yaml", slope_deg=30.0)


def test_multi_plane_sortie_loads_with_every_plane(gable):
    path = spanning_sortie(gable)
    m = load_mission(path, world="ideal")
    assert m.targets is not None and len(m.targets.planes) == 2
    assert {w.plane for w in plan_mission(m).windows} == {0, 1}


def test_planes_of_different_slopes_need_a_fixed_mount(gable, tmp_path):
    def steeper(d):
        d["planes"][1]["slope_deg"] = 35.0

    bad = _edit(spanning_sortie(gable), tmp_path / "bad.yaml", steeper)
    with pytest.raises(ConfigError, match="mount_angle_deg"):
        load_mission(bad, world="ideal")


# --------------------------------------------------------------------- plan against geometry


def _plane_geometry(p):
    """Up-slope, eave and into-roof unit vectors (G) of a sortie plane, from its yaw and slope."""
    a, psi = math.radians(p["slope_deg"]), math.radians(p["yaw_deg"])
    up = np.array([math.cos(a) * math.cos(psi), math.cos(a) * math.sin(psi), -math.sin(a)])
    eave = np.array([-math.sin(psi), math.cos(psi), 0.0])
    return np.asarray(p["corner_G_m"], float), up, eave, np.cross(up, eave)


def _rim_points_V(arm_m, prop_m, n_rotors=8, per_disc=12):
    pts = []
    for k in range(n_rotors):
        a = math.radians(22.5 + 360.0 / n_rotors * k)
        hub = np.array([arm_m * math.cos(a), arm_m * math.sin(a), 0.0])
        for j in range(per_disc):
            b = 2 * math.pi * j / per_disc
            pts.append(hub + prop_m * np.array([math.cos(b), math.sin(b), 0.0]))
    return np.array(pts)


def _rot_zyx(yaw, pitch, roll):
    cy, sy, cp, sp, cr, sr = (
        math.cos(yaw), math.sin(yaw), math.cos(pitch), math.sin(pitch), math.cos(roll),
        math.sin(roll),
    )  # fmt: skip
    Rz = np.array([[cy, -sy, 0], [sy, cy, 0], [0, 0, 1]])
    Ry = np.array([[cp, 0, sp], [0, 1, 0], [-sp, 0, cp]])
    Rx = np.array([[1, 0, 0], [0, cr, -sr], [0, sr, cr]])
    return Rz @ Ry @ Rx


def _sortie_plan(path):
    data, source = read_mission_mapping(path)
    m = mission_from_dict(data, source, world="ideal")
    return yaml.safe_load(path.read_text()), m, plan_mission(m)


def _check_clear_of_roof(raw, m, plan, margin_m):
    """No planned point of the vehicle (tip, rotor-disc rims) off the nailing segments comes
    within ``margin_m`` of any plane's surface over its outline, nor into a house block."""
    planes = [_plane_geometry(p) for p in raw["planes"]]
    rims_V = _rim_points_V(m.vehicle.arm_radius_m, m.vehicle.prop_radius_m)
    t = np.arange(0.0, plan.duration, 0.2)  # 10 cm at the 0.5 m/s transfer speed
    s = plan.sample(t)
    kinds = [plan.segments[k].kind for k in s.segment_index]
    ground_z = m.guidance.takeoff_G_m[2]
    checked = 0
    for i in range(len(t)):
        if kinds[i] in (SegmentKind.APPROACH, SegmentKind.RETRACT):
            continue  # nailing: the tip meets the deck on purpose
        R = _rot_zyx(s.yaw[i], m.vehicle.hover_pitch, m.vehicle.hover_roll)
        pts = np.vstack([s.p_tip_G[i], s.p[i] + rims_V @ R.T])
        for (c, up, eave, n), p in zip(planes, raw["planes"], strict=True):
            d = pts - c
            x, y, z = d @ up, d @ eave, d @ n
            over = (x >= 0) & (x <= p["length_m"]) & (y >= 0) & (y <= p["width_m"])
            assert np.all(z[over] < -margin_m), (t[i], kinds[i], p["id"], z[over].max())
            # the house block under the plane: its footprint, from the ground to the eave
            eave_z = c[2]
            horiz_up = up.copy()
            horiz_up[2] = 0.0
            horiz_up /= np.linalg.norm(horiz_up)
            hx = d @ horiz_up
            inside = (
                (hx >= 0) & (hx <= p["length_m"] * math.cos(math.radians(p["slope_deg"])))
                & (y >= 0) & (y <= p["width_m"]) & (pts[:, 2] >= eave_z) & (pts[:, 2] <= ground_z)
            )  # fmt: skip
            assert not np.any(inside), (t[i], kinds[i], p["id"])
        checked += 1
    return checked


def test_one_plane_sortie_plan_stays_clear_of_the_roof(gable):
    raw, m, plan = _sortie_plan(gable / "sortie_001.yaml")
    assert _check_clear_of_roof(raw, m, plan, margin_m=0.3) > 500


@pytest.mark.parametrize("roof", ["gable", "hip"])
def test_multi_plane_transfers_stay_clear_of_every_plane(roof, request):
    raw, m, plan = _sortie_plan(spanning_sortie(request.getfixturevalue(roof)))
    assert _check_clear_of_roof(raw, m, plan, margin_m=0.3) > 500
    # every nail is approached facing its own plane, the tip on the nail at contact
    ids = [p["id"] for p in raw["planes"]]
    for w in plan.windows:
        p = raw["planes"][ids.index(plan.planes[w.plane].id)]
        assert plan.yaw_at(w.t_contact) == pytest.approx(math.radians(p["yaw_deg"]))
        c, up, eave, _ = _plane_geometry(p)
        nail_G = c + w.p_nail_R[0] * up + w.p_nail_R[1] * eave
        assert plan.sample(w.t_contact).p_tip_G[0] == pytest.approx(nail_G, abs=1e-9)
    # the change of plane climbs above the highest point of the roof
    top = min(
        (np.asarray(p["corner_G_m"]) + x * _plane_geometry(p)[1])[2]
        for p in raw["planes"]
        for x in (0.0, p["length_m"])
    )
    s = plan.sample(np.arange(0.0, plan.duration, 0.1))
    assert s.p[:, 2].min() < top - (m.vehicle.arm_radius_m + m.vehicle.prop_radius_m)


def test_two_shingle_trim_loads(gable, tmp_path):
    m = load_mission(trimmed(gable / "sortie_001.yaml", tmp_path / "two.yaml", 2), world="lab")
    assert m.targets is not None and len(m.targets.shingles) == 2
    assert len(plan_mission(m).windows) == sum(len(s.nails) for s in m.targets.shingles)


def test_kinematic_sitl_refuses_a_multi_plane_sortie(gable, capsys):
    path = spanning_sortie(gable)
    args = ["sitl", str(path), "--vehicle", "kinematic", "--mavlink", "udpin:127.0.0.1:0"]
    assert main(args) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "--vehicle kinematic" in err[0] and "--vehicle sim" in err[0]


def test_plan_json_names_each_nail_plane_and_shingle(gable, tmp_path):
    path = spanning_sortie(gable)
    assert main(["plan", str(path), "-o", str(tmp_path / "plan")]) == 0
    doc = json.loads((tmp_path / "plan" / "plan.json").read_text())
    raw = yaml.safe_load(path.read_text())
    assert [p["id"] for p in doc["planes"]] == [p["id"] for p in raw["planes"]]
    assert [n["plane"] for n in doc["nails"]] == [
        s["plane"] for s in raw["shingles"] for _ in s["nails"]
    ]
    assert [n["shingle"] for n in doc["nails"]] == [
        s["number"] for s in raw["shingles"] for _ in s["nails"]
    ]
