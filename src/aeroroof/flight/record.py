"""The run record of a flight, simulated or real, its summary and its run directory.

A :class:`RunRecord` holds what every flight produces (mission, plan, the executive's result,
telemetry, nails) and, in explicit sections, what only one kind of flight has: the simulator's
truth (:class:`SimTruth`: seed, gain set, wind, faults, propeller clearance) or the link of a
real flight (:class:`LinkInfo`: URL, relay, signing, .tlog, link events). :func:`summary_of`
gives summary.json (a section that is absent writes its fields as null, so the keys are the
same for every flight) and :func:`write_run` the run directory that ``aeroroof report``,
``aeroroof analyze`` and the campaign tools read: telemetry.parquet, events.jsonl, nails.csv,
summary.json, mission.yaml, plan.json and the plots.

This module imports neither the simulator nor MuJoCo: a lean install records real flights.
"""

from __future__ import annotations

import json
import math
from dataclasses import asdict, dataclass
from enum import StrEnum
from pathlib import Path
from typing import Any, NotRequired, TypedDict

import numpy as np
import yaml

from aeroroof import __version__
from aeroroof.analysis.errors import NailResult, summarize_errors
from aeroroof.analysis.rundir import (
    EVENTS_FILE,
    MISSION_FILE,
    NAILS_FILE,
    PLAN_FILE,
    SUMMARY_FILE,
    TELEMETRY_FILE,
    json_ready,
    write_events_jsonl,
    write_nails_csv,
    write_telemetry_parquet,
)
from aeroroof.config.models import MissionConfig
from aeroroof.config.sim import GainSet, WindConfig
from aeroroof.executive.record import ExecutiveResult
from aeroroof.executive.states import ExitReason, MissionState
from aeroroof.flight.crash import CrashDict, CrashRecord
from aeroroof.flight.events import LinkEvent, run_events
from aeroroof.flight.faults import Fault
from aeroroof.flight.invariants import Invariants
from aeroroof.flight.shingles import ShingleRow, nail_targets, shingle_rows
from aeroroof.guidance.export import plan_to_dict
from aeroroof.guidance.plan import MissionPlan

__all__ = [
    "RUN_STATUS_COMPLETE",
    "TLOG_NAME",
    "Backend",
    "LinkInfo",
    "RelayKind",
    "RunFile",
    "RunRecord",
    "RunSummary",
    "SimTruth",
    "safety_violations",
    "summary_of",
    "write_run",
]

TLOG_NAME = "link.tlog"
"""The link's record in the run directory of a real flight."""


class RunFile(StrEnum):
    """The files of a run directory: keys of :func:`write_run`'s paths (str keys work too)."""

    TELEMETRY = "telemetry"
    EVENTS = "events"
    NAILS = "nails"
    SUMMARY = "summary"
    MISSION = "mission"
    PLAN = "plan"
    TRACKING = "tracking"
    NAILS_PLOT = "nails_plot"
    PATH3D = "path3d"
    TLOG = "tlog"
    """The link's .tlog, where the flight wrote it (:data:`TLOG_NAME` from the CLI)."""

    @property
    def file_name(self) -> str:
        """The file's name in the run directory."""
        return _FILE_NAMES[self]


_FILE_NAMES = {
    RunFile.TELEMETRY: TELEMETRY_FILE,
    RunFile.EVENTS: EVENTS_FILE,
    RunFile.NAILS: NAILS_FILE,
    RunFile.SUMMARY: SUMMARY_FILE,
    RunFile.MISSION: MISSION_FILE,
    RunFile.PLAN: PLAN_FILE,
    RunFile.TRACKING: "tracking.png",
    RunFile.NAILS_PLOT: "nails.png",
    RunFile.PATH3D: "path3d.png",
    RunFile.TLOG: TLOG_NAME,
}
_DATA_FILES = (
    RunFile.TELEMETRY, RunFile.EVENTS, RunFile.NAILS, RunFile.SUMMARY, RunFile.MISSION,
    RunFile.PLAN,
)  # fmt: skip


class Backend(StrEnum):
    """What the executive flew against (summary.json's ``backend``)."""

    SIM = "sim"
    """The MuJoCo world in process (``aeroroof simulate``)."""
    MAVLINK = "mavlink"
    """A vehicle over MAVLink (``aeroroof fly``: ArduPilot, or ``aeroroof sitl``)."""


