"""Pose from points: PnP with Levenberg-Marquardt refinement and a covariance.

:func:`solve_pose` runs ``cv2.solvePnP`` (IPPE for planar model points, else iterative),
refines with ``cv2.solvePnPRefineLM`` and takes the covariance of ``(rvec, tvec)`` from the
Jacobian of the reprojection (``cv2.projectPoints``): ``sigma^2 (J^T J)^-1`` with ``sigma``
the pixel noise, estimated from the residuals (floored at :data:`PIXEL_SIGMA_FLOOR_PX`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["PIXEL_SIGMA_FLOOR_PX", "PnPResult", "solve_pose"]

#: Lowest pixel noise assumed for the covariance (px): a quarter pixel.
PIXEL_SIGMA_FLOOR_PX = 0.25


@dataclass(frozen=True)
class PnPResult:
    """A pose of the model in C and its uncertainty.

    Attributes
    ----------
    R_M2C : ndarray, shape (3, 3)
        Model axes in C.
    t_M2C : ndarray, shape (3,)
        Model origin in C (m).
    cov : ndarray, shape (6, 6)
        Covariance of (rvec (rad), tvec (m)).
    rms_px : float
        Reprojection error, root mean square (px).
    """

    R_M2C: np.ndarray
    t_M2C: np.ndarray
    cov: np.ndarray
    rms_px: float

    def sigma_t_m(self) -> np.ndarray:
        """Return the standard deviation of the translation (m), shape (3,)."""
        return np.sqrt(np.clip(np.diag(self.cov)[3:], 0.0, None))


def solve_pose(
    p_M: np.ndarray, uv: np.ndarray, K: np.ndarray, dist: np.ndarray
) -> PnPResult | None:
    """Solve the pose of model points ``p_M`` seen at pixels ``uv``; None when PnP fails.

    Parameters
    ----------
    p_M : ndarray, shape (N, 3)
        Model points (m), N >= 4.
    uv : ndarray, shape (N, 2)
        Their pixels (distorted image).
    K, dist : ndarray, shapes (3, 3), (5,)
        Intrinsics.
    """
    import cv2

    obj = np.ascontiguousarray(p_M, np.float64).reshape(-1, 1, 3)
    img = np.ascontiguousarray(uv, np.float64).reshape(-1, 1, 2)
    planar = bool(np.ptp(obj[:, 0, 2]) < 1e-9)
    flag = cv2.SOLVEPNP_IPPE if planar else cv2.SOLVEPNP_ITERATIVE
    ok, rvec, tvec = cv2.solvePnP(obj, img, K, dist, flags=flag)
    if not ok:
        return None
    rvec, tvec = cv2.solvePnPRefineLM(obj, img, K, dist, rvec, tvec)
    proj, jac = cv2.projectPoints(obj, rvec, tvec, K, dist)
    res = (proj - img).reshape(-1)
    n = obj.shape[0]
    rms = float(np.sqrt(np.mean(res**2) * 2))
    dof = max(2 * n - 6, 1)
    sigma2 = max(float(res @ res) / dof, PIXEL_SIGMA_FLOOR_PX**2)
    J = jac[:, :6]
    try:
        cov = sigma2 * np.linalg.inv(J.T @ J)
    except np.linalg.LinAlgError:
        return None
    R, _ = cv2.Rodrigues(rvec)
    return PnPResult(np.asarray(R, float), tvec.reshape(3).astype(float), cov, rms)
