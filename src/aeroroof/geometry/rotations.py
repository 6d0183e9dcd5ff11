"""Rotations: elementary rotations, ZYX Euler angles, rotation matrices and quaternions.

Conventions (see CONVENTIONS.md): a rotation matrix ``R_A2B`` maps a vector expressed in
frame A to frame B (the paper's R_A^B). Euler angles are ZYX: yaw psi about z, then pitch
theta about the new y, then roll phi about the newest x, so ``R = Rz(psi) Ry(theta) Rx(phi)``.
Quaternions are scalar-first ``(w, x, y, z)``, like MuJoCo; scalar-last ``(x, y, z, w)``
quaternions (scipy, Motive, ROS) are converted by :func:`quat_wxyz_from_xyzw` and
:func:`quat_xyzw_from_wxyz` and nowhere else.

Every function takes one rotation or a stack of them: angles of shape ``(...)`` (a float for
one), matrices ``(..., 3, 3)``, quaternions ``(..., 4)``. One rotation takes a scalar path
(``math`` functions, the arithmetic the simulator, planner and executive were written and
fingerprinted with, kept to the bit); a stack takes a vectorised path (numpy ufuncs) that
agrees with it to round-off, since numpy's transcendental functions and reductions may round
the last bit differently from ``math``.
"""

from __future__ import annotations

import math
import struct

import numpy as np
from numpy.typing import ArrayLike

__all__ = [
    "GIMBAL_LOCK_TOL",
    "euler_zyx_from_matrix",
    "euler_zyx_from_quat",
    "matrix_from_euler_zyx",
    "matrix_from_quat",
    "quat_from_euler_zyx",
    "quat_from_matrix",
    "quat_wxyz_from_xyzw",
    "quat_xyzw_from_wxyz",
    "rot_x",
    "rot_y",
    "rot_z",
]

GIMBAL_LOCK_TOL = 1e-12
"""|sin(pitch)| above ``1 - GIMBAL_LOCK_TOL`` is gimbal lock: roll is set to 0."""

EulerZYX = tuple[float, float, float] | tuple[np.ndarray, np.ndarray, np.ndarray]
"""``(yaw, pitch, roll)`` (rad): floats for one rotation, arrays of shape (...) for a stack."""


def _matrices(*entries: np.ndarray) -> np.ndarray:
    """Stack nine broadcastable arrays, row by row, into matrices of shape (..., 3, 3)."""
    e = np.broadcast_arrays(*entries)
    return np.stack(e, axis=-1).reshape((*e[0].shape, 3, 3))


def _check_last(a: np.ndarray, shape: tuple[int, ...], what: str) -> None:
    if a.ndim < len(shape) or a.shape[-len(shape) :] != shape:
        want = ", ".join(str(n) for n in shape)
        raise ValueError(f"{what} must have shape (..., {want}), got {a.shape}")


def rot_x(angle: ArrayLike) -> np.ndarray:
    """Active rotation about x by ``angle``.

    Parameters
    ----------
    angle : float or array_like, shape (...)
        Rotation angle (rad).

    Returns
    -------
    ndarray, shape (3, 3) or (..., 3, 3)
        ``[[1, 0, 0], [0, c, -s], [0, s, c]]``.
    """
    a = np.asarray(angle, dtype=float)
    if a.ndim == 0:
        x = float(a)
        c, s = math.cos(x), math.sin(x)
        return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])
    c, s = np.cos(a), np.sin(a)
    one, zero = np.ones_like(a), np.zeros_like(a)
    return _matrices(one, zero, zero, zero, c, -s, zero, s, c)


def rot_y(angle: ArrayLike) -> np.ndarray:
    """Active rotation about y by ``angle``.

    Parameters
    ----------
    angle : float or array_like, shape (...)
        Rotation angle (rad).

    Returns
    -------
    ndarray, shape (3, 3) or (..., 3, 3)
        ``[[c, 0, s], [0, 1, 0], [-s, 0, c]]``.
    """
    a = np.asarray(angle, dtype=float)
    if a.ndim == 0:
        x = float(a)
        c, s = math.cos(x), math.sin(x)
        return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])
    c, s = np.cos(a), np.sin(a)
    one, zero = np.ones_like(a), np.zeros_like(a)
    return _matrices(c, zero, s, zero, one, zero, -s, zero, c)


