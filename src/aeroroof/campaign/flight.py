"""One campaign flight: build its mission, fly it, return its rows (runs in a worker)."""

from __future__ import annotations

import hashlib
import json
import os
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from aeroroof import __version__
from aeroroof.campaign.faults import NO_FAULT, fault_label
from aeroroof.campaign.records import (
    FlightRecord,
    FlightRow,
    FlightTask,
    MissionData,
    RecordNailRow,
)
from aeroroof.config.errors import ConfigError
from aeroroof.config.loader import mission_from_dict
from aeroroof.config.models import MissionConfig, NailPattern
from aeroroof.executive.states import MissionState
from aeroroof.flight.faults import Fault, FaultKind
from aeroroof.flight.shingles import nail_targets

if TYPE_CHECKING:
    from aeroroof.flight.record import RunRecord

__all__ = ["fly_task", "mission_for", "result_path", "simulate_task"]

SORTIE_SLOPE_TOL_DEG = 1e-6
"""A campaign condition's slope names a sortie's plane slope when within this (deg): the
sortie file writes the slope to 4 decimals (26.5651), a user copies it."""


def mission_for(base: MissionData, task: FlightTask) -> tuple[MissionConfig, np.ndarray]:
    """Build the mission flown by ``task`` and its target nail points.

    The condition sets the roof slope, the mount angle and guidance overrides; a bias
    correction shifts the commanded nail points by ``task['shift_R']`` (x_R, y_R) (m) while
    the targets stay where the nails should go.

    Parameters
    ----------
    base : MissionData
        The campaign's base mission as JSON, resolved in the condition's world.
    task : FlightTask
        The flight.

    Returns
    -------
    mission : MissionConfig
        The mission to fly (explicit, shifted nail points when a shift is set).
    targets : ndarray, shape (N, 2)
        Where the nails should go, ``(x_R, y_R)`` (m).
    """
    cond = task["condition"]
    data = json.loads(json.dumps(base))
    if data.get("targets") is not None:
        # a sortie: its planes fix the slope, the condition must name the same one
        fixed = float(data["roof"]["slope_deg"])
        if abs(float(cond["slope_deg"]) - fixed) > SORTIE_SLOPE_TOL_DEG:
            raise ConfigError(
                f"matrix.slope_deg: got {cond['slope_deg']:g}: the mission is a sortie whose "
                f"plane fixes the slope at {fixed:g} deg; set matrix.slope_deg: [{fixed}]"
            )
    else:
        data.setdefault("roof", {})["slope_deg"] = cond["slope_deg"]
    data.setdefault("tool", {})["mount_angle_deg"] = cond["mount_angle_deg"]
    data.setdefault("guidance", {}).update(cond["guidance"])
    if "localisation" in cond:
        loc = data.setdefault("sim", {}).setdefault("localisation", {})
        loc["mode"] = cond["localisation"]
        loc.setdefault("vision", {})["lighting"] = cond.get("lighting", "sun_high")
    unshifted = mission_from_dict(data, source=f"campaign flight {task['flight_id']}")
    targets = unshifted.nail_points_R()[:, :2]
    dx, dy = task["shift_R"]
    if dx == 0.0 and dy == 0.0:
        return unshifted, targets
    if data.get("targets") is not None:
        for s in data["targets"]["shingles"]:
            for n in s["nails"]:
                n["p_R_m"] = [float(n["p_R_m"][0] + dx), float(n["p_R_m"][1] + dy)]
        return mission_from_dict(data, source=f"campaign flight {task['flight_id']}"), targets
    shingle = dict(data.get("shingle") or {})
    shingle["nail_pattern"] = NailPattern.EXPLICIT.value
    shingle["nail_points_R_m"] = [[float(x + dx), float(y + dy)] for x, y in targets]
    data["shingle"] = shingle
    return mission_from_dict(data, source=f"campaign flight {task['flight_id']}"), targets


def _fault(d: dict[str, Any]) -> Fault:
    """Rebuild a :class:`Fault` from its JSON (``asdict``; ``v_G`` a list)."""
    v = [float(x) for x in d.get("v_G", (0.0, 0.0, 0.0))]
    return Fault(
        kind=FaultKind(d["kind"]),
        t_s=float(d.get("t_s", 0.0)),
        duration_s=float(d.get("duration_s", 0.0)),
        v_G=(v[0], v[1], v[2]),
        value=float(d.get("value", 0.0)),
        mode=str(d.get("mode", "")),
        motor=int(d.get("motor", 0)),
    )


