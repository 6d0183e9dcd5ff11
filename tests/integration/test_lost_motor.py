"""One motor of eight lost in flight (issue 12, item 6): the octocopter must not strike the deck.

Flown through the reliability campaign's own flight entry (its short mission, worlds and gain
sets by slope), with a motor lost during the transfer or the approach, on seeds no tuning used
(the benchmark flies 0-9999, the abort work was measured on 20000-20999). Invariant: no
propeller strike and no crash, at every slope of the set; the executive may abort (it should:
a lost motor is a degraded vehicle), but it must come home.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from aeroroof.campaign.flight import fly_task
from aeroroof.campaign.runner import plan_stage, world_bases
from aeroroof.campaign.spec import builtin_campaign, builtin_mission_path

pytestmark = pytest.mark.slow

#: Seeds of this test: outside the benchmark's 0-9999 and the tuning range 20000-20999.
SEEDS = (71003,)


def _tasks(tmp: Path) -> list[dict]:
    spec = builtin_campaign("reliability").model_copy(update={"flights": 20})
    bases = world_bases(spec, builtin_mission_path(spec))
    return list(plan_stage(spec, bases, tmp, 1, {}))  # one task per condition


@pytest.mark.parametrize("slope_deg", [20.0, 45.0])
@pytest.mark.parametrize(("t_s", "motor"), [(2.3, 5), (6.0, 4)])
def test_a_lost_motor_does_not_strike(tmp_path: Path, slope_deg: float, t_s: float, motor: int):
    conds = [
        t
        for t in _tasks(tmp_path)
        if float(t["condition"]["slope_deg"]) == slope_deg and t["condition"]["world"] == "lab"
    ]
    assert conds, "the reliability campaign flies this slope in the lab world"
    for seed in SEEDS:
        for base in conds:
            task = dict(base)
            task["seed"] = seed
            task["faults"] = [
                {
                    "kind": "motor_lost",
                    "t_s": t_s,
                    "duration_s": 0.0,
                    "v_G": [0.0, 0.0, 0.0],
                    "value": 0.0,
                    "mode": "",
                    "motor": motor,
                }
            ]
            s = fly_task(task)["summary"]
            label = f"seed {seed} {task['condition_label']} motor {motor} at {t_s} s"
            assert not s["prop_strike"], f"{label}: {s.get('crash')}"
            assert not s.get("crash"), f"{label}: {s.get('crash')}"
