"""Benchmark: plan the bundled mission and sample it at 1 kHz.

Baseline measured in the same run: evaluating one quintic polynomial (3 axes, position,
velocity and acceleration) at the same number of samples with plain numpy, the least any
sampler must do. Prints the ratio, then the contract line ``plan_ms=<float> sample_ms=<float>``
(median of repeats). Target: plan_ms + sample_ms < 50 on the 2-core CI machine.

Run: ``python bench/plan_speed.py [--repeats N]``.
"""

from __future__ import annotations

import argparse
import platform
import statistics
import time

import numpy as np

from aeroroof.config import load_mission
from aeroroof.guidance import plan_mission, poly_eval, solve_quintic

SAMPLE_RATE_HZ = 1000.0


def _ms(fn, repeats: int) -> float:
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        times.append((time.perf_counter() - t0) * 1e3)
    return statistics.median(times)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=20)
    args = ap.parse_args()
    mission = load_mission()
    plan = plan_mission(mission)
    t = np.arange(0.0, plan.duration, 1.0 / SAMPLE_RATE_HZ)

    z = np.zeros(3)
    c = solve_quintic(0.0, plan.duration, z, z, z, np.ones(3), z, z)

    def baseline() -> None:
        for order in (0, 1, 2):
            poly_eval(c, t, order)

    plan_ms = _ms(lambda: plan_mission(mission), args.repeats)
    sample_ms = _ms(lambda: plan.sample(t), args.repeats)
    base_ms = _ms(baseline, args.repeats)
    print(f"machine: {platform.machine()} python {platform.python_version()}")
    print(f"samples: {t.size} at {SAMPLE_RATE_HZ:g} Hz over {plan.duration:.1f} s")
    print(f"segments: {len(plan.segments)}")
    print(f"baseline single-quintic eval: {base_ms:.2f} ms")
    print(f"sampler / baseline = {sample_ms / base_ms:.2f}")
    print(f"total plan+sample: {plan_ms + sample_ms:.2f} ms (target < 50 ms)")
    print(f"plan_ms={plan_ms:.3f} sample_ms={sample_ms:.3f}")


if __name__ == "__main__":
    main()
