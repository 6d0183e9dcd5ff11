"""Benchmark: the bundled reliability campaign, N fault-injected flights on all cores.

Flies ``aeroroof campaign --builtin reliability --flights N`` (default 10,000) into a fresh
folder (``--out DIR`` keeps it; a rerun into the same folder resumes), then prints the wall
time, the per-flight cost, the extrapolated time of 10,000 flights, the per-fault counts and
one line per incident (crash, strike, unsafe fire, air shot). The campaign tables, plots and
report are skipped (``--report`` writes them).

Last line: ``flights=<n> unsafe_fires=<n> air_shots=<n> strikes=<n> crashed=<n>
landed_safe_rate=<x>``.
Run: ``python bench/reliability.py [--flights N] [--workers W] [--out DIR] [--report]``.
"""

from __future__ import annotations

import argparse
import os
import platform
import sys
import tempfile
import time
from pathlib import Path

from aeroroof.campaign.reliability import (
    incident_lines,
    per_fault,
    reliability_line,
    totals,
    write_reliability,
)
from aeroroof.campaign.runner import run_campaign
from aeroroof.campaign.spec import builtin_campaign, builtin_mission_path
from aeroroof.config.loader import ConfigError

FULL_FLIGHTS = 10_000
SECONDS_PER_MINUTE = 60.0


def _bar(done: int, total: int, t0: float) -> None:
    if done and (done % 50 == 0 or done == total):
        el = time.perf_counter() - t0
        print(f"  {done}/{total} flights, {el:.0f} s", file=sys.stderr, flush=True)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--flights", type=int, default=FULL_FLIGHTS, help="flights (default 10000)")
    ap.add_argument("--workers", type=int, default=None, help="processes (default: all cores)")
    ap.add_argument("--out", type=Path, default=None, help="campaign folder (default: temp)")
    ap.add_argument("--report", action="store_true", help="also write tables, plots, report")
    args = ap.parse_args()
    if args.flights < 1:
        ap.error(f"--flights: got {args.flights}: must be at least 1")
    if args.workers is not None and args.workers < 1:
        ap.error(f"--workers: got {args.workers}: must be at least 1")
    spec = builtin_campaign("reliability").model_copy(update={"flights": args.flights})
    workers = args.workers or os.cpu_count() or 1
    with tempfile.TemporaryDirectory() as tmp:
        out = args.out or Path(tmp) / "reliability"
        t0 = time.perf_counter()
        c0 = os.times()
        try:
            recs = run_campaign(
                spec,
                out,
                builtin_mission_path(spec),
                workers,
                on_progress=lambda d, n: _bar(d, n, t0),
            )
        except ConfigError as e:  # e.g. --out holding another campaign
            print(f"bench/reliability.py: {e}", file=sys.stderr)
            sys.exit(2)
        wall = time.perf_counter() - t0
        c1 = os.times()
        write_reliability(recs, out)
        if args.report:
            from aeroroof.campaign.cli import finish_campaign

            finish_campaign(recs, out)
    cpu = (c1.children_user + c1.children_system + c1.user + c1.system) - (
        c0.children_user + c0.children_system + c0.user + c0.system
    )
    n = len(recs)
    print(
        f"machine: {platform.machine()}, {os.cpu_count()} cores, python {platform.python_version()}"
    )
    print(f"load average at the end: {os.getloadavg()[0]:.2f}")
    print(f"flights {n} on {workers} workers: wall {wall:.1f} s, cpu {cpu:.1f} s")
    print(f"per flight: wall {wall / n:.3f} s, cpu {cpu / n:.3f} s")
    print(
        f"extrapolated {FULL_FLIGHTS} flights on {workers} workers: "
        f"{wall / n * FULL_FLIGHTS / SECONDS_PER_MINUTE:.1f} min"
    )
    print(
        "per fault: fault flights unsafe_fires air_shots strikes crashed landed_safe "
        "aborted completed"
    )
    for row in per_fault(recs):
        print("  " + " ".join(str(v) for v in row.values()))
    lines = incident_lines(recs)
    print(f"incidents ({len(lines)}):")
    for line in lines:
        print("  " + line)
    print(reliability_line(totals(recs)))


if __name__ == "__main__":
    main()
