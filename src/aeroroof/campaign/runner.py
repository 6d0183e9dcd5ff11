"""Running a campaign: local process pool by default, a Ray cluster when asked; resumable.

Flights are flown stage by stage (the bias-corrected tests need the errors of the test before
them). Each finished flight leaves one record file, written atomically, so a campaign killed
mid-way continues on rerun with no flight lost or recorded twice. The final tables are built
from the records sorted by flight id, so they are the same whatever the worker count, the
backend or the order in which flights finished.
"""

from __future__ import annotations

import json
import multiprocessing
import os
from collections.abc import Callable, Iterable, Mapping
from concurrent.futures import ProcessPoolExecutor, as_completed
from dataclasses import asdict
from pathlib import Path
from typing import Any

import numpy as np
import yaml
from pydantic import ValidationError

from aeroroof.analysis.rundir import json_ready
from aeroroof.campaign.faults import sample_fault
from aeroroof.campaign.flight import fly_task, mission_for, result_path
from aeroroof.campaign.records import FlightRecord, FlightTask, MissionData
from aeroroof.campaign.spec import CampaignSpec, Condition, FlightSpec
from aeroroof.config.loader import ConfigError, check_flyable, load_mission
from aeroroof.config.yamlsafe import parse_yaml

__all__ = [
    "default_workers",
    "load_records",
    "plan_stage",
    "run_campaign",
    "run_tasks",
    "stage_shift",
    "world_bases",
]

SPEC_FILE = "campaign.yaml"
MISSION_FILE = "mission.yaml"
WORLDS_DIR = "worlds"
"""Folder of the campaign's mission resolved in each world (``<world>.yaml``)."""


def default_workers() -> int:
    """All cores of this machine."""
    return os.cpu_count() or 1


def load_records(out: Path) -> dict[str, FlightRecord]:
    """Finished flight records by flight id.

    Parameters
    ----------
    out : Path
        The campaign folder.

    Returns
    -------
    dict of str to FlightRecord
        The records in ``out/flights/*.json``, by file stem (flight id).
    """
    folder = out / "flights"
    recs = {}
    if folder.is_dir():
        for p in sorted(folder.glob("*.json")):
            recs[p.stem] = json.loads(p.read_text())
    return recs


def stage_shift(
    records: Iterable[FlightRecord], previous: tuple[float, float], horizontal: bool
) -> tuple[float, float]:
    """Next commanded-point shift from one test's nails: previous + mean error (m).

    With nails landing at ``x_cmd - b`` the vertical error is ``e_v = -shift + b``, so adding
    the mean e_v to the shift cancels the bias b (the paper's correction); repeated, it is a
    run-to-run (integral) correction. The horizontal error is used only when asked.

    Parameters
    ----------
    records : iterable of FlightRecord
        The flights of one test of one condition.
    previous : tuple of float
        The shift ``(x_R, y_R)`` (m) those flights were flown with.
    horizontal : bool
        Also correct along y_R.

    Returns
    -------
    tuple of float
        The next shift ``(x_R, y_R)`` (m); ``previous`` when no nail fired.
    """
    ev, eh = [], []
    for r in records:
        for n in r["nails"]:
            if n["fired"]:
                ev.append(n["e_v"])
                eh.append(n["e_h"])
    if not ev:
        return previous
    dx = float(np.mean(ev))
    dy = float(np.mean(eh)) if horizontal else 0.0
    # e_h = y_d - y_a: a nail landing right of target (y_a > y_d) needs a shift to the left.
    return previous[0] + dx, previous[1] + dy


def world_bases(spec: CampaignSpec, mission_path: Path | None) -> dict[str, MissionData]:
    """Resolve the campaign's mission in each world of its matrix, as JSON.

    Parameters
    ----------
    spec : CampaignSpec
        The campaign (its ``matrix.world``).
    mission_path : Path or None
        Base mission file (bundled when None).

    Returns
    -------
    dict of str to MissionData
        World name to ``load_mission(mission_path, world=w).model_dump(mode="json")``.

    Raises
    ------
    ConfigError
        The mission cannot be loaded in one of the worlds; the message names it.
    """
    bases = {}
    for w in spec.matrix.world:
        try:
            bases[w.value] = load_mission(mission_path, world=w).model_dump(mode="json")
        except ConfigError as err:
            raise ConfigError(f"matrix.world {w.value!r}: {err}") from None
    return bases


