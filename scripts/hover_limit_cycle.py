"""Calm-hover roll limit cycle of a gain set (issue 12's steep defect; issue 13 item 2).

The world's own air (lab: a 0.15 m/s draft, 0.05 m/s eddies; calm).

Takes off in the given world and slope (the tool mount follows the slope), hovers, and over
``--window`` seconds after ``--settle`` seconds reports the std of the roll rate loop's output
(the mixer's roll input, -), the share of controller ticks with a rotor commanded to zero thrust,
and the dominant frequency of the roll output (Hz).

    PYTHONPATH=src python scripts/hover_limit_cycle.py --gains set2,steep,aeroroof --slopes 0,45
"""

from __future__ import annotations

import argparse
import sys

import numpy as np

from aeroroof.config.loader import load_mission
from aeroroof.sim.backend import SimAutopilot
from aeroroof.sim.world import SimWorld


def hover_roll_output(
    gains: str,
    slope_deg: float,
    world: str = "lab",
    seed: int = 20000,
    settle_s: float = 12.0,
    window_s: float = 8.0,
) -> tuple[np.ndarray, np.ndarray, float]:
    """Roll outputs (n,), minimum rotor thrust commands (n,) and the tick (s) in calm hover."""
    w = SimWorld(load_mission(slope_deg=slope_deg, world=world), seed=seed, gains=gains)
    ap = SimAutopilot(w)
    S = w._S
    roll, lo = [], []

    def sample(t: float) -> None:
        if settle_s <= t < settle_s + window_s:
            roll.append(float(S["rpy_out"][0]))
            lo.append(float(np.min(S["thrust_cmd"])))

    ap.tick_hooks.append(sample)
    assert ap.arm() and ap.takeoff(1.5)
    ap.wait_until(settle_s + window_s)
    return np.array(roll), np.array(lo), 1.0 / w.ctrl_hz


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("--gains", default="set2,steep,aeroroof")
    p.add_argument("--slopes", default="0,45")
    p.add_argument("--world", default="lab")
    p.add_argument("--seed", type=int, default=20000)
    a = p.parse_args()
    for g in a.gains.split(","):
        for s in (float(x) for x in a.slopes.split(",")):
            r, lo, dt = hover_roll_output(g, s, a.world, a.seed)
            spec = np.abs(np.fft.rfft(r - r.mean()))
            f = np.fft.rfftfreq(r.size, dt)[int(np.argmax(spec[1:])) + 1]
            print(
                f"{g:9s} {a.world} {s:4.0f} deg: roll output std {r.std():.4f}, ticks with a "
                f"rotor at zero {np.mean(lo <= 1e-9):.1%}, peak {f:.1f} Hz",
                flush=True,
            )
    return 0


if __name__ == "__main__":
    sys.exit(main())
