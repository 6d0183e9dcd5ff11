"""The onboard camera in the simulated flight: frames from the TRUE pose, fixes with latency.

:class:`FlightCamera` renders the real scene (the world's TRUE roof and shingle in the scene
``cfg.scene``, by default the laid roof of :mod:`aeroroof.vision.roof`,
:class:`aeroroof.vision.render.CameraRenderer`) from the TRUE camera pose (vehicle truth x
camera mount), with motion blur at the vehicle's true velocity, lens distortion and sensor
noise (seeds from ``default_rng([seed, CAMERA_RNG_TAG])``), in the configured lighting case,
and runs the classical detector with PnP (:func:`aeroroof.vision.detect.detect_shingle`) on the
image and the executive's prediction (:attr:`FlightCamera.prior`: which of the shingles seen
is the target; with :attr:`FlightCamera.prior_good`, the edge tracker close in). A frame is
exposed on an executive tick (the world's clock), at most
``fix_rate_hz``, while the executive asks for frames (:attr:`wanted`); its result, a
:class:`CameraFix` stamped with the exposure time, becomes available ``latency_s`` later.

This is the truth side: only :class:`CameraFix` (an image measurement: the shingle's pose in
C with its covariance, or "no fix") crosses to the executive.

The flight camera looks along the tool: :func:`flight_camera` turns the mount's pitch to
``delta - 90 deg`` (the optical axis parallel to the tool axis ``[sin delta, 0, cos delta]``
in V), so the nail being approached stays near the image centre.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from aeroroof.config.models import MissionConfig
from aeroroof.config.sim_localisation import CAMERA_RNG_TAG, VisionFixConfig
from aeroroof.geometry.rotations import matrix_from_euler_zyx
from aeroroof.vision.camera import CameraConfig

if TYPE_CHECKING:
    from aeroroof.sim.world import SimWorld

__all__ = ["CameraFix", "FlightCamera", "flight_camera"]

#: Seeds of the frames' noise are drawn below this.
_NOISE_SEED_MAX = 2**31 - 1


@dataclass(frozen=True)
class CameraFix:
    """One frame's result, as the executive receives it.

    Attributes
    ----------
    t_exposure : float
        Mid-exposure on the autopilot clock (s).
    t_available : float
        When the executive may use it (s).
    ok : bool
        A pose was found.
    reason : str
        Why not (empty when ``ok``).
    R_S2C, t_S2C : ndarray or None, shapes (3, 3), (3,)
        The shingle's pose in C (m).
    cov : ndarray or None, shape (6, 6)
        Covariance of (rvec, tvec).
    """

    t_exposure: float
    t_available: float
    ok: bool
    reason: str = ""
    R_S2C: np.ndarray | None = None
    t_S2C: np.ndarray | None = None
    cov: np.ndarray | None = None


def flight_camera(mission: MissionConfig, cfg: VisionFixConfig) -> CameraConfig:
    """Return the flight camera: the default module binned, its axis parallel to the tool."""
    delta = math.degrees(mission.tool.delta(mission.roof.alpha))
    cam = CameraConfig(mount_ypr_deg=(0.0, delta - 90.0, 0.0))
    return cam if cfg.binning == 1 else cam.binned(cfg.binning)


class FlightCamera:
    """Frames and fixes of the flight (module doc).

    Parameters
    ----------
    world : SimWorld
        The simulated world (its truth and its clock).
    mission : MissionConfig
        The believed mission (the shingle's shape the detector matches).
    cfg : VisionFixConfig
        Rate, latency, binning, lighting.
    seed : int
        The flight's seed.
    """

    def __init__(self, world: SimWorld, mission: MissionConfig, cfg: VisionFixConfig, seed: int):
        from aeroroof.vision.render import CameraRenderer
        from aeroroof.vision.scene import Lighting
        from aeroroof.vision.shingle import shingle_model

        self.world = world
        self.cfg = cfg
        self.cam = flight_camera(mission, cfg)
        self.sm = shingle_model(mission.shingle)
        self.renderer = CameraRenderer(world.true_mission, self.cam, scene=cfg.scene, seed=seed)
        self.renderer.set_lighting(Lighting(cfg.lighting))
        self.rng = np.random.default_rng([seed, CAMERA_RNG_TAG])
        self.wanted = False
        self.prior: tuple[np.ndarray, np.ndarray] | None = None
        """The target's predicted pose in C (R_S2C, t_S2C), set by the executive's side from
        its estimate and the believed geometry: of several shingles seen, the nearest."""
        self.prior_good = False
        """The prior is a recent fix carried by the estimate: track the edges close in."""
        self._next_t = -np.inf
        self._pending: list[CameraFix] = []
        self.frames = 0
        self.fixes = 0
        self.tracked = 0
        R_R2G = np.asarray(world.true_mission.roof.T_R2G().R, float)
        self._n_G = R_R2G[:, 2]
        self._corner_G = np.asarray(world.true_mission.roof.T_R2G().t, float)

    def close(self) -> None:
        """Free the renderer."""
        self.renderer.close()

    def _expose(self, t: float) -> CameraFix:
        from aeroroof.vision.detect import detect_shingle

        st = self.world.readout.true_state()
        yaw, pitch, roll = (float(a) for a in st.euler)
        R_V2G = matrix_from_euler_zyx(yaw, pitch, roll)
        R_C2G = R_V2G @ self.cam.R_C2V()
        p_C_G = np.asarray(st.p_G, float) + R_V2G @ np.asarray(self.cam.mount_pos_V_m, float)
        depth = float((self._corner_G - p_C_G) @ self._n_G)
        img = self.renderer.render(
            R_C2G, p_C_G, np.asarray(st.v_G, float), max(depth, 0.1),
            seed=int(self.rng.integers(_NOISE_SEED_MAX)),
        )  # fmt: skip
        det = detect_shingle(img, self.cam, self.sm, self.prior, track=self.prior_good)
        if det.ok and det.mode == "tracked":
            self.tracked += 1
        self.frames += 1
        t_av = t + self.cfg.latency_s
        if not det.ok or det.pose is None:
            return CameraFix(t, t_av, False, det.reason.value if det.reason else "no fix")
        self.fixes += 1
        p = det.pose
        return CameraFix(t, t_av, True, "", p.R_M2C, p.t_M2C, p.cov)

    def poll(self, t: float) -> list[CameraFix]:
        """Expose a frame at ``t`` if wanted and due; return the fixes available by ``t``."""
        if self.wanted and t >= self._next_t - 1e-9:
            self._pending.append(self._expose(t))
            self._next_t = t + 1.0 / self.cfg.fix_rate_hz
        ready = [f for f in self._pending if f.t_available <= t + 1e-9]
        self._pending = [f for f in self._pending if f.t_available > t + 1e-9]
        return ready
