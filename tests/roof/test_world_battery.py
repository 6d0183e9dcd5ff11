"""Sorties sized by the battery of the world they are flown in; a warning before a run-out."""

from __future__ import annotations

import json

import numpy as np
import pytest
import yaml

from aeroroof.cli import main
from aeroroof.config.errors import ConfigError
from aeroroof.config.loader import load_mission
from aeroroof.executive.config import ExecutiveConfig
from aeroroof.guidance import plan_mission
from aeroroof.roof.energy import endurance_warning, power_model
from support.roofs import shed


def _with_charge(mission, f0):
    battery = mission.sim.battery.model_copy(update={"initial_fraction": f0})
    return mission.model_copy(update={"sim": mission.sim.model_copy(update={"battery": battery})})


def test_ideal_world_is_the_energy_battery_lab_the_lipo():
    ideal = power_model(load_mission(world="ideal"), 0.2)
    lab = power_model(load_mission(world="lab"), 0.2)
    # the energy battery: its fraction falls by dt / hover_endurance_s at hover thrust
    assert ideal.battery == "energy" and ideal.world == "ideal"
    assert ideal.endurance_s == pytest.approx(0.8 * 720.0, rel=1e-12)
    # the LiPo: coulomb counting, capacity (1 - reserve) / pack current
    m = load_mission(world="lab")
    cap_C = m.sim.rotors.lipo.capacity_Ah * 3600.0
    assert lab.battery == "lipo" and lab.world == "lab"
    assert lab.endurance_s == pytest.approx(0.8 * cap_C / lab.pack_current_A, rel=1e-9)
    # the same vehicle hovers on the same power in both; the lab pack lasts longer (710 s)
    assert ideal.hover_power_W == pytest.approx(lab.hover_power_W, rel=1e-12)
    assert lab.endurance_s > ideal.endurance_s + 100.0


@pytest.mark.parametrize("world", ["ideal", "lab"])
def test_charge_at_takeoff_scales_the_usable_time(world):
    m = load_mission(world=world)
    full = power_model(m, 0.2).endurance_s
    half = power_model(_with_charge(m, 0.6), 0.2).endurance_s
    # energy battery exactly; the LiPo's mean voltage over the charge used shifts it a little
    assert half / full == pytest.approx(0.4 / 0.8, rel=1e-12 if world == "ideal" else 0.1)
    with pytest.raises(ConfigError, match="initial_fraction"):
        power_model(_with_charge(m, 0.2), 0.2)


def test_roof_plan_world_sizes_the_sorties_and_says_so(tmp_path):
    roof = tmp_path / "roof.yaml"
    # a shed of ~100 shingles: several sorties of the ideal world's 576 s
    roof.write_text(yaml.safe_dump(shed(length_m=8.0, width_m=6.0)))
    got = {}
    for world in ("ideal", "lab"):
        out = tmp_path / world
        assert main(["roof", "plan", str(roof), "--world", world, "-o", str(out)]) == 0
        summary = json.loads((out / "roof_summary.json").read_text())
        sorties = json.loads((out / "sorties.json").read_text())
        assert summary["world"] == sorties["world"] == world
        endurance = power_model(load_mission(world=world), 0.2).endurance_s
        assert summary["usable_endurance_s"] == pytest.approx(endurance, abs=1e-3)
        head = (out / "sortie_001.yaml").read_text().split("\nformat:", 1)[0]
        assert f"Sized for the {world} world's" in head
        times = np.array([r["flight_time_s"] for r in sorties["sorties"]])
        assert times.max() <= endurance
        got[world] = (len(times), out)
    # the shorter ideal battery takes more sorties
    assert got["ideal"][0] > got["lab"][0]
    # a sortie planned for the lab outlasts the ideal world's battery: simulate warns first
    out = got["lab"][1]
    longest = max(out.glob("sortie_*.yaml"), key=lambda p: yaml.safe_load(p.read_text())[
        "estimate"]["flight_time_s"])  # fmt: skip
    reserve = ExecutiveConfig().min_battery_fraction
    ideal = load_mission(longest, world="ideal")
    planned = plan_mission(ideal).duration
    assert planned > power_model(ideal, reserve).endurance_s
    text = endurance_warning(ideal, planned, reserve)
    assert "ideal world's energy battery" in text and "--world ideal" in text
    lab = load_mission(longest, world="lab")
    assert endurance_warning(lab, plan_mission(lab).duration, reserve) == ""
