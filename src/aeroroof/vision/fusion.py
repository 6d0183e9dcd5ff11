"""Fusion for the task, not the map: nail points relative to the vehicle from a camera fix.

A fix is the shingle's pose in the camera, ``p_C = R_S2C p_S + t_S2C`` with the covariance
of ``(rvec, tvec)`` (:class:`aeroroof.vision.pose.PnPResult`). The nail points (in S) are
carried into V through the camera's mount (``p_V = R_C2V p_C + m_V``) and into G through the
vehicle's ESTIMATED pose at the exposure (``p_G = p_est_G + R_V2G_est p_V``): where the nail
is in the frame the autopilot flies in, whatever that frame's error against the roof
(a GNSS bias cancels: the vehicle is off by it, and so is the nail point seen from it).

Covariances are carried to first order: ``Sigma_C = J Sigma_(rvec, tvec) J^T`` with
``J = [d p_C / d rvec, I]`` (the rvec part by central differences of Rodrigues' formula),
then rotated, ``Sigma_V = R_C2V Sigma_C R_C2V^T`` and ``Sigma_G = R_V2G Sigma_V R_V2G^T``
(the estimate's own attitude error is not added: it enters the measurement as the
simulator makes it).

:class:`AimFilter` fuses the fixes of one nail into the aim offset ``p_nail_G(seen) -
p_nail_G(planned)``: a Kalman filter on a 3-vector random walk (``drift_m_rt_s``), gated
against outliers.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["AimFilter", "attitude_cov", "nail_points_C", "nail_points_G", "nail_points_V"]

#: Step of the central differences in rvec (rad).
RVEC_STEP_RAD = 1e-6


def _rodrigues(rvec: np.ndarray) -> np.ndarray:
    """Rotation matrix of the rotation vector ``rvec`` (rad), shape (3, 3)."""
    theta = float(np.linalg.norm(rvec))
    if theta < 1e-12:
        return np.eye(3)
    k = rvec / theta
    K = np.array([[0.0, -k[2], k[1]], [k[2], 0.0, -k[0]], [-k[1], k[0], 0.0]])
    return np.eye(3) + np.sin(theta) * K + (1.0 - np.cos(theta)) * K @ K


def _rvec(R: np.ndarray) -> np.ndarray:
    """Rotation vector of ``R`` (rad), shape (3,); angles below pi."""
    c = np.clip((np.trace(R) - 1.0) / 2.0, -1.0, 1.0)
    theta = float(np.arccos(c))
    if theta < 1e-12:
        return np.zeros(3)
    w = np.array([R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]])
    return w * theta / (2.0 * np.sin(theta))


def nail_points_C(
    R_S2C: np.ndarray, t_S2C: np.ndarray, cov: np.ndarray, p_S: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Nail points in C and their covariances.

    Parameters
    ----------
    R_S2C, t_S2C : ndarray, shapes (3, 3), (3,)
        The shingle's pose in C (m).
    cov : ndarray, shape (6, 6)
        Covariance of (rvec (rad), tvec (m)).
    p_S : ndarray, shape (N, 3)
        Nail points in S (m).

    Returns
    -------
    p_C : ndarray, shape (N, 3)
        In C (m).
    cov_C : ndarray, shape (N, 3, 3)
        Their covariances (m^2).
    """
    p_S = np.asarray(p_S, float).reshape(-1, 3)
    r0 = _rvec(np.asarray(R_S2C, float))
    p_C = p_S @ np.asarray(R_S2C, float).T + np.asarray(t_S2C, float)
    J_r = np.zeros((len(p_S), 3, 3))
    for j in range(3):
        d = np.zeros(3)
        d[j] = RVEC_STEP_RAD
        hi = p_S @ _rodrigues(r0 + d).T
        lo = p_S @ _rodrigues(r0 - d).T
        J_r[:, :, j] = (hi - lo) / (2 * RVEC_STEP_RAD)
    J = np.concatenate([J_r, np.broadcast_to(np.eye(3), (len(p_S), 3, 3))], axis=2)
    cov_C = J @ np.asarray(cov, float) @ np.transpose(J, (0, 2, 1))
    return p_C, cov_C


