"""The localisation wrappers pass a thrust-press setpoint, and the hover throttle, on whole.

The vision modes wrap the executive's autopilot twice (``GnssAutopilot``: the GNSS-grade
estimate's frame; ``ReaimedAutopilot``: the camera's aim). Each moves the position target; an
attitude/thrust target (the ``aeroroof`` gain set's press, SET_ATTITUDE_TARGET) must reach the
autopilot unchanged, and every other field as the wrapper's frame shift says.
"""

from __future__ import annotations

import numpy as np
import pytest

from aeroroof.config.sim_localisation import GnssConfig, VisionFixConfig
from aeroroof.executive.press import hover_throttle_reader
from aeroroof.executive.reaim import ReaimedAutopilot
from aeroroof.interfaces import AttitudeTarget, Setpoint
from aeroroof.sim.gnss import GnssAutopilot


class _Recorder:
    """The least an autopilot wrapper calls here: a clock and a setpoint sink."""

    def __init__(self) -> None:
        self.sent: list[Setpoint] = []

    def time_s(self) -> float:
        return 10.0

    def send_setpoint(self, sp: Setpoint) -> None:
        self.sent.append(sp)


class _PressCapable(_Recorder):
    """An autopilot that reports its learned hover throttle (MOT_THST_HOVER)."""

    def hover_throttle(self) -> float:
        return 0.37


PRESS = Setpoint(
    p_G=np.array([2.0, 0.5, -1.5]),
    v_G=np.array([0.1, 0.0, 0.0]),
    a_G=np.array([0.0, 0.0, 0.2]),
    yaw=0.3,
    attitude=AttitudeTarget(roll=0.01, pitch=-0.2, yaw=0.3, thrust=0.41),
)


def test_gnss_frame_shift_keeps_the_attitude_target() -> None:
    inner = _Recorder()
    ap = GnssAutopilot(inner, GnssConfig(), seed=3)  # type: ignore[arg-type]
    ap.send_setpoint(PRESS)
    (got,) = inner.sent
    assert got.attitude == PRESS.attitude
    np.testing.assert_array_equal(got.p_G, PRESS.p_G - ap.offset_G)
    np.testing.assert_array_equal(got.v_G, PRESS.v_G - ap.error.rate_G)
    np.testing.assert_array_equal(got.a_G, PRESS.a_G)
    assert got.yaw == PRESS.yaw


def test_reaim_shift_keeps_the_attitude_target() -> None:
    inner = _Recorder()
    ap = ReaimedAutopilot(
        inner,  # type: ignore[arg-type]
        source=None,  # type: ignore[arg-type]
        cfg=VisionFixConfig(),
        nails_S={},
        nails_G={},
        R_C2V=np.eye(3),
        mount_V=np.zeros(3),
        p_tip_V=np.array([0.45, 0.0, 0.3]),
    )
    ap.applied = np.array([0.01, -0.02, 0.0])
    ap.send_setpoint(PRESS)
    (got,) = inner.sent
    assert got.attitude == PRESS.attitude
    np.testing.assert_allclose(got.p_G, PRESS.p_G + np.array([0.01, -0.02, 0.0]), rtol=0, atol=0)
    np.testing.assert_array_equal(got.v_G, PRESS.v_G)
    assert got.yaw == PRESS.yaw


def _reaimed(inner: _Recorder) -> ReaimedAutopilot:
    return ReaimedAutopilot(
        inner,  # type: ignore[arg-type]
        source=None,  # type: ignore[arg-type]
        cfg=VisionFixConfig(),
        nails_S={},
        nails_G={},
        R_C2V=np.eye(3),
        mount_V=np.zeros(3),
        p_tip_V=np.zeros(3),
    )


def test_the_hover_throttle_reaches_the_press_through_both_wrappers() -> None:
    """``--gains aeroroof --localisation vision`` stacks both wrappers on the simulated
    autopilot; the thrust press reads MOT_THST_HOVER through them (it used to refuse)."""
    stacked = _reaimed(GnssAutopilot(_PressCapable(), GnssConfig(), seed=3))  # type: ignore[arg-type]
    assert hover_throttle_reader(stacked)() == 0.37
    with pytest.raises(ValueError, match="MOT_THST_HOVER"):  # an autopilot without it still fails
        hover_throttle_reader(_reaimed(GnssAutopilot(_Recorder(), GnssConfig(), seed=3)))  # type: ignore[arg-type]
