"""`aeroroof roof plan`: outputs that load back, bad roofs answered with exit code 2."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest
import yaml

from aeroroof.cli import main
from aeroroof.roof.sortie_file import load_sortie
from support.roofs import shed


def _write(tmp_path, data, name="roof.yaml"):
    p = tmp_path / name
    p.write_text(yaml.safe_dump(data))
    return p


def test_plan_writes_every_output_and_sortie_files_load_back(tmp_path, capsys):
    roof = _write(tmp_path, shed(length_m=2.0, width_m=3.0))
    out = tmp_path / "out"
    assert main(["roof", "plan", str(roof), "-o", str(out)]) == 0
    printed = capsys.readouterr().out
    assert "nails per hour" in printed and "400-800" in printed
    for name in (
        "layout.svg",
        "layout.png",
        "sorties.json",
        "roof_summary.json",
        "sortie_001.yaml",
    ):
        assert (out / name).is_file(), name
    summary = json.loads((out / "roof_summary.json").read_text())
    for key in (
        "shingles",
        "nails",
        "sorties",
        "flight_time_s",
        "energy_J",
        "nails_per_hour_airborne",
    ):
        assert key in summary
    assert summary["roofer_nails_per_hour"] == [400, 800]
    sorties = json.loads((out / "sorties.json").read_text())["sorties"]
    assert len(sorties) == summary["sorties"] >= 1
    nails = 0
    seen = set()
    for row in sorties:
        s = load_sortie(out / row["file"])
        assert s.sortie == row["sortie"] and "aeroroof simulate" in s.note
        assert s.estimate.nails == row["nails"]
        assert s.guidance.takeoff_G_m == row["takeoff_G_m"]
        assert {p.id for p in s.planes} == {"shed"}
        for sh in s.shingles:
            for n in sh.nails:
                seen.add(n.nail)
        nails += s.estimate.nails
    assert nails == summary["nails_by_vehicle"] == len(seen)
    # every laid nail is either flown or a deck-edge hand nail (a shed has no steep plane)
    assert summary["nails"] == summary["nails_by_vehicle"] + summary["hand_nails"]
    assert summary["hand_nails"] > 0  # the rake ends of a 2 m x 3 m shed
    assert "hand nails" in printed
    svg = (out / "layout.svg").read_text()
    hand_rings = svg.count('class="hand-nail"')
    assert hand_rings == summary["hand_nails"]
    assert svg.count("<circle") - hand_rings == summary["nails"]
    assert svg.count("<polygon") >= summary["shingles"]
    # an existing output is refused without --overwrite
    assert main(["roof", "plan", str(roof), "-o", str(out)]) == 2
    assert main(["roof", "plan", str(roof), "-o", str(out), "--overwrite"]) == 0


def _bad(tmp_path, capsys, data):
    out = tmp_path / "o"
    code = main(["roof", "plan", str(_write(tmp_path, data)), "-o", str(out)])
    err = capsys.readouterr().err
    assert code == 2
    assert not out.exists()
    assert "Traceback" not in err
    assert err.count("\n") == err.strip().count("\n") + 1  # one message
    return err


def test_pitch_below_2_12_refused(tmp_path, capsys):
    err = _bad(tmp_path, capsys, shed(pitch="1/12"))
    assert "roof.yaml" in err and "1.00/12" in err and "at least 2/12" in err


def test_obstacle_off_the_roof_refused(tmp_path, capsys):
    ob = {"id": "vent", "kind": "vent", "outline_R_m": [[1, 5], [1, 5.3], [1.3, 5.3], [1.3, 5]]}
    err = _bad(tmp_path, capsys, shed(obstacles=[ob]))
    assert "'vent'" in err and "off the roof" in err and "inside the plane" in err


def test_overlapping_planes_refused(tmp_path, capsys):
    data = shed()
    twin = dict(data["planes"][0], id="twin")
    twin["corner_G_m"] = [3.5, -1.0, -2.5]
    data["planes"].append(twin)
    err = _bad(tmp_path, capsys, data)
    assert "'shed' and 'twin' overlap" in err


def test_unknown_field_and_bad_pitch_text(tmp_path, capsys):
    data = shed()
    data["planes"][0]["colour"] = "red"
    err = _bad(tmp_path, capsys, data)
    assert "planes.0.colour" in err and "unknown field" in err
    err = _bad(tmp_path, capsys, shed(pitch="steep"))
    assert "'steep'" in err and "rise/12" in err


def test_self_intersecting_outline(tmp_path, capsys):
    data = shed()
    data["planes"][0]["outline_R_m"] = [[0, 0], [3, 3], [3, 0], [0, 2]]
    err = _bad(tmp_path, capsys, data)
    assert "crosses itself" in err


def test_steep_plane_flagged_not_skipped(tmp_path, capsys):
    data = shed()
    steep = dict(data["planes"][0], id="mansard", pitch="21/12")
    steep["corner_G_m"] = [3.0, 3.0, -2.5]
    data["planes"].append(steep)
    out = tmp_path / "out"
    assert main(["roof", "plan", str(_write(tmp_path, data)), "-o", str(out)]) == 0
    printed = capsys.readouterr().out
    assert "steep region" in printed and "mansard" in printed
    summary = json.loads((out / "roof_summary.json").read_text())
    [region] = summary["steep_regions"]
    assert region["plane"] == "mansard" and region["nails"] > 0
    assert summary["nails"] == (
        summary["nails_by_vehicle"] + summary["hand_nails"] + region["nails"]
    )
    assert "too steep" in (out / "layout.svg").read_text()
    for row in json.loads((out / "sorties.json").read_text())["sorties"]:
        assert row["planes"] == ["shed"]


def test_builtin_unknown_and_import_stays_light(tmp_path, capsys):
    assert main(["roof", "plan", "--builtin", "castle", "-o", str(tmp_path / "o")]) == 2
    assert "gable-house" in capsys.readouterr().err
    code = (
        "import sys, aeroroof.cli as c; c.build_parser(); "
        "print(any(m.split('.')[0] in ('shapely', 'trimesh') for m in sys.modules))"
    )
    res = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert res.stdout.strip() == "False"


@pytest.mark.parametrize("name", ["gable-house", "hip-house"])
def test_builtin_roofs_plan_fast(name):
    from aeroroof.config.loader import load_mission
    from aeroroof.roof.loader import load_roof
    from aeroroof.roof.plan import plan_roof

    plan = plan_roof(load_roof(builtin=name), load_mission())
    assert plan.plan_ms < 3000  # the bench's 1 s target is checked in bench/roof_plan.py
    s = plan.summary()
    assert s["nails_by_vehicle"] + s["hand_nails"] == plan.nail_count
