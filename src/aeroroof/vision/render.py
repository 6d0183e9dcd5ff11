"""Offscreen camera images: pinhole render, lens distortion, motion blur, sensor noise.

:class:`CameraRenderer` draws the scene of :mod:`aeroroof.vision.scene` with MuJoCo's
offscreen renderer (:mod:`aeroroof.replay.gl`: EGL, else OSMesa; both run on the CPU) as an
ideal pinhole of the camera's focal length on a canvas large enough to hold every ray the
distorted image sees, then resamples it through Brown-Conrady distortion
(``cv2.remap`` with the map of :func:`distortion_map`). Motion blur: the average of
sub-frame renders at camera positions spread over the exposure along the camera's velocity
(as many as the blur in pixels asks, at most ``blur_subframes_max``). With ``auto_exposure``
the mid-exposure render is metered first and the AEC's settled exposure and gain
(:mod:`aeroroof.vision.exposure`) set the blur's length and the brightness; then shot and read
noise (:func:`aeroroof.vision.exposure.expose`; without the AEC
:func:`aeroroof.vision.camera.add_sensor_noise`). Nothing is simulated.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from aeroroof.config.models import MissionConfig
from aeroroof.config.vision_scene import VisionSceneConfig
from aeroroof.vision.camera import CameraConfig, add_sensor_noise, undistort_normalized
from aeroroof.vision.exposure import ExposureSettings, aec_settings, expose
from aeroroof.vision.scene import Lighting, build_vision_model, mj_cam_pose, set_lighting

__all__ = ["CameraRenderer", "distortion_map"]

#: Canvas margin (px) beyond the rays the image needs.
CANVAS_MARGIN_PX = 4
#: Sub-frames per pixel of blur (about one per pixel keeps the average smooth).
SUBFRAMES_PER_BLUR_PX = 1.0


def distortion_map(cam: CameraConfig) -> tuple[np.ndarray, np.ndarray, int, int]:
    """Where each pixel of the distorted image looks in a centred pinhole canvas.

    Returns
    -------
    map_x, map_y : ndarray of float32, shape (height_px, width_px)
        Canvas coordinates per image pixel (for ``cv2.remap``).
    canvas_w, canvas_h : int
        Canvas size (px), same focal length, principal point at its centre.
    """
    K = cam.K()
    u, v = np.meshgrid(np.arange(cam.width_px, dtype=float), np.arange(cam.height_px, dtype=float))
    xy_d = np.column_stack([(u.ravel() - K[0, 2]) / K[0, 0], (v.ravel() - K[1, 2]) / K[1, 1]])
    xy = undistort_normalized(xy_d, cam.dist())
    f = cam.f_px
    half_w = math.ceil(np.abs(xy[:, 0]).max() * f) + CANVAS_MARGIN_PX
    half_h = math.ceil(np.abs(xy[:, 1]).max() * f) + CANVAS_MARGIN_PX
    cw, ch = 2 * half_w, 2 * half_h
    map_x = (xy[:, 0] * f + (cw - 1) / 2).reshape(u.shape).astype(np.float32)
    map_y = (xy[:, 1] * f + (ch - 1) / 2).reshape(u.shape).astype(np.float32)
    return map_x, map_y, cw, ch


class CameraRenderer:
    """Renders camera images of a mission's roof.

    Parameters
    ----------
    mission : MissionConfig
        The scene.
    cam : CameraConfig
        The camera.
    tags : bool
        Draw the AprilTags (fiducial mode).
    scene : VisionSceneConfig, optional
        The roof around the target (:mod:`aeroroof.vision.roof`); None: the lone shingle.
    seed : int
        Seed of the roof's shingle tones.
    """

    def __init__(
        self,
        mission: MissionConfig,
        cam: CameraConfig,
        tags: bool = False,
        scene: VisionSceneConfig | None = None,
        seed: int = 0,
    ):
        import mujoco

        from aeroroof.replay.gl import make_context

        self.cam = cam
        self.map_x, self.map_y, self.cw, self.ch = distortion_map(cam)
        fovy = math.degrees(2 * math.atan(self.ch / 2 / cam.f_px))
        self.vm = build_vision_model(
            mission, self.cw, self.ch, fovy, tags=tags, scene=scene, seed=seed
        )
        m = self.vm.model
        self.data = mujoco.MjData(m)
        self._gl, self.backend = make_context(self.cw, self.ch)
        self._ctx = mujoco.MjrContext(m, mujoco.mjtFontScale.mjFONTSCALE_100)
        mujoco.mjr_setBuffer(mujoco.mjtFramebuffer.mjFB_OFFSCREEN, self._ctx)
        self.scene = mujoco.MjvScene(m, maxgeom=m.ngeom + 10)
        self.option = mujoco.MjvOption()
        self._mjcam = mujoco.MjvCamera()
        self._mjcam.type = mujoco.mjtCamera.mjCAMERA_FIXED
        self._mjcam.fixedcamid = self.vm.cam_id
        self._rect = mujoco.MjrRect(0, 0, self.cw, self.ch)
        self._pixels = np.zeros((self.ch, self.cw, 3), np.uint8)
        self.lighting = Lighting.SUN_HIGH
        self.last_exposure = ExposureSettings(cam.exposure_s, 1.0)
        """The exposure and gain of the last frame rendered."""
        mujoco.mj_kinematics(m, self.data)

    def close(self) -> None:
        """Free the GL context."""
        if self._gl is not None:
            self._gl.make_current()
            self._ctx.free()
            self._gl.free()
            self._gl = None

    def __enter__(self) -> CameraRenderer:
        """Enter: the renderer."""
        return self

    def __exit__(self, *exc: Any) -> None:
        """Exit: free the context."""
        self.close()

    def set_lighting(self, case: Lighting) -> None:
        """Switch the lighting case."""
        set_lighting(self.vm, case)
        self.lighting = case

    def pinhole(self, R_C2G: np.ndarray, p_C_G: np.ndarray) -> np.ndarray:
        """Render the undistorted canvas from C (axes (3, 3), centre (3,) in G): (ch, cw, 3)."""
        import mujoco

        if self._gl is not None:  # another renderer may have made its own context current
            self._gl.make_current()
        pos, quat = mj_cam_pose(R_C2G, p_C_G)
        self.data.mocap_pos[self.vm.cam_mocap] = pos
        self.data.mocap_quat[self.vm.cam_mocap] = quat
        mujoco.mj_kinematics(self.vm.model, self.data)
        mujoco.mj_camlight(self.vm.model, self.data)
        mujoco.mjv_updateScene(
            self.vm.model,
            self.data,
            self.option,
            None,
            self._mjcam,
            mujoco.mjtCatBit.mjCAT_ALL,
            self.scene,
        )
        mujoco.mjr_render(self._rect, self.scene, self._ctx)
        mujoco.mjr_readPixels(self._pixels, None, self._rect, self._ctx)
        return np.flipud(self._pixels).copy()

    def subframes(
        self,
        p_C_G: np.ndarray,
        v_C_G: np.ndarray | None,
        depth_m: float,
        exposure_s: float | None = None,
    ) -> int:
        """Sub-frames the blur of velocity ``v_C_G`` (m/s) at ``depth_m`` asks for.

        ``exposure_s``: the exposure time (s); None: the camera's nominal one.
        """
        if v_C_G is None:
            return 1
        t = self.cam.exposure_s if exposure_s is None else exposure_s
        blur_px = float(np.linalg.norm(v_C_G)) * t * self.cam.f_px / depth_m
        n = 1 + int(blur_px * SUBFRAMES_PER_BLUR_PX)
        return min(n, self.cam.blur_subframes_max)

    def _image(self, canvas: np.ndarray, gray: bool) -> np.ndarray:
        import cv2

        img = cv2.remap(canvas.astype(np.float32), self.map_x, self.map_y, cv2.INTER_LINEAR)
        return cv2.cvtColor(img, cv2.COLOR_RGB2GRAY) if gray else img

    def render(
        self,
        R_C2G: np.ndarray,
        p_C_G: np.ndarray,
        v_C_G: np.ndarray | None = None,
        depth_m: float = 1.0,
        seed: int | None = 0,
        gray: bool = True,
    ) -> np.ndarray:
        """Render a camera image: exposure with motion blur, distortion, then noise.

        Parameters
        ----------
        R_C2G, p_C_G : ndarray, shapes (3, 3) and (3,)
            Camera pose in G at mid-exposure (m).
        v_C_G : ndarray, shape (3,), optional
            Camera velocity in G (m/s); None: no blur.
        depth_m : float
            Typical depth of the scene (m), to size the blur.
        seed : int or None
            Noise seed; None: no noise.
        gray : bool
            A monochrome sensor (the OV9281 is): one channel.

        Returns
        -------
        ndarray of uint8, shape (height_px, width_px) or (height_px, width_px, 3)
        """
        settings = ExposureSettings(self.cam.exposure_s, 1.0)
        metered = None
        if self.cam.auto_exposure:  # the AEC meters the scene at mid-exposure
            metered = self._image(self.pinhole(R_C2G, p_C_G).astype(float), gray)
            settings = aec_settings(float(np.mean(metered)), self.cam)
        self.last_exposure = settings
        n = self.subframes(p_C_G, v_C_G, depth_m, settings.exposure_s)
        if metered is not None and n == 1:
            img = metered
        else:
            acc = np.zeros((self.ch, self.cw, 3), float)
            for k in range(n):
                shift = 0.0 if n == 1 else (k / (n - 1) - 0.5) * settings.exposure_s
                p = np.asarray(p_C_G, float)
                p = p + (0.0 if v_C_G is None else shift * np.asarray(v_C_G))
                acc += self.pinhole(R_C2G, p)
            img = self._image(acc / n, gray)
        if not self.cam.auto_exposure:
            if seed is None:
                return np.clip(np.rint(img), 0, 255).astype(np.uint8)
            return add_sensor_noise(img, self.cam, seed)
        return expose(img, self.cam, settings, seed)
