"""Mission files: defaults from the paper, overrides, and clear errors for bad input."""

import math
from pathlib import Path

import pytest
import yaml

from aeroroof.cli import main
from aeroroof.config import ConfigError, default_mission_text, load_mission, mission_from_dict


def test_bundled_default_is_the_papers_setup():
    m = load_mission()
    assert m.vehicle.mass_kg == 9.2
    assert m.vehicle.hover_roll_deg == 0.0 and m.vehicle.hover_pitch_deg == -2.0
    assert m.tool.spring_k_N_m == 3500.0 and m.tool.travel_m == 0.007
    assert m.tool.fire_hold_s == 0.5 and m.tool.follows_slope
    g = m.guidance
    assert (g.v_f_m_s, g.a_max_m_s2, g.d_s_m, g.d_b_m) == (0.15, 0.10, 1.0, 0.24)
    assert m.roof.deck_length_m == pytest.approx(2 * 0.3048)
    assert m.roof.deck_width_m == pytest.approx(4 * 0.3048)
    assert m.delta == m.roof.alpha == pytest.approx(math.radians(30))


def test_bundled_file_equals_model_defaults():
    # The YAML documents the defaults; both must agree so that a partial file means the paper.
    assert load_mission() == mission_from_dict({})
    assert yaml.safe_load(default_mission_text())["name"] == "paper-default"


def test_models_are_frozen():
    m = load_mission()
    with pytest.raises(Exception, match="frozen"):
        m.roof.slope_deg = 10.0


def write(tmp_path: Path, text: str) -> Path:
    p = tmp_path / "m.yaml"
    p.write_text(text)
    return p


BAD = [
    ("roof:\n  slop_deg: 20\n", ["roof.slop_deg", "unknown field"]),
    ("guidance:\n  v_f_m_s: fast\n", ["guidance.v_f_m_s", "'fast'", "number"]),
    ("guidance:\n  v_f_m_s: 0\n", ["guidance.v_f_m_s", "0", "greater than 0"]),
    ("guidance:\n  v_f_m_s: -0.1\n", ["guidance.v_f_m_s", "-0.1", "greater than 0"]),
    ("roof:\n  slope_deg: 90\n", ["roof.slope_deg", "90", "less than 90"]),
    ("roof:\n  slope_deg: -5\n", ["roof.slope_deg", "-5", "greater than or equal to 0"]),
    (
        "shingle:\n  nail_pattern: explicit\n  nail_points_R_m: [[0.25, 0.3], [0.9, 0.3]]\n",
        ["nail 2", "0.9", "off the shingle"],
    ),
    ("shingle:\n  origin_R_m: [0.5, 0.1]\n", ["origin_R_m", "0.5", "on the deck"]),
    ("roof:\n  deck_width_m: 0.5\n", ["on the deck", "0.5"]),
    ("shingle:\n  nail_pattern: zigzag\n", ["shingle.nail_pattern", "'zigzag'", "four_nail"]),
    ("roof: [1, 2\n", ["malformed YAML", "line"]),
    ("- 1\n- 2\n", ["mapping"]),
    ("vehicle:\n  mass_kg: 2.0\n", ["mass_kg", "tool.mass_kg"]),
]


@pytest.mark.parametrize(("text", "needles"), BAD)
def test_bad_input_exits_2_with_one_clear_message(tmp_path, capsys, text, needles):
    path = write(tmp_path, text)
    code = main(["plan", str(path), "-o", str(tmp_path / "out")])
    err = capsys.readouterr().err
    assert code == 2
    assert "Traceback" not in err
    assert str(path) in err
    for n in needles:
        assert n in err, f"{n!r} not in {err!r}"
    assert not (tmp_path / "out").exists()


def test_missing_file(tmp_path, capsys):
    code = main(["plan", str(tmp_path / "nope.yaml"), "-o", str(tmp_path / "o")])
    err = capsys.readouterr().err
    assert code == 2 and "nope.yaml" in err and "not found" in err


def test_slope_override_out_of_range(tmp_path, capsys):
    assert main(["plan", "--slope", "95", "-o", str(tmp_path)]) == 2
    err = capsys.readouterr().err
    assert "roof.slope_deg" in err and "95" in err and "less than 90" in err


def test_error_lists_every_problem():
    with pytest.raises(ConfigError) as e:
        mission_from_dict({"guidance": {"v_f_m_s": 0, "a_max_m_s2": -1}})
    assert "guidance.v_f_m_s" in str(e.value) and "guidance.a_max_m_s2" in str(e.value)


def test_d_s_shorter_than_acceleration_distance_is_rejected():
    with pytest.raises(ConfigError, match="s1"):
        mission_from_dict({"guidance": {"v_f_m_s": 1.0, "a_max_m_s2": 0.1, "d_s_m": 1.0}})
