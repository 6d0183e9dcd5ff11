"""The target shingle as the detector sees it: its outline, cutouts and sealant strip in S.

S is the shingle's frame: origin at its butt-left corner on its top surface, axes those of R
(x up the slope, y along the eave, z into the roof). Every point here is in S (m, z = 0).
The outline runs along the butt from the left end, in and out of each cutout (cutouts
``cutout_width_m`` wide and ``exposure_m`` deep, from the butt to the shingle line), up the
right end, and back along the top: ``4 + 4 (tabs - 1)`` vertices.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from aeroroof.config.models import ShingleConfig

__all__ = [
    "SEALANT_HALF_THICKNESS_M",
    "SEALANT_RGBA",
    "SEALANT_WIDTH_M",
    "SHINGLE_THICKNESS_M",
    "ShingleModel",
    "shingle_model",
]

#: Thickness of an asphalt strip shingle (m), as the replay draws it.
SHINGLE_THICKNESS_M = 0.003
#: Width of the factory sealant strip up the slope (m): about 1/2 in (assumed).
SEALANT_WIDTH_M = 0.0127
#: The sealant strip's colour (RGBA: near black, drawn glossy) and half thickness (m).
SEALANT_RGBA = (0.04, 0.04, 0.045, 1.0)
SEALANT_HALF_THICKNESS_M = 0.0002


@dataclass(frozen=True)
class ShingleModel:
    """Model points of one shingle in S.

    Attributes
    ----------
    outline_S : ndarray, shape (4 + 4 (tabs - 1), 3)
        Outline vertices in order (module doc).
    corners_S : ndarray, shape (4, 3)
        Butt-left, butt-right, top-right, top-left corners.
    cutouts_S : ndarray, shape (tabs - 1, 4, 3)
        Each cutout's butt-left, top-left, top-right, butt-right corners.
    sealant_x_m : tuple of float
        Lower and upper edge of the sealant strip (x_S, m).
    centre_S : ndarray, shape (3,)
        The middle of the nail line: where the pose error is measured.
    origin_R : ndarray, shape (3,)
        S's origin in R (m).
    """

    outline_S: np.ndarray
    corners_S: np.ndarray
    cutouts_S: np.ndarray
    sealant_x_m: tuple[float, float]
    centre_S: np.ndarray
    origin_R: np.ndarray


def shingle_model(s: ShingleConfig) -> ShingleModel:
    """Model points of the shingle ``s`` (module doc)."""
    x0, y0 = s.origin_R_m
    H, L, e, w = s.height_m, s.length_m, s.exposure_m, s.cutout_width_m / 2
    cut_y = [yc - y0 for yc in s.cutout_y_m()]
    outline = [(0.0, 0.0)]
    cutouts = []
    for yc in cut_y:
        outline += [(0.0, yc - w), (e, yc - w), (e, yc + w), (0.0, yc + w)]
        cutouts.append([(0.0, yc - w), (e, yc - w), (e, yc + w), (0.0, yc + w)])
    outline += [(0.0, L), (H, L), (H, 0.0)]

    def lift(pts: list) -> np.ndarray:
        a = np.asarray(pts, float)
        return np.concatenate([a, np.zeros((*a.shape[:-1], 1))], axis=-1)

    nails = s.nail_points_R()
    centre = np.array([nails[:, 0].mean() - x0, nails[:, 1].mean() - y0, 0.0])
    tar = s.tar_line_x_m - x0
    return ShingleModel(
        outline_S=lift(outline),
        corners_S=lift([(0.0, 0.0), (0.0, L), (H, L), (H, 0.0)]),
        cutouts_S=lift(cutouts).reshape(len(cut_y), 4, 3),
        sealant_x_m=(tar, tar + SEALANT_WIDTH_M),
        centre_S=centre,
        origin_R=np.array([x0, y0, -SHINGLE_THICKNESS_M]),
    )
