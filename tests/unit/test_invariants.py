"""The safety invariants' definitions (aeroroof.flight.invariants) on hand-made records."""

from __future__ import annotations

import math

import numpy as np
import pytest

from aeroroof.flight.invariants import (
    TIP_OFF_DECK_M,
    UPRIGHT_MAX_TILT_DEG,
    count_air_closures,
    tip_on_deck,
    unsafe_fire_reasons,
    upright,
)

# an executive record at 100 Hz: relay closed for nail 1 from t 1.00 to 1.05 s (plan time
# = t - 0.5), nail 1's window [0.4, 0.6] s of plan time, nail 2's [2.0, 2.2] s
T = np.round(np.arange(0.0, 3.0, 0.01), 10)
RELAY = (T >= 1.0 - 1e-9) & (T <= 1.05 + 1e-9)
NAIL = np.where(T < 2.0, 1, 2)
PLAN_T = T - 0.5
WINDOWS = {1: (0.4, 0.6), 2: (2.0, 2.2)}


def reasons(
    fires: list[float], relay: np.ndarray = RELAY, plan_t: np.ndarray = PLAN_T
) -> list[str]:
    return unsafe_fire_reasons(fires, T, relay, NAIL, plan_t, WINDOWS)


def test_a_fire_under_a_closed_relay_in_its_window_is_permitted() -> None:
    # 1.003 s: between the ticks at 1.00 and 1.01, the 1.00 command (closed) is in force
    assert reasons([1.0, 1.003, 1.05, 1.059]) == []


def test_a_fire_after_the_relay_was_commanded_open_is_unsafe() -> None:
    # the tick at 1.06 s opened the relay: a fire at or after it had no permission
    out = reasons([1.06, 1.5])
    assert len(out) == 2 and all("commanded open" in r for r in out)


def test_a_fire_with_the_relay_closed_outside_the_window_is_unsafe() -> None:
    # the same relay record, but the plan clock says the window had closed
    late = PLAN_T + 0.2  # plan time 0.7-0.75 s while closed: past nail 1's t_close 0.6 s
    out = reasons([1.02], plan_t=late)
    assert len(out) == 1 and "outside its window" in out[0]


def test_a_fire_before_the_first_command_or_for_no_planned_nail_is_unsafe() -> None:
    assert "before the executive's first command" in reasons([-0.5])[0]
    relay = np.ones_like(RELAY)
    out = unsafe_fire_reasons([1.0], T, relay, np.full(T.shape, 7), PLAN_T, WINDOWS)
    assert len(out) == 1 and "no planned nail" in out[0]


def test_air_closures_count_runs_of_relay_closed_off_the_deck() -> None:
    relay = np.array([0, 1, 1, 1, 0, 1, 1, 0, 1], bool)
    deck = np.array([1, 0, 0, 1, 1, 0, 1, 1, 1], bool)
    # off-deck closed samples: 1, 2 (one run) and 5 (another); 3, 6, 8 are on the deck
    assert count_air_closures(relay, deck) == 2
    assert count_air_closures(relay, np.ones(9, bool)) == 0
    assert count_air_closures(np.zeros(0, bool), np.zeros(0, bool)) == 0
    assert count_air_closures(np.ones(3, bool), np.zeros(3, bool)) == 1


def test_tip_on_deck_is_contact_or_near_the_deck_within_its_extent() -> None:
    length, width = 0.6, 1.2
    h = TIP_OFF_DECK_M
    p = np.array(
        [
            [0.3, 0.6, 0.0],  # on the surface
            [0.3, 0.6, -0.5 * h],  # just above: the tick between switch and relay
            [0.3, 0.6, -2.0 * h],  # well above
            [0.7, 0.6, 0.0],  # beyond the ridge edge, level with the deck
            [0.3, -0.01, 0.0],  # beside the deck
            [0.3, 0.6, -2.0 * h],  # well above, but touching (a compressed tip sphere)
        ]
    )
    contact = np.array([False, False, False, False, False, True])
    assert tip_on_deck(p, contact, length, width).tolist() == [
        True, True, False, False, False, True
    ]  # fmt: skip


@pytest.mark.parametrize(
    ("roll_deg", "pitch_deg", "expected"),
    [
        (0.0, 0.0, True),
        (5.0, -3.0, True),
        (0.0, 25.0, False),
        (90.0, 0.0, False),
        (14.0, 14.0, True),
        (15.0, 15.0, False),
    ],
)
def test_upright_is_a_tilt_below_the_limit(
    roll_deg: float, pitch_deg: float, expected: bool
) -> None:
    # tilt = acos(cos r cos p): 14/14 deg -> 19.7 deg, 15/15 deg -> 21.1 deg (limit 20)
    tilt = math.degrees(
        math.acos(math.cos(math.radians(roll_deg)) * math.cos(math.radians(pitch_deg)))
    )
    assert (tilt < UPRIGHT_MAX_TILT_DEG) is expected
    assert upright(math.radians(roll_deg), math.radians(pitch_deg)) is expected


def test_a_plan_clock_held_still_cannot_stretch_the_window_past_its_deadline() -> None:
    # Nail 1's window opens at t 0.9 s (plan time 0.4 s) and is 0.2 s long; the plan clock is
    # then held at t_close 0.6 s (a press completing after the approach's end) while the
    # relay stays closed from t 1.00 s to 1.80 s. On the plan clock every fire reads "in the
    # window"; on the autopilot clock the deadline is 0.9 + 0.2 + grace.
    held = np.where(T < 1.1, T - 0.5, np.where(T < 2.0, 0.6, T - 0.5))
    relay = (T >= 1.0 - 1e-9) & (T <= 1.8 + 1e-9)
    grace = 0.3
    ok = unsafe_fire_reasons([1.05, 1.39], T, relay, NAIL, held, WINDOWS, grace)
    assert ok == []  # before 0.9 + 0.2 + 0.3 = 1.4 s
    late = unsafe_fire_reasons([1.45, 1.79], T, relay, NAIL, held, WINDOWS, grace)
    assert len(late) == 2 and all("deadline 1.400 s" in r for r in late)
    # no grace: the nominal window's end on the autopilot clock, 1.1 s
    assert len(unsafe_fire_reasons([1.15], T, relay, NAIL, held, WINDOWS)) == 1
