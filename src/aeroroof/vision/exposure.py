"""Auto-exposure and gain (AEC/AGC) of the global-shutter module, and the exposure's noise.

A real camera module does not keep a fixed exposure: its AEC/AGC loop (on the sensor or in
the companion's driver) meters the frame's mean and moves the exposure time, then the analog
gain, until the mean sits at its target, within the sensor's limits. The simulated renderer
gives the scene's light as digital numbers at the camera's nominal exposure
(``CameraConfig.exposure_s``: 255 = a full well in that time); :func:`aec_settings` turns the
scene's metered mean into the settled exposure and gain:

- the brightness factor wanted is ``k = aec_target_mean / mean`` (at least 1: the nominal
  exposure is the shortest, the least motion blur; a scene brighter than the target keeps it);
- the exposure takes it first, up to ``aec_max_exposure_s`` (a longer exposure collects more
  electrons: the shot noise falls relative to the signal, the motion blur grows);
- the analog gain takes the rest, up to ``aec_max_gain`` (it multiplies signal, shot noise
  and read noise alike: contrast in grey levels, no better signal to noise);
- past both limits the frame stays darker than the target (nothing is clamped silently: the
  returned factor says how far it got).

:func:`expose` is the sensor then: electrons ``DN * (exposure / nominal) * full_well / 255``
clipped at the full well, Poisson shot noise plus Gaussian read noise (electrons), times the
gain back to digital numbers, clipped at 255 and quantised. At a factor of 1 it draws exactly
what :func:`aeroroof.vision.camera.add_sensor_noise` draws.

The loop settles in a few frames at the sensor's 60 Hz; the simulation meters the frame it
renders (the scene changes little in the 17 ms between sensor frames), so a settled AEC is
assumed at every frame rendered (the flight's 5 Hz frames are ~12 sensor frames apart).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from aeroroof.vision.camera import CameraConfig

__all__ = ["ExposureSettings", "aec_settings", "expose"]


@dataclass(frozen=True)
class ExposureSettings:
    """What the AEC settled on.

    Attributes
    ----------
    exposure_s : float
        Exposure time (s), from the nominal ``exposure_s`` to ``aec_max_exposure_s``.
    gain : float
        Analog gain (-), from 1 to ``aec_max_gain``.
    """

    exposure_s: float
    gain: float

    def factor(self, cam: CameraConfig) -> float:
        """Brightness against the nominal exposure at unit gain (-)."""
        return self.exposure_s / cam.exposure_s * self.gain


def aec_settings(scene_mean_dn: float, cam: CameraConfig) -> ExposureSettings:
    """Settled exposure and gain for a scene of mean ``scene_mean_dn`` at the nominal exposure.

    Parameters
    ----------
    scene_mean_dn : float
        The frame's mean (grey levels 0..255) at the nominal exposure and unit gain.
    cam : CameraConfig
        Nominal exposure, the AEC's target and limits; ``auto_exposure`` off: the nominal.

    Returns
    -------
    ExposureSettings
    """
    if not cam.auto_exposure:
        return ExposureSettings(cam.exposure_s, 1.0)
    k = cam.aec_target_mean / max(float(scene_mean_dn), 1e-6)
    if k <= 1.0:
        return ExposureSettings(cam.exposure_s, 1.0)
    t = min(cam.exposure_s * k, max(cam.aec_max_exposure_s, cam.exposure_s))
    g = min(k * cam.exposure_s / t, cam.aec_max_gain)
    return ExposureSettings(t, max(g, 1.0))


def expose(
    img_dn: np.ndarray, cam: CameraConfig, settings: ExposureSettings, seed: int | None
) -> np.ndarray:
    """Make the sensor's frame: electrons, shot and read noise, gain, 8 bits (module doc).

    Parameters
    ----------
    img_dn : ndarray, float or uint8, shape (H, W) or (H, W, 3)
        The scene at the nominal exposure (grey levels, 255 = full well).
    cam : CameraConfig
        Nominal exposure, full well, read noise.
    settings : ExposureSettings
        Exposure and gain.
    seed : int or None
        Seed of the noise draws; None: no noise (the mean frame).

    Returns
    -------
    ndarray of uint8, same shape
    """
    scale = cam.full_well_e / 255.0
    e = np.clip(np.asarray(img_dn, float) * (settings.exposure_s / cam.exposure_s), 0.0, 255.0)
    e = e * scale
    if seed is not None:
        rng = np.random.default_rng(seed)
        e = rng.poisson(e).astype(float) + rng.normal(0.0, cam.read_noise_e, e.shape)
    return np.clip(np.rint(e * (settings.gain / scale)), 0, 255).astype(np.uint8)
