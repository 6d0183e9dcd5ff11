"""Camera views of the target shingle, and the vehicle pose that carries the camera there.

A view looks at a point near the middle of the shingle from ``distance_m`` along a direction
tilted off the roof normal; the image's right is near +y_R (the shingle's length across the
wide side of the sensor), its top up the slope. :func:`sample_view` draws one from a seeded
generator; :func:`view_pose` builds it. ``T_S2C`` (the truth the detector is scored on) maps
S (:mod:`aeroroof.vision.shingle`) to C.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from aeroroof.config.models import MissionConfig
from aeroroof.geometry.rotations import rot_x, rot_y, rot_z
from aeroroof.vision.camera import CameraConfig
from aeroroof.vision.shingle import shingle_model

__all__ = ["View", "sample_view", "view_pose"]

#: Sampling ranges: tilt off the roof normal (deg), roll about the axis (deg), aim offset
#: from the shingle's centre (m), camera speed (m/s) for motion blur.
TILT_MAX_DEG = 20.0
ROLL_MAX_DEG = 8.0
AIM_OFFSET_M = (0.03, 0.08)
SPEED_MAX_M_S = 0.5


@dataclass(frozen=True)
class View:
    """A camera pose and its truth.

    Attributes
    ----------
    R_C2G, p_C_G : ndarray, shapes (3, 3), (3,)
        Camera axes and centre in G (m).
    v_C_G : ndarray, shape (3,)
        Camera velocity in G (m/s), for the blur.
    R_S2C, t_S2C : ndarray, shapes (3, 3), (3,)
        The shingle's pose in C (m).
    R_V2G, p_V_G : ndarray
        The vehicle's pose that carries the camera's mount there.
    distance_m : float
        Camera to aim point (m).
    """

    R_C2G: np.ndarray
    p_C_G: np.ndarray
    v_C_G: np.ndarray
    R_S2C: np.ndarray
    t_S2C: np.ndarray
    R_V2G: np.ndarray
    p_V_G: np.ndarray
    distance_m: float


def view_pose(
    mission: MissionConfig,
    cam: CameraConfig,
    distance_m: float,
    tilt_x_deg: float = 0.0,
    tilt_y_deg: float = 0.0,
    roll_deg: float = 0.0,
    aim_offset_S_m: tuple[float, float] = (0.0, 0.0),
    v_C_G: np.ndarray | None = None,
) -> View:
    """Build the view of the module doc.

    Parameters
    ----------
    mission, cam : MissionConfig, CameraConfig
        Roof, shingle; the camera's mount.
    distance_m : float
        Camera centre to aim point (m).
    tilt_x_deg, tilt_y_deg : float
        Optical axis turned off the roof normal about y_R and x_R (deg).
    roll_deg : float
        Image turned about the optical axis (deg).
    aim_offset_S_m : tuple of float
        Aim point minus the shingle's centre (x_S, y_S) (m).
    v_C_G : ndarray, shape (3,), optional
        Camera velocity (m/s).
    """
    sm = shingle_model(mission.shingle)
    T = mission.roof.T_R2G()
    R_R2G = np.asarray(T.R, float)
    # C in R with no tilt: right = +y_R, down = -x_R, forward = +z_R (into the roof)
    R_C2R = np.column_stack([[0.0, 1.0, 0.0], [-1.0, 0.0, 0.0], [0.0, 0.0, 1.0]])
    R_C2R = (
        rot_y(np.radians(tilt_x_deg)) @ rot_x(np.radians(tilt_y_deg)) @ R_C2R
        @ rot_z(np.radians(roll_deg))
    )  # fmt: skip
    aim_R = sm.origin_R + sm.centre_S + [aim_offset_S_m[0], aim_offset_S_m[1], 0.0]
    p_C_R = aim_R - distance_m * R_C2R[:, 2]
    R_C2G = R_R2G @ R_C2R
    p_C_G = np.asarray(T @ p_C_R, float)
    R_S2C = R_C2R.T  # S has R's axes
    t_S2C = R_C2R.T @ (sm.origin_R - p_C_R)
    R_V2G = R_C2G @ cam.R_C2V().T
    p_V_G = p_C_G - R_V2G @ np.asarray(cam.mount_pos_V_m, float)
    v = np.zeros(3) if v_C_G is None else np.asarray(v_C_G, float)
    return View(R_C2G, p_C_G, v, R_S2C, t_S2C, R_V2G, p_V_G, float(distance_m))


def sample_view(
    mission: MissionConfig, cam: CameraConfig, distance_m: float, rng: np.random.Generator
) -> View:
    """Draw a view at ``distance_m`` with tilt, roll, aim offset and speed drawn from ``rng``."""
    tx, ty = rng.uniform(-TILT_MAX_DEG, TILT_MAX_DEG, 2)
    roll = rng.uniform(-ROLL_MAX_DEG, ROLL_MAX_DEG)
    off = (
        rng.uniform(-AIM_OFFSET_M[0], AIM_OFFSET_M[0]),
        rng.uniform(-AIM_OFFSET_M[1], AIM_OFFSET_M[1]),
    )
    d = rng.normal(size=3)
    v = d / np.linalg.norm(d) * rng.uniform(0.0, SPEED_MAX_M_S)
    return view_pose(mission, cam, distance_m, tx, ty, roll, off, v)
