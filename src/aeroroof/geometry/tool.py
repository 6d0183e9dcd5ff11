"""Tooltip geometry and the vehicle position for nailing (paper section 'System Model')."""

from __future__ import annotations

import math

import numpy as np

__all__ = [
    "nailing_velocity",
    "tool_axis_in_vehicle",
    "tooltip_in_vehicle",
    "vehicle_position_for_nailing",
]


def tooltip_in_vehicle(w: float, l: float, h: float, delta: float) -> np.ndarray:
    """Tooltip position ``r_t^V`` in the vehicle frame V (m), shape (3,).

    ``r_t^V = [w cos(delta) + l sin(delta), 0, h - w sin(delta) + l cos(delta)]``: the mount
    pivot is ``h`` below the rotor plane, the tool is turned by the mount angle ``delta``
    (rad) about y_V, ``l`` is the offset along the tool axis and ``w`` across it.
    """
    c, s = math.cos(delta), math.sin(delta)
    return np.array([w * c + l * s, 0.0, h - w * s + l * c])


def tool_axis_in_vehicle(delta: float) -> np.ndarray:
    """Compute the unit vector of the tool axis (pointing out of the tip) in V.

    The axis is the direction of ``l`` in :func:`tooltip_in_vehicle`: ``[sin d, 0, cos d]``.

    Parameters
    ----------
    delta : float
        Mount angle of the tool about the vehicle y axis (rad).

    Returns
    -------
    ndarray, shape (3,)
        The axis in V (FRD), unit length.
    """
    return np.array([math.sin(delta), 0.0, math.cos(delta)])


def vehicle_position_for_nailing(
    p_nail_G: np.ndarray, R_V2G: np.ndarray, p_tip_V: np.ndarray
) -> np.ndarray:
    """Vehicle position that puts the tooltip on a point, shape (3,) or (n, 3) (m).

    ``t_V^G = R_R^G r_n^R + t_R^G - R_V^G r_t^V``, with ``p_nail_G = R_R^G r_n^R + t_R^G``
    already in G (shape (3,) or (n, 3)), ``R_V2G`` (3, 3) the vehicle attitude and
    ``p_tip_V`` (3,) the tooltip in V.
    """
    return np.asarray(p_nail_G, dtype=float) - R_V2G @ np.asarray(p_tip_V, dtype=float)


def nailing_velocity(k: float, m: float, c: float) -> float:
    """Approach speed that compresses the tooltip spring fully, ``v1 = sqrt(k/m) c`` (m/s).

    Energy balance ``m v1^2 / 2 = k c^2 / 2`` with spring constant ``k`` (N/m), total mass
    ``m`` (kg) and travel ``c`` (m). The paper's Table I gives 13.6 cm/s.
    """
    if k <= 0 or m <= 0 or c < 0:
        raise ValueError(f"need k > 0, m > 0, c >= 0; got k={k}, m={m}, c={c}")
    return math.sqrt(k / m) * c
