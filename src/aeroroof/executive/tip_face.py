"""Whether the estimated tooltip is on the believed deck's face at the nail: the relay's last gate.

A switch closed against something that is not the deck face at the nail (the deck's lower
edge after a gust pushed the tip there, issue 12's reliability campaign: 2.4 cm below the
deck plane) must not fire. The interlock therefore also asks that the estimated tip (the pose
estimate carried through the tool geometry, :func:`aeroroof.executive.monitors.tip_estimate_G`)
be on the believed deck's top face: in its plane within ``plane_tol_m``, inside its outline
shrunk by ``margin_m``, and within ``nail_tol_m`` of the nail point in the plane.

Frames: R = roof (x_R up the slope, y_R along the eave, z_R into the roof, 0 on the deck's
top face; the deck spans [0, L] x [0, W] in x_R, y_R).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["TipFace", "tip_on_face"]


@dataclass(frozen=True)
class TipFace:
    """The tolerances of :func:`tip_on_face`.

    Attributes
    ----------
    margin_m : float
        The outline is shrunk by this on every side (m), >= 0.
    plane_tol_m : float
        Largest distance of the tip from the deck plane, either side (m), > 0.
    nail_tol_m : float
        Largest in-plane distance of the tip from the nail point (m), > 0.
    """

    margin_m: float
    plane_tol_m: float
    nail_tol_m: float


def tip_on_face(
    tip_R: np.ndarray,
    nail_R: np.ndarray,
    length_m: float,
    width_m: float,
    tol: TipFace,
) -> bool:
    """Whether the tip is on the deck's top face near the nail point.

    Parameters
    ----------
    tip_R : ndarray, shape (3,)
        Estimated tip in R (m).
    nail_R : ndarray, shape (3,)
        Nail point in R (m) (its z_R is ignored: the nail is on the face).
    length_m, width_m : float
        Deck extent along x_R and y_R (m).
    tol
        Margin and tolerances.

    Returns
    -------
    bool
        True only if all three conditions hold; False for any NaN.
    """
    x, y, z = (float(v) for v in np.asarray(tip_R, float).reshape(3))
    m = tol.margin_m
    # Written so that a NaN fails every comparison, and so the check.
    inside = m <= x <= length_m - m and m <= y <= width_m - m
    in_plane = abs(z) <= tol.plane_tol_m
    d = float(np.hypot(x - float(nail_R[0]), y - float(nail_R[1])))
    return bool(inside and in_plane and d <= tol.nail_tol_m)
