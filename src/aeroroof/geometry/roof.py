"""The roof frame R and the nail points on a shingle, from plain numbers.

Nothing here knows the mission file: the config models pass their fields
(:meth:`aeroroof.config.models.RoofConfig.T_R2G`,
:meth:`aeroroof.config.models.ShingleConfig.nail_points_R`). Lengths are metres, angles
radians; R has its origin at the deck's lower-left corner, x_R up the slope, y_R along the
eave and z_R into the roof.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from numpy.typing import ArrayLike

from aeroroof.geometry.rotations import matrix_from_euler_zyx
from aeroroof.geometry.transforms import Transform

__all__ = [
    "FOUR_NAIL_OFFSETS_M",
    "R_R2G_from_roof",
    "T_R2G_from_roof",
    "cutout_y_R",
    "nail_points_R",
    "six_nail_offsets_m",
    "surface_points_R",
]

FOUR_NAIL_OFFSETS_M = (0.0,)
"""Cutout offsets of the four-nail pattern: one nail in line with each cutout (m)."""


def six_nail_offsets_m(offset_m: float) -> tuple[float, float]:
    """Cutout offsets of the six-nail pattern: a nail ``offset_m`` (m) either side of a cutout.

    Parameters
    ----------
    offset_m : float
        Distance along y_R from the cutout centre to each of its two nails (m).

    Returns
    -------
    tuple of float
        ``(-offset_m, offset_m)``, for :func:`nail_points_R`.
    """
    return (-offset_m, offset_m)


def R_R2G_from_roof(yaw: float, slope: float, roll: float) -> np.ndarray:
    """Rotation of the roof frame, ``R_R2G = Rz(psi_R) Ry(alpha) Rx(phi_R)``.

    Parameters
    ----------
    yaw : float
        Roof yaw psi_R (rad).
    slope : float
        Roof slope alpha = theta_R (rad).
    roll : float
        Roof roll phi_R (rad).

    Returns
    -------
    ndarray, shape (3, 3)
        ``R_R2G``, mapping vectors in R to G.
    """
    return matrix_from_euler_zyx(yaw, slope, roll)


def T_R2G_from_roof(corner_G: ArrayLike, yaw: float, slope: float, roll: float) -> Transform:
    """Transform from the roof frame R to G.

    Parameters
    ----------
    corner_G : array_like, shape (3,)
        The deck's lower-left corner (R's origin) in G, NED (m).
    yaw, slope, roll : float
        Roof yaw psi_R, slope alpha and roll phi_R (rad), as in :func:`R_R2G_from_roof`.

    Returns
    -------
    Transform
        ``T_R2G``: ``T_R2G @ p_R`` gives ``p_G``.
    """
    return Transform(R_R2G_from_roof(yaw, slope, roll), np.asarray(corner_G, dtype=float))


def cutout_y_R(y0_m: float, length_m: float, tabs: int) -> list[float]:
    """y_R of the cutout centres of a strip shingle with ``tabs`` equal tabs (m).

    Parameters
    ----------
    y0_m : float
        y_R of the shingle's left end (m).
    length_m : float
        Shingle length along y_R (m).
    tabs : int
        Number of tabs; there are ``tabs - 1`` cutouts.

    Returns
    -------
    list of float
        The ``tabs - 1`` cutout centres, increasing (m).
    """
    tab = length_m / tabs
    return [y0_m + tab * k for k in range(1, tabs)]


def nail_points_R(
    origin_R_m: Sequence[float],
    length_m: float,
    exposure_m: float,
    tabs: int,
    end_offset_m: float,
    nail_above_cutouts_m: float,
    cutout_offsets_m: Sequence[float] = FOUR_NAIL_OFFSETS_M,
) -> np.ndarray:
    """Nail points ``r_n,i^R`` of a strip shingle on the roof surface (z_R = 0).

    All nails lie on the nail line ``nail_above_cutouts_m`` above the top of the cutouts
    (``x_R = origin_R_m[0] + exposure_m + nail_above_cutouts_m``): one ``end_offset_m`` from
    each end and, at each cutout, one nail per entry of ``cutout_offsets_m`` (offset along
    y_R from the cutout centre). Nails are ordered along +y_R, starting at the left end (the
    end next to the previous shingle).

    Parameters
    ----------
    origin_R_m : sequence of float, shape (2,)
        Butt-left corner of the shingle, ``(x_R, y_R)`` (m).
    length_m : float
        Shingle length along y_R (m).
    exposure_m : float
        Exposure = cutout depth, from the butt to the shingle line (m).
    tabs : int
        Number of tabs (``tabs - 1`` cutouts).
    end_offset_m : float
        Distance of the end nails from each end (m).
    nail_above_cutouts_m : float
        Nail line above the top of the cutouts (m).
    cutout_offsets_m : sequence of float, optional
        Increasing offsets of the nails at a cutout (m): :data:`FOUR_NAIL_OFFSETS_M` (default)
        or :func:`six_nail_offsets_m`.

    Returns
    -------
    ndarray, shape (N, 3)
        Nail points in R (m), ``N = 2 + (tabs - 1) * len(cutout_offsets_m)``.
    """
    x0, y0 = float(origin_R_m[0]), float(origin_R_m[1])
    x = x0 + exposure_m + nail_above_cutouts_m
    ys = [y0 + end_offset_m]
    for yc in cutout_y_R(y0, length_m, tabs):
        ys += [yc + d for d in cutout_offsets_m]
    ys.append(y0 + length_m - end_offset_m)
    return np.array([[x, y, 0.0] for y in ys])


def surface_points_R(points_xy_R_m: Sequence[Sequence[float]]) -> np.ndarray:
    """Points on the roof surface (z_R = 0) from their ``(x_R, y_R)`` (m).

    Parameters
    ----------
    points_xy_R_m : sequence of (x_R, y_R)
        N points in R (m).

    Returns
    -------
    ndarray, shape (N, 3)
        The points with z_R = 0 (m).
    """
    return np.array([[p[0], p[1], 0.0] for p in points_xy_R_m])
