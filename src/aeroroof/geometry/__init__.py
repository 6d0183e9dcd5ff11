"""Frames, rotations, the roof, nail points and the tool."""

from aeroroof.geometry.roof import (
    FOUR_NAIL_OFFSETS_M,
    R_R2G_from_roof,
    T_R2G_from_roof,
    cutout_y_R,
    nail_points_R,
    six_nail_offsets_m,
    surface_points_R,
)
from aeroroof.geometry.rotations import (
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
from aeroroof.geometry.tool import (
    nailing_velocity,
    tool_axis_in_vehicle,
    tooltip_in_vehicle,
    vehicle_position_for_nailing,
)
from aeroroof.geometry.transforms import Transform

__all__ = [
    "FOUR_NAIL_OFFSETS_M",
    "R_R2G_from_roof",
    "T_R2G_from_roof",
    "Transform",
    "cutout_y_R",
    "euler_zyx_from_matrix",
    "euler_zyx_from_quat",
    "matrix_from_euler_zyx",
    "matrix_from_quat",
    "nail_points_R",
    "nailing_velocity",
    "quat_from_euler_zyx",
    "quat_from_matrix",
    "quat_wxyz_from_xyzw",
    "quat_xyzw_from_wxyz",
    "rot_x",
    "rot_y",
    "rot_z",
    "six_nail_offsets_m",
    "surface_points_R",
    "tool_axis_in_vehicle",
    "tooltip_in_vehicle",
    "vehicle_position_for_nailing",
]