def plan_stage(
    spec: CampaignSpec,
    bases: Mapping[str, MissionData],
    out: Path,
    stage: int,
    records: dict[str, FlightRecord],
) -> list[FlightTask]:
    """Tasks of one stage (all conditions x seeds), shifts from the stages before.

    Parameters
    ----------
    spec : CampaignSpec
        The campaign.
    bases : mapping of str to MissionData
        The base mission as JSON in each world (:func:`world_bases`).
    out : Path
        The campaign folder.
    stage : int
        Test number (1 = first).
    records : dict of str to FlightRecord
        Records of every earlier stage, by flight id.

    Returns
    -------
    list of FlightTask
        One task per condition and seed.
    """
    tasks = []
    h = spec.content_hash()
    for cond, seeds in spec.flight_conditions():
        shift = (0.0, 0.0)
        for k in range(1, stage):
            prev = [records[FlightSpec(campaign_hash=h, condition=cond, stage=k, seed=s).flight_id]
                    for s in seeds]  # fmt: skip
            shift = stage_shift(prev, shift, spec.correct_horizontal)
        for seed in seeds:
            fs = FlightSpec(campaign_hash=h, condition=cond, stage=stage, seed=seed)
            tasks.append(_task(spec, bases[cond.world.value], out, fs, cond, shift))
    return tasks


def _task(
    spec: CampaignSpec,
    base: MissionData,
    out: Path,
    fs: FlightSpec,
    cond: Condition,
    shift: tuple[float, float],
) -> FlightTask:
    return {
        "flight_id": fs.flight_id,
        "campaign": spec.name,
        "campaign_hash": fs.campaign_hash,
        "condition": cond.as_data(),
        "condition_key": cond.key,
        "condition_label": cond.label,
        "stage": fs.stage,
        "seed": fs.seed,
        "shift_R": [shift[0], shift[1]],
        "base_mission": base,
        "out": str(out),
        "faults": _faults_of(spec, fs.seed),
        "executive": dict(spec.executive),
    }


def _faults_of(spec: CampaignSpec, seed: int) -> list[dict[str, Any]]:
    """Return the flight's faults as JSON (``asdict(Fault)``): the axis's draw for ``seed``."""
    f = sample_fault(spec.faults, seed)
    return [] if f is None else [json_ready(asdict(f))]


def run_tasks(
    tasks: list[FlightTask], workers: int, tick: Callable[[], None], ray_address: str | None = None
) -> None:
    """Fly ``tasks`` (:func:`~aeroroof.campaign.flight.fly_task` each) on a pool or on Ray.

    Parameters
    ----------
    tasks : list of FlightTask
        The flights; each writes its record under its ``out``.
    workers : int
        Processes (or Ray CPUs for ``ray_address="local"``); 1 flies in this process.
    tick : callable
        Called after each finished flight.
    ray_address : str, optional
        None for the local pool, ``"local"`` or an address for Ray.
    """
    if ray_address is None:
        _run_local(tasks, workers, tick)
    else:
        _run_ray(tasks, ray_address, workers, tick)


def _run_local(tasks: list[FlightTask], workers: int, tick: Callable[[], None]) -> None:
    if workers == 1:
        for t in tasks:
            fly_task(t)
            tick()
        return
    ctx = multiprocessing.get_context("spawn")  # MuJoCo and numba state must not be forked
    with ProcessPoolExecutor(max_workers=workers, mp_context=ctx) as pool:
        futures = [pool.submit(fly_task, t) for t in tasks]
        for f in as_completed(futures):
            f.result()
            tick()


def _run_ray(tasks: list[FlightTask], address: str, workers: int, tick: Callable[[], None]) -> None:
    try:
        import ray
    except ImportError:
        raise ConfigError(
            "--ray: Ray is not installed; install the extra: pip install 'aeroroof[ray]'"
        ) from None
    started = False
    if not ray.is_initialized():
        if address == "local":
            ray.init(
                num_cpus=workers,
                include_dashboard=False,
                log_to_driver=False,
                configure_logging=False,
            )
        else:
            ray.init(address=address, log_to_driver=False)
        started = True
    try:
        remote = ray.remote(num_cpus=1)(fly_task)
        pending = [remote.remote(t) for t in tasks]
        while pending:
            done, pending = ray.wait(pending, num_returns=1)
            ray.get(done)
            tick()
    finally:
        if started:
            ray.shutdown()


def _stored_hash(spec_file: Path) -> str:
    try:
        old = CampaignSpec.model_validate(parse_yaml(spec_file.read_text(), str(spec_file)))
    except (ConfigError, ValidationError, OSError, UnicodeDecodeError):
        return "unreadable"
    return old.content_hash()


