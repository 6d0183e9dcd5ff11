"""The camera's roof scene (issue 16, items 1-2): neighbours, dark-on-dark edges, the target.

Pixel checks against the geometry (the target's projected edges land on the dark shadow
lines of the scene, the deck shows above its top), and the detector's choice among the
shingles found: the target near the prediction whatever the prediction's error within the
gate, never a neighbour, "ambiguous" half a pitch off; the edge tracker close in.
"""

import numpy as np
import pytest

pytest.importorskip("mujoco")
pytest.importorskip("cv2")

from aeroroof.config.vision_scene import VisionSceneConfig
from aeroroof.vision.among import PRIOR_GATE_M, select_target
from aeroroof.vision.camera import project_points
from aeroroof.vision.detect import NoFix, detect_shingle
from aeroroof.vision.pose import PnPResult
from aeroroof.vision.render import CameraRenderer
from aeroroof.vision.roof import roof_layout
from aeroroof.vision.scene import Lighting
from aeroroof.vision.shingle import shingle_model
from aeroroof.vision.views import view_pose

#: Both neighbours laid: a shingle on each side of the target.
SCENE = VisionSceneConfig(right_laid=1)


@pytest.fixture(scope="module")
def roof(mission30, small_cam):
    # the exposure fixed at the nominal: these tests are of the geometry and of the choice
    # among the shingles found, on the image they were written for (the AEC: test_exposure)
    cam = small_cam.model_copy(update={"auto_exposure": False})
    r = CameraRenderer(mission30, cam, scene=SCENE, seed=3)
    yield r
    r.close()


def _px(cam, view, p_S):
    return project_points(cam, (view.R_S2C @ np.asarray(p_S, float).T).T + view.t_S2C)


def test_layout_courses_and_neighbours(mission30):
    s = mission30.shingle
    lay = roof_layout(s, SCENE)
    target = lay[0]
    assert target.is_target and target.origin_R == tuple(s.origin_R_m)
    same = sorted(p.origin_R[1] for p in lay if p.course == 0)
    pitch = s.length_m + SCENE.joint_gap_m
    assert np.allclose(np.diff(same), pitch)  # left_laid 2, right_laid 1: four in the course
    assert len(same) == SCENE.left_laid + SCENE.right_laid + 1
    for c in range(1, SCENE.courses_below + 1):
        xs = np.array([p.origin_R[0] for p in lay if p.course == c])
        assert np.allclose(xs, s.origin_R_m[0] - c * s.exposure_m)
        joints = np.array([p.origin_R[1] for p in lay if p.course == c]) - s.origin_R_m[1]
        shift = np.mod(-joints, pitch)  # every joint of course c is c offsets to the left
        assert np.allclose(shift, (c * SCENE.course_offset_m) % pitch)
    tones = [p.tone for p in lay]
    assert min(tones) >= 1.0 - SCENE.tone_spread and max(tones) <= 1.0
    assert len(set(tones)) == len(tones)


def test_target_edges_land_on_the_dark_lines(roof, mission30, small_cam):
    s = mission30.shingle
    view = view_pose(mission30, small_cam, 0.8, aim_offset_S_m=(0.0, -0.2))
    roof.set_lighting(Lighting.OVERCAST)
    img = roof.render(view.R_C2G, view.p_C_G, None, 0.8, seed=None).astype(float)
    w = SCENE.edge_shadow_m
    ys = np.linspace(0.05, s.length_m - 0.05, 25)
    ys = ys[np.all(np.abs(ys[:, None] - (np.array(s.cutout_y_m()) - s.origin_R_m[1])) > 0.03, 1)]

    def grey(p_S):
        uv = np.rint(_px(small_cam, view, p_S)).astype(int)
        return np.median(img[uv[:, 1], uv[:, 0]])

    tab = grey([[s.exposure_m / 2, y, 0.0] for y in ys])
    butt_shadow = grey([[-w / 2, y, 0.0] for y in ys])
    assert butt_shadow < 0.75 * tab  # the butt's foot: a dark line on the course below
    below = grey([[-0.06, y, 0.0] for y in ys])  # the course below: asphalt again
    assert below > butt_shadow and abs(below - tab) < 0.25 * tab
    xs = np.linspace(0.03, s.height_m - 0.03, 12)
    joint = grey([[x, -SCENE.joint_gap_m / 2, 0.0] for x in xs])  # left end, to the neighbour
    assert joint < 0.75 * tab
    deck = grey([[s.height_m + 0.02, y, 0.0] for y in ys])
    assert deck > 1.5 * tab  # nothing laid above the target's course: the light deck


