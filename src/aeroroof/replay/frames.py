"""Frames of the recorded flight: pose the model, draw one camera or three tiled, add text.

One offscreen OpenGL context (:mod:`aeroroof.replay.gl`) and one MuJoCo render context draw
every frame, with the switches of :class:`~aeroroof.replay.quality.RenderQuality` (shadows,
reflections and multisampling off by default: on Mesa's llvmpipe, a CPU renderer, they cost
most of a frame and none helps to judge a flight; ``bench/render_speed.py`` measures each).
``all`` draws the three cameras into three viewports of one frame (2 x 2 tiles; the fourth
holds the text) and reads it once.
"""

from __future__ import annotations

import mujoco
import numpy as np

from aeroroof.replay.cameras import CameraName, CameraView, camera_view
from aeroroof.replay.gl import make_context
from aeroroof.replay.overlay import caption_lines, draw_panel, draw_text_bar
from aeroroof.replay.quality import RenderQuality
from aeroroof.replay.scene import ReplayModel, build_replay_model
from aeroroof.replay.track import ReplayPose, ReplayTrack

__all__ = ["FrameRenderer"]

#: Room in the scene for the model's geoms plus the nails and the force arrow.
EXTRA_GEOMS = 64


class FrameRenderer:
    """Draws frames of a track (``width x height`` RGB, uint8) for one camera or all.

    Parameters
    ----------
    track : ReplayTrack
        The flight.
    camera : CameraName
        Camera, or ``all`` for the three tiled.
    width, height : int
        Frame size (pixels).
    overlay : bool
        Draw the text (time, state, nail, force).
    quality : RenderQuality, optional
        Rendering switches (default: the replay's, :mod:`aeroroof.replay.quality`).
    """

    def __init__(
        self,
        track: ReplayTrack,
        camera: CameraName,
        width: int,
        height: int,
        overlay: bool = True,
        quality: RenderQuality | None = None,
    ) -> None:
        self.track, self.camera = track, CameraName(camera)
        self.width, self.height, self.overlay = int(width), int(height), overlay
        self.quality = quality or RenderQuality()
        self.rm: ReplayModel = build_replay_model(
            track.mission, self.width, self.height, self.quality
        )
        m = self.rm.model
        self.data = mujoco.MjData(m)
        self._gl, self.backend = make_context(self.width, self.height)
        self._ctx = mujoco.MjrContext(m, mujoco.mjtFontScale.mjFONTSCALE_100)
        mujoco.mjr_setBuffer(mujoco.mjtFramebuffer.mjFB_OFFSCREEN, self._ctx)
        self.scene = mujoco.MjvScene(m, maxgeom=m.ngeom + EXTRA_GEOMS)
        self.option = mujoco.MjvOption()
        self.option.sitegroup[:] = 0  # the rotor sites: the props are drawn as geoms
        flags = mujoco.mjtRndFlag
        self.scene.flags[flags.mjRND_SHADOW] = int(self.quality.shadows)
        self.scene.flags[flags.mjRND_REFLECTION] = int(self.quality.reflections)
        self.scene.flags[flags.mjRND_SKYBOX] = int(self.quality.skybox)
        for f in (flags.mjRND_FOG, flags.mjRND_HAZE):
            self.scene.flags[f] = 0
        self._cam = mujoco.MjvCamera()
        self._cam.type = mujoco.mjtCamera.mjCAMERA_FREE
        self._pixels = np.empty((self.height, self.width, 3), np.uint8)

    # ------------------------------------------------------------------ drawing
    def _tiles(self) -> list[tuple[CameraName, mujoco.MjrRect]]:
        W, H = self.width, self.height
        if self.camera is not CameraName.ALL:
            return [(self.camera, mujoco.MjrRect(0, 0, W, H))]
        w0, h0 = W // 2, H // 2
        # GL rects start at the bottom left: chase top left, side top right, tool bottom left
        return [
            (CameraName.CHASE, mujoco.MjrRect(0, H - h0, w0, h0)),
            (CameraName.SIDE, mujoco.MjrRect(w0, H - h0, W - w0, h0)),
            (CameraName.TOOL, mujoco.MjrRect(0, 0, w0, H - h0)),
        ]

    def view(self, name: CameraName, pose: ReplayPose) -> CameraView:
        """Place a single camera for ``pose`` (after :meth:`pose`)."""
        tip_W = np.asarray(self.data.geom_xpos[self.rm.tip_geom], float)
        return camera_view(name, pose, self.track, tip_W)

    def pose(self, t: float) -> ReplayPose:
        """Pose the model at time ``t`` (s) and return the recorded pose."""
        p = self.track.at(t)
        self.rm.pose(self.data, p)
        return p

    def _draw(self, pose: ReplayPose, segment: bool = False) -> np.ndarray:
        m = self.rm.model
        self.scene.flags[mujoco.mjtRndFlag.mjRND_SEGMENT] = int(segment)
        self.scene.flags[mujoco.mjtRndFlag.mjRND_IDCOLOR] = int(segment)
        mujoco.mjr_setBuffer(mujoco.mjtFramebuffer.mjFB_OFFSCREEN, self._ctx)
        full = mujoco.MjrRect(0, 0, self.width, self.height)
        mujoco.mjr_rectangle(full, 0.1, 0.1, 0.1, 1.0)
        for name, rect in self._tiles():
            v = self.view(name, pose)
            self._cam.lookat[:] = v.lookat_W
            self._cam.distance = v.distance_m
            self._cam.azimuth = v.azimuth_deg
            self._cam.elevation = v.elevation_deg
            mujoco.mjv_updateScene(
                m, self.data, self.option, None, self._cam, mujoco.mjtCatBit.mjCAT_ALL, self.scene
            )
            self.rm.add_markers(self.scene, self.data, self.track, pose)
            mujoco.mjr_render(rect, self.scene, self._ctx)
        mujoco.mjr_readPixels(self._pixels, None, full, self._ctx)
        return self._pixels[::-1]

    def frame(self, t: float) -> np.ndarray:
        """Draw the frame at time ``t`` (s): shape (height, width, 3), uint8, a new array."""
        pose = self.pose(t)
        img = np.array(self._draw(pose))
        if self.overlay:
            lines = caption_lines(self.track, pose)
            if self.camera is CameraName.ALL:
                h0, w0 = self.height // 2, self.width // 2
                draw_text_bar(img[:h0, :w0], [CameraName.CHASE.value], self.height)
                draw_text_bar(img[:h0, w0:], [CameraName.SIDE.value], self.height)
                draw_text_bar(img[h0:, :w0], [CameraName.TOOL.value], self.height)
                panel = [s.strip() for s in "   ".join(lines).split("   ")]
                draw_panel(img[h0:, w0:], panel, self.height)
            else:
                draw_text_bar(img, lines)
        return img

    def segmentation(self, t: float, camera: CameraName | None = None) -> np.ndarray:
        """Geom id seen at each pixel (-1: background) at time ``t``, shape (height, width).

        Draws one camera (default: this renderer's; not ``all``) with MuJoCo's segmentation
        colours, no overlay.
        """
        saved = self.camera
        self.camera = CameraName(camera or saved)
        try:
            pose = self.pose(t)
            rgb = self._draw(pose, segment=True).astype(np.int64)
        finally:
            self.camera = saved
        seg = rgb[..., 0] + rgb[..., 1] * 256 + rgb[..., 2] * 65536
        lut = np.full(self.scene.ngeom + 1, -1, np.int64)
        for i in range(self.scene.ngeom):
            g = self.scene.geoms[i]
            if g.segid >= 0 and g.objtype == mujoco.mjtObj.mjOBJ_GEOM:
                lut[g.segid + 1] = g.objid
        seg = np.where(seg <= self.scene.ngeom, seg, 0)
        return lut[seg]

    def close(self) -> None:
        """Free the GL and MuJoCo render contexts."""
        if self._ctx is not None:
            self._ctx.free()
            self._ctx = None
        if self._gl is not None:
            self._gl.free()
            self._gl = None

    def __enter__(self) -> FrameRenderer:
        """Enter: the renderer itself."""
        return self

    def __exit__(self, *exc: object) -> None:
        """Exit: free the contexts."""
        self.close()
