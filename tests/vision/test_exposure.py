"""The camera's auto-exposure and gain (vision/exposure.py): the AEC's settled point and its noise.

Against closed forms: the settled brightness factor brings the scene's mean to the target
while the limits allow, the exposure rises before the gain, past both limits it stops at
their product; a longer exposure raises the signal to noise as the square root of the light
collected (shot-noise limited), the gain does not; in the renderer a dark raking-sun scene
ends near the target mean, a bright one keeps the nominal exposure.
"""

import numpy as np
import pytest

from aeroroof.vision.camera import CameraConfig
from aeroroof.vision.exposure import ExposureSettings, aec_settings, expose

CAM = CameraConfig()


@pytest.mark.parametrize("mean", [5.0, 12.0, 30.0, 47.0, 80.0, 99.0])
def test_aec_reaches_its_target_within_its_bounds(mean):
    s = aec_settings(mean, CAM)
    assert CAM.exposure_s <= s.exposure_s <= CAM.aec_max_exposure_s + 1e-15
    assert 1.0 <= s.gain <= CAM.aec_max_gain
    if s.gain > 1.0:  # the exposure is used up first
        assert s.exposure_s == pytest.approx(CAM.aec_max_exposure_s)
    reach = CAM.aec_max_exposure_s / CAM.exposure_s * CAM.aec_max_gain
    wanted = CAM.aec_target_mean / mean
    assert s.factor(CAM) == pytest.approx(min(wanted, reach))
    if wanted <= reach:
        assert mean * s.factor(CAM) == pytest.approx(CAM.aec_target_mean)


def test_a_bright_scene_and_a_fixed_exposure_keep_the_nominal():
    assert aec_settings(180.0, CAM) == ExposureSettings(CAM.exposure_s, 1.0)
    fixed = CameraConfig(auto_exposure=False)
    assert aec_settings(10.0, fixed) == ExposureSettings(fixed.exposure_s, 1.0)


def _snr(img: np.ndarray) -> float:
    a = img.astype(float)
    return float(a.mean() / a.std())


def test_exposure_raises_the_signal_to_noise_and_gain_does_not():
    flat = np.full((200, 200), 20.0)  # a dark scene: 470 e- a pixel at the nominal exposure
    base = expose(flat, CAM, ExposureSettings(CAM.exposure_s, 1.0), seed=1)
    longer = expose(flat, CAM, ExposureSettings(4 * CAM.exposure_s, 1.0), seed=2)
    gained = expose(flat, CAM, ExposureSettings(CAM.exposure_s, 4.0), seed=3)
    e = 20.0 * CAM.full_well_e / 255.0
    snr = e / np.sqrt(e + CAM.read_noise_e**2)  # Poisson plus read noise, closed form
    assert _snr(base) == pytest.approx(snr, rel=0.05)
    e4 = 4 * e
    assert _snr(longer) == pytest.approx(e4 / np.sqrt(e4 + CAM.read_noise_e**2), rel=0.05)
    assert _snr(gained) == pytest.approx(snr, rel=0.05)
    assert longer.mean() == pytest.approx(80.0, abs=0.5)
    assert gained.mean() == pytest.approx(80.0, abs=0.5)


def test_the_full_well_clips_before_the_gain():
    flat = np.full((10, 10), 100.0)
    out = expose(flat, CAM, ExposureSettings(4 * CAM.exposure_s, 1.0), seed=None)
    assert np.all(out == 255)
    half = expose(flat, CAM, ExposureSettings(CAM.exposure_s, 2.0), seed=None)
    assert np.all(half == 200)


def test_the_renderer_settles_a_dark_scene_near_the_target(mission30, small_cam):
    pytest.importorskip("mujoco")
    pytest.importorskip("cv2")
    from aeroroof.config.vision_scene import VisionSceneConfig
    from aeroroof.vision.render import CameraRenderer
    from aeroroof.vision.scene import Lighting
    from aeroroof.vision.views import view_pose

    view = view_pose(mission30, small_cam, 1.2)
    fixed_cam = small_cam.model_copy(update={"auto_exposure": False})
    means, settings = {}, {}
    for name, cam in (("aec", small_cam), ("fixed", fixed_cam)):
        with CameraRenderer(mission30, cam, scene=VisionSceneConfig(), seed=1) as r:
            r.set_lighting(Lighting.SUN_LOW)
            means[name] = float(r.render(view.R_C2G, view.p_C_G, None, 1.2, seed=4).mean())
            settings[name] = r.last_exposure
    assert means["fixed"] < 0.7 * small_cam.aec_target_mean  # the raking sun: a dark roof
    assert settings["aec"].exposure_s > small_cam.exposure_s
    assert settings["fixed"] == ExposureSettings(small_cam.exposure_s, 1.0)
    assert means["aec"] == pytest.approx(small_cam.aec_target_mean, rel=0.05)
