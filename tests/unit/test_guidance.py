"""Quintic segments and the constant-velocity-from-rest profile: the paper's closed forms."""

import math

import numpy as np
import pytest
from hypothesis import example, given
from hypothesis import strategies as st

from aeroroof.config import load_mission
from aeroroof.guidance import (
    ConstantVelocityProfile,
    poly_eval,
    quintic_duration,
    quintic_matrix,
    rest_to_rest_duration,
    solve_quintic,
)

"""Residual of the quintic solve and evaluation per unit of the summed terms (a few eps per row
of the 6x6 system and per Horner step, with margin)."""

vec = st.lists(st.floats(-5, 5, allow_nan=False), min_size=3, max_size=3).map(np.array)


def paper_profile() -> ConstantVelocityProfile:
    g = load_mission().guidance
    return ConstantVelocityProfile(g.v_f_m_s, g.a_max_m_s2, g.d_s_m + g.d_b_m)


def test_paper_t1_is_2_25_s():
    pr = paper_profile()
    assert pr.t1 == pytest.approx(3 * 0.15 / (2 * 0.10), abs=1e-15)
    assert pr.t1 == pytest.approx(2.25, abs=1e-12)


def test_paper_b3_b4_and_tf():
    pr = paper_profile()
    assert pr.b3 == pytest.approx(4 * 0.1**2 / (9 * 0.15), rel=1e-15)
    assert pr.b4 == pytest.approx(-4 * 0.1**3 / (27 * 0.15**2), rel=1e-15)
    assert pr.s1 == pytest.approx(0.15 * 2.25 / 2, rel=1e-12)
    assert pr.t_f == pytest.approx(2.25 + (1.24 - pr.s1) / 0.15, rel=1e-12)
    assert float(pr.s(pr.t_f)) == pytest.approx(1.24, abs=1e-12)


def test_peak_acceleration_is_a_max_at_half_t1():
    pr = paper_profile()
    t = np.linspace(0, pr.t1, 20001)
    acc = pr.s_ddot(t)
    assert float(pr.s_ddot(pr.t1 / 2)) == pytest.approx(0.10, abs=1e-12)
    assert acc.max() == pytest.approx(0.10, abs=1e-9)
    assert t[np.argmax(acc)] == pytest.approx(pr.t1 / 2, abs=1e-3)
    # the extremum formula of the paper: t_ext = -b3 / (4 b4)
    assert -pr.b3 / (4 * pr.b4) == pytest.approx(pr.t1 / 2, rel=1e-12)


def test_velocity_reaches_v_f_at_t1_with_zero_acceleration():
    pr = paper_profile()
    assert float(pr.s_dot(pr.t1)) == pytest.approx(0.15, abs=1e-12)
    assert float(pr.s_ddot(pr.t1)) == pytest.approx(0.0, abs=1e-12)
    assert float(pr.s_dot(0.0)) == 0.0 and float(pr.s(0.0)) == 0.0
    # continuous across t1 from the polynomial side and the cruise side
    e = 1e-9
    assert float(pr.s(pr.t1 - e)) == pytest.approx(float(pr.s(pr.t1 + e)), abs=1e-9)


def test_profile_time_at_inverts_s():
    pr = paper_profile()
    for s in (0.01, 0.1, pr.s1, 0.5, 1.0, 1.24):
        assert float(pr.s(pr.time_at(s))) == pytest.approx(s, abs=1e-9)


def test_profile_rejects_short_distance():
    with pytest.raises(ValueError, match="acceleration distance"):
        ConstantVelocityProfile(0.15, 0.1, 0.1)


@given(st.floats(-10, 10), st.floats(0.1, 20), vec, vec, vec, vec, vec, vec)
@example(1.0, 0.109375, np.array([0.0, 0.0, 1.0]), *[np.zeros(3)] * 5)  # failed at 1e-9 alone
def test_quintic_meets_six_boundary_conditions(t0, dur, p0, v0, a0, pf, vf, af):
    tf = t0 + dur
    c = solve_quintic(t0, tf, p0, v0, a0, pf, vf, af)
    for t, p, v, a in ((t0, p0, v0, a0), (tf, pf, vf, af)):
        for k, want in enumerate((p, v, a)):
            # Round-off of the solve and of Horner's rule is a few eps times the sum of the
            # terms' magnitudes, which grows as (|t| / dur)^5 for short segments far from
            # t = 0; a fixed tolerance fails there for no fault of the solver.
            err = np.abs(poly_eval(c, t, k) - want)
            assert np.all(err <= 1e-12 * (1.0 + poly_eval(np.abs(c), abs(t), k))), (k, err)


def test_quintic_matrix_is_the_papers():
    M = quintic_matrix(0.0, 2.0)
    np.testing.assert_array_equal(M[0], [1, 0, 0, 0, 0, 0])
    np.testing.assert_array_equal(M[3], [1, 2, 4, 8, 16, 32])
    np.testing.assert_array_equal(M[5], [0, 0, 2, 12, 48, 160])


def test_quintic_boundary_conditions_exact_on_unit_segment():
    p0, pf, z = np.zeros(3), np.array([1.0, -2.0, 0.5]), np.zeros(3)
    c = solve_quintic(0.0, 3.0, p0, z, z, pf, z, z)
    for order, t, want in ((0, 0, p0), (1, 0, z), (2, 0, z), (0, 3, pf), (1, 3, z), (2, 3, z)):
        np.testing.assert_allclose(poly_eval(c, t, order), want, atol=1e-9)


@given(st.floats(0.01, 10), st.floats(0.05, 3), st.floats(0.05, 3))
def test_rest_to_rest_duration_meets_limits_tightly(d, v_max, a_max):
    T = rest_to_rest_duration(d, v_max, a_max, 0.0)
    c = solve_quintic(
        0.0, T, np.zeros(1), np.zeros(1), np.zeros(1), np.array([d]), np.zeros(1), np.zeros(1)
    )
    t = np.linspace(0, T, 4001)
    v, a = np.abs(poly_eval(c, t, 1)).max(), np.abs(poly_eval(c, t, 2)).max()
    assert v <= v_max * (1 + 1e-6) and a <= a_max * (1 + 1e-6)
    # one of the two limits is met with equality (the duration is the shortest)
    assert max(v / v_max, a / a_max) == pytest.approx(1.0, rel=1e-4)
    assert 15 * d / (8 * T) == pytest.approx(v, rel=1e-5)
    assert 10 * d / (math.sqrt(3) * T**2) == pytest.approx(a, rel=1e-4)


def test_general_quintic_duration_respects_limits():
    p0, v0, a0 = np.zeros(3), np.array([0.15, 0.0, 0.1]), np.zeros(3)
    pf = np.array([-0.8, 0.3, -0.5])
    T = quintic_duration(p0, v0, a0, pf, np.zeros(3), np.zeros(3), 0.5, 0.3, 1.0)
    c = solve_quintic(0, T, p0, v0, a0, pf, np.zeros(3), np.zeros(3))
    t = np.linspace(0, T, 2001)
    assert np.linalg.norm(poly_eval(c, t, 1), axis=1).max() <= 0.5 * 1.01
    assert np.linalg.norm(poly_eval(c, t, 2), axis=1).max() <= 0.3 * 1.01
