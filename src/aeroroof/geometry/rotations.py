"""Elementary rotations, ZYX Euler angles and quaternions.

Conventions (see CONVENTIONS.md): a rotation matrix ``R_A2B`` maps a vector expressed in
frame A to frame B (the paper's R_A^B). Euler angles are ZYX: yaw psi about z, then pitch
theta about the new y, then roll phi about the newest x, so ``R = Rz(psi) Ry(theta) Rx(phi)``.
Quaternions are scalar-first ``(w, x, y, z)``, like MuJoCo.
"""

from __future__ import annotations

import math

import numpy as np

__all__ = [
    "euler_zyx_from_matrix",
    "euler_zyx_from_quat",
    "matrix_from_euler_zyx",
    "matrix_from_quat",
    "quat_from_euler_zyx",
    "quat_from_matrix",
    "rot_x",
    "rot_y",
    "rot_z",
]


def rot_x(angle: float) -> np.ndarray:
    """Active rotation about x by ``angle`` (rad), shape (3, 3)."""
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


def rot_y(angle: float) -> np.ndarray:
    """Active rotation about y by ``angle`` (rad), shape (3, 3)."""
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


def rot_z(angle: float) -> np.ndarray:
    """Active rotation about z by ``angle`` (rad), shape (3, 3)."""
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def matrix_from_euler_zyx(yaw: float, pitch: float, roll: float) -> np.ndarray:
    """Rotation matrix ``Rz(yaw) Ry(pitch) Rx(roll)`` (angles in rad), shape (3, 3).

    This is the paper's R_b^a for Euler angles (phi, theta, psi) = (roll, pitch, yaw).
    """
    return rot_z(yaw) @ rot_y(pitch) @ rot_x(roll)


def euler_zyx_from_matrix(R: np.ndarray) -> tuple[float, float, float]:
    """ZYX Euler angles ``(yaw, pitch, roll)`` in rad of a rotation matrix, shape (3, 3).

    Pitch is in [-pi/2, pi/2]; at gimbal lock (|pitch| = pi/2) roll is set to 0.
    """
    R = np.asarray(R, dtype=float)
    sp = -R[2, 0]
    sp = min(1.0, max(-1.0, sp))
    pitch = math.asin(sp)
    if abs(sp) < 1.0 - 1e-12:
        yaw = math.atan2(R[1, 0], R[0, 0])
        roll = math.atan2(R[2, 1], R[2, 2])
    else:
        roll = 0.0
        yaw = math.atan2(-R[0, 1], R[1, 1])
    return yaw, pitch, roll


def quat_from_matrix(R: np.ndarray) -> np.ndarray:
    """Unit quaternion ``(w, x, y, z)`` with ``w >= 0`` of a rotation matrix, shape (4,)."""
    R = np.asarray(R, dtype=float)
    tr = R[0, 0] + R[1, 1] + R[2, 2]
    if tr > 0.0:
        s = 2.0 * math.sqrt(tr + 1.0)
        q = np.array(
            [0.25 * s, (R[2, 1] - R[1, 2]) / s, (R[0, 2] - R[2, 0]) / s, (R[1, 0] - R[0, 1]) / s]
        )
    elif R[0, 0] > R[1, 1] and R[0, 0] > R[2, 2]:
        s = 2.0 * math.sqrt(1.0 + R[0, 0] - R[1, 1] - R[2, 2])
        q = np.array(
            [(R[2, 1] - R[1, 2]) / s, 0.25 * s, (R[0, 1] + R[1, 0]) / s, (R[0, 2] + R[2, 0]) / s]
        )
    elif R[1, 1] > R[2, 2]:
        s = 2.0 * math.sqrt(1.0 + R[1, 1] - R[0, 0] - R[2, 2])
        q = np.array(
            [(R[0, 2] - R[2, 0]) / s, (R[0, 1] + R[1, 0]) / s, 0.25 * s, (R[1, 2] + R[2, 1]) / s]
        )
    else:
        s = 2.0 * math.sqrt(1.0 + R[2, 2] - R[0, 0] - R[1, 1])
        q = np.array(
            [(R[1, 0] - R[0, 1]) / s, (R[0, 2] + R[2, 0]) / s, (R[1, 2] + R[2, 1]) / s, 0.25 * s]
        )
    q /= np.linalg.norm(q)
    return q if q[0] >= 0.0 else -q


def matrix_from_quat(q: np.ndarray) -> np.ndarray:
    """Rotation matrix of a quaternion ``(w, x, y, z)`` (normalised first), shape (3, 3)."""
    w, x, y, z = np.asarray(q, dtype=float) / np.linalg.norm(q)
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
        ]
    )


def quat_from_euler_zyx(yaw: float, pitch: float, roll: float) -> np.ndarray:
    """Quaternion ``(w, x, y, z)`` of ZYX Euler angles (rad), shape (4,)."""
    return quat_from_matrix(matrix_from_euler_zyx(yaw, pitch, roll))


def euler_zyx_from_quat(q: np.ndarray) -> tuple[float, float, float]:
    """ZYX Euler angles ``(yaw, pitch, roll)`` (rad) of a quaternion ``(w, x, y, z)``."""
    return euler_zyx_from_matrix(matrix_from_quat(q))
