"""Benchmark: plan the bundled gable house (layout, nails, sorties and their order).

Baseline measured in the same run: today's one-shingle planner, ``plan_mission`` of the bundled
mission (one shingle, four nails), timed and scaled to the roof's shingle count: what planning
the roof one mission at a time would cost in planning alone. Prints the ratio, then the
contract line ``shingles= nails= sorties= plan_ms=`` (plan_ms the median of repeats of
:func:`aeroroof.roof.plan.plan_roof`, the roof file already loaded; the files are not
written). Target: plan_ms < 1000 for the gable house's >= 2,000 shingles.

Run: ``python bench/roof_plan.py [--repeats N]``.
"""

from __future__ import annotations

import argparse
import platform
import statistics
import time

from aeroroof.config import load_mission
from aeroroof.guidance import plan_mission
from aeroroof.roof.loader import load_roof
from aeroroof.roof.plan import plan_roof


def _ms(fn, repeats: int) -> float:
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        times.append((time.perf_counter() - t0) * 1e3)
    return statistics.median(times)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=5)
    args = ap.parse_args()
    mission = load_mission()
    roof = load_roof(builtin="gable-house")
    plan = plan_roof(roof, mission)  # warm up (imports, caches)
    plan_ms = _ms(lambda: plan_roof(roof, mission), args.repeats)
    one_ms = _ms(lambda: plan_mission(mission), 50)
    base_ms = one_ms * len(plan.shingles)
    s = plan.summary()
    print(f"machine: {platform.machine()} python {platform.python_version()}")
    print(f"roof: {roof.name}, {s['deck_area_sq_ft']:.0f} sq ft of deck, {len(roof.planes)} planes")
    print(
        f"flight {s['flight_time_s'] / 3600:.2f} h, energy {s['energy_Wh'] / 1000:.1f} kWh, "
        f"{s['nails_per_hour_airborne']:.0f} nails/h airborne (a roofer: 400-800)"
    )
    print(
        f"baseline: plan_mission {one_ms:.3f} ms x {len(plan.shingles)} shingles = {base_ms:.0f} ms"
    )
    print(f"roof plan / baseline = {plan_ms / base_ms:.2f}")
    print(
        f"target: plan_ms < 1000 with >= 2000 shingles: "
        f"{'met' if plan_ms < 1000 and len(plan.shingles) >= 2000 else 'NOT met'}"
    )
    print(
        f"shingles={len(plan.shingles)} nails={plan.nail_count} sorties={len(plan.sorties)} "
        f"plan_ms={plan_ms:.1f}"
    )


if __name__ == "__main__":
    main()
