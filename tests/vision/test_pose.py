"""PnP with refinement on synthetic projections: exact pose, and a covariance that fits."""

import numpy as np
import pytest

cv2 = pytest.importorskip("cv2")

from aeroroof.geometry.rotations import matrix_from_euler_zyx  # noqa: E402
from aeroroof.vision.camera import CameraConfig, project_points  # noqa: E402
from aeroroof.vision.pose import solve_pose  # noqa: E402
from aeroroof.vision.shingle import shingle_model  # noqa: E402


def _truth():
    R = matrix_from_euler_zyx(0.1, -0.15, 0.2)
    t = np.array([-0.4, 0.12, 1.0])
    return R, t


def test_pnp_recovers_the_pose_of_exact_corners(mission30):
    sm = shingle_model(mission30.shingle)
    cam = CameraConfig()
    R, t = _truth()
    uv = project_points(cam, (R @ sm.outline_S.T).T + t)
    res = solve_pose(sm.outline_S, uv, cam.K(), cam.dist())
    assert res is not None
    np.testing.assert_allclose(res.R_M2C, R, atol=1e-6)
    np.testing.assert_allclose(res.t_M2C, t, atol=1e-6)
    assert res.rms_px < 1e-4  # px: the LM stops there


def test_covariance_matches_the_scatter_of_noisy_fits(mission30):
    sm = shingle_model(mission30.shingle)
    cam = CameraConfig()
    R, t = _truth()
    uv = project_points(cam, (R @ sm.outline_S.T).T + t)
    rng = np.random.default_rng(11)
    sigma_px = 0.5
    ts, sig = [], []
    for _ in range(150):
        res = solve_pose(sm.outline_S, uv + rng.normal(0, sigma_px, uv.shape), cam.K(), cam.dist())
        assert res is not None
        ts.append(res.t_M2C)
        sig.append(res.sigma_t_m())
    scatter = np.std(ts, axis=0)
    # the covariance uses the residuals' own estimate of the noise: within 35 % of the scatter
    np.testing.assert_allclose(np.median(sig, axis=0), scatter, rtol=0.35)
