"""Gain sets: ArduPilot parameters from YAML, and their conversion to SI (the one place).

``set1`` is ArduPilot Copter's defaults, ``set2`` the set tuned for this airframe (see the
header of ``sim/data/set2.yaml`` for how). A gain set file is a flat mapping of ArduPilot
parameter names to values in ArduPilot's units; missing names take the ArduPilot default.

One key is not a parameter: ``tuned_on`` (:data:`TUNED_ON_KEY`) lists the seeds and scenarios
the set was tuned on (:class:`TunedOn`), so that a test can fly other seeds than the ones the
gains were fitted to. Every bundled set has it; in a user's file it is optional.
"""

from __future__ import annotations

import copy
import math
from importlib import resources
from pathlib import Path
from typing import Any

import yaml
from pydantic import Field, ValidationError, field_validator

from aeroroof.config.base import Frozen
from aeroroof.config.gain_files import NOT_PARAMETERS
from aeroroof.config.loader import ConfigError, format_validation_error
from aeroroof.config.sim import BUNDLED_GAIN_SETS
from aeroroof.config.sim_gains import GainsConfig
from aeroroof.config.yamlsafe import read_yaml_file
from aeroroof.units import CDEG_PER_DEG, CM_PER_M

__all__ = [
    "BUNDLED_GAIN_SETS",
    "TUNED_ON_KEY",
    "TunedOn",
    "load_gains",
    "si_gains",
    "tuned_on",
    "tuned_seeds",
]

#: The top-level key of a gain set file that holds :class:`TunedOn`, not a parameter.
TUNED_ON_KEY = "tuned_on"

#: ArduPilot's legacy units: centimetres and centidegrees.
#: AC_PosControl scales the z-accel PID output (cm/s^2 in, throttle * 1000 out).
ACCZ_OUTPUT_SCALE = 1000.0
#: AC_AttitudeControl limits of the angle-error sqrt controller (deg/s^2).
ACCEL_RP_CONTROLLER_MIN_DEG_S2 = 40.0
ACCEL_RP_CONTROLLER_MAX_DEG_S2 = 720.0
ACCEL_Y_CONTROLLER_MIN_DEG_S2 = 10.0
ACCEL_Y_CONTROLLER_MAX_DEG_S2 = 120.0


class TunedOn(Frozen):
    """What a gain set was tuned on: the seeds and scenarios whose flights chose its values.

    A seed counts when any flight on it was used to pick or reject the gains (a tuning grid,
    or a test the candidates were judged by), since a test on such a seed grades the set on
    data it was fitted to.
    """

    seeds: list[int] = Field(
        description="simulator seeds (SimWorld seed) whose flights chose the gains; empty "
        "when the set was not tuned on this simulator"
    )
    slopes_deg: list[float] = Field(
        description="roof slopes flown while tuning (deg); empty when not tuned here"
    )
    winds: list[str] = Field(
        description="wind conditions flown while tuning, in words ('calm', or a gust's speed, "
        "direction and timing); empty when not tuned here"
    )
    note: str = Field(min_length=1, description="where these lists come from (the file header)")

    @field_validator("seeds")
    @classmethod
    def _seeds_unique_non_negative(cls, v: list[int]) -> list[int]:
        if any(s < 0 for s in v) or len(set(v)) != len(v):
            raise ValueError(f"expected distinct seeds >= 0, got {v}")
        return v

    @field_validator("slopes_deg")
    @classmethod
    def _slopes_in_range(cls, v: list[float]) -> list[float]:
        if any(not 0.0 <= s < 90.0 for s in v):
            raise ValueError(f"expected slopes in [0, 90) deg, got {v}")
        return v


_BUNDLED_PARSED: dict[str, Any] = {}
"""Bundled gain files as parsed, by name (a campaign worker loads one per flight)."""


