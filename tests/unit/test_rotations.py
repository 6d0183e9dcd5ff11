"""Rotations and transforms: the paper's matrix, exact references, identities, round trips
for one rotation and for stacks."""

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from aeroroof.geometry import (
    Transform,
    euler_zyx_from_matrix,
    euler_zyx_from_quat,
    matrix_from_euler_zyx,
    matrix_from_quat,
    quat_from_euler_zyx,
    quat_from_matrix,
    quat_wxyz_from_xyzw,
    quat_xyzw_from_wxyz,
    rot_x,
    rot_y,
    rot_z,
)

angle = st.floats(-math.pi, math.pi, allow_nan=False)
pitch = st.floats(-1.5, 1.5, allow_nan=False)
vec = st.lists(st.floats(-10, 10, allow_nan=False), min_size=3, max_size=3).map(np.array)


def paper_matrix(psi: float, theta: float, phi: float) -> np.ndarray:
    """The closed-form R_b^a printed in the paper (System Model, Euler angles)."""
    c, s = math.cos, math.sin
    return np.array(
        [
            [c(psi) * c(theta), c(psi) * s(theta) * s(phi) - c(phi) * s(psi),
             s(psi) * s(phi) + c(psi) * c(phi) * s(theta)],
            [c(theta) * s(psi), c(psi) * c(phi) + s(psi) * s(theta) * s(phi),
             c(phi) * s(psi) * s(theta) - c(psi) * s(phi)],
            [-s(theta), c(theta) * s(phi), c(theta) * c(phi)],
        ]
    )  # fmt: skip


def test_elementary_rotations_reference_cases():
    # Active rotations by 90 deg map the axes as a right-handed frame requires.
    np.testing.assert_allclose(rot_z(math.pi / 2) @ [1, 0, 0], [0, 1, 0], atol=1e-15)
    np.testing.assert_allclose(rot_y(math.pi / 2) @ [0, 0, 1], [1, 0, 0], atol=1e-15)
    np.testing.assert_allclose(rot_x(math.pi / 2) @ [0, 1, 0], [0, 0, 1], atol=1e-15)


@given(angle, pitch, angle)
def test_matches_paper_closed_form(psi, theta, phi):
    np.testing.assert_allclose(
        matrix_from_euler_zyx(psi, theta, phi), paper_matrix(psi, theta, phi), atol=1e-14
    )


@given(angle, pitch, angle)
def test_euler_round_trip(psi, theta, phi):
    R = matrix_from_euler_zyx(psi, theta, phi)
    np.testing.assert_allclose(R @ R.T, np.eye(3), atol=1e-12)
    assert np.linalg.det(R) == pytest.approx(1.0, abs=1e-12)
    np.testing.assert_allclose(matrix_from_euler_zyx(*euler_zyx_from_matrix(R)), R, atol=1e-12)
    _, p, _ = euler_zyx_from_matrix(R)
    assert p == pytest.approx(theta, abs=1e-9)


@given(angle, pitch, angle)
def test_quaternion_round_trip(psi, theta, phi):
    q = quat_from_euler_zyx(psi, theta, phi)
    assert np.linalg.norm(q) == pytest.approx(1.0)
    assert q[0] >= 0
    R = matrix_from_euler_zyx(psi, theta, phi)
    np.testing.assert_allclose(matrix_from_quat(q), R, atol=1e-12)
    np.testing.assert_allclose(quat_from_matrix(matrix_from_quat(q)), q, atol=1e-12)
    np.testing.assert_allclose(matrix_from_euler_zyx(*euler_zyx_from_quat(q)), R, atol=1e-12)


def test_quaternion_reference_case():
    # 90 deg yaw: (cos 45, 0, 0, sin 45), scalar first.
    np.testing.assert_allclose(
        quat_from_euler_zyx(math.pi / 2, 0, 0), [math.sqrt(0.5), 0, 0, math.sqrt(0.5)]
    )


@given(angle, pitch, angle, vec, angle, pitch, angle, vec, vec)
def test_transform_chain_and_inverse(y1, p1, r1, t1, y2, p2, r2, t2, x):
    T_A2B = Transform(matrix_from_euler_zyx(y1, p1, r1), t1)
    T_B2C = Transform(matrix_from_euler_zyx(y2, p2, r2), t2)
    T_A2C = T_A2B.then(T_B2C)
    np.testing.assert_allclose(T_A2C @ x, T_B2C @ (T_A2B @ x), atol=1e-9)
    np.testing.assert_allclose(T_A2B.inverse() @ (T_A2B @ x), x, atol=1e-9)
    np.testing.assert_allclose(T_A2C.as_matrix(), T_B2C.as_matrix() @ T_A2B.as_matrix(), atol=1e-9)
    pts = np.vstack([x, x + 1.0])
    np.testing.assert_allclose(T_A2B @ pts, np.vstack([T_A2B @ x, T_A2B @ (x + 1.0)]), atol=1e-12)


