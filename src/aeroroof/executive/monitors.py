"""Pure fault measures the executive compares against its limits.

All vectors are in G, NED; positions in m, velocities in m/s.
"""

from __future__ import annotations

import numpy as np

from aeroroof.geometry.rotations import matrix_from_euler_zyx
from aeroroof.interfaces import Setpoint, VehicleState

__all__ = ["in_plane", "tip_estimate_G", "tracking_error"]


def in_plane(d_G: np.ndarray, n_G: np.ndarray) -> np.ndarray:
    """The part of vector ``d_G`` (3,) in the plane with unit normal ``n_G`` (3,)."""
    d, n = np.asarray(d_G, float), np.asarray(n_G, float)
    return d - float(d @ n) * n


def tracking_error(
    sp: Setpoint, est: VehicleState, roof_normal_G: np.ndarray | None = None
) -> tuple[float, float]:
    """Position (m) and velocity (m/s) error norms between setpoint and estimate.

    With ``roof_normal_G`` (unit, (3,)) only the components in the roof plane count: near
    the roof the error along the normal is the intended pressing offset or the contact
    stopping the vehicle, not a disturbance.
    """
    ep = np.asarray(sp.p_G, float) - np.asarray(est.p_G, float)
    ev = np.asarray(sp.v_G, float) - np.asarray(est.v_G, float)
    if roof_normal_G is not None:
        ep, ev = in_plane(ep, roof_normal_G), in_plane(ev, roof_normal_G)
    return float(np.linalg.norm(ep)), float(np.linalg.norm(ev))


def tip_estimate_G(est: VehicleState, p_tip_V: np.ndarray) -> np.ndarray:
    """Tooltip position in G (m) from the estimated pose: ``p_G + R_V2G(euler) p_tip_V``.

    This is the pose estimate carried to the tip through the tool geometry, not a tip sensor:
    rotating about the pressed tip does not move it, translating the vehicle does.
    """
    yaw, pitch, roll = (float(a) for a in est.euler)
    return np.asarray(est.p_G, float) + matrix_from_euler_zyx(yaw, pitch, roll) @ np.asarray(
        p_tip_V, float
    )
