"""ArduCopter's RTL return altitude (mode_rtl.cpp ``compute_return_target``), by hand.

Each expected value is worked out from the ArduPilot definition in the test's comment:
min_alt = max(RTL_ALT_MIN 0.3 m, alt + RTL_CLIMB_MIN); target = max(RTL_ALT, min_alt);
with a cone (slope >= 0.5) target = min(target, max(dist * slope, min_alt)); never below alt.
"""

from __future__ import annotations

import numpy as np
import pytest

from aeroroof.config.sim_rtl import RtlConfig
from aeroroof.sim.rtl import return_altitude


def _cfg(**kw: float) -> RtlConfig:
    return RtlConfig(enabled=True, **kw)


def test_defaults_are_arducopters() -> None:
    c = RtlConfig()
    # RTL_ALT 1500 cm, RTL_CLIMB_MIN 0, RTL_CONE_SLOPE 3, RTL_LOIT_TIME 5000 ms, FS_GCS_TIMEOUT 5
    assert (c.rtl_alt_m, c.rtl_climb_min_m, c.rtl_cone_slope) == (15.0, 0.0, 3.0)
    assert (c.rtl_loit_time_s, c.fs_gcs_timeout_s) == (5.0, 5.0)
    assert not c.enabled  # the ideal world keeps the simplified RTL


@pytest.mark.parametrize(
    ("kw", "alt", "dist", "expected"),
    [
        # below RTL_ALT, no cone: climb to RTL_ALT
        ({"rtl_alt_m": 2.0, "rtl_cone_slope": 0.0}, 0.6, 1.2, 2.0),
        # above RTL_ALT: never descend first
        ({"rtl_alt_m": 2.0, "rtl_cone_slope": 0.0}, 2.6, 1.2, 2.6),
        # RTL_CLIMB_MIN lifts a vehicle above RTL_ALT further: 2.6 + 0.5
        ({"rtl_alt_m": 2.0, "rtl_climb_min_m": 0.5, "rtl_cone_slope": 0.0}, 2.6, 1.2, 3.1),
        # cone 3 at 0.4 m: min(15, max(1.2, 0.6)) = 1.2
        ({}, 0.6, 0.4, 1.2),
        # cone 3 at 0.1 m: max(0.3, 0.6 + 0) = 0.6 bounds the cone: stays at 0.6
        ({}, 0.6, 0.1, 0.6),
        # cone 3 far away: min(15, 30) = 15
        ({}, 0.6, 10.0, 15.0),
        # slope 0.4 < RTL_MIN_CONE_SLOPE 0.5: no cone, RTL_ALT
        ({"rtl_cone_slope": 0.4}, 0.6, 0.1, 15.0),
        # RTL_ALT below RTL_ALT_MIN on the ground: 0.3 m
        ({"rtl_alt_m": 0.1, "rtl_cone_slope": 0.0}, 0.0, 0.0, 0.3),
    ],
)
def test_return_altitude(kw: dict, alt: float, dist: float, expected: float) -> None:
    assert return_altitude(alt, dist, _cfg(**kw)) == pytest.approx(expected, abs=1e-12)


def test_bad_values_are_refused() -> None:
    with pytest.raises(ValueError, match="fs_gcs_timeout_s"):
        RtlConfig(fs_gcs_timeout_s=1.0)  # ArduPilot's FS_GCS_TIMEOUT range is 2-120 s
    with pytest.raises(ValueError, match="rtl_cone_slope"):
        RtlConfig(rtl_cone_slope=-1.0)


def test_stopping_distance_is_the_sqrt_controllers_inverse() -> None:
    """AP_Math stopping_distance by hand: linear below accel/p, then a/(2p^2) + v^2/(2a)."""
    from aeroroof.sim.rtl import stopping_distance, stopping_offset

    p, a = 1.0, 2.5  # PSC_POSXY_P 1, WPNAV_ACCEL 250 cm/s^2
    assert stopping_distance(1.9, p, a) == pytest.approx(1.9)  # 1.9 < a/p = 2.5: v / p
    assert stopping_distance(4.0, p, a) == pytest.approx(2.5 / 2 + 16.0 / 5.0)
    # continuous at the cross-over: v / p = a/(2p^2) + v^2/(2a) at v = a / p
    assert stopping_distance(2.5, p, a) == pytest.approx(2.5)
    assert stopping_distance(2.0, 0.0, a) == pytest.approx(4.0 / 5.0)  # no P: v^2 / (2a)
    off = stopping_offset(np.array([-1.9, 0.0]), p, a, 5.0)
    assert off == pytest.approx([-1.9, 0.0])  # along the velocity
    off = stopping_offset(np.array([3.0, 4.0]), p, a, 1.0)  # 5 m/s capped at 1 m/s
    assert off == pytest.approx(np.array([0.6, 0.8]) * 1.0)
    assert stopping_offset(np.zeros(2), p, a, 5.0) == pytest.approx([0.0, 0.0])