def test_transform_is_immutable_and_checked():
    T = Transform(np.eye(3), [1, 2, 3])
    with pytest.raises(ValueError):
        T.t[0] = 5.0
    with pytest.raises(ValueError, match="shape"):
        Transform(np.eye(2), [0, 0, 0])


# --------------------------------------------------------------------- exact references

S = math.sqrt(0.5)
P_XYZ = np.array([[0.0, 0.0, 1.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]])
"""120 deg about (1, 1, 1) / sqrt 3: x -> y -> z -> x, quaternion (1/2, 1/2, 1/2, 1/2)."""


@pytest.mark.parametrize("theta", [0.0, 0.3, -1.2, math.pi / 2, 2.5, math.pi])
def test_axis_rotations_are_the_closed_forms(theta):
    c, s = math.cos(theta), math.sin(theta)
    np.testing.assert_array_equal(rot_x(theta), [[1, 0, 0], [0, c, -s], [0, s, c]])
    np.testing.assert_array_equal(rot_y(theta), [[c, 0, s], [0, 1, 0], [-s, 0, c]])
    np.testing.assert_array_equal(rot_z(theta), [[c, -s, 0], [s, c, 0], [0, 0, 1]])
    # a quaternion about an axis is (cos(theta / 2), sin(theta / 2) n)
    ch, sh = math.cos(theta / 2), math.sin(theta / 2)
    for q, R in (([ch, sh, 0, 0], rot_x(theta)), ([ch, 0, sh, 0], rot_y(theta)),
                 ([ch, 0, 0, sh], rot_z(theta))):  # fmt: skip
        np.testing.assert_allclose(matrix_from_quat(q), R, atol=1e-15)
        np.testing.assert_allclose(quat_from_matrix(R), q, atol=1e-15)
    # single-axis Euler angles come back as they went in
    assert euler_zyx_from_matrix(rot_z(theta)) == pytest.approx((theta, 0.0, 0.0), abs=1e-15)
    if abs(theta) < math.pi / 2:
        assert euler_zyx_from_matrix(rot_y(theta)) == pytest.approx((0, theta, 0), abs=1e-15)
    assert euler_zyx_from_matrix(rot_x(theta)) == pytest.approx((0.0, 0.0, theta), abs=1e-15)


@pytest.mark.parametrize(
    ("q", "R"),
    [
        ([1, 0, 0, 0], np.eye(3)),
        ([0, 1, 0, 0], np.diag([1.0, -1, -1])),  # half turns: w = 0, each Shepperd branch
        ([0, 0, 1, 0], np.diag([-1.0, 1, -1])),
        ([0, 0, 0, 1], np.diag([-1.0, -1, 1])),
        ([0.5, 0.5, 0.5, 0.5], P_XYZ),
        ([S, 0, 0, S], [[0, -1, 0], [1, 0, 0], [0, 0, 1]]),  # 90 deg yaw: north to east
    ],
)
def test_known_quaternions(q, R):
    np.testing.assert_allclose(matrix_from_quat(q), R, atol=1e-15)
    np.testing.assert_allclose(quat_from_matrix(R), q, atol=1e-15)
    np.testing.assert_allclose(matrix_from_quat(-np.asarray(q, float)), R, atol=1e-15)
    np.testing.assert_allclose(matrix_from_quat(3.0 * np.asarray(q, float)), R, atol=1e-15)


def test_exact_cases_are_exact():
    np.testing.assert_array_equal(quat_from_matrix(P_XYZ), [0.5, 0.5, 0.5, 0.5])
    np.testing.assert_array_equal(matrix_from_quat([0.5, 0.5, 0.5, 0.5]), P_XYZ)
    np.testing.assert_array_equal(quat_from_matrix(np.diag([1.0, -1, -1])), [0, 1, 0, 0])
    np.testing.assert_array_equal(matrix_from_quat([0, 0, 0, 2.0]), np.diag([-1.0, -1, 1]))
    assert quat_from_euler_zyx(0.0, 0.0, 0.0).tolist() == [1.0, 0.0, 0.0, 0.0]


def test_gimbal_lock_puts_the_rotation_in_yaw():
    R = matrix_from_euler_zyx(0.4, math.pi / 2, 0.3)  # only yaw - roll is observable
    yaw, pitch, roll = euler_zyx_from_matrix(R)
    assert (pitch, roll) == (pytest.approx(math.pi / 2), 0.0)
    assert yaw == pytest.approx(0.1, abs=1e-7)
    np.testing.assert_allclose(matrix_from_euler_zyx(yaw, pitch, roll), R, atol=1e-7)


def test_scalar_last_conversion():
    q = np.array([0.9, 0.1, -0.2, 0.3])
    np.testing.assert_array_equal(quat_xyzw_from_wxyz(q), [0.1, -0.2, 0.3, 0.9])
    np.testing.assert_array_equal(quat_wxyz_from_xyzw([0.0, 0.0, 0.0, 1.0]), [1, 0, 0, 0])
    qs = np.random.default_rng(3).normal(size=(2, 5, 4))
    np.testing.assert_array_equal(quat_wxyz_from_xyzw(quat_xyzw_from_wxyz(qs)), qs)
    np.testing.assert_array_equal(quat_xyzw_from_wxyz(qs)[..., 3], qs[..., 0])


