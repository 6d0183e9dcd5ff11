"""The detectors on renders with known truth, the AprilTag mode, and "no fix".

Renders are 640 x 400 (the default camera binned 2 x 2: pixels of 6 um, f = 300 px). At
distance d a pixel covers ``d / f`` on the roof (3.3 mm at 1 m). Tolerances:

- the detected outline, reprojected, is within 0.5 px of the labelled (true) corners;
- the pose of the middle of the nail line is within 2 pixel footprints (6.7 mm at 1 m): a
  depth error of ``e`` px on an edge ~270 px long moves the depth by ``e / 270`` of it;
- the AprilTag pose (three 80 mm tags, ~25 px each at 1 m) within 5 footprints;
- a shingle whose ends are off the image, from its cutouts alone, within 4 footprints (six
  points over 0.3 x 0.13 m, the slots 6 px wide here; see bench/RESULTS.md at full size).
"""

import numpy as np
import pytest

from aeroroof.vision.camera import project_points
from aeroroof.vision.detect import NoFix, detect_shingle, detect_tags
from aeroroof.vision.scene import Lighting
from aeroroof.vision.shingle import shingle_model
from aeroroof.vision.views import view_pose


def _centre_error_m(det, view, sm):
    true = view.R_S2C @ sm.centre_S + view.t_S2C
    est = det.pose.R_M2C @ sm.centre_S + det.pose.t_M2C
    return float(np.linalg.norm(est - true))


@pytest.mark.parametrize("lighting", list(Lighting))
def test_classical_detector_finds_the_shingle_and_its_pose(
    renderer, mission30, small_cam, lighting
):
    sm = shingle_model(mission30.shingle)
    d = 1.0
    view = view_pose(mission30, small_cam, d, tilt_x_deg=8.0, tilt_y_deg=-5.0, roll_deg=3.0,
                     v_C_G=np.array([0.2, 0.1, 0.0]))  # fmt: skip
    renderer.set_lighting(lighting)
    img = renderer.render(view.R_C2G, view.p_C_G, view.v_C_G, d, seed=7)
    det = detect_shingle(img, small_cam, sm)
    assert det.ok, det.reason
    footprint_m = d / small_cam.f_px
    assert _centre_error_m(det, view, sm) < 2 * footprint_m
    truth_uv = project_points(small_cam, (view.R_S2C @ sm.outline_S.T).T + view.t_S2C)
    corner_px = np.abs(det.points_px - truth_uv).max()
    assert corner_px < 0.5, corner_px
    assert det.pose.cov.shape == (6, 6)
    assert np.all(np.linalg.eigvalsh(det.pose.cov) > 0)
    if lighting is not Lighting.SUN_LOW:  # a raking sun hides the dark strip in the dark
        assert det.sealant_x_m is not None
        assert abs(det.sealant_x_m[0] - sm.sealant_x_m[0]) < 2 * footprint_m


def test_apriltag_pose_from_a_render(renderer, mission30, small_cam):
    sm = shingle_model(mission30.shingle)
    d = 0.8
    view = view_pose(mission30, small_cam, d, tilt_x_deg=-6.0, tilt_y_deg=4.0)
    renderer.set_lighting(Lighting.OVERCAST)
    img = renderer.render(view.R_C2G, view.p_C_G, None, d, seed=3)
    det = detect_tags(img, small_cam, sm)
    assert det.ok, det.reason
    assert sorted(det.tag_ids) == [0, 1, 2]
    assert _centre_error_m(det, view, sm) < 5 * d / small_cam.f_px


def test_no_fix_without_a_shingle(renderer, mission30, small_cam):
    sm = shingle_model(mission30.shingle)
    flat = np.random.default_rng(0).normal(120, 3, (small_cam.height_px, small_cam.width_px))
    det = detect_shingle(np.clip(flat, 0, 255).astype(np.uint8), small_cam, sm)
    assert not det.ok and det.reason is NoFix.NO_CANDIDATE
    assert detect_tags(flat.astype(np.uint8), small_cam, sm).reason is NoFix.NO_TAGS
    # the camera over the ground beside the roof: no shingle in view
    view = view_pose(mission30, small_cam, 1.0, aim_offset_S_m=(0.0, 2.5))
    img = renderer.render(view.R_C2G, view.p_C_G, None, 1.0, seed=1)
    det = detect_shingle(img, small_cam, sm)
    assert not det.ok and det.reason is not None


def test_a_clipped_shingle_is_found_by_its_cutouts_or_is_no_fix(renderer, mission30, small_cam):
    sm = shingle_model(mission30.shingle)
    renderer.set_lighting(Lighting.SUN_HIGH)
    d = 0.5
    # one end off the image, both cutouts in it: the pose from the cutouts alone
    view = view_pose(mission30, small_cam, d, aim_offset_S_m=(0.0, 0.3))
    img = renderer.render(view.R_C2G, view.p_C_G, None, d, seed=2)
    det = detect_shingle(img, small_cam, sm)
    assert det.ok, det.reason
    assert _centre_error_m(det, view, sm) < 4 * d / small_cam.f_px
    # a cutout off the image too: no fix
    view = view_pose(mission30, small_cam, d, aim_offset_S_m=(0.0, 0.6))
    img = renderer.render(view.R_C2G, view.p_C_G, None, d, seed=2)
    det = detect_shingle(img, small_cam, sm)
    assert not det.ok and det.reason is NoFix.CLIPPED


def test_motion_blur_smears_the_edges_at_flight_speed(renderer, mission30, small_cam):
    view = view_pose(mission30, small_cam, 1.0)
    fast = np.array([0.0, 3.0, 0.0])  # 3 m/s across the image's long axis, 2 ms: 3 px at 1 m
    assert renderer.subframes(view.p_C_G, fast, 1.0) > 1
    renderer.set_lighting(Lighting.OVERCAST)
    sharp = renderer.render(view.R_C2G, view.p_C_G, None, 1.0, seed=None).astype(float)
    smeared = renderer.render(view.R_C2G, view.p_C_G, fast, 1.0, seed=None).astype(float)
    grad = lambda im: np.abs(np.diff(im, axis=1)).mean()  # noqa: E731
    assert grad(smeared) < 0.9 * grad(sharp)
