"""Campaign files: expansion of the matrix, stable ids, bundled designs, bias-correction step."""

import numpy as np
import pytest

from aeroroof.campaign.runner import stage_shift
from aeroroof.campaign.spec import (
    BUILTIN_CAMPAIGNS,
    CampaignSpec,
    FlightSpec,
    Procedure,
    builtin_campaign,
    load_campaign,
)
from aeroroof.config.loader import ConfigError


def test_matrix_expansion_and_counts():
    spec = CampaignSpec.model_validate(
        {
            "name": "t",
            "matrix": {"slope_deg": [0, 15, 30], "gains": ["set1", "set2"], "wind": ["calm"]},
            "repetitions": 4,
            "procedure": "bias_corrected",
            "iterations": 3,
        }
    )
    assert len(spec.conditions()) == 6
    assert spec.seed_list == [0, 1, 2, 3]
    assert spec.stages == 3
    assert spec.flight_count == 6 * 4 * 3
    keys = {c.key for c in spec.conditions()}
    assert len(keys) == 6


def test_ids_are_content_based_and_stable():
    a = CampaignSpec.model_validate({"name": "a", "matrix": {"slope_deg": [30]}})
    b = CampaignSpec.model_validate({"name": "a", "matrix": {"slope_deg": [30.0]}})
    assert a.content_hash() == b.content_hash()
    c = a.conditions()[0]
    f1 = FlightSpec(campaign_hash=a.content_hash(), condition=c, stage=1, seed=3)
    assert f1.flight_id == f"{c.key}-s1-3"
    assert (
        a.content_hash()
        != CampaignSpec.model_validate({"name": "a", "repetitions": 2}).content_hash()
    )


@pytest.mark.parametrize("name", BUILTIN_CAMPAIGNS)
def test_builtin_campaigns(name):
    spec = builtin_campaign(name)
    if name == "smoke":
        assert spec.flight_count <= 8
    elif name == "reliability":
        # issue 12: 10,000 short fault-injected flights, slopes 0-45 deg, both worlds
        assert spec.flight_count == 10_000 and spec.faults
        assert min(spec.matrix.slope_deg) == 0 and max(spec.matrix.slope_deg) == 45
        assert {w.value for w in spec.matrix.world} == {"lab", "outdoor"}
    else:
        # the paper's design: 4 slopes x calm/windy x set1/set2 x first and corrected tests
        assert sorted(spec.matrix.slope_deg) == [0, 15, 30, 45]
        assert set(spec.matrix.wind) == {"calm", "windy"}
        assert set(spec.matrix.gains) == {"set1", "set2"}
        assert spec.procedure is Procedure.BIAS_CORRECTED and spec.stages == 2


def test_bad_campaign_files(tmp_path):
    p = tmp_path / "c.yaml"
    p.write_text("name: x\nmatrix:\n  gains: [set9]\n")
    with pytest.raises(ConfigError, match="set9"):
        load_campaign(p)
    p.write_text("name: x\nmatrix:\n  slope_deg: [95]\n")
    with pytest.raises(ConfigError, match="95"):
        load_campaign(p)
    p.write_text("name: x\nrepetitons: 3\n")
    with pytest.raises(ConfigError, match="repetitons"):
        load_campaign(p)
    with pytest.raises(ConfigError, match="not found"):
        load_campaign(tmp_path / "none.yaml")
    with pytest.raises(ConfigError, match="smoke"):
        builtin_campaign("nope")


def _rec(ev, eh, fired=True):
    return {"nails": [{"fired": fired, "e_v": v, "e_h": h} for v, h in zip(ev, eh, strict=True)]}


def test_stage_shift_cancels_a_constant_bias():
    # Nails land 2 cm below the commanded line (e_v = +0.02 with no shift): the next test
    # commands 2 cm higher; a second step with zero mean error keeps the shift.
    first = [_rec([0.02, 0.03, 0.01], [0.005, -0.005, 0.0])]
    s1 = stage_shift(first, (0.0, 0.0), horizontal=False)
    assert s1 == pytest.approx((0.02, 0.0))
    s2 = stage_shift([_rec([0.0, 0.0], [0.0, 0.0])], s1, horizontal=False)
    assert s2 == pytest.approx(s1)
    s3 = stage_shift(first, (0.0, 0.0), horizontal=True)
    assert s3 == pytest.approx((0.02, 0.0))
    # unfired nails do not count; no fired nail keeps the previous shift
    assert stage_shift([_rec([0.5], [0.5], fired=False)], (0.01, 0.0), False) == (0.01, 0.0)


