"""One flight of the bundled reliability campaign with its drawn fault replaced (test helper)."""

from __future__ import annotations

from pathlib import Path

from aeroroof.campaign.runner import plan_stage, world_bases
from aeroroof.campaign.spec import builtin_campaign, builtin_mission_path


def reliability_task(seed: int, label: str, tmp: Path, fault: dict) -> dict:
    """The campaign's task for ``seed`` in condition ``label``, flying ``fault`` instead.

    ``fault`` gives ``kind`` and any of ``t_s``, ``duration_s``, ``v_G``, ``value``, ``mode``,
    ``motor``; the others take the campaign's neutral values.
    """
    spec = builtin_campaign("reliability").model_copy(update={"flights": None, "seeds": [seed]})
    tasks = plan_stage(spec, world_bases(spec, builtin_mission_path(spec)), tmp, 1, {})
    (task,) = [t for t in tasks if t["condition_label"] == label]
    neutral = {"t_s": 0.0, "duration_s": 0.0, "v_G": [0.0, 0.0, 0.0], "value": 0.0, "mode": ""}
    return task | {"faults": [neutral | {"motor": 0} | fault]}
