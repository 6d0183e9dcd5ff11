"""Re-fly chosen flights of the bundled reliability campaign in this process, with truth
telemetry, and print what happened (dev tool for strike analysis).

    PYTHONPATH=src python scripts/refly.py 139 359 ...  [--flights 1000]
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path


def tasks_for(seeds: list[int], flights: int):
    from aeroroof.campaign.runner import plan_stage, world_bases
    from aeroroof.campaign.spec import builtin_campaign, builtin_mission_path

    spec = builtin_campaign("reliability").model_copy(update={"flights": flights})
    bases = world_bases(spec, builtin_mission_path(spec))
    tasks = plan_stage(spec, bases, Path("/tmp/refly"), 1, {})
    by_seed = {t["seed"]: t for t in tasks}
    return [by_seed[s] for s in seeds]


def fly(task):
    from aeroroof.campaign.flight import simulate_task

    return simulate_task(task, truth_telemetry=True)


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("seeds", type=int, nargs="+")
    ap.add_argument("--flights", type=int, default=1000)
    ap.add_argument("-v", action="store_true")
    a = ap.parse_args()
    from aeroroof.flight.record import summary_of

    for task in tasks_for(a.seeds, a.flights):
        run = fly(task)
        s = summary_of(run)
        inv = {
            k: s.get(k)
            for k in (
                "unsafe_fires",
                "air_shots",
                "strikes",
                "crashed",
                "landed_safe",
                "exit_reason",
                "min_prop_clearance_m",
            )
        }
        print(
            task["seed"], task["condition_label"], task["faults"], inv, s.get("crash"), flush=True
        )
        if a.v:
            for e in run.result.events():
                print("   ", e)
    return 0


if __name__ == "__main__":
    sys.exit(main())
