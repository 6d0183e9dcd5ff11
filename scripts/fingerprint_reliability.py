"""Fingerprints of the first flights of the bundled reliability campaign (speed-work guard).

Plans the campaign's first stage exactly as ``aeroroof campaign --builtin reliability`` does
(:func:`aeroroof.campaign.runner.plan_stage`: same faults, worlds, executive overrides and
vehicle script) and flies each task through the campaign's own per-flight entry point
(:func:`aeroroof.campaign.flight.fly_task`) in this process, then prints one SHA-256 per
flight over its telemetry columns (names, dtypes, raw bytes), its events, its nails, its
simulator truth (invariants, clearance, crash) and the record the campaign wrote. Run before
and after an optimisation and diff: every line must match.

    PYTHONPATH=src .venv/bin/python scripts/fingerprint_reliability.py [N] > rel_before.txt
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
import sys
import tempfile
from pathlib import Path

import numpy as np

import aeroroof.flight.simulated as simulated
from aeroroof.analysis.rundir import json_ready
from aeroroof.campaign.flight import fly_task
from aeroroof.campaign.runner import plan_stage, world_bases
from aeroroof.campaign.spec import builtin_campaign, builtin_mission_path

DEFAULT_FLIGHTS = 40


def _digest(run, record) -> str:
    h = hashlib.sha256()
    for name in sorted(run.telemetry):
        a = np.ascontiguousarray(run.telemetry[name])
        h.update(name.encode())
        h.update(str(a.dtype).encode())
        h.update(a.tobytes() if a.dtype != object else repr(a.tolist()).encode())
    h.update(json.dumps(json_ready(run.result.events()), sort_keys=True).encode())
    h.update(repr([n.__dict__ for n in run.nails]).encode())
    sim = run.sim
    if sim is not None:
        d = {f.name: getattr(sim, f.name) for f in dataclasses.fields(sim) if f.name != "truth"}
        h.update(repr(d).encode())
    h.update(json.dumps(record, sort_keys=True).encode())
    return h.hexdigest()


def main() -> None:
    n = int(sys.argv[1]) if len(sys.argv) > 1 else DEFAULT_FLIGHTS
    spec = builtin_campaign("reliability").model_copy(update={"flights": n})
    mission_path = builtin_mission_path(spec)
    bases = world_bases(spec, mission_path)
    runs = []
    real = simulated.simulate_mission

    def capture(*a, **kw):
        run = real(*a, **kw)
        runs.append(run)
        return run

    simulated.simulate_mission = capture  # fly_task imports it at call time
    with tempfile.TemporaryDirectory() as tmp:
        tasks = plan_stage(spec, bases, Path(tmp), 1, {})[:n]
        for t in tasks:
            record = fly_task(t)
            print(t["flight_id"], _digest(runs[-1], record), flush=True)


if __name__ == "__main__":
    main()
