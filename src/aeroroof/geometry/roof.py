"""The roof frame R and the nail points on a shingle."""

from __future__ import annotations

import numpy as np

from aeroroof.config.models import NailPattern, RoofConfig, ShingleConfig
from aeroroof.geometry.rotations import matrix_from_euler_zyx
from aeroroof.geometry.transforms import Transform

__all__ = ["R_R2G_from_roof", "T_R2G_from_roof", "nail_points_G", "nail_points_R"]


def R_R2G_from_roof(roof: RoofConfig) -> np.ndarray:
    """Rotation of the roof frame, ``R_R2G = Rz(psi_R) Ry(alpha) Rx(phi_R)``, shape (3, 3)."""
    return matrix_from_euler_zyx(roof.psi, roof.alpha, roof.phi)


def T_R2G_from_roof(roof: RoofConfig) -> Transform:
    """Transform from the roof frame R (origin at the deck's lower-left corner) to G."""
    return Transform(R_R2G_from_roof(roof), np.asarray(roof.corner_G_m, dtype=float))


def nail_points_R(shingle: ShingleConfig) -> np.ndarray:
    """Nail points ``r_n,i^R`` on the roof surface (z_R = 0), shape (N, 3), metres.

    Four-nail: one nail ``end_offset_m`` from each end and one in line with each cutout, all on
    the nail line ``nail_above_cutouts_m`` above the top of the cutouts. Six-nail: the end nails
    plus one nail ``six_nail_cutout_offset_m`` either side of each cutout. Nails are ordered
    along +y_R, starting at the left end (the end next to the previous shingle).
    """
    if shingle.nail_pattern is NailPattern.EXPLICIT:
        pts = np.array([[p[0], p[1], 0.0] for p in shingle.nail_points_R_m or []])
        return pts
    x = shingle.shingle_line_x_m + shingle.nail_above_cutouts_m
    y0 = shingle.origin_R_m[1]
    ys = [y0 + shingle.end_offset_m]
    for yc in shingle.cutout_y_m():
        if shingle.nail_pattern is NailPattern.FOUR_NAIL:
            ys.append(yc)
        else:
            ys += [yc - shingle.six_nail_cutout_offset_m, yc + shingle.six_nail_cutout_offset_m]
    ys.append(y0 + shingle.length_m - shingle.end_offset_m)
    return np.array([[x, y, 0.0] for y in ys])


def nail_points_G(shingle: ShingleConfig, roof: RoofConfig) -> np.ndarray:
    """Nail points in the ground frame, ``r_n,i^G = R_R2G r_n,i^R + t_R2G``, shape (N, 3)."""
    return T_R2G_from_roof(roof) @ nail_points_R(shingle)
