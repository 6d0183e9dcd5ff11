"""The one-for-every-slope configuration (gain set aeroroof) has no hover limit cycle in lab.

Issue 12's defect: steep's PSC_VELXY_D 1.5 against the lab world's compliant tool mount
(~6.8 Hz rocking) gives a saturating roll limit cycle in calm hover. The references here are
independent of the set under test: a limit cycle that saturates shows ticks with a rotor
commanded to zero thrust (the mixer's floor), and its roll output stands far above the noise
floor, measured on set2 at another slope (0 deg) in the same world. The bound (5 x that floor)
is checked to catch the known defect (steep at 45 deg), so it is not one that cannot fail.
"""

from __future__ import annotations

import numpy as np
import pytest

from aeroroof.config.loader import load_mission
from aeroroof.sim.backend import SimAutopilot
from aeroroof.sim.gains import load_gains
from aeroroof.sim.world import SimWorld

SETTLE_S, WINDOW_S = 12.0, 4.0
#: The roll output may sit this many times above set2's noise floor.
FLOOR_FACTOR = 5.0


def hover(gains: str, slope_deg: float) -> tuple[float, float]:
    """Roll output std (-) and share of ticks with a rotor at zero thrust, calm lab hover."""
    w = SimWorld(load_mission(slope_deg=slope_deg, world="lab"), seed=4, gains=gains)
    ap = SimAutopilot(w)
    S = w._S
    roll, low = [], []

    def sample(t: float) -> None:
        if t >= SETTLE_S:
            roll.append(float(S["rpy_out"][0]))
            low.append(float(np.min(S["thrust_cmd"])) <= 0.0)

    ap.tick_hooks.append(sample)
    assert ap.arm() and ap.takeoff(1.5)
    ap.wait_until(SETTLE_S + WINDOW_S)
    return float(np.std(roll)), float(np.mean(low))


def test_aeroroof_flies_set2s_gains() -> None:
    assert load_gains("aeroroof") == load_gains("set2")


@pytest.mark.slow
def test_no_roll_limit_cycle_in_lab_hover_at_45_deg() -> None:
    floor, floor_low = hover("set2", 0.0)
    assert floor_low == 0.0
    bound = FLOOR_FACTOR * floor
    std, low = hover("aeroroof", 45.0)
    assert low == 0.0 and std < bound
    steep_std, steep_low = hover("steep", 45.0)  # the defect the bound must catch
    assert steep_std > bound and steep_low > 0.0