def _centre(p, sm):
    return p.R_M2C @ sm.centre_S + p.t_M2C


def _view(mission30, small_cam):
    return view_pose(mission30, small_cam, 1.2, 6.0, -4.0, 2.0, (0.0, -0.25))


def test_detector_takes_the_target_not_a_neighbour(roof, mission30, small_cam):
    sm = shingle_model(mission30.shingle)
    view = _view(mission30, small_cam)
    roof.set_lighting(Lighting.OVERCAST)
    img = roof.render(view.R_C2G, view.p_C_G, None, 1.2, seed=5)
    truth = view.R_S2C @ sm.centre_S + view.t_S2C
    for dx, dy in ((0.0, 0.0), (0.05, -0.3), (-0.05, 0.3), (0.0, 0.15)):
        prior = (view.R_S2C, view.t_S2C + view.R_S2C @ np.array([dx, dy, 0.0]))
        det = detect_shingle(img, small_cam, sm, prior)
        assert det.ok, (dx, dy, det.reason)
        assert np.linalg.norm(_centre(det.pose, sm) - truth) < 0.005
    pitch = mission30.shingle.length_m + SCENE.joint_gap_m
    for k in (-1, 1):  # predicted one shingle over: never the target
        prior = (view.R_S2C, view.t_S2C + view.R_S2C @ np.array([0.0, k * pitch, 0.0]))
        det = detect_shingle(img, small_cam, sm, prior)
        assert not (det.ok and np.linalg.norm(_centre(det.pose, sm) - truth) < 0.1)
    prior = (view.R_S2C, view.t_S2C + view.R_S2C @ np.array([0.0, -pitch / 2, 0.0]))
    det = detect_shingle(img, small_cam, sm, prior)  # half a pitch: nothing to choose by
    assert not det.ok and det.reason is NoFix.AMBIGUOUS


def _pose(y_m):
    return PnPResult(np.eye(3), np.array([0.0, y_m, 1.0]), np.eye(6) * 1e-6, 0.3)


def test_select_target_nearest_gated_and_ambiguous(mission30):
    sm = shingle_model(mission30.shingle)
    poses = [_pose(0.0), _pose(0.918), _pose(0.0005)]  # the third: the first seen again
    prior = (np.eye(3), np.array([0.0, 0.1, 1.0]))
    target, others = select_target(poses, sm, prior)
    assert target is poses[0] and others == [poses[1]]
    target, _ = select_target(poses, sm, (np.eye(3), np.array([0.0, 0.459, 1.0])))
    assert target is None  # equally far from both
    far = (np.eye(3), np.array([0.0, PRIOR_GATE_M + 0.05, 1.0]))
    assert select_target([_pose(0.0)], sm, far)[0] is None  # alone, but not near
    near = (np.eye(3), np.array([0.0, PRIOR_GATE_M - 0.05, 1.0]))
    assert select_target([_pose(0.0)], sm, near)[0] is not None
    flipped = PnPResult(np.diag([-1.0, -1.0, 1.0]), np.array([0.0, 0.0, 1.0]), np.eye(6), 0.3)
    assert select_target([flipped], sm, prior) == (None, [])  # half a turn off the prior


def test_tracker_close_in_where_the_outline_runs_off(roof, mission30, small_cam):
    import cv2

    sm = shingle_model(mission30.shingle)
    nail = mission30.shingle.nail_points_R()[0, :2] - sm.origin_R[:2]
    view = view_pose(mission30, small_cam, 0.4, 4.0, -3.0, 0.0, tuple(nail - sm.centre_S[:2]))
    roof.set_lighting(Lighting.SUN_HIGH)
    img = roof.render(view.R_C2G, view.p_C_G, None, 0.4, seed=9)
    truth = view.R_S2C @ sm.centre_S + view.t_S2C
    assert not detect_shingle(img, small_cam, sm).ok  # the whole shingle is not in view
    dR, _ = cv2.Rodrigues(np.array([0.004, -0.003, 0.002]))
    prior = (dR @ view.R_S2C, view.t_S2C + np.array([0.006, -0.005, 0.004]))
    det = detect_shingle(img, small_cam, sm, prior, track=True)
    assert det.ok and det.mode == "tracked"
    assert np.linalg.norm(_centre(det.pose, sm) - truth) < 0.002
    assert not detect_shingle(img, small_cam, sm, prior, track=False).ok
