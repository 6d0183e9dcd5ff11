"""The press's static balance (guidance/contact_balance.py) against closed forms.

References worked by hand in the roof's vertical plane (roof yaw 0, vehicle heading +x, the
roof rising along +x so its inward normal is ``(sin a, 0, cos a)`` in G, NED): a push
``F_n`` along the normal needs the thrust ``(F_n sin a, 0, -(m g - F_n cos a))``, i.e. a
nose-down pitch ``atan(F_n sin a / (m g - F_n cos a))`` and magnitude
``hypot(m g - F_n cos a, F_n sin a)``.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from aeroroof.geometry.roof import R_R2G_from_roof
from aeroroof.geometry.rotations import matrix_from_euler_zyx
from aeroroof.guidance.contact_balance import (
    GRAVITY_M_S2,
    attitude_for_thrust_direction,
    press_balance,
    press_force_R,
    throttle_for_thrust,
    thrust_axis_G,
    thrust_for_normal_force,
    tip_moment_V,
)

M_KG = 9.2
MG = M_KG * GRAVITY_M_S2


def test_push_is_vertical_while_the_slope_allows_it() -> None:
    a = math.radians(10.0)  # tan 10 deg = 0.176 < 0.25
    f = press_force_R(30.0, a, 0.25)
    assert f[2] == 30.0 and f[1] == 0.0
    assert f[0] == pytest.approx(-30.0 * math.tan(a), rel=1e-12)
    # pushed on the roof: the force in G is vertical
    F_G = R_R2G_from_roof(0.0, a, 0.0) @ f
    assert abs(F_G[0]) < 1e-12 and F_G[2] > 0.0


def test_steep_push_keeps_the_tangential_share() -> None:
    f = press_force_R(30.0, math.radians(45.0), 0.25)
    assert f[0] / f[2] == pytest.approx(-0.25, rel=1e-12)


@pytest.mark.parametrize("slope_deg", [0.0, 15.0, 30.0, 45.0])
def test_normal_push_matches_the_closed_form(slope_deg: float) -> None:
    a = math.radians(slope_deg)
    Fn = 33.0
    b = press_balance(M_KG, R_R2G_from_roof(0.0, a, 0.0), press_force_R(Fn, a, 0.0), 0.0)
    up = MG - Fn * math.cos(a)
    side = Fn * math.sin(a)
    assert b.thrust_N == pytest.approx(math.hypot(up, side), rel=1e-12)
    assert b.pitch == pytest.approx(-math.atan2(side, up), abs=1e-12)
    assert b.roll == pytest.approx(0.0, abs=1e-12)
    assert b.tilt == pytest.approx(math.atan2(side, up), abs=1e-12)
    assert b.vertical_thrust_N == pytest.approx(up, rel=1e-12)


def test_flat_roof_press_lifts_the_weight_less_the_push() -> None:
    b = press_balance(M_KG, np.eye(3), press_force_R(25.0, 0.0, 0.25), 0.3)
    assert b.thrust_N == pytest.approx(MG - 25.0, rel=1e-12)
    assert b.roll == pytest.approx(0.0, abs=1e-12) and b.pitch == pytest.approx(0.0, abs=1e-12)


@pytest.mark.parametrize("tilt_deg", [0.0, 2.0, -5.0])
def test_attitude_points_the_tilted_thrust_axis(tilt_deg: float) -> None:
    rng = np.random.default_rng(3)
    tau = math.radians(tilt_deg)
    for _ in range(20):
        d = np.array([*rng.uniform(-0.4, 0.4, 2), -1.0])
        d /= np.linalg.norm(d)
        yaw = float(rng.uniform(-math.pi, math.pi))
        roll, pitch = attitude_for_thrust_direction(d, yaw, tau)
        assert np.allclose(thrust_axis_G(roll, pitch, yaw, tau), d, atol=1e-9)


def test_thrust_for_normal_force_agrees_with_the_balance() -> None:
    a = math.radians(45.0)
    R = R_R2G_from_roof(0.4, a, 0.0)
    tau = math.radians(2.0)
    b = press_balance(M_KG, R, press_force_R(33.0, a, 0.25), 0.4, tau)
    t_G = thrust_axis_G(b.roll, b.pitch, b.yaw, tau)
    assert thrust_for_normal_force(M_KG, R[:, 2], t_G, 33.0) == pytest.approx(b.thrust_N, 1e-9)
    # level on a flat roof: the thrust is the weight less the push
    assert thrust_for_normal_force(M_KG, [0, 0, 1], [0, 0, -1], 20.0) == pytest.approx(MG - 20.0)
    with pytest.raises(ValueError):
        thrust_for_normal_force(M_KG, [0, 0, 1], [0, 0, -1], MG + 1.0)


def test_tip_moment_is_r_cross_reaction() -> None:
    # tip 0.4 m below the CoM, the roof pushed forward with 10 N: the reaction (-10 N along
    # x) at r = (0, 0, 0.4) gives a moment r x F = (0, -4, 0) N m (nose up in FRD)
    M = tip_moment_V(np.eye(3), [0.0, 0.0, 0.4], [0.0, 0.0, 0.0], [10.0, 0.0, 0.0])
    assert np.allclose(M, [0.0, -4.0, 0.0])
    # rotated vehicle: the same moment in V for a force rotated with it
    R = matrix_from_euler_zyx(0.7, 0.1, -0.2)
    M2 = tip_moment_V(R, [0.0, 0.0, 0.4], [0.0, 0.0, 0.0], R @ np.array([10.0, 0.0, 0.0]))
    assert np.allclose(M2, M)


def test_throttle_scales_from_the_hover_throttle() -> None:
    assert throttle_for_thrust(MG, MG, 0.33) == pytest.approx(0.33)
    assert throttle_for_thrust(0.5 * MG, MG, 0.4) == pytest.approx(0.2)
    with pytest.raises(ValueError):
        throttle_for_thrust(10.0, MG, 1.2)
