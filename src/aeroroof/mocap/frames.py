"""The motion-capture world and body frames, and their conversion to G (NED) and V (FRD).

A mocap system reports a rigid body's pose in its world frame W with its own axes: Vicon and
Qualisys are Z-up (x, y horizontal, z up; right-handed), OptiTrack Motive is Y-up by default
(x, z horizontal, y up; right-handed). A rigid body's frame B is the world's axes at the
moment the body was created, so with the body defined level and facing W's x axis, B is
forward-left-up (Z-up) or forward-up-right (Y-up). Both map onto the project's frames by the
same constant rotation ``C`` (:data:`R_W2G`), W's x axis taken as north (G's x):

- Z-up: ``C = diag(1, -1, -1)`` (x north, y west -> east, z up -> down);
- Y-up: ``C`` maps (x, y, z) to (x, z, -y) (x north, z east, y up -> down);
- NED: the identity (a system already set up in NED/FRD).

A position is ``p_G = C p_W``; an attitude is ``R_V2G = C R_B2W C^T`` (V is B in the same
convention, so ``R_V2B = C^T``). Quaternions are scalar-first (w, x, y, z) throughout, as
motioncapture's ``Quaternion`` (Eigen) and the project's conventions.
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import StrEnum

import numpy as np

from aeroroof.geometry.rotations import euler_zyx_from_matrix, matrix_from_quat, quat_from_matrix

__all__ = ["MocapAxes", "PoseG", "R_W2G", "pose_in_ned"]


class MocapAxes(StrEnum):
    """How the mocap world's axes are laid out (``--frame``)."""

    ZUP = "zup"
    """x, y horizontal, z up (Vicon, Qualisys, VRPN servers of those)."""
    YUP = "yup"
    """x, z horizontal, y up (OptiTrack Motive's default)."""
    NED = "ned"
    """Already north-east-down (a system or VRPN server set up so)."""


R_W2G: dict[MocapAxes, np.ndarray] = {
    MocapAxes.ZUP: np.diag([1.0, -1.0, -1.0]),
    MocapAxes.YUP: np.array([[1.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, -1.0, 0.0]]),
    MocapAxes.NED: np.eye(3),
}
"""Rotation from the mocap world W to G, per axis layout (proper rotations, det +1)."""


@dataclass(frozen=True)
class PoseG:
    """A rigid body's pose in the project's frames.

    Attributes
    ----------
    p_G : ndarray, shape (3,)
        Position in G, NED (m).
    q_V2G : ndarray, shape (4,)
        Attitude of V in G, scalar-first, w >= 0.
    euler : ndarray, shape (3,)
        ZYX Euler angles (yaw, pitch, roll) of V in G (rad).
    """

    p_G: np.ndarray
    q_V2G: np.ndarray
    euler: np.ndarray


def pose_in_ned(axes: MocapAxes, p_W: np.ndarray, q_B2W: np.ndarray) -> PoseG:
    """Convert a mocap pose (world W, body B) to G and V.

    Parameters
    ----------
    axes
        The layout of W (and so of B).
    p_W : ndarray, shape (3,)
        Position in W (m).
    q_B2W : ndarray, shape (4,)
        Attitude of B in W, scalar-first (normalised here).

    Returns
    -------
    PoseG
        Position and attitude of the vehicle in G.
    """
    C = R_W2G[axes]
    q = np.asarray(q_B2W, float)
    R_V2G = C @ matrix_from_quat(q / np.linalg.norm(q)) @ C.T
    q_V2G = np.asarray(quat_from_matrix(R_V2G), float)
    if q_V2G[0] < 0.0:
        q_V2G = -q_V2G  # one of the two equal quaternions, so messages are comparable
    yaw, pitch, roll = euler_zyx_from_matrix(R_V2G)
    return PoseG(C @ np.asarray(p_W, float), q_V2G, np.array([yaw, pitch, roll], float))