def test_iterative_correction_converges_on_a_linear_process():
    # A process that lands nails at x_cmd - b with b = 3 cm: run-to-run the error goes to 0.
    b, shift = 0.03, (0.0, 0.0)
    errors = []
    for _ in range(4):
        x_d = 0.2429
        x_a = (x_d + shift[0]) - b
        errors.append(x_d - x_a)
        shift = stage_shift([_rec([x_d - x_a], [0.0])], shift, False)
    np.testing.assert_allclose(errors, [0.03, 0.0, 0.0, 0.0], atol=1e-15)


def test_world_axis_defaults_to_lab_and_expands():
    default = CampaignSpec.model_validate({"name": "w"})
    assert [c.world.value for c in default.conditions()] == ["lab"]
    assert default.conditions()[0].wind == "world"  # the world's own wind by default
    spec = CampaignSpec.model_validate(
        {"name": "w", "matrix": {"world": ["ideal", "lab", "outdoor"], "slope_deg": [0, 30]}}
    )
    conds = spec.conditions()
    assert len(conds) == 6 and len({c.key for c in conds}) == 6
    assert [c.world.value for c in conds[:2]] == ["ideal", "ideal"]
    assert conds[0].label.startswith("ideal ") and conds[0].as_data()["world"] == "ideal"
    with pytest.raises(ValueError, match="mars"):
        CampaignSpec.model_validate({"name": "w", "matrix": {"world": ["mars"]}})


def test_each_condition_flies_its_world():
    from pathlib import Path

    from aeroroof.campaign.flight import mission_for
    from aeroroof.campaign.runner import _task, check_conditions, world_bases

    spec = CampaignSpec.model_validate(
        {"name": "w", "matrix": {"world": ["ideal", "outdoor"], "wind": ["world", "calm"]}}
    )
    bases = world_bases(spec, None)
    assert {k: v["sim"]["world"] for k, v in bases.items()} == {
        "ideal": "ideal", "outdoor": "outdoor",
    }  # fmt: skip
    check_conditions(spec, bases)  # all flyable, winds holdable
    h = spec.content_hash()
    for cond in spec.conditions():
        fs = FlightSpec(campaign_hash=h, condition=cond, stage=1, seed=0)
        base = bases[cond.world.value]
        mission, _ = mission_for(base, _task(spec, base, Path(), fs, cond, (0.0, 0.0)))
        assert mission.sim.world is cond.world
    assert bases["ideal"]["sim"]["wind"]["mean_G_m_s"] == [0.0, 0.0, 0.0]
    assert bases["outdoor"]["sim"]["wind"]["mean_G_m_s"] != [0.0, 0.0, 0.0]


def test_campaign_world_option_replaces_the_matrix_world_axis(monkeypatch, tmp_path):
    """``campaign --world W`` (given twice) flies the campaign in those worlds, in that order."""
    import argparse

    from rich.console import Console

    from aeroroof.campaign import cli, runner
    from aeroroof.config.worlds import World

    seen = {}

    def fake_run(spec, out, mission_path, workers, ray, progress):
        seen["spec"] = spec
        return {}

    monkeypatch.setattr(runner, "run_campaign", fake_run)
    monkeypatch.setattr(cli, "finish_campaign", lambda records, out, console=None: None)
    args = argparse.Namespace(
        campaign=None, builtin="paper-test-sets", output=tmp_path, workers=1, ray=None,
        world=[World.OUTDOOR, World.LAB, World.OUTDOOR],
    )  # fmt: skip
    assert cli._cmd_campaign(args, Console(file=None, quiet=True)) == 0
    spec = seen["spec"]
    assert spec.matrix.world == [World.OUTDOOR, World.LAB]
    base = 4 * 2 * 2 * 3 * 2  # the file's 96 flights (slopes x gains x winds x reps x tests)
    assert spec.flight_count == 2 * base
    assert {c.world for c in spec.conditions()} == {World.OUTDOOR, World.LAB}


