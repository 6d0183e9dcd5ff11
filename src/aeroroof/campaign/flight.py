"""One campaign flight: build its mission, fly it, return its rows (runs in a worker)."""

from __future__ import annotations

import hashlib
import json
import os
from pathlib import Path
from typing import Any, TypedDict

import numpy as np

from aeroroof import __version__
from aeroroof.config.loader import mission_from_dict
from aeroroof.config.models import MissionConfig, NailPattern
from aeroroof.geometry.roof import nail_points_R

__all__ = [
    "ConditionDict",
    "FlightInfo",
    "FlightRecord",
    "FlightTask",
    "mission_for",
    "fly_task",
    "result_path",
]


class ConditionDict(TypedDict):
    """A :class:`~aeroroof.campaign.spec.Condition` as JSON (``model_dump(mode="json")``)."""

    slope_deg: float
    gains: str
    wind: str
    mount_angle_deg: float | None
    guidance: dict[str, float]


class FlightTask(TypedDict):
    """A JSON-ready description of one flight (picklable for process pools and Ray)."""

    flight_id: str
    campaign: str
    campaign_hash: str
    condition: ConditionDict
    condition_key: str
    condition_label: str
    stage: int
    seed: int
    shift_R: list[float]
    """Shift of the commanded nail points (x_R, y_R) (m)."""
    base_mission: dict[str, Any]
    """The base mission as JSON (``MissionConfig.model_dump(mode="json")``)."""
    out: str
    """The campaign folder."""


class FlightInfo(TypedDict):
    """The ``flight`` part of a flight record: spec and provenance (a flights.parquet row)."""

    flight_id: str
    campaign: str
    campaign_hash: str
    config_hash: str
    aeroroof_version: str
    condition_key: str
    condition: str
    slope_deg: float
    gains: str
    wind: str
    mount_angle_deg: float | None
    guidance: str
    """The guidance overrides as sorted JSON."""
    stage: int
    seed: int
    shift_x: float
    shift_y: float


class FlightRecord(TypedDict):
    """A finished flight's record file (``flights/<flight_id>.json``)."""

    flight: FlightInfo
    summary: dict[str, Any]
    """summary.json's scalar fields (JSON-ready)."""
    nails: list[dict[str, Any]]
    """nails.csv rows plus the commanded points ``x_cmd``, ``y_cmd`` (m)."""


def mission_for(base: dict[str, Any], task: FlightTask) -> tuple[MissionConfig, np.ndarray]:
    """The mission flown by ``task`` and the target nail points in R (N, 2) (m).

    The condition sets the roof slope, the mount angle and guidance overrides; a bias
    correction shifts the commanded nail points by ``task['shift_R']`` (x_R, y_R) (m) while
    the targets stay where the nails should go.
    """
    cond = task["condition"]
    data = json.loads(json.dumps(base))
    data.setdefault("roof", {})["slope_deg"] = cond["slope_deg"]
    data.setdefault("tool", {})["mount_angle_deg"] = cond["mount_angle_deg"]
    data.setdefault("guidance", {}).update(cond["guidance"])
    unshifted = mission_from_dict(data, source=f"campaign flight {task['flight_id']}")
    targets = nail_points_R(unshifted.shingle)[:, :2]
    dx, dy = task["shift_R"]
    if dx == 0.0 and dy == 0.0:
        return unshifted, targets
    shingle = dict(data.get("shingle") or {})
    shingle["nail_pattern"] = NailPattern.EXPLICIT.value
    shingle["nail_points_R_m"] = [[float(x + dx), float(y + dy)] for x, y in targets]
    data["shingle"] = shingle
    return mission_from_dict(data, source=f"campaign flight {task['flight_id']}"), targets


def result_path(out: Path, flight_id: str) -> Path:
    """Where a finished flight's record lives."""
    return out / "flights" / f"{flight_id}.json"


def fly_task(task: FlightTask) -> FlightRecord:
    """Fly one flight and write its record atomically to ``task['out']``; returns the record.

    The record has ``flight`` (spec and provenance), ``summary`` (summary.json fields) and
    ``nails`` (nails.csv rows plus the commanded points).
    """
    from aeroroof.analysis.rundir import json_ready
    from aeroroof.config.wind import parse_wind
    from aeroroof.flight.record import summary_of
    from aeroroof.flight.simulated import simulate_mission

    mission, targets = mission_for(task["base_mission"], task)
    cond = task["condition"]
    run = simulate_mission(
        mission,
        seed=task["seed"],
        gains=cond["gains"],
        wind=parse_wind(cond["wind"]),
        targets_R=targets,
    )
    config_hash = hashlib.sha256(
        json.dumps(mission.model_dump(mode="json"), sort_keys=True).encode()
    ).hexdigest()[:12]
    flight: FlightInfo = {
        "flight_id": task["flight_id"],
        "campaign": task["campaign"],
        "campaign_hash": task["campaign_hash"],
        "config_hash": config_hash,
        "aeroroof_version": __version__,
        "condition_key": task["condition_key"],
        "condition": task["condition_label"],
        "slope_deg": cond["slope_deg"],
        "gains": cond["gains"],
        "wind": cond["wind"],
        "mount_angle_deg": cond["mount_angle_deg"],
        "guidance": json.dumps(cond["guidance"], sort_keys=True),
        "stage": task["stage"],
        "seed": task["seed"],
        "shift_x": float(task["shift_R"][0]),
        "shift_y": float(task["shift_R"][1]),
    }
    summary = {k: v for k, v in summary_of(run).items() if not isinstance(v, dict | list)}
    cmd = nail_points_R(mission.shingle)
    nails = []
    for n, c in zip(run.nails, cmd, strict=True):
        nails.append({**n.as_row(), "x_cmd": float(c[0]), "y_cmd": float(c[1])})
    record: FlightRecord = {
        "flight": flight,
        "summary": json_ready(summary),
        "nails": nails,
    }
    path = result_path(Path(task["out"]), task["flight_id"])
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_suffix(f".tmp{os.getpid()}")
    tmp.write_text(json.dumps(record, sort_keys=True))
    os.replace(tmp, path)  # atomic: a killed flight leaves no record, a finished one a whole one
    return record
