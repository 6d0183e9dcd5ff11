"""Press survey (issue 13 items 2 and 5): in-band rate, bounces, tip force, time per nail.

For each (gains, press, world, slope, seed) flies the bundled mission with ``simulate_mission``
and prints one line per flight and a summary per cell. Per nail, from the first switch closure
of the approach that fired to its fire: bounces (the executive's switch reading opening before
the fire) and the true normal tip force's min and max (N). Time per nail: the mean interval
between successive fires (s). Tuning seeds start at 20000 (common rules); report fresh seeds.

    PYTHONPATH=src python scripts/press_survey.py --gains set2,steep,aeroroof \
        --world lab --slopes 0,15,30,45 --seeds 20000-20002
"""

from __future__ import annotations

import argparse
import sys
import time

import numpy as np

from aeroroof.analysis.press_stats import press_stats
from aeroroof.config.loader import load_mission
from aeroroof.executive.config import ExecutiveConfig
from aeroroof.executive.press_config import PressConfig, PressMode
from aeroroof.flight.simulated import simulate_mission


def nail_press_stats(run) -> list[tuple[int, float, float]]:
    """Return (bounces, F_min, F_max) per fired nail (``press_stats``)."""
    return [(p.bounces, p.force_min_N, p.force_max_N) for p in press_stats(run)]


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--gains", default="set2,steep,aeroroof")
    ap.add_argument("--world", default="lab")
    ap.add_argument("--slopes", default="0,15,30,45")
    ap.add_argument("--seeds", default="20000-20001")
    ap.add_argument("--press", default="", help="force the press mode (plan|thrust)")
    a = ap.parse_args()
    lo, _, hi = a.seeds.partition("-")
    seeds = range(int(lo), int(hi or lo) + 1)
    for g in a.gains.split(","):
        for slope in [float(s) for s in a.slopes.split(",")]:
            inband = fired = planned = bounces = strikes = 0
            fmin, fmax, spn = np.inf, -np.inf, []
            for seed in seeds:
                m = load_mission(slope_deg=slope, world=a.world)
                cfg = None
                if a.press:
                    cfg = ExecutiveConfig(press=PressConfig(mode=PressMode(a.press)))
                t0 = time.process_time()
                run = simulate_mission(m, seed=seed, gains=g, exec_config=cfg)
                cpu = time.process_time() - t0
                st = nail_press_stats(run)
                tf = sorted(n.t_fire for n in run.nails if n.fired and n.t_fire is not None)
                ib = sum(n.in_band for n in run.nails)
                inband += ib
                fired += sum(n.fired for n in run.nails)
                planned += len(run.nails)
                b = sum(s[0] for s in st)
                bounces += b
                if st:
                    fmin = min(fmin, min(s[1] for s in st))
                    fmax = max(fmax, max(s[2] for s in st))
                if len(tf) > 1:
                    spn.append((tf[-1] - tf[0]) / (len(tf) - 1))
                strikes += int(run.sim.prop_strike)
                print(
                    f"  {g} {a.world} {slope:4.0f} s{seed}: inband {ib}/{len(run.nails)} "
                    f"bounces {b} F [{min((s[1] for s in st), default=np.nan):.1f}, "
                    f"{max((s[2] for s in st), default=np.nan):.1f}] N "
                    f"s/nail {spn[-1] if len(tf) > 1 else np.nan:.2f} strike "
                    f"{int(run.sim.prop_strike)} cpu {cpu:.0f}s",
                    flush=True,
                )
            print(
                f"{g} {a.world} {slope:.0f} deg: inband {inband}/{planned} fired {fired} "
                f"bounces {bounces} F_min {fmin:.1f} F_max {fmax:.1f} N s/nail "
                f"{np.mean(spn) if spn else np.nan:.2f} strikes {strikes}",
                flush=True,
            )
    return 0


if __name__ == "__main__":
    sys.exit(main())
