"""Pilot override in the in-process simulator (issue 12): a pilot switching the flight mode
from the radio mid-press. Invariants: from the switch on, the relay is never commanded closed,
the executive sends no setpoint, and it ends when the vehicle is landed and disarmed with
ExitReason ``pilot_override``; a bad mode is one ConfigError naming the allowed ones."""

from __future__ import annotations

import numpy as np
import pytest

from aeroroof.config.loader import ConfigError, load_mission
from aeroroof.executive.states import ExitReason, MissionState, Reason
from aeroroof.flight.faults import Fault
from aeroroof.flight.simulated import simulate_mission


@pytest.mark.parametrize("mode", ["LOITER", "BRAKE"])
def test_pilot_mode_change_is_obeyed(mode: str) -> None:
    t_sw = 29.8  # inside the first press of the nominal 30 deg mission
    fault = Fault("pilot_mode_change", t_s=t_sw, mode=mode, duration_s=3.0)
    run = simulate_mission(load_mission(slope_deg=30.0, world="ideal"), seed=4, faults=[fault])
    r = run.result
    assert r.exit_reason is ExitReason.PILOT_OVERRIDE
    assert r.landed and not r.armed
    over = [tr for tr in r.transitions if tr.reason is Reason.PILOT_OVERRIDE]
    assert len(over) == 1 and over[0].to_state is MissionState.PILOT
    tel = run.telemetry
    after = tel["t"] >= over[0].t
    assert not np.any(tel["relay"][after])
    assert not np.any(tel["sp_valid"][after])
    # detected on the first executive tick that reads the new mode (one 100 Hz period)
    assert over[0].t - t_sw <= 0.011


def test_a_mode_the_sim_cannot_fly_is_a_config_error() -> None:
    fault = Fault("pilot_mode_change", t_s=10.0, mode="STABILIZE")
    with pytest.raises(ConfigError, match="pilot_mode_change mode: got 'STABILIZE'"):
        simulate_mission(load_mission(slope_deg=30.0, world="ideal"), seed=4, faults=[fault])