class RelayKind(StrEnum):
    """Who drives the nailgun's trigger relay in a real flight (summary.json's ``relay``)."""

    MAVLINK = "mavlink"
    """The autopilot (MAV_CMD_DO_SET_RELAY); the switch comes back as NAILSW."""
    GPIO = "gpio"
    """The companion computer's GPIO (libgpiod)."""


@dataclass(frozen=True)
class SimTruth:
    """What only the simulator knows about a flight.

    Attributes
    ----------
    seed : int
        Seed of sensor noise and turbulence.
    gains : GainSet
        Controller gain set.
    wind : WindConfig
        Wind condition.
    faults : tuple[Fault, ...]
        Faults injected.
    min_prop_clearance_m : float
        Least distance of a propeller disc to the deck or the ground over the flight (m).
    prop_strike : bool
        Whether a propeller disc crossed the deck (the geometric clearance check).
    truth : dict of str to Any or None
        The true vehicle and scene the world drew around the mission file
        (:meth:`aeroroof.sim.truth.Truth.as_dict`: plain JSON values); the planner never
        reads it.
    misfires : tuple[int, ...]
        Nails whose shot misfired: the gun cycled (the executive saw the fire) but set no nail.
    crash : CrashRecord or None
        The propeller or arm contact that ended the flight (``sim.crash.end_flight``).
    air_shots : int
        Fires with the tip not on the shingle (never deployed, each a safety violation).
    invariants : Invariants or None
        The flight's safety invariants (:mod:`aeroroof.flight.invariants`).
    unsafe_fire_reasons : tuple of str
        One line per unsafe fire: when, and what the executive had commanded.
    """

    seed: int
    gains: GainSet
    wind: WindConfig
    faults: tuple[Fault, ...]
    min_prop_clearance_m: float
    prop_strike: bool
    truth: dict[str, Any] | None = None
    # --- nailer ---
    misfires: tuple[int, ...] = ()
    crash: CrashRecord | None = None
    air_shots: int = 0
    # --- rel ---
    invariants: Invariants | None = None
    unsafe_fire_reasons: tuple[str, ...] = ()


@dataclass(frozen=True)
class LinkInfo:
    """The link of a real flight.

    Attributes
    ----------
    connect : str
        Vehicle URL as connected (``udpout:HOST:PORT``, ...).
    relay : RelayKind
        Who drove the trigger relay.
    signed : bool
        Whether MAVLink2 signing was used.
    tlog_path : Path or None
        Where the link's ``.tlog`` was written (None when none was).
    events : tuple[LinkEvent, ...]
        What happened on the link, merged into events.jsonl.
    """

    connect: str
    relay: RelayKind
    signed: bool
    tlog_path: Path | None
    events: tuple[LinkEvent, ...] = ()


@dataclass(frozen=True)
class RunRecord:
    """Everything a flight produced; the sections say which kind of flight it was.

    Attributes
    ----------
    mission : MissionConfig
        The mission flown.
    plan : MissionPlan
        Its plan.
    result : ExecutiveResult
        The executive's run.
    telemetry : dict of str to ndarray
        Flat columns, each shape (n,): the executive's (see
        :data:`~aeroroof.executive.record.TELEMETRY_COLUMNS`), plus the simulator's truth columns
        for a simulated flight.
    nails : list[NailResult]
        Per planned nail: where it went and its errors (for a real flight, from the estimate).
    backend : Backend
        What the executive flew against.
    sim : SimTruth or None
        The simulator's truth (simulated flights only).
    link : LinkInfo or None
        The link (flights over MAVLink only).
    """

    mission: MissionConfig
    plan: MissionPlan
    result: ExecutiveResult
    telemetry: dict[str, np.ndarray]
    nails: list[NailResult]
    backend: Backend
    sim: SimTruth | None = None
    link: LinkInfo | None = None


RUN_STATUS_COMPLETE = "complete"
"""summary.json's ``status`` of a finished run directory."""