def rot_z(angle: ArrayLike) -> np.ndarray:
    """Active rotation about z by ``angle``.

    Parameters
    ----------
    angle : float or array_like, shape (...)
        Rotation angle (rad).

    Returns
    -------
    ndarray, shape (3, 3) or (..., 3, 3)
        ``[[c, -s, 0], [s, c, 0], [0, 0, 1]]``.
    """
    a = np.asarray(angle, dtype=float)
    if a.ndim == 0:
        x = float(a)
        c, s = math.cos(x), math.sin(x)
        return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
    c, s = np.cos(a), np.sin(a)
    one, zero = np.ones_like(a), np.zeros_like(a)
    return _matrices(c, -s, zero, s, c, zero, zero, zero, one)


def matrix_from_euler_zyx(yaw: ArrayLike, pitch: ArrayLike, roll: ArrayLike) -> np.ndarray:
    """Rotation matrix ``Rz(yaw) Ry(pitch) Rx(roll)`` of ZYX Euler angles.

    This is the paper's R_b^a for Euler angles (phi, theta, psi) = (roll, pitch, yaw).

    Parameters
    ----------
    yaw, pitch, roll : float or array_like, shape (...)
        Euler angles (rad); arrays broadcast against each other.

    Returns
    -------
    ndarray, shape (3, 3) or (..., 3, 3)
        The rotation matrix (of the body frame in the reference frame, e.g. ``R_V2G``).
    """
    if isinstance(yaw, float) and isinstance(pitch, float) and isinstance(roll, float):
        # One rotation: the executive asks for the same estimate's matrix several times a
        # tick (hazard horizons, tip estimate); the last one is kept, keyed by the exact bits
        # of the angles, and a copy returned, so callers still own what they get.
        key = struct.pack("<3d", yaw, pitch, roll)
        last = _LAST_EULER_MATRIX[0]
        if last is not None and last[0] == key:
            return last[1].copy()
        R = rot_z(yaw) @ rot_y(pitch) @ rot_x(roll)
        _LAST_EULER_MATRIX[0] = (key, R.copy())  # one tuple: a thread sees key and matrix together
        return R
    return rot_z(yaw) @ rot_y(pitch) @ rot_x(roll)


_LAST_EULER_MATRIX: list[tuple[bytes, np.ndarray] | None] = [None]
"""The last one-rotation :func:`matrix_from_euler_zyx`: (angle bits, matrix)."""


def euler_zyx_from_matrix(R: ArrayLike) -> EulerZYX:
    """ZYX Euler angles ``(yaw, pitch, roll)`` of rotation matrices.

    Pitch is in [-pi/2, pi/2]; at gimbal lock (|pitch| = pi/2, see :data:`GIMBAL_LOCK_TOL`)
    roll is set to 0 and yaw carries the whole rotation about z.

    Parameters
    ----------
    R : array_like, shape (3, 3) or (..., 3, 3)
        Rotation matrices.

    Returns
    -------
    yaw, pitch, roll : float or ndarray, shape (...)
        Angles (rad); floats for one matrix.
    """
    R = np.asarray(R, dtype=float)
    _check_last(R, (3, 3), "R")
    if R.ndim == 2:
        sp = -R[2, 0]
        sp = min(1.0, max(-1.0, sp))
        pitch = math.asin(sp)
        if abs(sp) < 1.0 - GIMBAL_LOCK_TOL:
            yaw = math.atan2(R[1, 0], R[0, 0])
            roll = math.atan2(R[2, 1], R[2, 2])
        else:
            roll = 0.0
            yaw = math.atan2(-R[0, 1], R[1, 1])
        return yaw, pitch, roll
    sp = np.clip(-R[..., 2, 0], -1.0, 1.0)
    lock = np.abs(sp) >= 1.0 - GIMBAL_LOCK_TOL
    pitch_a = np.arcsin(sp)
    yaw_a = np.where(
        lock,
        np.arctan2(-R[..., 0, 1], R[..., 1, 1]),
        np.arctan2(R[..., 1, 0], R[..., 0, 0]),
    )
    roll_a = np.where(lock, 0.0, np.arctan2(R[..., 2, 1], R[..., 2, 2]))
    return yaw_a, pitch_a, roll_a


