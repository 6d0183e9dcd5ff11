"""Where the final approach's localisation comes from: motion capture, onboard vision, or both.

The ``sim.localisation`` section (issue 16, item 3). ``mode: mocap`` (the default) is today's
flight, bit-identical: the autopilot's estimate is the motion-capture one and the executive
aims at the planned nail points. ``mode: vision`` models a roof without a mocap lab: the
autopilot's position estimate is a GNSS-grade EKF (:class:`GnssConfig`,
:mod:`aeroroof.sim.gnss`), and the nail points relative to the vehicle come from the onboard
camera (:class:`VisionFixConfig`, :mod:`aeroroof.vision.in_flight`, fused by
:mod:`aeroroof.vision.fusion` and :mod:`aeroroof.executive.reaim`). ``mode: both`` keeps the
mocap estimate and adds the vision update of the nail points.

New randomness (the GNSS error, the camera's noise) is drawn from generators of its own,
``np.random.default_rng([seed, tag])`` with :data:`GNSS_RNG_TAG` / :data:`CAMERA_RNG_TAG`, and
only when the mode asks for it: the world's noise block is untouched.
"""

from __future__ import annotations

from enum import StrEnum

from pydantic import Field

from aeroroof.config.base import Frozen
from aeroroof.config.vision_scene import VisionSceneConfig

__all__ = [
    "CAMERA_RNG_TAG",
    "GNSS_RNG_TAG",
    "GnssConfig",
    "LocalisationConfig",
    "LocalisationMode",
    "VisionFixConfig",
]

#: Tags of the generators of this feature (``default_rng([seed, tag])``): never the world's.
GNSS_RNG_TAG = 16_001
CAMERA_RNG_TAG = 16_002


class LocalisationMode(StrEnum):
    """What localises the vehicle against the shingle for the final approach."""

    MOCAP = "mocap"
    """Motion capture only (today's flight, the default)."""
    VISION = "vision"
    """A GNSS-grade estimate, and the nail points relative to the vehicle from the camera."""
    BOTH = "both"
    """The motion-capture estimate, and the nail points updated from the camera."""


class GnssConfig(Frozen):
    """A GNSS-grade EKF position error: a slowly drifting bias (``mode: vision`` only).

    Per axis of G the error ``b`` follows ``b' = -b / bias_time_constant_s + r`` with the
    rate ``r`` a first-order Gauss-Markov process (``rate_std_m_s``, ``rate_time_constant_s``):
    smooth over seconds (the EKF fuses GNSS velocity, EK3_VELNE_M_NSE 0.3 m/s, so its
    position does not jump) and wandering by tens of cm over minutes. Both start from their
    stationary spread. The horizontal spread of the defaults is about 0.2 m (1 sigma): well
    inside EK3_POSNE_M_NSE 0.5 m, the EKF's own GNSS position noise (realism.md sec. 2).
    """

    rate_std_m_s: float = Field(
        0.004,
        ge=0.0,
        le=1.0,
        description="1 sigma of the error's drift rate per horizontal axis (m/s); a hovering "
        "GNSS copter wanders by centimetres per second (engineering assumption, consistent "
        "with EK3_POSNE_M_NSE 0.5 m and EK3_VELNE_M_NSE 0.3 m/s, realism.md sec. 2)",
    )
    rate_time_constant_s: float = Field(
        20.0,
        gt=0.0,
        le=3600.0,
        description="correlation time of the drift rate (s): multipath and atmosphere change "
        "over tens of seconds (engineering assumption)",
    )
    bias_time_constant_s: float = Field(
        120.0,
        gt=0.0,
        le=36000.0,
        description="time the error takes to forget itself (s); with the rate figures, about "
        "0.2 m horizontal 1 sigma (tens of cm: the brief; assumption)",
    )
    vertical_factor: float = Field(
        1.5,
        ge=0.0,
        le=10.0,
        description="vertical error spread over horizontal (-): GNSS vertical is about 1.5x "
        "worse (engineering assumption; baro height drifts too, EK3_ALT_M_NSE 2.0 m)",
    )


