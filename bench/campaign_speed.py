"""Benchmark: campaign throughput with 1 and 2 worker processes, in the same run.

The baseline is the 1-worker run of the same flights (the same seeds, conditions and mission):
the ratio is the speedup of the local process pool. Target on the 2-core CI machine: >= 1.7.
Each configuration runs in its own fresh folder, so nothing is resumed. The tables of both
runs are compared too (they must be identical).

Last line: ``flights_per_hour_1=<x> flights_per_hour_2=<x> speedup=<x>``.
Run: ``python bench/campaign_speed.py [--flights N]``.
"""

from __future__ import annotations

import argparse
import platform
import tempfile
import time
from pathlib import Path

from aeroroof.campaign.runner import run_campaign
from aeroroof.campaign.spec import CampaignSpec
from aeroroof.campaign.store import tables_from_records

SECONDS_PER_HOUR = 3600.0


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--flights", type=int, default=8, help="flights per configuration (even)")
    args = ap.parse_args()
    spec = CampaignSpec.model_validate(
        {
            "name": "bench",
            "matrix": {"slope_deg": [0.0, 30.0], "gains": ["set2"], "wind": ["calm"]},
            "repetitions": max(1, args.flights // 2),
        }
    )
    rates, tables = {}, {}
    for workers in (1, 2):
        with tempfile.TemporaryDirectory() as d:
            t0 = time.perf_counter()
            recs = run_campaign(spec, Path(d), workers=workers)
            wall = time.perf_counter() - t0
        rates[workers] = len(recs) * SECONDS_PER_HOUR / wall
        tables[workers] = tables_from_records(recs)["nails"]
        print(f"workers={workers}: {len(recs)} flights in {wall:.1f} s")
    same = tables[1].equals(tables[2])
    print(f"machine: {platform.machine()}, python {platform.python_version()}")
    print(f"tables identical across worker counts: {same}")
    speedup = rates[2] / rates[1]
    print(
        f"flights_per_hour_1={rates[1]:.1f} flights_per_hour_2={rates[2]:.1f} speedup={speedup:.3f}"
    )


if __name__ == "__main__":
    main()
