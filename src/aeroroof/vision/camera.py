"""The onboard camera: a global-shutter module's intrinsics, lens distortion, exposure, noise.

:class:`CameraConfig` holds the figures of an OmniVision OV9281 module (1280 x 800 pixels of
3 um, global shutter, up to 120 fps: OmniVision's OV9281 product brief) behind a wide M12
lens, and the camera's mount on the vehicle (C in V). The camera frame C is OpenCV's: x right,
y down, z along the optical axis; pixels (u, v) from the top-left pixel's centre.

The lens model is Brown-Conrady (OpenCV's ``k1, k2, p1, p2, k3``): for normalised pinhole
coordinates ``(x, y)``, ``r^2 = x^2 + y^2``,
``x_d = x (1 + k1 r^2 + k2 r^4 + k3 r^6) + 2 p1 x y + p2 (r^2 + 2 x^2)`` and
``y_d = y (1 + k1 r^2 + k2 r^4 + k3 r^6) + p1 (r^2 + 2 y^2) + 2 p2 x y``; then
``u = fx x_d + cx``, ``v = fy y_d + cy``. :func:`distort_normalized` is that closed form and
:func:`undistort_normalized` its fixed-point inverse.

Noise (:func:`add_sensor_noise`): shot noise (Poisson in electrons of a full well) and read
noise (Gaussian, electrons), then 8-bit quantisation; seeded.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np
from pydantic import Field, model_validator

from aeroroof.config.base import Frozen
from aeroroof.geometry.rotations import matrix_from_euler_zyx

__all__ = [
    "CameraConfig",
    "R_C2V_BASE",
    "add_sensor_noise",
    "distort_normalized",
    "project_points",
    "undistort_normalized",
    "undistort_pixels",
]

#: C's axes in V with the mount at zero angles: optical axis forward (x_V), image right = y_V
#: (right), image down = z_V (down). Columns: x_C, y_C, z_C in V.
R_C2V_BASE = np.array([[0.0, 0.0, 1.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]])
#: Fixed-point iterations of :func:`undistort_normalized` (converges to < 1e-12 in the field
#: of view of the default lens).
UNDISTORT_ITERATIONS = 20
#: Checks of a camera: largest principal point offset (px), mount distance from the vehicle's
#: centre (m), least slope of the lens's radial mapping, how far past the image corners it must
#: hold (factor), and how far out (undistorted, factor of the corners) it is searched.
PRINCIPAL_OFFSET_MAX_PX = 100.0
MOUNT_REACH_MAX_M = 1.0
LENS_MIN_SLOPE = 0.3
LENS_CHECK_REACH = 1.05
LENS_SEARCH_REACH = 3.0


class CameraConfig(Frozen):
    """A global-shutter camera on the vehicle (default: OV9281 behind a 1.8 mm M12 lens)."""

    width_px: int = Field(
        1280, ge=16, le=8192, description="image width (px); OV9281: 1280 (product brief)"
    )
    height_px: int = Field(
        800, ge=16, le=8192, description="image height (px); OV9281: 800 (product brief)"
    )
    pixel_size_m: float = Field(
        3.0e-6, gt=0.0, le=1e-4, description="pixel pitch (m); OV9281: 3 um (product brief)"
    )
    focal_length_m: float = Field(
        1.8e-3,
        gt=0.0,
        le=0.1,
        description="lens focal length (m); a wide M12 lens, 1.8 mm (assumed; 94 deg HFOV)",
    )
    principal_offset_px: tuple[float, float] = Field(
        (3.5, -2.0),
        description="principal point minus the image centre (u, v) (px); assumed assembly error",
    )
    distortion: tuple[float, float, float, float, float] = Field(
        (-0.12, 0.02, 0.0004, -0.0003, 0.0),
        description="Brown-Conrady k1, k2, p1, p2, k3 (OpenCV order); typical of a calibrated "
        "wide M12 lens (assumed, not a published figure)",
    )
    frame_rate_hz: float = Field(
        60.0, gt=0.0, le=120.0, description="frame rate (Hz); OV9281: up to 120 at 1280x800"
    )
    exposure_s: float = Field(
        2.0e-3, gt=0.0, le=0.05, description="exposure time (s), global shutter"
    )
    full_well_e: float = Field(
        6000.0, gt=0.0, le=1e6, description="electrons at full scale (e-); assumed"
    )
    read_noise_e: float = Field(3.0, ge=0.0, le=100.0, description="read noise (e- rms); assumed")
    auto_exposure: bool = Field(
        True,
        description="AEC/AGC on (vision/exposure.py): the exposure, then the analog gain, "
        "rise from the nominal exposure_s until the frame's mean reaches aec_target_mean, as "
        "a real module's loop does; off: the fixed nominal exposure at unit gain",
    )
    aec_target_mean: float = Field(
        100.0,
        gt=0.0,
        le=255.0,
        description="the AEC's target frame mean (grey levels): 100, about 40 % of full "
        "scale, inside the usual 35-50 % stable band of a sensor's AEC (assumed)",
    )
    aec_max_exposure_s: float = Field(
        8.0e-3,
        gt=0.0,
        le=0.05,
        description="longest exposure the AEC sets (s): 8 ms, half the 60 Hz frame period; "
        "motion blur 0.7 px at full resolution at the approach's 0.15 m/s at 1 m (f 600 px)",
    )
    aec_max_gain: float = Field(
        8.0,
        ge=1.0,
        le=64.0,
        description="highest analog gain the AGC sets (-): 8x, a conservative figure for an "
        "OV-class global-shutter sensor's analog gain (assumed, below the datasheet range)",
    )
    blur_subframes_max: int = Field(
        6, ge=1, le=32, description="most sub-frame renders averaged for motion blur"
    )
    mount_pos_V_m: tuple[float, float, float] = Field(
        (0.18, 0.0, 0.06), description="camera centre in V (m), forward-right-down"
    )
    mount_ypr_deg: tuple[float, float, float] = Field(
        (0.0, -25.0, 0.0),
        description="mount yaw, pitch, roll (deg, ZYX about V) applied to the forward-looking "
        "camera; negative pitch looks down",
    )

    @model_validator(mode="after")
    def _check(self) -> CameraConfig:
        if max(abs(v) for v in self.principal_offset_px) > PRINCIPAL_OFFSET_MAX_PX:
            raise ValueError(
                f"principal_offset_px must be within +-{PRINCIPAL_OFFSET_MAX_PX} px, got "
                f"{self.principal_offset_px}"
            )
        if max(abs(v) for v in self.mount_pos_V_m) > MOUNT_REACH_MAX_M:
            raise ValueError(
                f"mount_pos_V_m must be within {MOUNT_REACH_MAX_M} m of the vehicle's centre, "
                f"got {self.mount_pos_V_m}"
            )
        if any(abs(v) > 180.0 for v in self.mount_ypr_deg) or abs(self.mount_ypr_deg[1]) > 90:
            raise ValueError(f"mount_ypr_deg: yaw, roll within +-180, pitch +-90, got "
                             f"{self.mount_ypr_deg}")  # fmt: skip
        # the lens must map radius to radius one to one until the distorted radius reaches
        # past the image's corners (else the image cannot be undistorted):
        # r_d = r (1 + k1 r^2 + k2 r^4 + k3 r^6) rising with r
        k1, k2, _, _, k3 = self.distortion
        half = np.hypot(self.width_px, self.height_px) / 2 / self.f_px
        r = np.linspace(0.0, LENS_SEARCH_REACH * half, 2000)
        r_d = r * (1 + k1 * r**2 + k2 * r**4 + k3 * r**6)
        slope = 1 + 3 * k1 * r**2 + 5 * k2 * r**4 + 7 * k3 * r**6
        folds = np.flatnonzero(slope <= LENS_MIN_SLOPE)
        reach = r_d[folds[0]] if len(folds) else r_d[-1]
        if reach < LENS_CHECK_REACH * half:
            raise ValueError(
                f"distortion {self.distortion}: the lens folds back at a distorted radius of "
                f"{reach:.2f} (normalised), inside the image's corners ({half:.2f}); use "
                "smaller k1, k2, k3"
            )
        return self

    @property
    def f_px(self) -> float:
        """Focal length in pixels."""
        return self.focal_length_m / self.pixel_size_m

    def K(self) -> np.ndarray:
        """Camera matrix, shape (3, 3)."""
        cx = (self.width_px - 1) / 2 + self.principal_offset_px[0]
        cy = (self.height_px - 1) / 2 + self.principal_offset_px[1]
        return np.array([[self.f_px, 0.0, cx], [0.0, self.f_px, cy], [0.0, 0.0, 1.0]])

    def dist(self) -> np.ndarray:
        """Distortion coefficients ``k1, k2, p1, p2, k3``, shape (5,)."""
        return np.asarray(self.distortion, float)

    def R_C2V(self) -> np.ndarray:
        """Camera axes in V, shape (3, 3)."""
        y, p, r = np.radians(self.mount_ypr_deg)
        return matrix_from_euler_zyx(y, p, r) @ R_C2V_BASE

    def binned(self, factor: int) -> CameraConfig:
        """Return this camera at ``1/factor`` resolution (pixels ``factor`` times larger).

        The field of view, the lens and the noise per pixel are kept.
        """
        off = self.principal_offset_px
        return self.model_copy(
            update={
                "width_px": self.width_px // factor,
                "height_px": self.height_px // factor,
                "pixel_size_m": self.pixel_size_m * factor,
                "principal_offset_px": (off[0] / factor, off[1] / factor),
            }
        )


def distort_normalized(xy: np.ndarray, dist: np.ndarray) -> np.ndarray:
    """Apply Brown-Conrady distortion to normalised coordinates.

    Parameters
    ----------
    xy : ndarray, shape (N, 2)
        Pinhole coordinates ``(X/Z, Y/Z)``.
    dist : ndarray, shape (5,)
        ``k1, k2, p1, p2, k3``.

    Returns
    -------
    ndarray, shape (N, 2)
        Distorted normalised coordinates.
    """
    k1, k2, p1, p2, k3 = np.asarray(dist, float)
    x, y = np.asarray(xy, float).T
    r2 = x * x + y * y
    radial = 1 + k1 * r2 + k2 * r2**2 + k3 * r2**3
    xd = x * radial + 2 * p1 * x * y + p2 * (r2 + 2 * x * x)
    yd = y * radial + p1 * (r2 + 2 * y * y) + 2 * p2 * x * y
    return np.column_stack([xd, yd])


def undistort_normalized(xy_d: np.ndarray, dist: np.ndarray) -> np.ndarray:
    """Invert :func:`distort_normalized` by fixed-point iteration.

    Parameters
    ----------
    xy_d : ndarray, shape (N, 2)
        Distorted normalised coordinates.
    dist : ndarray, shape (5,)
        ``k1, k2, p1, p2, k3``.

    Returns
    -------
    ndarray, shape (N, 2)
        Pinhole coordinates.
    """
    k1, k2, p1, p2, k3 = np.asarray(dist, float)
    xd, yd = np.asarray(xy_d, float).T
    x, y = xd.copy(), yd.copy()
    for _ in range(UNDISTORT_ITERATIONS):
        r2 = x * x + y * y
        radial = 1 + k1 * r2 + k2 * r2**2 + k3 * r2**3
        dx = 2 * p1 * x * y + p2 * (r2 + 2 * x * x)
        dy = p1 * (r2 + 2 * y * y) + 2 * p2 * x * y
        x, y = (xd - dx) / radial, (yd - dy) / radial
    return np.column_stack([x, y])


@lru_cache(maxsize=8)
def _undistort_table(cam: CameraConfig) -> np.ndarray:
    """:func:`undistort_normalized` of every pixel centre, shape (height_px, width_px, 2)."""
    K = cam.K()
    u, v = np.meshgrid(np.arange(cam.width_px, dtype=float), np.arange(cam.height_px, dtype=float))
    uv = np.column_stack([u.ravel(), v.ravel()])
    xy = undistort_normalized((uv - K[:2, 2]) / [K[0, 0], K[1, 1]], cam.dist())
    return xy.reshape(cam.height_px, cam.width_px, 2)


def undistort_pixels(cam: CameraConfig, px: np.ndarray) -> np.ndarray:
    """Pinhole (undistorted) normalised coordinates of distorted pixels.

    The same values as :func:`undistort_normalized` of ``(px - c) / f``; for whole pixels
    inside the image (an outline's points) they come from a table computed once per camera
    (the fixed-point iteration costs ~2 ms per outline).

    Parameters
    ----------
    cam : CameraConfig
        Intrinsics and distortion.
    px : ndarray, shape (N, 2)
        Pixel coordinates (u, v).

    Returns
    -------
    ndarray, shape (N, 2)
    """
    px = np.asarray(px, float).reshape(-1, 2)
    iu = px.astype(np.intp)
    whole = bool(np.all(iu == px))
    inside = whole and bool(
        np.all((iu >= 0) & (iu < [cam.width_px, cam.height_px]))
    )  # fmt: skip
    if inside:
        return _undistort_table(cam)[iu[:, 1], iu[:, 0]]
    K = cam.K()
    return undistort_normalized((px - K[:2, 2]) / [K[0, 0], K[1, 1]], cam.dist())


def project_points(cam: CameraConfig, p_C: np.ndarray) -> np.ndarray:
    """Project points given in C to distorted pixels (the closed form of the module doc).

    Parameters
    ----------
    cam : CameraConfig
        Intrinsics and distortion.
    p_C : ndarray, shape (N, 3)
        Points in C (m), in front of the camera (z > 0).

    Returns
    -------
    ndarray, shape (N, 2)
        Pixel coordinates (u, v).
    """
    p = np.asarray(p_C, float).reshape(-1, 3)
    xy = distort_normalized(p[:, :2] / p[:, 2:3], cam.dist())
    K = cam.K()
    return np.column_stack([K[0, 0] * xy[:, 0] + K[0, 2], K[1, 1] * xy[:, 1] + K[1, 2]])


def add_sensor_noise(img: np.ndarray, cam: CameraConfig, seed: int) -> np.ndarray:
    """Shot and read noise on an 8-bit image, quantised back to 8 bits.

    Parameters
    ----------
    img : ndarray, shape (H, W) or (H, W, 3), float or uint8
        Exposure as digital numbers 0..255 (255 = full well).
    cam : CameraConfig
        Full well and read noise.
    seed : int
        Seed of the draws.

    Returns
    -------
    ndarray of uint8, same shape
    """
    rng = np.random.default_rng(seed)
    e = np.clip(np.asarray(img, float), 0.0, 255.0) * (cam.full_well_e / 255.0)
    noisy = rng.poisson(e).astype(float) + rng.normal(0.0, cam.read_noise_e, e.shape)
    return np.clip(np.rint(noisy * (255.0 / cam.full_well_e)), 0, 255).astype(np.uint8)
