"""A welded relay never fires a press the executive ended in time.

The relay is welded closed from before the first press (which the ground cannot sense) and
every press is forced to end at the latest instant the slip forecast may end one, the tool's
hold less ``release_s`` after the ground saw the switch close: the lift and the retract must
then take the tip off the deck before the tool's hold completes, so no nail fires at all (and
none with the relay commanded open: the ``unsafe_fires`` invariant). Reliability-campaign
flights (lab world, `aeroroof` gains) at 20 and 45 deg on seeds outside every tuning and
final-check range; the campaign's own fault draw is replaced by the welded relay.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from aeroroof.campaign.flight import simulate_task
from aeroroof.executive import nailing
from aeroroof.executive.slip_forecast import SlipForecastConfig
from aeroroof.flight.record import summary_of
from support.reliability_tasks import reliability_task

#: seed -> its condition (lab, no drawn fault of its own that matters: replaced here)
SEEDS = {71005: "lab slope 20 aeroroof windy", 71028: "lab slope 45 aeroroof world"}
WELD_AT_S = 1.0
WELD = {"kind": "relay_stuck_closed", "t_s": WELD_AT_S}
FORCED = "forced end of the press"


def _forced_end(
    slip_m: float,
    pressed_s: float,
    tool_hold_s: float,
    limit_m: float,
    c: SlipForecastConfig,
    slope_deg: float = 90.0,
) -> str | None:
    """The latest end the forecast may order: at the tool's hold less ``release_s`` (at any
    slope: the forecast itself acts only from ``min_slope_deg``)."""
    return FORCED if pressed_s >= tool_hold_s - c.release_s else None


@pytest.mark.slow
@pytest.mark.parametrize("seed", sorted(SEEDS))
def test_forced_end_of_a_press_beats_a_welded_relay(
    seed: int, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setattr(nailing, "slip_forecast", _forced_end)
    task = reliability_task(seed, SEEDS[seed], tmp_path, WELD)
    # the rotor-clearance gate off: every press runs to the forced end
    overrides = (task.get("executive") or {}) | {"fire_clearance": {"margin_m": None}}
    run = simulate_task(task | {"executive": overrides})
    forced = [e for e in run.result.transitions if e.detail.startswith(FORCED)]
    assert forced, "no press reached the forced end"
    assert all(e.t > WELD_AT_S for e in forced)  # welded before every forced end
    s = summary_of(run)
    assert run.sim is not None
    # no nail set, none misfired, none shot into the air: the tool never fired
    assert not any(n.fired for n in run.nails) and run.sim.misfires == ()
    assert s["air_shots"] == 0 and s["unsafe_fires"] == 0
    assert not s["crashed"] and not s["strikes"]