class VisionFixConfig(Frozen):
    """The camera in the loop and the fusion's limits (``mode: vision`` and ``both``)."""

    fix_rate_hz: float = Field(
        5.0,
        gt=0.0,
        le=60.0,
        description="camera fixes per second in flight (Hz); the OV9281 runs at 60 fps, but a "
        "CPU render costs about 45 ms a frame at 640x400 here: 5 Hz keeps a flight's renders "
        "near 10 s of CPU; the frame is exposed on an executive tick (rate rounded to one)",
    )
    latency_s: float = Field(
        0.06,
        ge=0.0,
        le=1.0,
        description="exposure to the fix reaching the executive (s): half the 2 ms exposure, "
        "8 ms readout (OV9281 at 120 fps), detection ~7 ms here at 640x400, x4 for a "
        "Raspberry-Pi-class companion (~30 ms), plus the link and a tick (derived)",
    )
    binning: int = Field(
        2,
        ge=1,
        le=8,
        description="sensor binning of the flight camera (-): 2 gives 640x400, pose error "
        "~1-4 mm at 0.6-1.4 m (measured with bench/vision.py's views)",
    )
    lighting: str = Field(
        "sun_high",
        pattern="^(sun_high|sun_low|overcast)$",
        description="lighting case of the scene (aeroroof.vision.scene.Lighting)",
    )
    max_fix_age_s: float = Field(
        4.0,
        gt=0.0,
        le=30.0,
        description="freshness bound (s): the executive starts an approach only with a fix "
        "younger than this and ends the attempt (retract) when the last fix grows older while "
        "approaching or pressing; in the last ~0.4 m of the approach the whole shingle does "
        "not fit the view (about 3 s at 15 cm/s): the edge tracker keeps fixes coming there",
    )
    no_fix_wait_s: float = Field(
        6.0,
        gt=0.0,
        le=120.0,
        description="longest hold at a safety point waiting for a fresh, converged fix (s); "
        "then the nail is skipped (logged), never a blind press",
    )
    converge_tol_m: float = Field(
        0.01,
        gt=0.0,
        le=0.5,
        description="the re-aim is converged when the applied aim is within this of the "
        "fused one (m); below the 15 mm half band",
    )
    aim_slew_m_s: float = Field(
        0.08,
        gt=0.0,
        le=2.0,
        description="fastest change of the applied aim (m/s): a step would look like a gust "
        "to the executive's tracking monitor; about half the approach speed",
    )
    max_sigma_m: float = Field(
        0.01,
        gt=0.0,
        le=0.5,
        description="a fix whose nail point has a larger 1 sigma (m, largest axis) is not used",
    )
    gate_m: float = Field(
        0.1,
        gt=0.0,
        le=5.0,
        description="a fix whose nail point is farther than this from the fused one (m) after "
        "the first is an outlier and not used",
    )
    attitude_sigma_rad: float = Field(
        0.005,
        ge=0.0,
        le=0.1,
        description="1 sigma of the estimated attitude's error (rad) that a fix's nail point "
        "inherits over its lever from the tooltip (the part that does not cancel at contact); "
        "0.3 deg: an accelerometer bias of 0.05 m/s^2 (sim.sensors) tilts the level estimate "
        "so much; it makes near fixes weigh more than far ones",
    )
    scene: VisionSceneConfig = Field(
        VisionSceneConfig(),
        description="what the in-flight camera's scene holds around the target: the laid "
        "roof by default (courses below, neighbours, dark-on-dark edges), or the lone shingle",
    )
    drift_m_rt_s: float = Field(
        0.004,
        ge=0.0,
        le=1.0,
        description="process noise of the fused aim (m/sqrt(s)): how fast the estimate's "
        "frame may drift against the roof (the GNSS drift rate; assumption)",
    )


class LocalisationConfig(Frozen):
    """``sim.localisation``: mode, GNSS-grade estimate, the camera's fixes."""

    mode: LocalisationMode = Field(
        LocalisationMode.MOCAP,
        description="mocap (default: today's flight), vision (GNSS-grade estimate and camera "
        "fixes) or both (mocap estimate and camera fixes)",
    )
    gnss: GnssConfig = GnssConfig()
    vision: VisionFixConfig = VisionFixConfig()

    @property
    def uses_camera(self) -> bool:
        """Whether the camera's fixes re-aim the executive."""
        return self.mode != LocalisationMode.MOCAP

    @property
    def uses_gnss(self) -> bool:
        """Whether the estimate is GNSS-grade."""
        return self.mode == LocalisationMode.VISION
