"""Fusion maths (issue 16, item 3) against independent references.

- a known shingle pose in C gives the nail points in V and G that the mission's geometry
  gives directly (frames chained by hand from the view's vehicle pose);
- the rendered, detected view at a known vehicle pose puts the nail points in V within a few
  millimetres of that reference;
- covariance propagation: the first-order covariance of a nail point matches the spread of
  Monte Carlo draws of (rvec, tvec) pushed through Rodrigues' formula; a rotation of the
  frames rotates the covariance (its eigenvalues stay);
- the attitude term has no spread along its lever, ``sigma |l|`` across it;
- the aim filter converges on a constant offset at the rate of 1/sqrt(n) and rejects an
  outlier.
"""

from __future__ import annotations

import numpy as np
import pytest

from aeroroof.vision.fusion import (
    AimFilter,
    attitude_cov,
    nail_points_C,
    nail_points_G,
    nail_points_V,
)


def _nails_S(mission):
    from aeroroof.vision.shingle import shingle_model

    return mission.shingle.nail_points_R() - shingle_model(mission.shingle).origin_R


def _rot(axis, angle):
    from scipy.spatial.transform import Rotation

    return Rotation.from_rotvec(np.asarray(axis, float) / np.linalg.norm(axis) * angle).as_matrix()


def test_known_pose_gives_the_nail_points_in_V_and_G(mission30, small_cam):
    from aeroroof.vision.views import view_pose

    view = view_pose(mission30, small_cam, 1.1, tilt_x_deg=7.0, tilt_y_deg=-4.0, roll_deg=3.0)
    p_S = _nails_S(mission30)
    p_C, cov_C = nail_points_C(view.R_S2C, view.t_S2C, 1e-6 * np.eye(6), p_S)
    p_V, _ = nail_points_V(p_C, cov_C, small_cam.R_C2V(), np.asarray(small_cam.mount_pos_V_m))
    p_G, _ = nail_points_G(p_V, cov_C, view.p_V_G, view.R_V2G)
    # reference: the nail points of the mission in G, and seen from the vehicle's pose
    ref_G = np.array([mission30.roof.T_R2G() @ p for p in mission30.shingle.nail_points_R()])
    ref_V = (ref_G - view.p_V_G) @ view.R_V2G
    assert np.allclose(p_G, ref_G, atol=1e-9)
    assert np.allclose(p_V, ref_V, atol=1e-9)


def test_detected_view_puts_the_nails_within_millimetres(mission30, small_cam, renderer):
    from aeroroof.vision.detect import detect_shingle
    from aeroroof.vision.scene import Lighting
    from aeroroof.vision.shingle import shingle_model
    from aeroroof.vision.views import view_pose

    renderer.set_lighting(Lighting.OVERCAST)
    view = view_pose(mission30, small_cam, 1.0, tilt_x_deg=5.0, roll_deg=-2.0)
    img = renderer.render(view.R_C2G, view.p_C_G, None, 1.0, seed=3)
    det = detect_shingle(img, small_cam, shingle_model(mission30.shingle))
    assert det.ok and det.pose is not None
    p_S = _nails_S(mission30)
    p_C, cov_C = nail_points_C(det.pose.R_M2C, det.pose.t_M2C, det.pose.cov, p_S)
    p_V, cov_V = nail_points_V(p_C, cov_C, small_cam.R_C2V(), np.asarray(small_cam.mount_pos_V_m))
    ref_G = np.array([mission30.roof.T_R2G() @ p for p in mission30.shingle.nail_points_R()])
    ref_V = (ref_G - view.p_V_G) @ view.R_V2G
    err = np.linalg.norm(p_V - ref_V, axis=1)
    assert err.max() < 0.006, err  # issue 16 target: <= 5 mm at 1 m (pose), plus the lever
    # the covariance is an honest size: errors within 5 sigma of its largest axis
    sig = np.sqrt(np.linalg.eigvalsh(cov_V)[:, -1])
    assert np.all(err < 5 * sig + 1e-3), (err, sig)


def test_covariance_matches_monte_carlo_through_rodrigues():
    from scipy.spatial.transform import Rotation

    rng = np.random.default_rng(7)
    R0 = _rot([0.3, -1.0, 0.2], 0.8)
    t0 = np.array([0.1, -0.05, 1.2])
    A = rng.normal(size=(6, 6))
    D = np.diag(np.r_[[1e-3] * 3, [3e-4] * 3])  # ~0.06 deg and 0.3 mm per axis
    cov = D @ (A @ A.T / 6) @ D
    p_S = np.array([[0.03, 0.4, 0.0], [0.2, 0.02, 0.0]])
    _, cov_C = nail_points_C(R0, t0, cov, p_S)
    r0 = Rotation.from_matrix(R0).as_rotvec()
    draws = rng.multivariate_normal(np.r_[r0, t0], cov, size=20000)
    pts = np.array(
        [p_S @ Rotation.from_rotvec(d[:3]).as_matrix().T + d[3:] for d in draws]
    )  # (n, N, 3)
    for k in range(len(p_S)):
        mc = np.cov(pts[:, k, :].T)
        assert np.allclose(cov_C[k], mc, rtol=0.06, atol=2e-9), (cov_C[k], mc)


def test_rotating_the_frames_rotates_the_covariance():
    rng = np.random.default_rng(3)
    A = rng.normal(size=(3, 3))
    cov = A @ A.T * 1e-6
    R = _rot([1.0, 2.0, -0.5], 1.1)
    _, cov_V = nail_points_V(np.zeros((1, 3)), cov[None], R, np.zeros(3))
    assert np.allclose(np.linalg.eigvalsh(cov_V[0]), np.linalg.eigvalsh(cov), rtol=1e-9)
    assert np.allclose(cov_V[0], R @ cov @ R.T)
    p_G, _ = nail_points_G(np.array([[1.0, 0.0, 0.0]]), cov[None], np.array([1, 2, 3.0]), R)
    assert np.allclose(p_G[0], np.array([1, 2, 3.0]) + R[:, 0])


def test_attitude_cov_is_across_the_lever_only():
    lev = np.array([0.0, 0.0, 0.8])
    c = attitude_cov(lev, 0.01)
    assert c @ lev == pytest.approx(np.zeros(3))
    assert np.sqrt(c[0, 0]) == pytest.approx(0.01 * 0.8)
    assert np.sqrt(c[1, 1]) == pytest.approx(0.01 * 0.8)


def test_aim_filter_converges_and_gates_an_outlier():
    rng = np.random.default_rng(11)
    truth = np.array([0.12, -0.05, 0.02])
    f = AimFilter(drift_m_rt_s=0.0, gate_m=0.05)
    sigma = 0.004
    n = 400
    for k in range(n):
        f.update(0.2 * k, truth + rng.normal(0.0, sigma, 3), sigma**2 * np.eye(3))
    assert f.x is not None and f.P is not None
    # a constant seen n times: error ~ sigma / sqrt(n), the filter's own P says so
    assert np.sqrt(f.P[0, 0]) == pytest.approx(sigma / np.sqrt(n), rel=1e-6)
    assert np.all(np.abs(f.x - truth) < 5 * sigma / np.sqrt(n))
    assert not f.update(0.2 * n, truth + np.array([0.2, 0.0, 0.0]), sigma**2 * np.eye(3))
