"""A planned mission 'flown' with a lag and logged the way a real flight is (PX4 + Motive).

The tests of ``aeroroof analyze`` and of the replay of analysed flights start from the same
synthetic flight: the plan sampled 0.2 s late with a small constant pitch, recorded by Motive
(CSV) from its own t = 0 and by PX4 (ULog) on an autopilot clock ``offset_s`` ahead.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from aeroroof.guidance.plan import MissionPlan
from support.writers import write_motive_csv, write_ulog

LAG_S = 0.2
"""How late the vehicle follows the plan (s)."""
PITCH_RAD = -0.035
"""The vehicle's constant pitch (rad)."""


def write_lagged_flight(
    d: Path, plan: MissionPlan, mocap_hz: float, log_hz: float, offset_s: float
) -> tuple[Path, Path]:
    """Write ``d/take.csv`` (Motive at ``mocap_hz``) and ``d/flight.ulg`` (PX4 at ``log_hz``).

    Returns
    -------
    (Path, Path)
        The ULog, then the Motive CSV.
    """
    t_m = np.arange(0.0, plan.duration, 1 / mocap_hz)
    flown = plan.sample(np.maximum(t_m - LAG_S, 0.0))
    ypr = np.column_stack([flown.yaw, np.full(t_m.size, PITCH_RAD), np.zeros(t_m.size)])
    mocap = write_motive_csv(d / "take.csv", t_m, flown.p, ypr, body="octo")
    t = np.round(np.arange(offset_s, offset_s + plan.duration, 1 / log_hz), 6)
    ref = plan.sample(t - offset_s)
    est = plan.sample(np.maximum(t - offset_s - LAG_S, 0.0))
    tel = {"t": t, "est_roll": np.zeros(t.size), "est_pitch": np.full(t.size, PITCH_RAD),
           "est_yaw": est.yaw, "sp_yaw": ref.yaw}  # fmt: skip
    for k, ax in enumerate("xyz"):
        tel[f"est_{ax}"], tel[f"est_v{ax}"] = est.p[:, k], est.v[:, k]
        tel[f"sp_{ax}"], tel[f"sp_v{ax}"], tel[f"sp_a{ax}"] = ref.p[:, k], ref.v[:, k], ref.a[:, k]
    log = write_ulog(d / "flight.ulg", tel, [(offset_s, 14), (offset_s + plan.duration - 5, 18)])
    return log, mocap
