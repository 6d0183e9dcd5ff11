"""Tooltip geometry, nailing velocity, roof frame and nail points (paper System Model)."""

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from aeroroof.config import load_mission, mission_from_dict
from aeroroof.geometry import (
    FOUR_NAIL_OFFSETS_M,
    T_R2G_from_roof,
    cutout_y_R,
    matrix_from_euler_zyx,
    nail_points_R,
    nailing_velocity,
    six_nail_offsets_m,
    surface_points_R,
    tool_axis_in_vehicle,
    tooltip_in_vehicle,
    vehicle_position_for_nailing,
)

IN = 0.0254


def test_table1_nailing_velocity_is_13_6_cm_s():
    # Table I: k = 3.5 kN/m, c = 7 mm, m = 9.2 kg -> v1 = 13.6 cm/s (printed to 0.1 cm/s).
    v1 = nailing_velocity(3500.0, 9.2, 0.007)
    assert v1 == pytest.approx(math.sqrt(3500.0 / 9.2) * 0.007, rel=1e-15)
    assert abs(v1 * 100 - 13.6) < 0.1
    # and the spring force at full travel is Table I's 25 N (to its precision)
    assert 3500.0 * 0.007 == pytest.approx(24.5)


def test_nailing_velocity_rejects_bad_input():
    with pytest.raises(ValueError, match="k > 0"):
        nailing_velocity(0.0, 9.2, 0.007)


def test_tooltip_reference_cases():
    np.testing.assert_allclose(tooltip_in_vehicle(0.1, 0.45, 0.15, 0.0), [0.1, 0, 0.6])
    np.testing.assert_allclose(
        tooltip_in_vehicle(0.1, 0.45, 0.15, math.pi / 2), [0.45, 0, 0.05], atol=1e-15
    )
    d = math.radians(30)
    np.testing.assert_allclose(
        tooltip_in_vehicle(0.1, 0.45, 0.15, d),
        [0.1 * math.cos(d) + 0.45 * math.sin(d), 0, 0.15 - 0.1 * math.sin(d) + 0.45 * math.cos(d)],
    )


@given(st.floats(-0.5, 0.5), st.floats(0.05, 1.0), st.floats(-0.5, 0.5), st.floats(0, 1.5))
def test_tooltip_is_pivot_plus_rotated_offsets(w, l, h, delta):
    # r_t^V = [0, 0, h] + Ry(delta) [w, 0, l]: the mount turns the tool about y_V.
    Ry = matrix_from_euler_zyx(0.0, delta, 0.0)
    np.testing.assert_allclose(
        tooltip_in_vehicle(w, l, h, delta), [0, 0, h] + Ry @ [w, 0, l], atol=1e-12
    )
    np.testing.assert_allclose(tool_axis_in_vehicle(delta), Ry @ [0, 0, 1], atol=1e-12)


@given(st.floats(-3, 3), st.floats(-0.3, 0.3), st.floats(-0.3, 0.3))
def test_vehicle_position_puts_tip_on_nail(yaw, pitch, roll):
    R_V2G = matrix_from_euler_zyx(yaw, pitch, roll)
    p_tip_V = tooltip_in_vehicle(0.1, 0.45, 0.15, 0.5)
    p_nail_G = np.array([2.0, -0.3, -1.0])
    t_V_G = vehicle_position_for_nailing(p_nail_G, R_V2G, p_tip_V)
    np.testing.assert_allclose(R_V2G @ p_tip_V + t_V_G, p_nail_G, atol=1e-12)


def test_four_nail_points_follow_the_trade_rules():
    m = load_mission()
    s = m.shingle
    pts = s.nail_points_R()
    assert pts.shape == (4, 3)
    # nail line 5/8 in above the 5 in cutouts, from the butt at x_R = 0.10 m
    np.testing.assert_allclose(pts[:, 0], 0.10 + 5 * IN + 0.0159)
    # 1 in from each end, middle two in line with the cutouts 12 in apart
    np.testing.assert_allclose(pts[:, 1], 0.1524 + np.array([IN, 12 * IN, 24 * IN, 36 * IN - IN]))
    assert np.all(pts[:, 2] == 0)
    # every nail is inside the band between the shingle line and the tar line
    assert np.all((pts[:, 0] > s.shingle_line_x_m) & (pts[:, 0] < s.tar_line_x_m))


def test_six_nail_and_explicit_patterns():
    m = mission_from_dict({"shingle": {"nail_pattern": "six_nail"}})
    pts = m.shingle.nail_points_R()
    y0 = 0.1524
    np.testing.assert_allclose(
        pts[:, 1],
        y0 + np.array([IN, 12 * IN - IN, 12 * IN + IN, 24 * IN - IN, 24 * IN + IN, 35 * IN]),
    )
    e = mission_from_dict(
        {"shingle": {"nail_pattern": "explicit", "nail_points_R_m": [[0.25, 0.3], [0.25, 0.6]]}}
    )
    np.testing.assert_allclose(e.shingle.nail_points_R(), [[0.25, 0.3, 0], [0.25, 0.6, 0]])


def test_geometry_takes_plain_numbers():
    # A 3 ft three-tab shingle (inches to metres), butt-left corner at (0, 0): the geometry
    # needs no mission file.
    pts = nail_points_R((0.0, 0.0), 36 * IN, 5 * IN, 3, IN, 0.5 * IN)
    np.testing.assert_allclose(pts, [[5.5 * IN, y, 0.0] for y in (IN, 12 * IN, 24 * IN, 35 * IN)])
    assert FOUR_NAIL_OFFSETS_M == (0.0,)
    six = nail_points_R((0.0, 0.0), 36 * IN, 5 * IN, 3, IN, 0.5 * IN, six_nail_offsets_m(IN))
    np.testing.assert_allclose(six[:, 1], np.array([1, 11, 13, 23, 25, 35]) * IN)
    assert cutout_y_R(0.5, 0.9, 3) == pytest.approx([0.8, 1.1])
    np.testing.assert_array_equal(surface_points_R([[1.0, 2.0]]), [[1.0, 2.0, 0.0]])
    # the config models hand their fields over unchanged: same bits
    s = load_mission().shingle
    direct = nail_points_R(s.origin_R_m, s.length_m, s.exposure_m, s.tabs, s.end_offset_m,
                           s.nail_above_cutouts_m)  # fmt: skip
    np.testing.assert_array_equal(s.nail_points_R(), direct)


def test_roof_frame_axes():
    m = mission_from_dict({"roof": {"slope_deg": 30.0, "yaw_deg": 0.0}})
    T = m.roof.T_R2G()
    a = math.radians(30)
    # x_R goes up the slope (north and up = negative down), z_R into the roof
    np.testing.assert_allclose(T.R[:, 0], [math.cos(a), 0, -math.sin(a)], atol=1e-15)
    np.testing.assert_allclose(T.R[:, 1], [0, 1, 0], atol=1e-15)
    np.testing.assert_allclose(T.R[:, 2], [math.sin(a), 0, math.cos(a)], atol=1e-15)
    np.testing.assert_allclose(T @ [0, 0, 0], m.roof.corner_G_m)
    T_plain = T_R2G_from_roof(m.roof.corner_G_m, 0.0, a, 0.0)
    np.testing.assert_array_equal(T_plain.R, T.R)
    np.testing.assert_array_equal(T_plain.t, T.t)
