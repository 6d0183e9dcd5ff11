"""Pure fault measures the executive compares against its limits.

All vectors are in G, NED; positions in m, velocities in m/s.
"""

from __future__ import annotations

import numpy as np

from aeroroof.geometry.rotations import matrix_from_euler_zyx
from aeroroof.interfaces import Setpoint, VehicleState

__all__ = ["in_plane", "tip_estimate_G", "tracking_error"]


def in_plane(d_G: np.ndarray, n_G: np.ndarray) -> np.ndarray:
    """Project a vector onto a plane.

    Parameters
    ----------
    d_G : ndarray, shape (3,)
        The vector, in G (any unit).
    n_G : ndarray, shape (3,)
        Unit normal of the plane, in G.

    Returns
    -------
    ndarray, shape (3,)
        The part of ``d_G`` in the plane (unit of ``d_G``).
    """
    d, n = np.asarray(d_G, float), np.asarray(n_G, float)
    return d - float(d @ n) * n


def tracking_error(
    sp: Setpoint, est: VehicleState, roof_normal_G: np.ndarray | None = None
) -> tuple[float, float]:
    """Position and velocity error norms between setpoint and estimate.

    Parameters
    ----------
    sp : Setpoint
        The setpoint flown.
    est : VehicleState
        The autopilot's estimate.
    roof_normal_G : ndarray, shape (3,), optional
        Unit roof normal in G. With it only the components in the roof plane count: near
        the roof the error along the normal is the intended pressing offset or the contact
        stopping the vehicle, not a disturbance.

    Returns
    -------
    e_p, e_v : float
        Position error (m) and velocity error (m/s).
    """
    ep = np.asarray(sp.p_G, float) - np.asarray(est.p_G, float)
    ev = np.asarray(sp.v_G, float) - np.asarray(est.v_G, float)
    if roof_normal_G is not None:
        ep, ev = in_plane(ep, roof_normal_G), in_plane(ev, roof_normal_G)
    return float(np.linalg.norm(ep)), float(np.linalg.norm(ev))


def tip_estimate_G(est: VehicleState, p_tip_V: np.ndarray) -> np.ndarray:
    """Tooltip position from the estimated pose: ``p_G + R_V2G(euler) p_tip_V``.

    This is the pose estimate carried to the tip through the tool geometry, not a tip sensor:
    rotating about the pressed tip does not move it, translating the vehicle does.

    Parameters
    ----------
    est : VehicleState
        Estimated pose (position in G, ZYX Euler angles).
    p_tip_V : ndarray, shape (3,)
        Tooltip in the vehicle frame V (m).

    Returns
    -------
    ndarray, shape (3,)
        Estimated tooltip position in G, NED (m).
    """
    yaw, pitch, roll = (float(a) for a in est.euler)
    return np.asarray(est.p_G, float) + matrix_from_euler_zyx(yaw, pitch, roll) @ np.asarray(
        p_tip_V, float
    )
