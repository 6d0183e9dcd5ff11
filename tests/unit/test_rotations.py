"""Rotations and transforms: the paper's matrix, identities and round trips."""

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