class RunSummary(TypedDict):
    """summary.json, key by key in file order; enum fields hold their values (str).

    ``world`` is the world preset the mission was loaded in (:mod:`aeroroof.config.worlds`)
    and ``world_sources`` its fragments merged (null and empty for a real flight, where the
    simulator's conditions do not apply). The simulator's fields (``seed`` to ``faults``,
    ``min_prop_clearance_m``, ``prop_strike``, ``truth``: the drawn true world, ``crash``) are
    null for a real flight, which adds the link fields at the end. ``crash`` is null when no
    propeller or arm touched anything; ``air_shots`` counts the fires with the tip off the
    shingle and ``safety_violations`` those plus a crash or strike.
    Errors are in m over fired nails (NaN, written null, when none fired; the medians are
    then absent). ``status`` is ``complete`` in a finished run directory (the directory is
    written under a temporary name and renamed only when every file is there).
    """

    status: str
    aeroroof_version: str
    mission: str
    slope_deg: float
    world: str | None
    world_sources: list[str]
    seed: int | None
    gains: str | None
    wind: dict[str, Any] | None
    faults: list[dict[str, Any]]
    nails_planned: int
    nails_attempted: int
    nails_deployed: int
    nails_in_band: int
    final_state: str
    exit_reason: str
    abort_reason: str | None
    landed: bool
    armed: bool
    flight_time_s: float
    time_per_nail_s: float
    planned_duration_s: float
    min_prop_clearance_m: float | None
    prop_strike: bool | None
    truth: dict[str, Any] | None
    crash: CrashDict | None
    air_shots: int
    fires_unconfirmed: int
    safety_violations: int
    backend: str
    e_h_mean: float
    e_v_mean: float
    e_h_median: NotRequired[float]
    e_v_median: NotRequired[float]
    abs_err_max: float
    in_band_rate: float
    nails_misfired: NotRequired[int]
    connect: NotRequired[str]
    relay: NotRequired[str]
    signed: NotRequired[bool]
    tlog: NotRequired[str | None]
    # --- rel --- (a simulated flight's invariants, aeroroof.flight.invariants)
    unsafe_fires: NotRequired[int]
    relay_air_closures: NotRequired[int]
    strikes: NotRequired[int]
    crashed: NotRequired[bool]
    landed_safe: NotRequired[bool]
    unsafe_fire_reasons: NotRequired[list[str]]
    # --- multi --- (a sortie of several shingles, aeroroof.flight.shingles)
    shingles: NotRequired[list[ShingleRow]]


def _time_per_nail_s(run: RunRecord) -> float:
    """From the first approach's hold to the return, per attempted nail (s); NaN if none."""
    res = run.result
    attempted = sum(1 for k in res.attempts.values() if k > 0)
    t_first = next((tr.t for tr in res.transitions if tr.to_state is MissionState.APPROACH), None)
    t_ret = next((tr.t for tr in res.transitions if tr.to_state is MissionState.RETURN), res.t_end)
    if not attempted or t_first is None:
        return math.nan
    return (t_ret - (t_first - run.mission.guidance.hold_s)) / attempted


def safety_violations(run: RunRecord) -> int:
    """Count the run's safety violations: every air shot, and a crash or propeller strike.

    A crash and a strike of the same flight count once (a disc crossing the deck is both). For
    a real flight, the air shots its nails record and a run the autopilot ended as crashed.
    """
    sim = run.sim
    crashed = run.result.exit_reason is ExitReason.CRASHED
    if sim is None:
        return sum(n.air_shot for n in run.nails) + int(crashed)
    return sim.air_shots + int(crashed or sim.crash is not None or sim.prop_strike)