def check_conditions(spec: CampaignSpec, bases: Mapping[str, MissionData]) -> None:
    """Refuse a campaign with a condition that cannot be flown, before anything is written.

    Parameters
    ----------
    spec : CampaignSpec
        The campaign.
    bases : mapping of str to MissionData
        Its base mission as JSON in each world (:func:`world_bases`).

    Raises
    ------
    ConfigError
        A condition's mission is invalid or cannot be flown, or its wind is beyond what the
        vehicle can hold; the message names the condition.
    """
    from aeroroof.config.wind import resolve_wind
    from aeroroof.flight.limits import check_holdable_wind

    h = spec.content_hash()
    for cond in spec.conditions():
        fs = FlightSpec(campaign_hash=h, condition=cond, stage=1, seed=spec.seed_list[0])
        base = bases[cond.world.value]
        try:
            mission, _ = mission_for(base, _task(spec, base, Path(), fs, cond, (0.0, 0.0)))
            check_flyable(mission, "the mission")
        except ConfigError as err:
            raise ConfigError(f"condition '{cond.label}': {err}") from None
        wind = resolve_wind(cond.wind, mission.sim.wind, "matrix.wind")
        check_holdable_wind(mission, wind, cond.gains, f"matrix.wind {cond.wind!r}")


def run_campaign(
    spec: CampaignSpec,
    out: Path,
    mission_path: Path | None = None,
    workers: int | None = None,
    ray_address: str | None = None,
    on_progress: Callable[[int, int], None] | None = None,
) -> dict[str, FlightRecord]:
    """Fly every flight of ``spec`` not yet recorded in ``out``; returns all records.

    Parameters
    ----------
    spec
        The campaign.
    out
        Campaign folder; holds ``campaign.yaml``, ``flights/*.json`` and later ``results/``.
    mission_path
        Base mission (bundled when None).
    workers
        Processes (or Ray CPUs for ``--ray local``); all cores by default.
    ray_address
        None for the local pool, ``"local"`` to start a local Ray cluster, else an address.
    on_progress
        Called with (flights done, flights total) after each flight.

    Returns
    -------
    dict of str to FlightRecord
        Every flight's record by flight id.
    """
    workers = workers or default_workers()
    if workers < 1:
        raise ConfigError(f"--workers: got {workers}: must be at least 1")
    bases = world_bases(spec, mission_path)
    check_conditions(spec, bases)  # a campaign that cannot be flown writes nothing
    spec_file = out / SPEC_FILE
    dump = spec.model_dump(mode="json")
    if out.exists() and not out.is_dir():
        raise ConfigError(f"-o {out}: exists and is not a directory")
    if spec_file.exists():
        old_hash = _stored_hash(spec_file)
        if old_hash != spec.content_hash():
            raise ConfigError(
                f"-o {out}: holds a different campaign (campaign hash {old_hash}; this "
                f"campaign's hash is {spec.content_hash()}): a folder resumes only the same "
                "campaign; use a new folder"
            )
    elif out.is_dir() and any(out.iterdir()):
        raise ConfigError(f"-o {out}: exists, is not empty and holds no {SPEC_FILE}; use a new one")
    else:
        out.mkdir(parents=True, exist_ok=True)
        tmp = spec_file.with_name(f".{SPEC_FILE}.partial")
        tmp.write_text(yaml.safe_dump(dump, sort_keys=False))
        tmp.replace(spec_file)
    # The base mission travels with the results, so the folder is self-describing: in the
    # matrix's first world as mission.yaml (what the report draws), each world in worlds/.
    first = spec.matrix.world[0].value
    (out / MISSION_FILE).write_text(yaml.safe_dump(bases[first], sort_keys=False))
    (out / WORLDS_DIR).mkdir(exist_ok=True)
    for name, base in bases.items():
        (out / WORLDS_DIR / f"{name}.yaml").write_text(yaml.safe_dump(base, sort_keys=False))
    records = load_records(out)
    total = spec.flight_count
    done = [sum(1 for _ in records)]

    def tick() -> None:
        done[0] += 1
        if on_progress is not None:
            on_progress(done[0], total)

    if on_progress is not None:
        on_progress(done[0], total)
    for stage in range(1, spec.stages + 1):
        tasks = plan_stage(spec, bases, out, stage, records)
        todo = [t for t in tasks if not result_path(out, t["flight_id"]).exists()]
        if todo:
            run_tasks(todo, workers, tick, ray_address)
        records = load_records(out)
    return records
