"""The JSON shapes of a campaign flight: the task a worker gets and the record it writes.

Both are plain dicts (JSON-ready and picklable for process pools and Ray), typed here so
that every key has a name, a type and a unit. A record is ``flights/<flight_id>.json``; the
results tables (:mod:`aeroroof.campaign.store`) are built from the records.
"""

from __future__ import annotations

from typing import Any, NotRequired, TypedDict

from aeroroof.analysis.errors import NailRow

__all__ = [
    "ConditionData",
    "FlightRecord",
    "FlightRow",
    "FlightTask",
    "MissionData",
    "RecordNailRow",
]

MissionData = dict[str, Any]
"""A mission as JSON (``MissionConfig.model_dump(mode="json")``): open, the mission schema
validates it (:func:`aeroroof.config.loader.mission_from_dict`)."""


class ConditionData(TypedDict):
    """One cell of the campaign matrix as JSON (``Condition.as_data()``, its JSON dump)."""

    world: str
    """World preset name (:class:`aeroroof.config.worlds.World`)."""

    slope_deg: float
    """Roof slope (deg)."""
    gains: str
    """Gain set name."""
    wind: str
    """Wind spec (``world``: the world's own wind)."""
    mount_angle_deg: float | None
    """Fixed mount angle (deg); None: the mount follows the slope."""
    guidance: dict[str, float]
    """Guidance overrides, field name to value (SI, as in the mission file)."""
    localisation: NotRequired[str]
    """Localisation mode (absent: mocap, the default)."""
    lighting: NotRequired[str]
    """Camera lighting case (absent: sun_high, the default)."""


class FlightTask(TypedDict):
    """What a worker needs to fly one campaign flight."""

    flight_id: str
    campaign: str
    """Campaign name."""
    campaign_hash: str
    condition: ConditionData
    condition_key: str
    """Stable id of the condition (12 hex digits)."""
    condition_label: str
    stage: int
    """Test number within the condition (1 = first)."""
    seed: int
    shift_R: list[float]
    """Bias correction: commanded-point shift ``[x_R, y_R]`` (m)."""
    base_mission: MissionData
    """The campaign's mission resolved in the condition's world (states ``sim.world``)."""
    out: str
    """Campaign folder (a path)."""
    executive: NotRequired[dict[str, Any]]
    """Executive overrides (``ExecutiveConfig`` fields); empty for its defaults."""
    faults: NotRequired[list[dict[str, Any]]]
    """The faults injected (``asdict(Fault)`` each, JSON): the ``faults:`` axis's draw."""


class FlightRow(TypedDict):
    """A flight's row of ``results/flights.parquet``: condition, test, seed, provenance."""

    flight_id: str
    campaign: str
    campaign_hash: str
    config_hash: str
    """Hash of the mission flown (12 hex digits)."""
    aeroroof_version: str
    condition_key: str
    condition: str
    """The condition's label."""
    world: str
    """World preset the flight was flown in."""
    slope_deg: float
    gains: str
    wind: str
    mount_angle_deg: float | None
    guidance: str
    """Guidance overrides as sorted JSON."""
    stage: int
    seed: int
    shift_x: float
    """Commanded-point shift along x_R (m)."""
    shift_y: float
    """Commanded-point shift along y_R (m)."""
    fault_kind: str
    """Kind of the injected fault (``none`` for none; :class:`aeroroof.flight.faults.FaultKind`)."""
    fault: str
    """The injected fault in one line (kind and drawn parameters)."""


class RecordNailRow(NailRow):
    """A nail of a flight record: the nails.csv row plus the commanded point in R (m)."""

    x_cmd: float
    y_cmd: float
    shingle: NotRequired[int]
    """A sortie's flight: the nail's roof-wide shingle number."""
    plane: NotRequired[str]
    """A sortie's flight: the nail's plane id."""


class FlightRecord(TypedDict):
    """One finished flight, ``flights/<flight_id>.json``."""

    flight: FlightRow
    summary: dict[str, Any]
    """summary.json's scalar fields (open: the run summary's keys, JSON values)."""
    nails: list[RecordNailRow]
