"""Shared fixtures of the vision tests: one small renderer (the camera binned 2 x 2)."""

import pytest

#: Binning of the test camera: 640 x 400 pixels of 6 um (the default camera's field of view).
TEST_BINNING = 2


@pytest.fixture(scope="session")
def mission30():
    from aeroroof.config.loader import load_mission

    return load_mission(slope_deg=30.0)


@pytest.fixture(scope="session")
def small_cam():
    from aeroroof.vision.camera import CameraConfig

    return CameraConfig().binned(TEST_BINNING)


@pytest.fixture(scope="session")
def renderer(mission30, small_cam):
    pytest.importorskip("mujoco")
    pytest.importorskip("cv2")
    from aeroroof.vision.render import CameraRenderer

    r = CameraRenderer(mission30, small_cam, tags=True)
    yield r
    r.close()
