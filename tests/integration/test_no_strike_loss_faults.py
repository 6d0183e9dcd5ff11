"""No propeller strike when the estimate, the link or the ground goes, or the pilot takes RTL.

Invariant over a fixed set of reliability-campaign flights (lab world, 45 deg roof, the
campaign's `aeroroof` gains; until stop 22 the campaign flew steep there, where the
benchmark's strikes in these faults were): no strike, no crash, no unsafe
fire, no air shot. The seeds are the first ones from 70000 whose drawn fault is one of these
kinds (fixed before any was flown; the work on these faults was measured on 20000-23999).
"""

from __future__ import annotations

from pathlib import Path

import pytest

from aeroroof.campaign.flight import fly_task
from aeroroof.campaign.runner import plan_stage, world_bases
from aeroroof.campaign.spec import builtin_campaign, builtin_mission_path

CONDITION = "lab slope 45 aeroroof world"
SEEDS = {
    70004: "estimate_loss",
    70012: "mocap_jitter",
    70016: "pilot_mode_change",
    70019: "link_loss",
    70026: "ground_killed",
    70034: "mocap_jitter",
    70035: "ground_killed",
    70058: "link_loss",
    70063: "estimate_loss",
}


def _tasks(tmp: Path) -> list[dict]:
    spec = builtin_campaign("reliability")
    spec = spec.model_copy(update={"flights": None, "seeds": sorted(SEEDS)})
    bases = world_bases(spec, builtin_mission_path(spec))
    tasks = [t for t in plan_stage(spec, bases, tmp, 1, {}) if t["condition_label"] == CONDITION]
    assert {t["seed"]: t["faults"][0]["kind"] for t in tasks} == SEEDS
    return tasks


@pytest.mark.slow
def test_loss_faults_at_45_deg_never_strike(tmp_path: Path) -> None:
    bad = []
    for task in _tasks(tmp_path):
        s = fly_task(task)["summary"]
        if s["strikes"] or s["crashed"] or s["unsafe_fires"] or s["air_shots"]:
            bad.append((task["seed"], task["faults"][0]["kind"], s.get("crash")))
    assert bad == []
