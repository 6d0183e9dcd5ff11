"""What ``aeroroof sitl`` does with a SET_ATTITUDE_TARGET, decided as ArduCopter 4.5+ does.

The cases of ``GCS_MAVLINK_Copter::handle_message_set_attitude_target``: the throttle ignored,
some but not all body rates ignored, or a quaternion off unit length by more than 1e-3 hold
the position; GUID_OPTIONS bit 3 clear reads the thrust as a climb rate (not simulated, so
refused); otherwise the attitude is the quaternion's ZYX angles (checked against a rotation
built by hand) and the thrust is constrained to -1..1.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from aeroroof.mavlink.link.ardupilot import mavlink2
from aeroroof.mavlink.vehicle.attitude import AttitudeOutcome, attitude_target_from_message

M = mavlink2
RATES = 0b111


def _msg(q: list[float], thrust: float, mask: int = RATES) -> M.MAVLink_message:
    return M.MAVLink_set_attitude_target_message(0, 1, 1, mask, q, 0.0, 0.0, 0.0, thrust)


def _q_about_x(angle: float) -> list[float]:
    """Rotation by ``angle`` about the body x axis: a pure roll."""
    return [math.cos(angle / 2), math.sin(angle / 2), 0.0, 0.0]


def _q_about_y(angle: float) -> list[float]:
    """Rotation by ``angle`` about the y axis: a pure pitch."""
    return [math.cos(angle / 2), 0.0, math.sin(angle / 2), 0.0]


def test_a_pure_roll_and_a_pure_pitch_are_read_as_such() -> None:
    d = attitude_target_from_message(_msg(_q_about_x(0.2), 0.4), 8)
    assert d.outcome is AttitudeOutcome.FLY and d.target is not None
    assert (d.target.roll, d.target.pitch, d.target.yaw) == pytest.approx((0.2, 0.0, 0.0))
    assert d.target.thrust == pytest.approx(0.4)
    d = attitude_target_from_message(_msg(_q_about_y(-0.3), 0.4), 8 | 16)
    assert d.target is not None
    assert (d.target.roll, d.target.pitch, d.target.yaw) == pytest.approx((0.0, -0.3, 0.0))


def test_thrust_is_constrained_to_one() -> None:
    d = attitude_target_from_message(_msg([1.0, 0.0, 0.0, 0.0], 1.7), 8)
    assert d.target is not None and d.target.thrust == 1.0


@pytest.mark.parametrize(
    ("q", "mask", "why"),
    [
        ([1.0, 0.0, 0.0, 0.0], RATES | M.ATTITUDE_TARGET_TYPEMASK_THROTTLE_IGNORE, "throttle"),
        ([1.0, 0.0, 0.0, 0.0], 0b011, "some body rates"),
        ([1.002, 0.0, 0.0, 0.0], RATES, "unit length"),
        ([float("nan"), 0.0, 0.0, 0.0], RATES, "not finite"),
    ],
)
def test_what_arducopter_refuses_holds_the_position(q: list[float], mask: int, why: str) -> None:
    d = attitude_target_from_message(_msg(q, 0.4, mask), 8)
    assert d.outcome is AttitudeOutcome.HOLD and d.target is None and why in d.reason


def test_a_quaternion_within_the_unit_tolerance_is_flown() -> None:
    q = list(np.array([1.0, 0.0, 0.0, 0.0]) * 1.0009)
    assert attitude_target_from_message(_msg(q, 0.4), 8).outcome is AttitudeOutcome.FLY


@pytest.mark.parametrize("options", [0, 4, 16, 7])
def test_bit_3_clear_is_the_climb_rate_reading_and_refused(options: int) -> None:
    d = attitude_target_from_message(_msg([1.0, 0.0, 0.0, 0.0], 0.4), options)
    assert d.outcome is AttitudeOutcome.UNSUPPORTED and f"GUID_OPTIONS {options}" in d.reason