def nail_points_V(
    p_C: np.ndarray, cov_C: np.ndarray, R_C2V: np.ndarray, mount_V: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Points and covariances from C to V through the camera mount.

    Parameters
    ----------
    p_C : ndarray, shape (N, 3)
    cov_C : ndarray, shape (N, 3, 3)
    R_C2V : ndarray, shape (3, 3)
        Camera axes in V.
    mount_V : ndarray, shape (3,)
        Camera centre in V (m).

    Returns
    -------
    p_V : ndarray, shape (N, 3)
    cov_V : ndarray, shape (N, 3, 3)
    """
    R = np.asarray(R_C2V, float)
    return p_C @ R.T + np.asarray(mount_V, float), R @ cov_C @ R.T


def nail_points_G(
    p_V: np.ndarray, cov_V: np.ndarray, p_est_G: np.ndarray, R_V2G_est: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Points and covariances from V to G through the vehicle's estimated pose.

    Parameters
    ----------
    p_V : ndarray, shape (N, 3)
    cov_V : ndarray, shape (N, 3, 3)
    p_est_G : ndarray, shape (3,)
        Estimated vehicle position at the exposure (m).
    R_V2G_est : ndarray, shape (3, 3)
        Estimated attitude at the exposure.

    Returns
    -------
    p_G : ndarray, shape (N, 3)
    cov_G : ndarray, shape (N, 3, 3)
    """
    R = np.asarray(R_V2G_est, float)
    return p_V @ R.T + np.asarray(p_est_G, float), R @ cov_V @ R.T


def attitude_cov(lever: np.ndarray, sigma_rad: float) -> np.ndarray:
    """Covariance (m^2, (3, 3)) of ``dtheta x lever`` for an isotropic attitude error.

    With ``dtheta ~ N(0, sigma^2 I)``, ``dtheta x l = -[l]x dtheta`` has covariance
    ``sigma^2 [l]x [l]x^T = sigma^2 (|l|^2 I - l l^T)``: nothing along the lever.

    Parameters
    ----------
    lever : ndarray, shape (3,)
        Lever arm (m).
    sigma_rad : float
        1 sigma per axis (rad).
    """
    lev = np.asarray(lever, float)
    return sigma_rad**2 * (float(lev @ lev) * np.eye(3) - np.outer(lev, lev))


@dataclass
class AimFilter:
    """The aim offset of one nail (G, m): seen minus planned nail point, fused over fixes.

    Parameters
    ----------
    drift_m_rt_s : float
        Random-walk process noise (m/sqrt(s)).
    gate_m : float
        A measurement farther than this from the estimate (after the first) is rejected (m).

    Attributes
    ----------
    x, P : ndarray or None, shapes (3,), (3, 3)
        The offset (m) and its covariance (m^2); None before the first fix.
    t : float
        Time of the last update (s).
    seeded : bool
        Started from another nail's estimate.
    updates : int
        Fixes fused.
    """

    drift_m_rt_s: float
    gate_m: float
    x: np.ndarray | None = None
    P: np.ndarray | None = None
    t: float = float("nan")
    seeded: bool = False
    updates: int = 0

    def seed_from(self, other: AimFilter, inflate_m: float) -> None:
        """Start from another nail's estimate with ``inflate_m`` (1 sigma, m) added."""
        if other.x is None or other.P is None:
            return
        self.x = other.x.copy()
        self.P = other.P + inflate_m**2 * np.eye(3)
        self.t = other.t
        self.seeded = True

    def update(self, t: float, z: np.ndarray, R: np.ndarray) -> bool:
        """Fuse measurement ``z`` (3,) of covariance ``R`` (3, 3) taken at ``t``; False if gated."""
        z = np.asarray(z, float)
        if self.x is None or self.P is None:
            self.x, self.P, self.t = z.copy(), np.asarray(R, float).copy(), float(t)
            self.updates = 1
            return True
        dt = max(float(t) - self.t, 0.0)
        P = self.P + (self.drift_m_rt_s**2 * dt) * np.eye(3)
        innov = z - self.x
        if self.updates > 0 and float(np.linalg.norm(innov)) > self.gate_m:
            return False
        S = P + R
        K = P @ np.linalg.inv(S)
        self.x = self.x + K @ innov
        self.P = (np.eye(3) - K) @ P
        self.t = float(t)
        self.updates += 1
        return True