def test_shapes_are_checked():
    with pytest.raises(ValueError, match=r"shape \(\.\.\., 4\)"):
        matrix_from_quat([1.0, 0.0, 0.0])
    with pytest.raises(ValueError, match=r"shape \(\.\.\., 3, 3\)"):
        quat_from_matrix(np.eye(4))
    with pytest.raises(ValueError, match="q_xyzw"):
        quat_wxyz_from_xyzw(np.zeros((2, 3)))


# --------------------------------------------------------------------------- stacks


def _euler_stack(shape: tuple[int, ...], seed: int = 0) -> tuple[np.ndarray, ...]:
    rng = np.random.default_rng(seed)
    return (rng.uniform(-math.pi, math.pi, shape), rng.uniform(-1.5, 1.5, shape),
            rng.uniform(-math.pi, math.pi, shape))  # fmt: skip


@pytest.mark.parametrize("shape", [(1,), (7,), (3, 4)])
def test_stacks_agree_with_one_at_a_time(shape):
    yaw, pitch, roll = _euler_stack(shape)
    R = matrix_from_euler_zyx(yaw, pitch, roll)
    q = quat_from_euler_zyx(yaw, pitch, roll)
    assert R.shape == (*shape, 3, 3) and q.shape == (*shape, 4)
    angles = euler_zyx_from_quat(q)
    for idx in np.ndindex(*shape):
        args = (yaw[idx], pitch[idx], roll[idx])
        np.testing.assert_allclose(R[idx], matrix_from_euler_zyx(*args), atol=1e-15)
        np.testing.assert_allclose(q[idx], quat_from_euler_zyx(*args), atol=1e-15)
        one = euler_zyx_from_quat(quat_from_euler_zyx(*args))
        np.testing.assert_allclose([a[idx] for a in angles], one, atol=1e-14)
    for f in (rot_x, rot_y, rot_z):
        stack = f(yaw)
        for idx in np.ndindex(*shape):
            np.testing.assert_allclose(stack[idx], f(float(yaw[idx])), atol=1e-15)


def test_stack_round_trips():
    yaw, pitch, roll = _euler_stack((50, 2), seed=1)
    R = matrix_from_euler_zyx(yaw, pitch, roll)
    np.testing.assert_allclose(R @ np.swapaxes(R, -1, -2), np.broadcast_to(np.eye(3), R.shape),
                               atol=1e-14)  # fmt: skip
    back = euler_zyx_from_matrix(R)
    for got, want in zip(back, (yaw, pitch, roll), strict=True):
        np.testing.assert_allclose(got, want, atol=1e-12)
    q = quat_from_matrix(R)
    assert np.all(q[..., 0] >= 0)
    np.testing.assert_allclose(np.linalg.norm(q, axis=-1), 1.0, atol=1e-15)
    np.testing.assert_allclose(matrix_from_quat(q), R, atol=1e-14)
    np.testing.assert_allclose(quat_from_matrix(matrix_from_quat(-2.0 * q)), q, atol=1e-14)
    np.testing.assert_allclose(matrix_from_euler_zyx(*euler_zyx_from_quat(q)), R, atol=1e-12)


def test_stack_takes_every_shepperd_branch_and_gimbal_lock():
    lock = matrix_from_euler_zyx(0.4, math.pi / 2, 0.3)
    Rs = np.stack([rot_z(0.2), np.diag([1.0, -1, -1]), np.diag([-1.0, 1, -1]),
                   np.diag([-1.0, -1, 1]), P_XYZ, lock])  # fmt: skip
    q = quat_from_matrix(Rs)
    for k, R in enumerate(Rs):
        np.testing.assert_allclose(q[k], quat_from_matrix(R), atol=1e-15)
    yaw, pitch, roll = euler_zyx_from_matrix(Rs)
    for k, R in enumerate(Rs):
        np.testing.assert_allclose((yaw[k], pitch[k], roll[k]), euler_zyx_from_matrix(R),
                                   atol=1e-15)  # fmt: skip
    assert roll[-1] == 0.0


def test_broadcasting_and_nan_rows():
    R = matrix_from_euler_zyx(np.array([0.0, 0.5]), 0.1, 0.0)
    np.testing.assert_allclose(R[1], matrix_from_euler_zyx(0.5, 0.1, 0.0), atol=1e-15)
    q = np.array([[1.0, 0, 0, 0], [np.nan, np.nan, np.nan, np.nan]])
    yaw, pitch, roll = euler_zyx_from_quat(q)
    assert (yaw[0], pitch[0], roll[0]) == (0.0, 0.0, 0.0)
    assert np.isnan([yaw[1], pitch[1], roll[1]]).all()