def crash_cause(run: RunRecord, fault: str) -> str | None:
    """Say in one line how a crashed flight crashed (None when it did not crash).

    What touched what, when, how fast and where (R), the executive's state and the fault.
    """
    sim = run.sim
    if sim is None or sim.crash is None:
        return None
    c = sim.crash
    before = [  # the state it was in: the executive logs CRASHED at its next tick
        tr
        for tr in run.result.transitions
        if tr.t <= c.t and tr.to_state is not MissionState.CRASHED
    ]
    state = before[-1].to_state.value if before else "preflight"
    return (
        f"{c.part} hit {c.other} at t {c.t:.2f} s ({c.speed_m_s:.2f} m/s, at "
        f"p_R ({c.p_R[0]:+.2f}, {c.p_R[1]:+.2f}, {c.p_R[2]:+.2f}) m) in state {state}, "
        f"fault {fault}"
    )


def result_path(out: Path, flight_id: str) -> Path:
    """Where a finished flight's record lives."""
    return out / "flights" / f"{flight_id}.json"


def simulate_task(task: FlightTask, truth_telemetry: bool = False) -> RunRecord:
    """Fly one campaign flight in the simulator, as :func:`fly_task` does, and return its run.

    The task's mission, condition (gains, wind), faults and ``executive`` overrides are applied;
    nothing is written.

    Parameters
    ----------
    task : FlightTask
        The flight.
    truth_telemetry : bool
        Keep the simulator's truth columns (the campaign keeps none).

    Returns
    -------
    RunRecord
        The simulated run.
    """
    from aeroroof.config.wind import resolve_wind
    from aeroroof.executive.config import ExecutiveConfig
    from aeroroof.flight.simulated import simulate_mission

    mission, targets = mission_for(task["base_mission"], task)
    cond = task["condition"]
    overrides = task.get("executive") or {}
    return simulate_mission(
        mission,
        seed=task["seed"],
        gains=cond["gains"],
        wind=resolve_wind(cond["wind"], mission.sim.wind, "matrix.wind"),
        targets_R=targets,
        faults=[_fault(f) for f in task.get("faults", [])],
        exec_config=ExecutiveConfig.model_validate(overrides) if overrides else None,
        truth_telemetry=truth_telemetry,
    )


def fly_task(task: FlightTask) -> FlightRecord:
    """Fly one flight and write its record atomically to ``task['out']``.

    Parameters
    ----------
    task : FlightTask
        The flight.

    Returns
    -------
    FlightRecord
        ``flight`` (spec and provenance), ``summary`` (summary.json fields) and ``nails``
        (nails.csv rows plus the commanded points), as written to
        :func:`result_path`.
    """
    from aeroroof.analysis.rundir import json_ready
    from aeroroof.flight.record import summary_of

    run = simulate_task(task)
    mission, cond = run.mission, task["condition"]
    config_hash = hashlib.sha256(
        json.dumps(mission.model_dump(mode="json"), sort_keys=True).encode()
    ).hexdigest()[:12]
    flight: FlightRow = {
        "flight_id": task["flight_id"],
        "campaign": task["campaign"],
        "campaign_hash": task["campaign_hash"],
        "config_hash": config_hash,
        "aeroroof_version": __version__,
        "condition_key": task["condition_key"],
        "condition": task["condition_label"],
        "world": mission.sim.world.value,
        "slope_deg": cond["slope_deg"],
        "gains": cond["gains"],
        "wind": cond["wind"],
        "mount_angle_deg": cond["mount_angle_deg"],
        "guidance": json.dumps(cond["guidance"], sort_keys=True),
        "stage": task["stage"],
        "seed": task["seed"],
        "shift_x": float(task["shift_R"][0]),
        "shift_y": float(task["shift_R"][1]),
        "fault_kind": next((f["kind"] for f in task.get("faults", [])), NO_FAULT),
        "fault": "; ".join(fault_label(f) for f in task.get("faults", [])) or NO_FAULT,
    }
    full = summary_of(run)
    summary = {k: v for k, v in full.items() if not isinstance(v, dict | list)}
    summary["unsafe_fire_reasons"] = "; ".join(full.get("unsafe_fire_reasons", [])) or None
    crash = full["crash"]
    # the crash object as one line: the tables hold scalars
    summary["crash"] = (
        None
        if crash is None
        else (
            f"{crash['part']} hit {crash['other']} at t {crash['t']:.2f} s, "
            f"{crash['speed_m_s']:.2f} m/s"
        )
    )
    summary["crash_cause"] = crash_cause(run, flight["fault"])
    cmd = mission.nail_points_R()
    nails = [
        RecordNailRow(**n.as_row(), x_cmd=float(c[0]), y_cmd=float(c[1]))
        for n, c in zip(run.nails, cmd, strict=True)
    ]
    for row, target in zip(nails, nail_targets(run.plan) or (), strict=False):
        row["shingle"], row["plane"] = target  # a sortie: each nail's shingle and plane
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
