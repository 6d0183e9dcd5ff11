"""The interlock's rules, one at a time, with numbers."""

from __future__ import annotations

import math

import pytest

from aeroroof.executive.interlock import (
    Interlock,
    InterlockInputs,
    InterlockLimits,
    InterlockMemory,
    RelayInhibit,
    interlock_step,
)
from aeroroof.executive.states import NAILING_STATES, MissionState

HOLD_S = 0.55
MAX_TILT = math.radians(15.0)
DT = 0.01


def ok(t: float, **kw: object) -> InterlockInputs:
    """Inputs that permit the relay for nail 1, with overrides."""
    base: dict[str, object] = dict(
        t=t,
        state=MissionState.CONTACT,
        nail=1,
        switch_pressed=True,
        tilt=math.radians(2.0),
        estimate_healthy=True,
        in_window=True,
    )
    base.update(kw)
    return InterlockInputs(**base)  # type: ignore[arg-type]


def run(inputs: list[InterlockInputs]) -> tuple[list[bool], list[int | None]]:
    il = Interlock(HOLD_S, MAX_TILT)
    relays, fires = [], []
    for u in inputs:
        relays.append(il.update(u))
        fires.append(il.last.fired_nail)
    return relays, fires


@pytest.mark.parametrize("state", list(MissionState))
def test_relay_closes_only_in_approach_or_contact(state: MissionState) -> None:
    relay, _ = run([ok(0.0, state=state)])
    assert relay == [state in NAILING_STATES]


@pytest.mark.parametrize(
    ("override", "inhibit"),
    [
        ({"nailing_enabled": False}, RelayInhibit.NAILING_DISABLED),
        ({"nail": None}, RelayInhibit.NO_NAIL),
        ({"in_window": False}, RelayInhibit.OUTSIDE_WINDOW),
        ({"nail_fired": True}, RelayInhibit.ALREADY_FIRED),
        ({"estimate_healthy": False}, RelayInhibit.ESTIMATE_UNHEALTHY),
        ({"tilt": math.radians(15.01)}, RelayInhibit.EXCESSIVE_TILT),
        ({"tilt": float("nan")}, RelayInhibit.EXCESSIVE_TILT),
        ({"switch_pressed": False}, RelayInhibit.SWITCH_OPEN),
        ({"state": MissionState.HOLD}, RelayInhibit.NOT_NAILING_STATE),
    ],
)
def test_each_condition_opens_the_relay_at_once(
    override: dict[str, object], inhibit: RelayInhibit
) -> None:
    il = Interlock(HOLD_S, MAX_TILT)
    assert il.update(ok(0.0)) is True
    assert il.update(ok(DT, **override)) is False  # the very next update
    assert il.last.inhibit is inhibit


def test_tilt_exactly_at_the_limit_is_allowed() -> None:
    relay, _ = run([ok(0.0, tilt=MAX_TILT)])
    assert relay == [True]


def test_fire_after_continuous_press_of_hold_time() -> None:
    n = round(HOLD_S / DT)  # 55 updates of 10 ms after the first
    relays, fires = run([ok(k * DT) for k in range(n + 5)])
    fire_k = [k for k, f in enumerate(fires) if f is not None]
    assert fire_k == [n]  # t = 0.55 s: the first update with t - t_start >= hold
    assert all(relays[:n]) and not any(relays[n:])  # opens at the fire, never re-closes


def test_break_restarts_the_count() -> None:
    # 0.30 s pressed, one update released, then pressed again from t = 0.31 s.
    seq = [ok(k * DT) for k in range(31)]
    seq.append(ok(0.31, switch_pressed=False))
    seq += [ok(0.32 + k * DT) for k in range(60)]
    _, fires = run(seq)
    k_fire = next(k for k, f in enumerate(fires) if f is not None)
    assert seq[k_fire].t == pytest.approx(0.32 + HOLD_S)


def test_pressing_another_nail_restarts_the_count() -> None:
    seq = [ok(k * DT) for k in range(30)] + [ok(0.30 + k * DT, nail=2) for k in range(60)]
    _, fires = run(seq)
    fired = [(seq[k].t, f) for k, f in enumerate(fires) if f is not None]
    assert len(fired) == 1
    t_fire, nail = fired[0]
    assert nail == 2
    assert t_fire == pytest.approx(0.30 + HOLD_S)


def test_one_fire_per_nail_even_when_pressed_again() -> None:
    seq = [ok(k * DT) for k in range(200)]
    seq += [ok(2.0 + k * DT, switch_pressed=False) for k in range(5)]
    seq += [ok(2.05 + k * DT) for k in range(200)]
    relays, fires = run(seq)
    assert [f for f in fires if f is not None] == [1]
    assert sum(relays) == round(HOLD_S / DT)


def test_backwards_clock_opens_and_restarts() -> None:
    seq = [ok(k * DT) for k in range(30)] + [ok(0.1)] + [ok(0.30 + k * DT) for k in range(60)]
    relays, fires = run(seq)
    assert relays[30] is False
    k_fire = next(k for k, f in enumerate(fires) if f is not None)
    # The count restarts at the first monotonic update after the backwards one (t = 0.30 s).
    assert seq[k_fire].t == pytest.approx(0.30 + HOLD_S)


def test_step_is_pure() -> None:
    limits = InterlockLimits(HOLD_S, MAX_TILT)
    m0 = InterlockMemory()
    a = interlock_step(limits, m0, ok(0.0))
    b = interlock_step(limits, m0, ok(0.0))
    assert a == b
    assert m0 == InterlockMemory()


@pytest.mark.parametrize(("hold_s", "max_tilt"), [(0.0, 0.1), (-1.0, 0.1), (0.5, 0.0)])
def test_limits_are_validated(hold_s: float, max_tilt: float) -> None:
    with pytest.raises(ValueError, match="must be > 0"):
        InterlockLimits(hold_s, max_tilt)
