"""Plan the bundled paper mission at the paper's four slopes and compare the plans.

Run: ``python examples/plan_slopes.py`` (headless; prints one line per slope).
"""

from __future__ import annotations

import math

import numpy as np

from aeroroof.config import load_mission
from aeroroof.guidance import plan_mission

PAPER_SLOPES_DEG = (0.0, 15.0, 30.0, 45.0)


def main() -> None:
    for slope in PAPER_SLOPES_DEG:
        plan = plan_mission(load_mission(slope_deg=slope))
        first = plan.windows[0]
        # vehicle position when the planned tip touches nail 1, and its tooltip in R
        s = plan.sample(first.t_contact)
        print(
            f"slope {slope:4.1f} deg: delta {math.degrees(plan.mission.delta):4.1f} deg, "
            f"{plan.duration:6.1f} s total, {plan.time_per_nail:5.1f} s per nail, "
            f"vehicle at nail 1 = {np.round(s.p[0], 3)} m (NED), "
            f"tip in R = {np.round(s.p_tip_R[0], 4)} m"
        )


if __name__ == "__main__":
    main()