def test_gains_by_slope_gives_each_slope_one_set():
    spec = CampaignSpec.model_validate(
        {
            "name": "t",
            "matrix": {
                "slope_deg": [0, 30, 31, 45],
                "wind": ["calm", "windy"],
                "gains_by_slope": {30: "set2", 45: "steep"},
            },
        }
    )
    got = [(c.slope_deg, c.gains.value, c.wind) for c in spec.conditions()]
    want = [
        (s, "set2" if s <= 30 else "steep", w) for s in (0, 30, 31, 45) for w in ("calm", "windy")
    ]
    assert got == want
    # The reliability campaign flies the project's one configuration at every slope.
    rel = builtin_campaign("reliability")
    assert {c.gains.value for c in rel.conditions()} == {"aeroroof"}
    assert {c.slope_deg for c in rel.conditions()} == {0, 10, 20, 30, 45}


def test_gains_by_slope_keeps_the_hash_of_campaigns_without_it():
    # The hash of a campaign without the field is that of its content alone (a campaign dir
    # made before the field existed still continues): sha256 of the dump without the key.
    import hashlib
    import json

    spec = CampaignSpec.model_validate({"name": "a", "matrix": {"slope_deg": [30]}})
    d = spec.model_dump(mode="json")
    del d["matrix"]["gains_by_slope"]
    del d["matrix"]["localisation"], d["matrix"]["lighting"]  # likewise (issue 16's axes)
    want = hashlib.sha256(json.dumps(d, sort_keys=True).encode()).hexdigest()[:12]
    assert spec.content_hash() == want
    other = CampaignSpec.model_validate(
        {"name": "a", "matrix": {"slope_deg": [30], "gains_by_slope": {30: "set2"}}}
    )
    assert other.content_hash() != want


def test_bad_gains_by_slope(tmp_path):
    p = tmp_path / "c.yaml"
    p.write_text("name: x\nmatrix:\n  slope_deg: [45]\n  gains_by_slope: {30: set2}\n")
    with pytest.raises(ConfigError, match=r"slope 45\.0 deg has no gain set"):
        load_campaign(p)
    p.write_text("name: x\nmatrix:\n  gains: [set1]\n  gains_by_slope: {30: set2}\n")
    with pytest.raises(ConfigError, match="gains or gains_by_slope"):
        load_campaign(p)


def test_localisation_axis_crosses_lighting_for_the_camera_modes_only():
    """matrix.localisation x lighting: mocap once (it sees no light), camera modes per case;
    a campaign without the axes keeps its hash and its mocap conditions their keys."""
    from aeroroof.campaign.flight import mission_for
    from aeroroof.config.sim_localisation import LocalisationMode

    plain = CampaignSpec.model_validate({"name": "p", "matrix": {"slope_deg": [0.0, 30.0]}})
    spec = CampaignSpec.model_validate(
        {
            "name": "p",
            "matrix": {
                "slope_deg": [0.0, 30.0],
                "localisation": ["mocap", "vision", "both"],
                "lighting": ["sun_high", "overcast"],
            },
        }
    )
    conds = spec.conditions()
    assert len(conds) == 2 * (1 + 2 * 2)
    mocap = [c for c in conds if c.localisation is LocalisationMode.MOCAP]
    assert [c.key for c in mocap] == [c.key for c in plain.conditions()]
    explicit = CampaignSpec.model_validate(
        {"name": "p", "matrix": {"slope_deg": [0.0, 30.0], "localisation": ["mocap"]}}
    )
    assert explicit.content_hash() == plain.content_hash()
    assert len({c.key for c in conds}) == len(conds)
    vis = next(c for c in conds if c.localisation is LocalisationMode.VISION)
    assert "vision" in vis.label
    task = {"condition": vis.as_data(), "flight_id": "x", "shift_R": (0.0, 0.0)}
    from aeroroof.config.loader import load_mission

    base = load_mission(world="lab").model_dump(mode="json")
    mission, _ = mission_for(base, task)  # type: ignore[arg-type]
    assert mission.sim.localisation.mode is LocalisationMode.VISION
    assert mission.sim.localisation.vision.lighting == vis.lighting
    with pytest.raises(ValueError, match=r"matrix\.lighting"):
        CampaignSpec.model_validate({"name": "p", "matrix": {"lighting": ["dusk"]}})
