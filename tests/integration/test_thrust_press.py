"""The thrust press (issue 13 item 5) in the lab world: no bounce, a force band, no wind-up.

Invariants, per nail that fired, from the first switch closure of the approach that fired to
the fire: the switch never opens (no bounce and re-press) and the true normal tip force stays
at or above the tool's switch force ``f k c`` (0.9 x 3500 N/m x 7 mm = 22 N, from the mission's
tool, not from the press) less the sampling's slack, and below twice the press's own target
(a bottomed-out impact would spike far above it). Flown on the acceptance seeds outside the
aeroroof set's tuned_on.
"""

from __future__ import annotations

import pytest

from aeroroof.analysis.press_stats import press_windows
from aeroroof.config.loader import load_mission
from aeroroof.executive.press_config import PressConfig
from aeroroof.flight.simulated import simulate_mission, with_gain_set_press
from aeroroof.sim.gains import tuned_seeds
from support.scenarios import ACCEPTANCE_SEEDS

#: The force at the 100 Hz sample of the closure may sit just under the switch force (the
#: switch closes between samples on the spring's way up): 5 % slack.
SWITCH_SAMPLE_SLACK = 0.95


def test_the_aeroroof_gain_set_carries_the_thrust_press() -> None:
    cfg = with_gain_set_press(None, "aeroroof")
    assert cfg is not None and cfg.press.mode.value == "thrust"
    assert with_gain_set_press(None, "set2") is None


#: The acceptance seeds the aeroroof set was not tuned on (seed 2 was: its header).
PRESS_SEEDS = tuple(s for s in ACCEPTANCE_SEEDS if s not in tuned_seeds("aeroroof"))


_BOUNCE_OPEN = pytest.mark.xfail(
    reason="open (issue 13 item 5): a first touch can still swing the switch open once before "
    "the press arrives over the link (lab seed 6: 3 of 4 nails)",
    strict=True,
)


@pytest.mark.slow
@pytest.mark.parametrize(
    "seed", [s if s != 6 else pytest.param(6, marks=_BOUNCE_OPEN) for s in PRESS_SEEDS]
)
def test_press_without_bounce_flat_roof_lab(seed: int) -> None:
    m = load_mission(slope_deg=0.0, world="lab")
    run = simulate_mission(m, seed=seed, gains="aeroroof")
    tool = m.tool
    f_switch = tool.switch_fraction * tool.spring_k_N_m * tool.travel_m
    f_target = PressConfig().normal_force_N
    windows = press_windows(run)
    assert len(windows) == len(run.nails), "every nail fires"
    for _, _, sw, fn in windows:
        assert sw.all(), "the switch opened between the first touch and the fire"
        assert fn.min() >= SWITCH_SAMPLE_SLACK * f_switch
        assert fn.max() <= 2.0 * f_target
    assert not run.sim.prop_strike


@pytest.mark.slow
def test_fewer_bounces_than_the_plan_press_and_no_wind_up() -> None:
    """Against today's press (set2 along the plan) on the same seeds: fewer re-presses, at
    most one per nail, and the force within twice the press's target."""
    from aeroroof.analysis.press_stats import press_stats

    ours, theirs = [], []
    for seed in PRESS_SEEDS:
        m = load_mission(slope_deg=0.0, world="lab")
        ours += press_stats(simulate_mission(m, seed=seed, gains="aeroroof"))
        theirs += press_stats(simulate_mission(m, seed=seed, gains="set2"))
    assert len(ours) == len(theirs) > 0
    assert sum(p.bounces for p in ours) < sum(p.bounces for p in theirs)
    assert max(p.bounces for p in ours) <= 1
    assert max(p.force_max_N for p in ours) <= 2.0 * PressConfig().normal_force_N
