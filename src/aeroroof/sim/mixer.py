"""The octo-X motor table (ArduPilot AP_MotorsMatrix, MOTOR_FRAME_OCTA / X) and rotor layout.

Roll factor ``cos(angle + 90 deg)``, pitch factor ``cos(angle)``, yaw factor -1 for CW and +1
for CCW motors; roll and pitch factors are normalised so the largest is 0.5 and yaw factors
are +-0.5, as ``AP_MotorsMatrix::normalise_rpy_factors`` does.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

__all__ = ["OCTO_X_TABLE", "Spin", "MixerTable", "octo_x_mixer"]

#: (motor number, angle from forward positive to the right (deg), spin) from ardupilot.md.
OCTO_X_TABLE: tuple[tuple[int, float, str], ...] = (
    (1, 22.5, "CW"),
    (2, -157.5, "CW"),
    (3, 67.5, "CCW"),
    (4, 157.5, "CCW"),
    (5, -22.5, "CCW"),
    (6, -112.5, "CCW"),
    (7, -67.5, "CW"),
    (8, 112.5, "CW"),
)
#: ArduPilot normalises roll, pitch and yaw factors to this largest magnitude.
FACTOR_NORM = 0.5


class Spin:
    """Propeller spin seen from above and ArduPilot's yaw factor sign."""

    CW = -1.0
    CCW = 1.0


@dataclass(frozen=True)
class MixerTable:
    """Per-motor factors and geometry, in motor-number order.

    Attributes
    ----------
    roll, pitch, yaw : ndarray, shape (8,)
        Normalised mixer factors (-).
    spin : ndarray, shape (8,)
        -1 for CW, +1 for CCW (ArduPilot's raw yaw factor).
    p_rotor_V : ndarray, shape (8, 3)
        Rotor hub positions in V, FRD (m), in the rotor plane (z_V = 0).
    """

    roll: np.ndarray
    pitch: np.ndarray
    yaw: np.ndarray
    spin: np.ndarray
    p_rotor_V: np.ndarray


def octo_x_mixer(arm_radius_m: float) -> MixerTable:
    """Build the octo-X table for rotors on a ring of radius ``arm_radius_m`` (m)."""
    ang = np.radians([a for _, a, _ in OCTO_X_TABLE])
    spin = np.array([Spin.CW if s == "CW" else Spin.CCW for _, _, s in OCTO_X_TABLE])
    roll = np.cos(ang + math.pi / 2)
    pitch = np.cos(ang)
    rp_max = max(np.abs(roll).max(), np.abs(pitch).max())
    p_rotor_V = np.stack(
        [arm_radius_m * np.cos(ang), arm_radius_m * np.sin(ang), np.zeros(ang.size)], axis=1
    )
    return MixerTable(
        roll=roll * FACTOR_NORM / rp_max,
        pitch=pitch * FACTOR_NORM / rp_max,
        yaw=spin * FACTOR_NORM,
        spin=spin,
        p_rotor_V=p_rotor_V,
    )