def _read_gain_file(name_or_path: str) -> tuple[str, dict]:
    """Read a bundled gain set or a YAML file: its source label and its raw mapping."""
    if name_or_path in BUNDLED_GAIN_SETS:
        source = f"<bundled {name_or_path}.yaml>"
        if name_or_path not in _BUNDLED_PARSED:  # package data: parsed once per process
            res = resources.files("aeroroof.sim.data").joinpath(f"{name_or_path}.yaml")
            _BUNDLED_PARSED[name_or_path] = yaml.safe_load(res.read_text()) or {}
        data = copy.deepcopy(_BUNDLED_PARSED[name_or_path])  # the caller may change its copy
    else:
        p = Path(name_or_path)
        if not p.is_file():
            raise ConfigError(
                f"gain set {name_or_path!r}: expected one of {BUNDLED_GAIN_SETS} or a YAML file"
            )
        source = str(p)
        data = read_yaml_file(p, "gain set")[1] or {}
    if not isinstance(data, dict):
        raise ConfigError(f"{source}: expected a mapping of ArduPilot parameter names")
    return source, data


def load_gains(name_or_path: str) -> GainsConfig:
    """Load a bundled gain set (:data:`BUNDLED_GAIN_SETS`) or a YAML file of ArduPilot parameters.

    The file's :data:`TUNED_ON_KEY` entry, if any, is not a gain and is left out here (see
    :func:`tuned_on`).

    Parameters
    ----------
    name_or_path : str
        Name of a bundled set, or the path of a YAML mapping of ArduPilot parameter names.

    Returns
    -------
    GainsConfig
        The validated gains (ArduPilot's units).

    Raises
    ------
    ConfigError
        If the name is neither a bundled set nor a file, or the file is not a valid mapping.
    """
    source, data = _read_gain_file(name_or_path)
    params = {k: v for k, v in data.items() if k not in NOT_PARAMETERS}
    try:
        return GainsConfig.model_validate(params)
    except ValidationError as err:
        raise ConfigError(format_validation_error(err, source)) from None


def tuned_on(name_or_path: str) -> TunedOn | None:
    """Return the seeds and scenarios a gain set was tuned on (None if its file does not say).

    Parameters
    ----------
    name_or_path : str
        Name of a bundled set, or the path of a gain set YAML file.

    Returns
    -------
    TunedOn or None
        The file's :data:`TUNED_ON_KEY` entry; None when it has none (only user files may).

    Raises
    ------
    ConfigError
        If the file cannot be read or its entry is invalid.
    """
    source, data = _read_gain_file(name_or_path)
    if TUNED_ON_KEY not in data:
        return None
    try:
        return TunedOn.model_validate(data[TUNED_ON_KEY])
    except ValidationError as err:
        raise ConfigError(format_validation_error(err, f"{source} {TUNED_ON_KEY}")) from None


def tuned_seeds(gain_set: str) -> frozenset[int]:
    """Return the simulator seeds a gain set was tuned on (empty for set1, the defaults).

    Parameters
    ----------
    gain_set : str
        Name of a bundled set, or the path of a gain set YAML file.

    Returns
    -------
    frozenset of int
        The seeds of its :data:`TUNED_ON_KEY` entry.

    Raises
    ------
    ConfigError
        If the file does not say what it was tuned on: unknown is not "nothing".
    """
    t = tuned_on(gain_set)
    if t is None:
        raise ConfigError(
            f"gain set {gain_set!r}: expected a {TUNED_ON_KEY!r} entry saying which seeds it "
            "was tuned on, found none"
        )
    return frozenset(t.seeds)


def _rad(cdeg: float) -> float:
    return math.radians(cdeg / CDEG_PER_DEG)