def _quat_from_one_matrix(R: np.ndarray) -> np.ndarray:
    """Shepperd's method on one matrix (3, 3): the branch with the largest pivot."""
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


def _quat_from_matrices(R: np.ndarray) -> np.ndarray:
    """Shepperd's method on a stack (..., 3, 3), each matrix by the branch the scalar takes."""
    r00, r01, r02 = R[..., 0, 0], R[..., 0, 1], R[..., 0, 2]
    r10, r11, r12 = R[..., 1, 0], R[..., 1, 1], R[..., 1, 2]
    r20, r21, r22 = R[..., 2, 0], R[..., 2, 1], R[..., 2, 2]
    tr = r00 + r11 + r22
    b0 = tr > 0.0
    b1 = ~b0 & (r00 > r11) & (r00 > r22)
    b2 = ~b0 & ~b1 & (r11 > r22)
    b3 = ~(b0 | b1 | b2)
    q = np.empty((*R.shape[:-2], 4))
    s = 2.0 * np.sqrt(tr[b0] + 1.0)
    q[b0] = np.stack([0.25 * s, (r21[b0] - r12[b0]) / s, (r02[b0] - r20[b0]) / s,
                      (r10[b0] - r01[b0]) / s], axis=-1)  # fmt: skip
    s = 2.0 * np.sqrt(1.0 + r00[b1] - r11[b1] - r22[b1])
    q[b1] = np.stack([(r21[b1] - r12[b1]) / s, 0.25 * s, (r01[b1] + r10[b1]) / s,
                      (r02[b1] + r20[b1]) / s], axis=-1)  # fmt: skip
    s = 2.0 * np.sqrt(1.0 + r11[b2] - r00[b2] - r22[b2])
    q[b2] = np.stack([(r02[b2] - r20[b2]) / s, (r01[b2] + r10[b2]) / s, 0.25 * s,
                      (r12[b2] + r21[b2]) / s], axis=-1)  # fmt: skip
    s = 2.0 * np.sqrt(1.0 + r22[b3] - r00[b3] - r11[b3])
    q[b3] = np.stack([(r10[b3] - r01[b3]) / s, (r02[b3] + r20[b3]) / s,
                      (r12[b3] + r21[b3]) / s, 0.25 * s], axis=-1)  # fmt: skip
    q /= np.linalg.norm(q, axis=-1, keepdims=True)
    return np.where(q[..., :1] >= 0.0, q, -q)


def quat_from_matrix(R: ArrayLike) -> np.ndarray:
    """Convert rotation matrices to unit quaternions ``(w, x, y, z)`` with ``w >= 0``.

    Parameters
    ----------
    R : array_like, shape (3, 3) or (..., 3, 3)
        Rotation matrices.

    Returns
    -------
    ndarray, shape (4,) or (..., 4)
        Scalar-first unit quaternions, the one of each pair ``q, -q`` with ``w >= 0``.
    """
    R = np.asarray(R, dtype=float)
    _check_last(R, (3, 3), "R")
    return _quat_from_one_matrix(R) if R.ndim == 2 else _quat_from_matrices(R)


def matrix_from_quat(q: ArrayLike) -> np.ndarray:
    """Rotation matrices of quaternions ``(w, x, y, z)``, each normalised first.

    Parameters
    ----------
    q : array_like, shape (4,) or (..., 4)
        Scalar-first quaternions, any non-zero length.

    Returns
    -------
    ndarray, shape (3, 3) or (..., 3, 3)
        The rotation matrices (``q`` and ``-q`` give the same one).
    """
    qa = np.asarray(q, dtype=float)
    _check_last(qa, (4,), "q")
    if qa.ndim == 1:
        w, x, y, z = qa / np.linalg.norm(q)
        return np.array(
            [
                [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
                [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
                [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
            ]
        )
    w, x, y, z = np.moveaxis(qa / np.linalg.norm(qa, axis=-1, keepdims=True), -1, 0)
    return _matrices(
        1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y),
        2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x),
        2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y),
    )  # fmt: skip


