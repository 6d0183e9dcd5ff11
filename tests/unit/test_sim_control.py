"""Controller pieces: mixer table, thrust linearisation, sqrt controller, gains in SI."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from aeroroof.config.loader import ConfigError
from aeroroof.config.sim import GainsConfig, RatesConfig
from aeroroof.sim.control import actuator_to_thrust, thrust_to_actuator
from aeroroof.sim.gains import load_gains, si_gains
from aeroroof.sim.mixer import octo_x_mixer
from aeroroof.sim.nbmath import sqrt_controller
from aeroroof.sim.ramp import LineRamp

ARM_M = 0.5225


def test_octo_x_factors_give_pure_axes() -> None:
    mx = octo_x_mixer(ARM_M)
    x, y = mx.p_rotor_V[:, 0], mx.p_rotor_V[:, 1]
    # FRD: roll torque -sum(y T), pitch torque sum(x T), per unit factor
    assert -np.sum(y * mx.roll) > 0 and abs(np.sum(x * mx.roll)) < 1e-12
    assert np.sum(x * mx.pitch) > 0 and abs(np.sum(y * mx.pitch)) < 1e-12
    assert abs(np.sum(mx.yaw)) < 1e-12 and abs(np.sum(mx.roll)) < 1e-12
    assert (
        np.allclose(np.abs(mx.yaw), 0.5)
        and max(np.abs(mx.roll).max(), np.abs(mx.pitch).max()) == 0.5
    )
    # motor 1 at 22.5 deg, front right, CW (ardupilot.md)
    assert math.degrees(math.atan2(y[0], x[0])) == pytest.approx(22.5)
    assert mx.spin[0] == -1.0 and mx.spin[2] == 1.0


@given(st.floats(0.0, 1.0), st.floats(0.0, 1.0))
def test_thrust_linearisation_inverts_the_rotor_curve(thrust: float, expo: float) -> None:
    u = thrust_to_actuator(thrust, expo, 0.15, 0.95)
    assert 0.15 <= u <= 0.95
    assert actuator_to_thrust(u, expo, 0.15, 0.95) == pytest.approx(thrust, abs=1e-9)


@given(st.floats(-5.0, 5.0))
def test_sqrt_controller_linear_near_zero_sqrt_beyond(err: float) -> None:
    p, lim = 1.5, 2.5
    out = sqrt_controller(err, p, lim, 0.0)
    if abs(err) <= lim / p**2:
        assert out == pytest.approx(p * err)
    else:
        assert out == pytest.approx(
            math.copysign(math.sqrt(2 * lim * (abs(err) - lim / (2 * p**2))), err)
        )


def test_gain_sets() -> None:
    assert load_gains("set1") == GainsConfig()  # the ArduPilot defaults
    s2 = load_gains("set2")
    assert s2.ATC_RAT_PIT_P > GainsConfig().ATC_RAT_PIT_P
    si = si_gains(GainsConfig())
    assert si["accz_p"] == pytest.approx(0.05) and si["velxy_imax"] == pytest.approx(10.0)
    assert si["angle_max"] == pytest.approx(math.radians(30.0))
    with pytest.raises(ConfigError, match="set3"):
        load_gains("set3")


def test_rates_must_divide() -> None:
    with pytest.raises(ValueError, match="physics_hz / rate_ctrl_hz"):
        RatesConfig(physics_hz=1000.0)
    assert RatesConfig().substeps == 3


def test_line_ramp_rest_to_rest() -> None:
    r = LineRamp(np.zeros(3), np.array([0.0, 0.0, -2.0]), 1.0, 0.5, 1.0)
    p, v, _ = r.at(r.t_end)
    assert np.allclose(p, [0, 0, -2.0]) and np.allclose(v, 0.0)
    _, v_mid, _ = r.at((r.t0 + r.t_end) / 2)
    assert np.linalg.norm(v_mid) == pytest.approx(1.0)