def si_gains(g: GainsConfig) -> dict[str, float]:
    """Convert ArduPilot gains to the controller's constants in SI (m, s, rad; throttle 0..1).

    Returns
    -------
    dict of str to float
        Constants keyed by their field name in :data:`aeroroof.sim.records.PARAMS_DTYPE`.
    """
    acc_r, acc_p, acc_y = _rad(g.ATC_ACCEL_R_MAX), _rad(g.ATC_ACCEL_P_MAX), _rad(g.ATC_ACCEL_Y_MAX)
    rp_lo, rp_hi = (
        math.radians(ACCEL_RP_CONTROLLER_MIN_DEG_S2),
        math.radians(ACCEL_RP_CONTROLLER_MAX_DEG_S2),
    )
    y_lo, y_hi = (
        math.radians(ACCEL_Y_CONTROLLER_MIN_DEG_S2),
        math.radians(ACCEL_Y_CONTROLLER_MAX_DEG_S2),
    )
    return {
        "posxy_p": g.PSC_POSXY_P,
        "velxy_p": g.PSC_VELXY_P,
        "velxy_i": g.PSC_VELXY_I,
        "velxy_d": g.PSC_VELXY_D,
        "velxy_imax": g.PSC_VELXY_IMAX / CM_PER_M,
        "velxy_flte_hz": g.PSC_VELXY_FLTE,
        "velxy_fltd_hz": g.PSC_VELXY_FLTD,
        "posz_p": g.PSC_POSZ_P,
        "velz_p": g.PSC_VELZ_P,
        # throttle = P * err[cm/s^2] / 1000 = P * err[m/s^2] * 100 / 1000
        "accz_p": g.PSC_ACCZ_P * CM_PER_M / ACCZ_OUTPUT_SCALE,
        "accz_i": g.PSC_ACCZ_I * CM_PER_M / ACCZ_OUTPUT_SCALE,
        "accz_d": g.PSC_ACCZ_D * CM_PER_M / ACCZ_OUTPUT_SCALE,
        "accz_imax": g.PSC_ACCZ_IMAX / ACCZ_OUTPUT_SCALE,
        "accz_flte_hz": g.PSC_ACCZ_FLTE,
        "accel_xy_max": g.WPNAV_ACCEL / CM_PER_M,
        "accel_z_max": g.WPNAV_ACCEL_Z / CM_PER_M,
        "speed_xy": g.WPNAV_SPEED / CM_PER_M,
        "speed_up": g.WPNAV_SPEED_UP / CM_PER_M,
        "speed_dn": g.WPNAV_SPEED_DN / CM_PER_M,
        "land_speed": g.LAND_SPEED / CM_PER_M,
        "ang_p_r": g.ATC_ANG_RLL_P,
        "ang_p_p": g.ATC_ANG_PIT_P,
        "ang_p_y": g.ATC_ANG_YAW_P,
        "rat_p_r": g.ATC_RAT_RLL_P,
        "rat_i_r": g.ATC_RAT_RLL_I,
        "rat_d_r": g.ATC_RAT_RLL_D,
        "rat_imax_r": g.ATC_RAT_RLL_IMAX,
        "rat_fltd_r": g.ATC_RAT_RLL_FLTD,
        "rat_flte_r": 0.0,
        "rat_p_p": g.ATC_RAT_PIT_P,
        "rat_i_p": g.ATC_RAT_PIT_I,
        "rat_d_p": g.ATC_RAT_PIT_D,
        "rat_imax_p": g.ATC_RAT_PIT_IMAX,
        "rat_fltd_p": g.ATC_RAT_PIT_FLTD,
        "rat_flte_p": 0.0,
        "rat_p_y": g.ATC_RAT_YAW_P,
        "rat_i_y": g.ATC_RAT_YAW_I,
        "rat_d_y": g.ATC_RAT_YAW_D,
        "rat_imax_y": g.ATC_RAT_YAW_IMAX,
        "rat_fltd_y": 0.0,
        "rat_flte_y": g.ATC_RAT_YAW_FLTE,
        "acc_max_r": acc_r,
        "acc_max_p": acc_p,
        "acc_max_y": acc_y,
        "ang_acc_r": min(max(acc_r / 2.0, rp_lo), rp_hi),
        "ang_acc_p": min(max(acc_p / 2.0, rp_lo), rp_hi),
        "ang_acc_y": min(max(acc_y / 2.0, y_lo), y_hi),
        "slew_yaw": _rad(g.ATC_SLEW_YAW),
        "input_tc": g.ATC_INPUT_TC,
        "angle_max": _rad(g.ANGLE_MAX),
        "gyro_filt_hz": g.INS_GYRO_FILTER,
        "mot_expo": g.MOT_THST_EXPO,
        "spin_arm": g.MOT_SPIN_ARM,
        "spin_min": g.MOT_SPIN_MIN,
        "spin_max": g.MOT_SPIN_MAX,
        "thr_hover0": g.MOT_THST_HOVER,
        "hover_learn": float(g.MOT_HOVER_LEARN > 0),
    }