def quat_from_euler_zyx(yaw: ArrayLike, pitch: ArrayLike, roll: ArrayLike) -> np.ndarray:
    """Quaternions ``(w, x, y, z)`` (``w >= 0``) of ZYX Euler angles.

    Parameters
    ----------
    yaw, pitch, roll : float or array_like, shape (...)
        Euler angles (rad); arrays broadcast against each other.

    Returns
    -------
    ndarray, shape (4,) or (..., 4)
        Scalar-first unit quaternions, through :func:`matrix_from_euler_zyx`.
    """
    return quat_from_matrix(matrix_from_euler_zyx(yaw, pitch, roll))


def euler_zyx_from_quat(q: ArrayLike) -> EulerZYX:
    """ZYX Euler angles ``(yaw, pitch, roll)`` of quaternions ``(w, x, y, z)``.

    Parameters
    ----------
    q : array_like, shape (4,) or (..., 4)
        Scalar-first quaternions, any non-zero length.

    Returns
    -------
    yaw, pitch, roll : float or ndarray, shape (...)
        Angles (rad) as :func:`euler_zyx_from_matrix` gives them; floats for one quaternion.
    """
    qa = np.asarray(q, dtype=float)
    if qa.shape == (4,):
        return _euler_zyx_from_one_quat(qa)
    return euler_zyx_from_matrix(matrix_from_quat(q))


def _euler_zyx_from_one_quat(qa: np.ndarray) -> tuple[float, float, float]:
    """:func:`euler_zyx_from_matrix` of :func:`matrix_from_quat` for one quaternion (4,).

    The same floating-point operations in the same order (``np.linalg.norm`` of a vector is
    ``sqrt(x.dot(x))``; both square roots are correctly rounded), only the matrix entries the
    angles read, and no array temporaries: bit-identical and several times faster (the
    estimate's attitude is read every executive tick).
    """
    w, x, y, z = (qa / math.sqrt(qa.dot(qa))).tolist()
    sp = -(2 * (x * z - w * y))
    sp = min(1.0, max(-1.0, sp))
    pitch = math.asin(sp)
    if abs(sp) < 1.0 - GIMBAL_LOCK_TOL:
        yaw = math.atan2(2 * (x * y + w * z), 1 - 2 * (y * y + z * z))
        roll = math.atan2(2 * (y * z + w * x), 1 - 2 * (x * x + y * y))
    else:
        roll = 0.0
        yaw = math.atan2(-(2 * (x * y - w * z)), 1 - 2 * (x * x + z * z))
    return yaw, pitch, roll


def quat_wxyz_from_xyzw(q_xyzw: ArrayLike) -> np.ndarray:
    """Scalar-first quaternions from scalar-last ones (scipy, Motive, ROS order).

    Parameters
    ----------
    q_xyzw : array_like, shape (4,) or (..., 4)
        Quaternions ``(x, y, z, w)``.

    Returns
    -------
    ndarray, shape (4,) or (..., 4)
        The same quaternions as ``(w, x, y, z)``.
    """
    q = np.asarray(q_xyzw, dtype=float)
    _check_last(q, (4,), "q_xyzw")
    return q[..., [3, 0, 1, 2]]


def quat_xyzw_from_wxyz(q: ArrayLike) -> np.ndarray:
    """Scalar-last quaternions (scipy, Motive, ROS order) from scalar-first ones.

    Parameters
    ----------
    q : array_like, shape (4,) or (..., 4)
        Quaternions ``(w, x, y, z)``.

    Returns
    -------
    ndarray, shape (4,) or (..., 4)
        The same quaternions as ``(x, y, z, w)``.
    """
    qa = np.asarray(q, dtype=float)
    _check_last(qa, (4,), "q")
    return qa[..., [1, 2, 3, 0]]
