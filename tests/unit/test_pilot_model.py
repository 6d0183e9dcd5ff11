"""The simulated pilot: RTL instead of a LAND over the deck, LAND where clear of it."""

from __future__ import annotations

import numpy as np
import pytest

from aeroroof.config.loader import load_mission
from aeroroof.flight.faults import Fault
from aeroroof.flight.pilot import PILOT_LAND_MARGIN_M, over_deck, pilot_mode, pilot_switches
from aeroroof.interfaces import FlightMode


@pytest.fixture(scope="module")
def mission():
    return load_mission(slope_deg=30.0)


def _deck_point_G(mission, x_R: float, y_R: float) -> np.ndarray:
    T = mission.roof.T_R2G()
    return np.asarray(T.t, float) + np.asarray(T.R, float) @ np.array([x_R, y_R, 0.0])


def test_above_the_deck_centre_a_land_becomes_rtl(mission):
    p = _deck_point_G(mission, mission.roof.deck_length_m / 2, mission.roof.deck_width_m / 2)
    p = p + np.array([0.0, 0.0, -1.0])  # 1 m above it (NED)
    assert over_deck(p, mission)
    assert pilot_mode(FlightMode.LAND, p, mission) is FlightMode.RTL
    for m in (FlightMode.LOITER, FlightMode.BRAKE, FlightMode.RTL):
        assert pilot_mode(m, p, mission) is m


def test_the_rotor_span_counts_and_far_away_land_stays_land(mission):
    span = mission.vehicle.arm_radius_m + mission.vehicle.prop_radius_m
    # Beside the deck along -y_R (the eave direction is horizontal): the horizontal distance
    # from the outline is exactly the offset along y_R.
    edge = _deck_point_G(mission, mission.roof.deck_length_m / 2, 0.0)
    T = mission.roof.T_R2G()
    y_G = np.asarray(T.R, float)[:, 1]
    assert abs(y_G[2]) < 1e-12  # y_R is horizontal
    up = np.array([0.0, 0.0, -1.0])
    inside_span = edge - y_G * (span - 0.02) + up
    outside_span = edge - y_G * (span + 0.02) + up
    assert over_deck(inside_span, mission)
    assert not over_deck(outside_span, mission)
    # The pilot wants the margin too: just outside the span is still too near for a LAND,
    # just outside span + margin is not.
    assert pilot_mode(FlightMode.LAND, outside_span, mission) is FlightMode.RTL
    m = PILOT_LAND_MARGIN_M
    assert over_deck(edge - y_G * (span + m - 0.02) + up, mission, m)
    clear = edge - y_G * (span + m + 0.02) + up
    assert not over_deck(clear, mission, m)
    assert pilot_mode(FlightMode.LAND, clear, mission) is FlightMode.LAND


def test_below_the_deck_is_not_over_it(mission):
    low = _deck_point_G(mission, 0.3, 0.6) + np.array([0.0, 0.0, 5.0])  # 5 m below (NED +z)
    assert not over_deck(low, mission)


def test_switches_keep_their_times():
    f = Fault("pilot_mode_change", t_s=5.0, duration_s=2.0, mode="BRAKE")
    assert pilot_switches([f]) == [(5.0, FlightMode.BRAKE), (7.0, FlightMode.LAND)]