def summary_of(run: RunRecord) -> RunSummary:
    """Summarise a run (summary.json): counts, errors, times, final state, provenance.

    Parameters
    ----------
    run
        The record.

    Returns
    -------
    RunSummary
        In summary.json's key order; NaN where unknown (``json_ready`` writes null).
    """
    res, sim, link = run.result, run.sim, run.link
    air_shots = sum(n.air_shot for n in run.nails) if sim is None else sim.air_shots
    summary: RunSummary = {
        "status": RUN_STATUS_COMPLETE,
        "aeroroof_version": __version__,
        "mission": run.mission.name,
        "slope_deg": run.mission.roof.slope_deg,
        "world": None if sim is None else run.mission.sim.world.value,
        "world_sources": [] if sim is None else list(run.mission.sim.world_sources),
        "seed": None if sim is None else sim.seed,
        "gains": None if sim is None else sim.gains,
        "wind": None if sim is None else sim.wind.model_dump(mode="json"),
        "faults": [] if sim is None else [asdict(f) for f in sim.faults],
        "nails_planned": run.plan.nail_count,
        "nails_attempted": sum(1 for k in res.attempts.values() if k > 0),
        "nails_deployed": sum(1 for n in run.nails if n.fired),
        "nails_in_band": sum(1 for n in run.nails if n.in_band),
        "final_state": res.final_state.value,
        "exit_reason": res.exit_reason.value,
        "abort_reason": None if res.abort_reason is None else res.abort_reason.value,
        # a crashed vehicle is disarmed, which the land detector reads as landed: it did not land
        "landed": res.landed and res.exit_reason is not ExitReason.CRASHED,
        "armed": res.armed,
        "flight_time_s": res.flight_time_s,
        "time_per_nail_s": _time_per_nail_s(run),
        "planned_duration_s": run.plan.duration,
        "min_prop_clearance_m": None if sim is None else sim.min_prop_clearance_m,
        "prop_strike": None if sim is None else sim.prop_strike,
        "truth": None if sim is None else sim.truth,
        "crash": None if sim is None or sim.crash is None else sim.crash.as_dict(),
        "air_shots": air_shots,
        "fires_unconfirmed": sum(1 for ok in res.fire_confirmed.values() if not ok),
        "safety_violations": safety_violations(run),
        "backend": run.backend,
        **summarize_errors(run.nails),  # type: ignore[typeddict-item]
    }
    if sim is not None:
        summary["nails_misfired"] = len(sim.misfires)
    if sim is not None and sim.invariants is not None:  # --- rel ---
        inv = sim.invariants
        summary["unsafe_fires"] = inv.unsafe_fires
        summary["relay_air_closures"] = inv.relay_air_closures
        summary["strikes"] = inv.strikes
        summary["crashed"] = inv.crashed
        summary["landed_safe"] = inv.landed_safe
        summary["unsafe_fire_reasons"] = list(sim.unsafe_fire_reasons)
    if link is not None:
        summary["connect"] = link.connect
        summary["relay"] = link.relay
        summary["signed"] = link.signed
        summary["tlog"] = TLOG_NAME if link.tlog_path is not None else None
    shingles = shingle_rows(run.plan, run.nails)
    if shingles is not None:  # a sortie (several shingles): nails per shingle
        summary["shingles"] = shingles
    return summary


def write_run(run: RunRecord, out: Path, plots: bool = True) -> dict[RunFile, Path]:
    """Write the run directory ``out`` (created if needed).

    Parameters
    ----------
    run
        The record.
    out
        The run directory.
    plots
        Also draw tracking.png, nails.png and path3d.png.

    Returns
    -------
    dict of RunFile to Path
        The files written: the data files, with ``plots`` the plots, and for a real flight
        with a .tlog where it is.
    """
    out.mkdir(parents=True, exist_ok=True)
    paths = {f: out / f.file_name for f in _DATA_FILES}
    write_telemetry_parquet(run.telemetry, paths[RunFile.TELEMETRY])
    link_events = () if run.link is None else run.link.events
    crash = None if run.sim is None else run.sim.crash
    write_events_jsonl(run_events(run.result, link_events, crash), paths[RunFile.EVENTS])
    write_nails_csv(
        run.nails, paths[RunFile.NAILS], run.result.fire_confirmed, nail_targets(run.plan)
    )
    summary = json.dumps(json_ready(summary_of(run)), indent=2) + "\n"
    paths[RunFile.SUMMARY].write_text(summary)
    mission = yaml.safe_dump(run.mission.model_dump(mode="json"), sort_keys=False)
    paths[RunFile.MISSION].write_text(mission)
    plan = json.dumps(json_ready(plan_to_dict(run.plan)), indent=1) + "\n"
    paths[RunFile.PLAN].write_text(plan)
    if plots:
        from aeroroof.analysis.flight_plots import (
            plot_nails_on_shingle,
            plot_path_3d,
            plot_tracking,
        )

        sim = run.sim
        how = (
            "flown"
            if sim is None
            else f"{run.mission.sim.world} world, gains {sim.gains}, seed {sim.seed}"
        )
        title = f"{run.mission.name}: slope {run.mission.roof.slope_deg:g} deg, {how}"
        for f in (RunFile.TRACKING, RunFile.NAILS_PLOT, RunFile.PATH3D):
            paths[f] = out / f.file_name
        plot_tracking(run.telemetry, paths[RunFile.TRACKING], title=title)
        plot_nails_on_shingle(run.mission, run.nails, paths[RunFile.NAILS_PLOT], title=title)
        plot_path_3d(run.mission, run.telemetry, paths[RunFile.PATH3D], run.nails)
    if run.link is not None and run.link.tlog_path is not None:
        paths[RunFile.TLOG] = run.link.tlog_path
    return paths
