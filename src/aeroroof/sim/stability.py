"""Divergence check of the MuJoCo state: the simulator never reports a flight it did not fly.

MuJoCo resets the state when an acceleration becomes non-finite (``mjWARN_BADQACC``) and goes
on, so an unstable simulation can look like a take-off, an abort and a landing. The check
reads the state once per executive tick (it changes nothing, so stable runs stay
bit-identical) and ends the run with :class:`SimulationUnstableError` on a non-finite position or
velocity, a warning of MuJoCo's about a bad state, or a speed no vehicle of this kind reaches.
"""

from __future__ import annotations

import math

import mujoco
import numpy as np

from aeroroof.config.errors import ConfigError

__all__ = ["MAX_RATE_RAD_S", "MAX_SPEED_M_S", "SimulationUnstableError", "instability"]

MAX_SPEED_M_S = 100.0
"""The vehicle moving faster than this (m/s) means the integration has diverged: it tops out
near 20 m/s."""
MAX_RATE_RAD_S = 100.0
"""The vehicle turning faster than this (rad/s, ~16 turns a second) means the same."""
FREE_JOINT_DOFS = 6
"""The vehicle's free joint comes first in qvel: linear (3, m/s) then angular (3, rad/s)."""
_BAD_STATE_WARNINGS = (
    ("badqacc", mujoco.mjtWarning.mjWARN_BADQACC),
    ("badqpos", mujoco.mjtWarning.mjWARN_BADQPOS),
    ("badqvel", mujoco.mjtWarning.mjWARN_BADQVEL),
)


class SimulationUnstableError(ConfigError):
    """The simulation diverged; the message gives the reason and the sim time.

    A ConfigError: with every input checked at load, what is left to make a stable model
    diverge is an input at the edge of what it can integrate (wind, stiffness, gains).
    """


def instability(data: mujoco.MjData, qvel: np.ndarray, qpos: np.ndarray) -> str | None:
    """Why the state is not a physical one, or None when it is.

    Parameters
    ----------
    data : mujoco.MjData
        The world's data (its warning counters).
    qvel, qpos : ndarray
        Its generalised velocity and position, the vehicle's free joint first.

    Returns
    -------
    str or None
        The reason (non-finite state, MuJoCo warning, a speed above :data:`MAX_SPEED_M_S`
        or a rate above :data:`MAX_RATE_RAD_S`).
    """
    counts = data.warning.number  # one read of all counters, not one struct per warning
    for name, w in _BAD_STATE_WARNINGS:
        if counts[w] > 0:
            return f"MuJoCo warning {name} (a non-finite or exploding state was reset)"
    if not (np.isfinite(qpos).all() and np.isfinite(qvel).all()):
        return "non-finite position or velocity"
    speed = math.sqrt(float(qvel[0] ** 2 + qvel[1] ** 2 + qvel[2] ** 2))
    if speed > MAX_SPEED_M_S:
        return f"vehicle speed {speed:.3g} m/s, above {MAX_SPEED_M_S:g} m/s"
    rate = math.sqrt(float(qvel[3] ** 2 + qvel[4] ** 2 + qvel[5] ** 2))
    if rate > MAX_RATE_RAD_S:
        return f"vehicle rate {rate:.3g} rad/s, above {MAX_RATE_RAD_S:g} rad/s"
    return None
