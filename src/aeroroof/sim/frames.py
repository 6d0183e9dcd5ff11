"""The one place that knows MuJoCo's frames (rotorpy's ``M_enu2ned`` pattern).

MuJoCo's world W is z-up. We use W = North-West-Up with its origin at the take-off point and
the vehicle body B = Forward-Left-Up, so both differ from the project's frames by the same
half turn about x: ``v_W = M v_G`` and ``v_B = M v_V`` with ``M = diag(1, -1, -1)``
(G = NED, V = FRD). Hence ``R_B2W = M R_V2G M`` and the quaternion of a body attitude changes
as ``(w, x, y, z) -> (w, x, -y, -z)``. A frame that keeps its own axes in MuJoCo (the roof
deck, a box along R's axes) is placed with ``R_R2W = M R_R2G``.

Everything else in the package works in G/V/R only and calls these functions at the boundary
(model building, reading MuJoCo state, writing applied forces). The ``*_nb`` functions are the
same maps for the numba tick; they read and write caller-owned arrays.
"""

from __future__ import annotations

import numpy as np
from numba import njit

__all__ = [
    "M_NED2MJ",
    "GRAVITY_M_S2",
    "mj_from_ned",
    "ned_from_mj",
    "mj_body_from_frd",
    "frd_from_mj_body",
    "mj_frame_rot_from_ned",
    "mj_quat_from_ned",
    "ned_quat_from_mj",
    "mj_ground_plane_from_ned",
    "gravity_mj",
    "state_ned_from_mj_nb",
    "force_mj_from_ned_nb",
]

#: Half turn about x mapping NED (G) to NWU (W), and FRD (V) to FLU (B); its own inverse.
M_NED2MJ = np.diag([1.0, -1.0, -1.0])
#: Standard gravity (m/s^2), ArduPilot's GRAVITY_MSS.
GRAVITY_M_S2 = 9.80665


def mj_from_ned(v_G: np.ndarray) -> np.ndarray:
    """World vector or point in W from G, shape (..., 3)."""
    return np.asarray(v_G, dtype=float) @ M_NED2MJ


def ned_from_mj(v_W: np.ndarray) -> np.ndarray:
    """World vector or point in G from W, shape (..., 3)."""
    return np.asarray(v_W, dtype=float) @ M_NED2MJ


def mj_body_from_frd(v_V: np.ndarray) -> np.ndarray:
    """Body vector or point in B (FLU) from V (FRD), shape (..., 3)."""
    return np.asarray(v_V, dtype=float) @ M_NED2MJ


def frd_from_mj_body(v_B: np.ndarray) -> np.ndarray:
    """Body vector or point in V (FRD) from B (FLU), shape (..., 3)."""
    return np.asarray(v_B, dtype=float) @ M_NED2MJ


def mj_frame_rot_from_ned(R_A2G: np.ndarray) -> np.ndarray:
    """Orientation in W of a frame A that keeps its axes (``R_A2W = M R_A2G``), shape (3, 3)."""
    return M_NED2MJ @ np.asarray(R_A2G, dtype=float)


def mj_quat_from_ned(q_V2G: np.ndarray) -> np.ndarray:
    """Body quaternion ``q_B2W`` (w, x, y, z) from ``q_V2G``, shape (4,)."""
    w, x, y, z = np.asarray(q_V2G, dtype=float)
    return np.array([w, x, -y, -z])


def ned_quat_from_mj(q_B2W: np.ndarray) -> np.ndarray:
    """Body quaternion ``q_V2G`` (w, x, y, z) from MuJoCo's ``q_B2W``, shape (4,)."""
    w, x, y, z = np.asarray(q_B2W, dtype=float)
    return np.array([w, x, -y, -z])


def mj_ground_plane_from_ned(z_G: float) -> tuple[np.ndarray, np.ndarray]:
    """Pose in W of the horizontal ground plane at height ``z_G`` (m, NED), normal up.

    A MuJoCo plane faces along its local +z, which is W's up already.

    Returns
    -------
    pos_W : ndarray, shape (3,)
        A point of the plane (m, W).
    quat_W : ndarray, shape (4,)
        Its orientation (w, x, y, z): the identity.
    """
    return np.array([0.0, 0.0, -z_G]), np.array([1.0, 0.0, 0.0, 0.0])


def gravity_mj() -> np.ndarray:
    """Gravity acceleration in W (m/s^2), shape (3,)."""
    return np.array([0.0, 0.0, -GRAVITY_M_S2])


@njit(cache=True, nogil=True)
def state_ned_from_mj_nb(
    qpos: np.ndarray,
    qvel: np.ndarray,
    p_G: np.ndarray,
    v_G: np.ndarray,
    q_V2G: np.ndarray,
    omega_V: np.ndarray,
) -> None:
    """Convert the free-joint state (qpos[0:7], qvel[0:6]) to NED/FRD, in place.

    Writes ``p_G`` (3,) (m, G), ``v_G`` (3,) (m/s, G), ``q_V2G`` (4,) (w, x, y, z) and
    ``omega_V`` (3,) (rad/s, V). MuJoCo's free joint keeps the linear velocity in W and the
    angular velocity in B.
    """
    p_G[0] = qpos[0]
    p_G[1] = -qpos[1]
    p_G[2] = -qpos[2]
    q_V2G[0] = qpos[3]
    q_V2G[1] = qpos[4]
    q_V2G[2] = -qpos[5]
    q_V2G[3] = -qpos[6]
    v_G[0] = qvel[0]
    v_G[1] = -qvel[1]
    v_G[2] = -qvel[2]
    omega_V[0] = qvel[3]
    omega_V[1] = -qvel[4]
    omega_V[2] = -qvel[5]


@njit(cache=True, nogil=True)
def force_mj_from_ned_nb(f_G: np.ndarray, xfrc: np.ndarray) -> None:
    """Write a force in G (N) as the force part of a MuJoCo ``xfrc_applied`` row, in place.

    ``f_G`` is (3,) (N, G); ``xfrc`` (6,) gets the force in W and zero torque.
    """
    xfrc[0] = f_G[0]
    xfrc[1] = -f_G[1]
    xfrc[2] = -f_G[2]
    xfrc[3] = 0.0
    xfrc[4] = 0.0
    xfrc[5] = 0.0
