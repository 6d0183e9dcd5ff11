"""The camera model against closed forms: projection, distortion round trip, noise."""

import numpy as np
import pytest

from aeroroof.vision.camera import (
    CameraConfig,
    add_sensor_noise,
    distort_normalized,
    project_points,
    undistort_normalized,
)


def test_projection_matches_the_closed_form_and_opencv():
    cam = CameraConfig()
    p_C = np.array([[0.0, 0.0, 1.0], [0.3, -0.2, 1.2], [-0.5, 0.4, 0.9]])
    k1, k2, p1, p2, k3 = cam.distortion
    fx = fy = cam.focal_length_m / cam.pixel_size_m
    cx = (cam.width_px - 1) / 2 + cam.principal_offset_px[0]
    cy = (cam.height_px - 1) / 2 + cam.principal_offset_px[1]
    want = []
    for X, Y, Z in p_C:  # Brown-Conrady written out by hand
        x, y = X / Z, Y / Z
        r2 = x * x + y * y
        rad = 1 + k1 * r2 + k2 * r2 * r2 + k3 * r2**3
        xd = x * rad + 2 * p1 * x * y + p2 * (r2 + 2 * x * x)
        yd = y * rad + p1 * (r2 + 2 * y * y) + 2 * p2 * x * y
        want.append((fx * xd + cx, fy * yd + cy))
    got = project_points(cam, p_C)
    np.testing.assert_allclose(got, want, atol=1e-9)
    cv2 = pytest.importorskip("cv2")
    uv, _ = cv2.projectPoints(p_C, np.zeros(3), np.zeros(3), cam.K(), cam.dist())
    np.testing.assert_allclose(got, uv.reshape(-1, 2), atol=1e-6)
    # the principal point projects the optical axis
    np.testing.assert_allclose(got[0], (cx, cy), atol=1e-12)


def test_undistort_inverts_distort_over_the_field_of_view():
    cam = CameraConfig()
    rng = np.random.default_rng(3)
    # the image's corners reach about (1.07, 0.67) distorted: sample the pinhole plane there
    xy = rng.uniform([-1.2, -0.75], [1.2, 0.75], (500, 2))
    back = undistort_normalized(distort_normalized(xy, cam.dist()), cam.dist())
    np.testing.assert_allclose(back, xy, atol=1e-10)


def test_binning_keeps_the_field_of_view():
    cam = CameraConfig()
    b = cam.binned(4)
    assert b.width_px == cam.width_px // 4
    assert b.f_px == pytest.approx(cam.f_px / 4)
    assert np.arctan(b.width_px / 2 / b.f_px) == pytest.approx(
        np.arctan(cam.width_px / 2 / cam.f_px)
    )


def test_noise_is_seeded_and_has_the_shot_noise_variance():
    cam = CameraConfig()
    img = np.full((200, 200), 128.0)
    a, b = add_sensor_noise(img, cam, 5), add_sensor_noise(img, cam, 5)
    np.testing.assert_array_equal(a, b)
    e = 128.0 / 255.0 * cam.full_well_e
    sigma_dn = np.sqrt(e + cam.read_noise_e**2) * 255.0 / cam.full_well_e
    assert a.astype(float).std() == pytest.approx(np.sqrt(sigma_dn**2 + 1 / 12), rel=0.1)


def test_a_lens_that_folds_back_inside_the_image_is_refused():
    from pydantic import ValidationError

    with pytest.raises(ValidationError, match="folds back"):
        CameraConfig(distortion=(-0.28, 0.075, 0.0, 0.0, -0.008))
    with pytest.raises(ValidationError, match="principal_offset_px"):
        CameraConfig(principal_offset_px=(500.0, 0.0))
