"""The replay's cameras: where each looks from, for a pose of the recorded flight.

Each camera is MuJoCo's free camera (``mjvCamera``: a look-at point, a distance, an azimuth
and an elevation, in W = North-West-Up) with the model's vertical field of view:

- ``chase``: follows the vehicle from behind, above and to one side, looking roughly along
  its heading;
- ``side``: fixed, beside the roof, looking along the eave (+y_R) at the middle of the nail
  row: the approach to the roof and the climb show as motion across the picture;
- ``tool``: a close side view of the tooltip (the slide, the nails going in, the force);
- ``all``: the three tiled (:mod:`aeroroof.replay.frames`).

:func:`camera_extrinsics` gives a camera's position and axes in W (to project points into the
picture: a pinhole with the model's ``vis.global_.fovy`` and square pixels).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from aeroroof.replay.options import CameraName
from aeroroof.replay.track import ReplayPose, ReplayTrack
from aeroroof.sim.frames import mj_from_ned

__all__ = [
    "CameraName",
    "CameraView",
    "camera_extrinsics",
    "camera_view",
]


SINGLE_CAMERAS = (CameraName.CHASE, CameraName.SIDE, CameraName.TOOL)
#: Chase: distance (m), elevation (deg, negative = looking down) and azimuth off the heading
#: (deg, to the left): a three-quarter view from behind shows the roof's slope and the tool.
CHASE_DISTANCE_M = 2.6
CHASE_ELEVATION_DEG = -15.0
CHASE_AZIMUTH_OFFSET_DEG = 35.0
#: Side: distance (m) from the middle of the nail row, elevation (deg), and the look-at point
#: lifted this far above the deck's surface (m, toward the flight).
SIDE_DISTANCE_M = 4.0
SIDE_ELEVATION_DEG = -8.0
SIDE_LIFT_M = 0.6
#: Tool close-up: distance (m) and elevation (deg).
TOOL_DISTANCE_M = 0.9
TOOL_ELEVATION_DEG = -10.0


@dataclass(frozen=True)
class CameraView:
    """A free camera: look-at point in W (m), distance (m), azimuth and elevation (deg)."""

    lookat_W: np.ndarray
    distance_m: float
    azimuth_deg: float
    elevation_deg: float


def _heading_deg_W(yaw_G: float) -> float:
    """Azimuth in W (from x_W = north, counter-clockwise about up) of NED yaw ``yaw_G``."""
    return -math.degrees(yaw_G)


def camera_view(
    name: CameraName, pose: ReplayPose, track: ReplayTrack, tip_W: np.ndarray
) -> CameraView:
    """Place camera ``name`` for ``pose``.

    Parameters
    ----------
    name : CameraName
        A single camera (not ``all``).
    pose : ReplayPose
        The recorded pose.
    track : ReplayTrack
        The flight (roof pose, nail row).
    tip_W : ndarray, shape (3,)
        The tooltip's position in W (m) at ``pose``.
    """
    roof = track.mission.roof
    if name is CameraName.CHASE:
        yaw = math.atan2(pose.R_V2G[1, 0], pose.R_V2G[0, 0])
        return CameraView(
            mj_from_ned(pose.p_G),
            CHASE_DISTANCE_M,
            _heading_deg_W(yaw) + CHASE_AZIMUTH_OFFSET_DEG,
            CHASE_ELEVATION_DEG,
        )
    # side views look along +y_R: the eave's direction in W
    T = roof.T_R2G()
    y_W = mj_from_ned(T.R @ np.array([0.0, 1.0, 0.0]))
    az = math.degrees(math.atan2(y_W[1], y_W[0]))
    if name is CameraName.TOOL:
        return CameraView(np.asarray(tip_W, float), TOOL_DISTANCE_M, az, TOOL_ELEVATION_DEG)
    if name is CameraName.SIDE:
        p_R = track.mission.shingle.nail_points_R()
        mid_R = p_R.mean(axis=0) - [0.0, 0.0, SIDE_LIFT_M]
        return CameraView(mj_from_ned(T @ mid_R), SIDE_DISTANCE_M, az, SIDE_ELEVATION_DEG)
    raise ValueError(f"camera_view: {name!r} is not a single camera ({SINGLE_CAMERAS})")


def camera_extrinsics(view: CameraView) -> tuple[np.ndarray, np.ndarray]:
    """Position and axes of a free camera in W, as MuJoCo places it (``mjv_updateCamera``).

    Returns
    -------
    pos_W : ndarray, shape (3,)
        Camera position (m).
    R_C2W : ndarray, shape (3, 3)
        Columns: the camera's right, up and backward (-forward) axes in W (OpenGL's camera).
    """
    az, el = math.radians(view.azimuth_deg), math.radians(view.elevation_deg)
    fwd = np.array([math.cos(el) * math.cos(az), math.cos(el) * math.sin(az), math.sin(el)])
    up = np.array([-math.sin(el) * math.cos(az), -math.sin(el) * math.sin(az), math.cos(el)])
    right = np.cross(fwd, up)
    pos = np.asarray(view.lookat_W, float) - view.distance_m * fwd
    return pos, np.column_stack([right, up, -fwd])
