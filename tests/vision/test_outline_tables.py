"""The detector's shortcuts against first principles: the undistortion table, the outline bound.

``undistort_pixels`` (a table of the pixel centres) must invert the closed-form distortion
at whole pixels as at any other point; ``min_outline_points`` must never exceed the points of
a real outline enclosing that area (the isoperimetric bound), else a region would be lost.
"""

import numpy as np
import pytest

from aeroroof.vision.among import min_outline_points
from aeroroof.vision.camera import CameraConfig, distort_normalized, undistort_pixels


@pytest.mark.parametrize("binning", [1, 2])
def test_undistort_pixels_inverts_the_lens_at_whole_and_fractional_pixels(binning):
    cam = CameraConfig().binned(binning)
    K = cam.K()
    rng = np.random.default_rng(7)
    whole = np.column_stack(
        [rng.integers(0, cam.width_px, 400), rng.integers(0, cam.height_px, 400)]
    )
    frac = whole + rng.uniform(0.0, 0.99, whole.shape)
    for px in (whole.astype(float), frac):
        xy = undistort_pixels(cam, px)
        back = distort_normalized(xy, cam.dist()) * [K[0, 0], K[1, 1]] + K[:2, 2]
        assert np.abs(back - px).max() < 1e-6


def test_the_outline_bound_keeps_every_region_that_large():
    cv2 = pytest.importorskip("cv2")
    for shape in ("disc", "square", "strip"):
        mask = np.zeros((400, 640), np.uint8)
        if shape == "disc":
            cv2.circle(mask, (300, 200), 60, 1, -1)
        elif shape == "square":
            mask[100:220, 200:320] = 1
        else:
            mask[190:215, 20:620] = 1
        (c,), _ = cv2.findContours(mask, cv2.RETR_EXTERNAL, cv2.CHAIN_APPROX_NONE)
        area = cv2.contourArea(c)
        assert len(c) >= min_outline_points(area), shape
    assert min_outline_points(2560.0) == int(np.sqrt(2 * np.pi * 2560.0))
