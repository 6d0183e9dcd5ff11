"""The press's forecasts: the tip drift and the rotor clearance carried to the tool's fire.

Closed forms: the slip forecast is the drift scaled by hold / pressed time (a constant rate
from the press's start); both act only between their start and the point of no return (the
tool's hold less the release time), and the clearance gate takes the least of the clearance
now, at the velocity horizon and carried to the fire at its mean rate of fall.
"""

from __future__ import annotations

import numpy as np
import pytest

from aeroroof.executive.fire_clearance import FireClearanceConfig, fire_clearance
from aeroroof.executive.slip_forecast import SlipForecastConfig, past_no_return, slip_forecast
from aeroroof.interfaces import FlightMode, VehicleState

HOLD_S = 0.5
LIMIT_M = 0.02
FC = SlipForecastConfig()  # release 0.25 s, from 0.1 s into the press


def test_slip_forecast_scales_the_drift_to_the_fire() -> None:
    # at 0.2 s a drift d forecasts d * 0.5 / 0.2 = 2.5 d: the limit is crossed at d = 8 mm
    assert slip_forecast(0.0079, 0.2, HOLD_S, LIMIT_M, FC) is None
    why = slip_forecast(0.0082, 0.2, HOLD_S, LIMIT_M, FC)
    assert why is not None and "forecast 0.0205 m" in why


def test_slip_forecast_only_between_its_start_and_the_point_of_no_return() -> None:
    big = 0.019  # forecast far past the limit at any of these times
    assert slip_forecast(big, FC.min_press_s * 0.99, HOLD_S, LIMIT_M, FC) is None
    assert slip_forecast(big, FC.min_press_s, HOLD_S, LIMIT_M, FC) is not None
    assert slip_forecast(big, HOLD_S - FC.release_s, HOLD_S, LIMIT_M, FC) is not None
    assert slip_forecast(big, HOLD_S - FC.release_s + 0.01, HOLD_S, LIMIT_M, FC) is None
    off = FC.model_copy(update={"enabled": False})
    assert slip_forecast(big, 0.2, HOLD_S, LIMIT_M, off) is None
    flat = FC.min_slope_deg - 0.1
    assert slip_forecast(big, 0.2, HOLD_S, LIMIT_M, FC, flat) is None
    assert slip_forecast(big, 0.2, HOLD_S, LIMIT_M, FC, FC.min_slope_deg) is not None


def test_point_of_no_return_is_the_hold_less_the_release() -> None:
    # 0.5 s hold, 0.25 s release: from 0.25 s into the press no abort beats the tool
    rel = FC.release_s
    assert not past_no_return(0.0, HOLD_S, rel)
    assert not past_no_return(HOLD_S - rel - 1e-9, HOLD_S, rel)
    assert past_no_return(HOLD_S - rel + 1e-9, HOLD_S, rel)
    assert past_no_return(HOLD_S + 1.0, HOLD_S, rel)
    assert past_no_return(0.11, HOLD_S, 0.4) and not past_no_return(0.09, HOLD_S, 0.4)


class _Deck:
    """Stands in for BelievedDeck: clearance = 1 m less the vehicle's x (a wall at x = 1 m)."""

    def disc_clearance(self, p_G: np.ndarray, R_V2G: np.ndarray) -> float:
        assert np.allclose(R_V2G @ R_V2G.T, np.eye(3))
        return 1.0 - float(p_G[0])


def _est(x: float, vx: float = 0.0) -> VehicleState:
    z3 = np.zeros(3)
    return VehicleState(
        0.0, np.array([x, 0.0, 0.0]), np.array([vx, 0.0, 0.0]), z3, z3,
        True, False, True, 1.0, FlightMode.GUIDED,
    )  # fmt: skip


GATE = FireClearanceConfig()  # margin 0.05 m, horizon 0.25 s
REL = FC.release_s


def test_gate_takes_the_clearance_now_ahead_and_at_the_fire() -> None:
    deck = _Deck()
    # 6 cm now, at rest, not falling: room
    assert fire_clearance(_est(0.94), deck, (0.1, HOLD_S, 0.06), REL, GATE) is None  # type: ignore[arg-type]
    # 4.9 cm now
    assert fire_clearance(_est(0.951), deck, (0.1, HOLD_S, 0.049), REL, GATE) is not None  # type: ignore[arg-type]
    # 6 cm now, moving at 5 cm/s toward it: 4.75 cm in 0.25 s
    why = fire_clearance(_est(0.94, 0.05), deck, (0.1, HOLD_S, 0.06), REL, GATE)  # type: ignore[arg-type]
    assert why is not None and "in 0.25 s" in why
    # 6 cm now, from 7 cm at the press's start 0.1 s ago: 10 cm/s, 6 - 4 = 2 cm at the fire
    why = fire_clearance(_est(0.94), deck, (0.1, HOLD_S, 0.07), REL, GATE)  # type: ignore[arg-type]
    assert why is not None and "0.020 m at the fire" in why
    # a clearance that grew is not carried on (no credit for a rise)
    assert fire_clearance(_est(0.94), deck, (0.1, HOLD_S, 0.05), REL, GATE) is None  # type: ignore[arg-type]


@pytest.mark.parametrize("pressed_s", [HOLD_S - REL + 0.001, HOLD_S])
def test_gate_says_nothing_past_the_point_of_no_return(pressed_s: float) -> None:
    assert fire_clearance(_est(0.99), _Deck(), (pressed_s, HOLD_S, 0.02), REL, GATE) is None  # type: ignore[arg-type]
    off = GATE.model_copy(update={"margin_m": None})
    assert fire_clearance(_est(0.99), _Deck(), (0.1, HOLD_S, 0.02), REL, off) is None  # type: ignore[arg-type]
