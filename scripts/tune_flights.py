"""Fly a filtered slice of the bundled reliability campaign on tuning seeds (dev tool).

The 10,000-flight benchmark flies seeds 0-9999 (flight k is seed k in condition k mod 20).
Work on monitors and abort paths is measured here on other seeds (default from 20000), so
that the benchmark's seeds stay untuned. Each flight goes through the campaign's own entry
point (:func:`aeroroof.campaign.flight.fly_task`), with its faults, worlds and overrides.

    PYTHONPATH=src python scripts/tune_flights.py --start 20000 --count 2000 \
        [--slope 45] [--fault motor_lost,gust] [--jobs 2] [--gains aeroroof]

Prints one line per incident (strike, crash, unsafe fire, air shot) and the last line
``flights= unsafe_fires= air_shots= strikes= crashed= landed_safe_rate=``.
"""

from __future__ import annotations

import argparse
import multiprocessing
import sys
import tempfile
from pathlib import Path


def _tasks(
    start: int,
    count: int,
    slopes: set[float] | None,
    faults: set[str] | None,
    out: Path,
    gains: str | None = None,
):
    from aeroroof.campaign.runner import plan_stage, world_bases
    from aeroroof.campaign.spec import builtin_campaign, builtin_mission_path
    from aeroroof.config.sim import GainSet

    spec = builtin_campaign("reliability").model_copy(update={"flights": start + count})
    if gains is not None:  # one gain set at every slope instead of the campaign's schedule
        matrix = spec.matrix.model_copy(update={"gains_by_slope": {89.0: GainSet(gains)}})
        spec = spec.model_copy(update={"matrix": matrix})
    bases = world_bases(spec, builtin_mission_path(spec))
    tasks = [t for t in plan_stage(spec, bases, out, 1, {}) if t["seed"] >= start]
    if slopes is not None:
        tasks = [t for t in tasks if float(t["condition"]["slope_deg"]) in slopes]
    if faults is not None:
        tasks = [t for t in tasks if (t["faults"][0]["kind"] if t["faults"] else "none") in faults]
    return tasks


def _fly(task):
    from aeroroof.campaign.flight import fly_task

    rec = fly_task(task)
    s = rec["summary"]
    return task["seed"], task["condition_label"], task["faults"], {
        k: s.get(k)
        for k in ("unsafe_fires", "air_shots", "strikes", "crashed", "landed_safe",
                  "exit_reason", "min_prop_clearance_m", "crash")
    }  # fmt: skip


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--start", type=int, default=20000, help="first seed (default 20000)")
    ap.add_argument("--count", type=int, default=1000, help="seeds from --start (default 1000)")
    ap.add_argument("--slope", default=None, help="comma list of slopes (deg) to keep")
    ap.add_argument("--fault", default=None, help="comma list of fault kinds to keep")
    ap.add_argument("--jobs", type=int, default=1)
    ap.add_argument("--gains", default=None, help="fly this gain set at every slope")
    a = ap.parse_args()
    slopes = None if a.slope is None else {float(x) for x in a.slope.split(",")}
    faults = None if a.fault is None else set(a.fault.split(","))
    with tempfile.TemporaryDirectory() as tmp:
        tasks = _tasks(a.start, a.count, slopes, faults, Path(tmp), a.gains)
        tot = dict(flights=0, unsafe_fires=0, air_shots=0, strikes=0, crashed=0, landed=0)
        with multiprocessing.get_context("spawn").Pool(a.jobs) as pool:
            for seed, label, fl, s in pool.imap_unordered(_fly, tasks):
                tot["flights"] += 1
                for k in ("unsafe_fires", "air_shots", "strikes"):
                    tot[k] += int(s.get(k) or 0)
                tot["crashed"] += int(bool(s.get("crashed")))
                tot["landed"] += int(bool(s.get("landed_safe")))
                keys = ("crashed", "strikes", "unsafe_fires", "air_shots")
                if any(s.get(k) for k in keys):
                    print(seed, label, fl, s, flush=True)
    n = max(tot["flights"], 1)
    print(
        f"flights={tot['flights']} unsafe_fires={tot['unsafe_fires']} "
        f"air_shots={tot['air_shots']} strikes={tot['strikes']} crashed={tot['crashed']} "
        f"landed_safe_rate={tot['landed'] / n:.4f}"
    )
    return 0


if __name__ == "__main__":
    sys.exit(main())
