"""Gusts beyond the limits near the roof, in the lab world: no propeller strike, and the gust
hold's setpoint keeps the configured standoff from the believed deck (invariants, not a script).

The short reliability mission (one nail) at 30 and 45 deg; 11 m/s gusts (the vehicle holds
~5 m/s) for 2.5 s from just before the planned contact, towards the roof, along the eave and
away from it. Seeds 101-102 (not the campaign's tuning seeds 20000+ or the benchmark's 0-9999).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from aeroroof.campaign.spec import builtin_campaign, builtin_mission_path
from aeroroof.config.loader import load_mission
from aeroroof.executive.config import ExecutiveConfig
from aeroroof.executive.guards import BelievedDeck
from aeroroof.executive.gust_standoff import GustStandoff
from aeroroof.flight.faults import Fault
from aeroroof.flight.simulated import simulate_mission
from aeroroof.geometry.rotations import matrix_from_euler_zyx

GUST_T_S = 6.2
"""Gust start (s): the tip is at or near the deck (contact is planned at ~6.5 s)."""
GUST_S = 2.5
GUST_M_S = 11.0
DIRECTIONS = {"at_roof": (1.0, 0.0), "along_eave": (0.0, 1.0), "off_roof": (-1.0, 0.0)}
"""Horizontal gust directions in G (north, east); the roof rises to the north (yaw 0)."""


def _gust_hold_rows(events: list, t: np.ndarray) -> np.ndarray:
    """Rows of ABORT_HOLDs that follow an ABORT_RETRACT begun for a gust (the gust hold)."""
    rows = np.zeros(t.shape, bool)
    gust, since = False, None
    for e in (e for e in events if e["type"] == "transition"):
        if since is not None:
            rows |= (t >= since) & (t < e["t"])
            since = None
        if e["to_state"] == "abort_retract":
            gust = e["reason"] == "gust"
        elif e["to_state"] == "abort_hold" and gust:
            since = e["t"]
    if since is not None:
        rows |= t >= since
    return rows


CASES = [
    (slope, gains, seed, d)
    for slope, gains in ((30.0, "set2"), (45.0, "steep"))
    for seed, d in ((101, "at_roof"), (102, "along_eave"), (101, "off_roof"))
]


@pytest.mark.parametrize(("slope", "gains", "seed", "direction"), CASES)
def test_gust_beyond_limits_strikes_nothing(
    slope: float, gains: str, seed: int, direction: str
) -> None:
    path = builtin_mission_path(builtin_campaign("reliability"))
    mission = load_mission(path, slope_deg=slope, world="lab")
    n, e = DIRECTIONS[direction]
    gust = Fault("gust", t_s=GUST_T_S, duration_s=GUST_S, v_G=(GUST_M_S * n, GUST_M_S * e, 0.0))
    cfg = ExecutiveConfig(land_timeout_s=0.3)
    run = simulate_mission(
        mission, seed=seed, gains=gains, faults=[gust], exec_config=cfg, max_time_s=45.0
    )
    sim = run.sim
    assert sim is not None
    assert sim.crash is None, sim.crash
    assert not sim.prop_strike
    assert sim.min_prop_clearance_m > 0.0
    c = run.telemetry
    hold = _gust_hold_rows(run.result.events(), np.asarray(c["t"]))
    # every setpoint of the hold: the rotor discs, tilted gust_tilt_deg any way, are at least
    # gust_standoff_m off the believed deck (the exact rim geometry of BelievedDeck)
    deck = BelievedDeck.from_plan(run.plan)
    assert cfg.gust_standoff_m is not None
    so = GustStandoff(deck, cfg)
    sp = np.stack([c["sp_x"], c["sp_y"], c["sp_z"]], axis=1)[hold]
    tilt = math.radians(cfg.gust_tilt_deg)
    for p in sp[:: max(1, len(sp) // 40)]:  # (none when another abort took the gust)
        for heading in np.radians(np.arange(0.0, 360.0, 45.0)):
            R = matrix_from_euler_zyx(heading, tilt, 0.0)
            assert deck.disc_clearance(p, R) >= cfg.gust_standoff_m - 1e-6
        assert -p[2] >= so.height_m - 1e-9
