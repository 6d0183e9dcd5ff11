"""Small run directories for the replay tests, written by the project's own writers.

:func:`write_hover_run` writes a 4 s flight through :func:`aeroroof.flight.record.write_run`
(what ``simulate`` and ``fly`` call), with a known path: 0-2 s hovering with the tooltip
:data:`HOVER_OUT_M` out of the roof over nail 1 (fired at :data:`FIRE_T`, the press force
recorded in [FIRE_T, FIRE_T + 0.2) s), then 2-4 s flying :data:`MOVE_G` (G, NED) away at
constant speed. ``backend='sim'`` writes the truth columns (``x..yaw``, the tool's), as a
simulated run has; ``backend='mavlink'`` only the estimate, as ``fly`` writes.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from aeroroof.analysis.errors import NailResult
from aeroroof.config.loader import load_mission
from aeroroof.config.models import MissionConfig
from aeroroof.executive.record import ExecutiveResult
from aeroroof.executive.states import ExitReason, MissionState, Reason, Transition
from aeroroof.flight.record import Backend, RunRecord, write_run
from aeroroof.geometry.tool import tooltip_in_vehicle
from aeroroof.guidance.plan import plan_mission

__all__ = ["FIRE_T", "HOVER_OUT_M", "MOVE_G", "RATE_HZ", "hover_path", "write_hover_run"]

RATE_HZ = 50.0
DURATION_S = 4.0
FIRE_T = 1.0
HOVER_OUT_M = 0.2
MOVE_G = np.array([-0.6, 0.0, -0.3])
PRESS_N = 30.0


def hover_path(mission: MissionConfig, t: np.ndarray) -> np.ndarray:
    """Vehicle position in G (m), shape (len(t), 3), level at the roof's yaw (module docstring)."""
    T = mission.roof.T_R2G()
    nail_R = mission.shingle.nail_points_R()[0]
    tip_G = T @ (nail_R - np.array([0.0, 0.0, HOVER_OUT_M]))
    tool = mission.tool
    c, s = np.cos(mission.roof.psi), np.sin(mission.roof.psi)
    R_V2G = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
    p0 = tip_G - R_V2G @ tooltip_in_vehicle(tool.w_m, tool.l_m, tool.h_m, mission.delta)
    frac = np.clip((t - 2.0) / 2.0, 0.0, 1.0)[:, None]
    return p0 + frac * MOVE_G


def write_hover_run(out: Path, backend: str = "sim") -> Path:
    """Write the run directory (module docstring) to ``out``; returns ``out``."""
    mission = load_mission(None, 30.0, "ideal")
    plan = plan_mission(mission)
    t = np.round(np.arange(0.0, DURATION_S + 1e-9, 1.0 / RATE_HZ), 9)
    n = t.size
    p = hover_path(mission, t)
    state = np.where(t < FIRE_T, "contact", np.where(t < 2.0, "fired", "retract"))
    tel: dict[str, np.ndarray] = {"t": t, "state": state.astype(object)}
    zeros = np.zeros(n)
    for k, ax in enumerate("xyz"):
        tel[f"sp_{ax}"] = p[:, k]
        tel[f"est_{ax}"] = p[:, k] + 0.01  # the estimate 1 cm off, so it is not the truth
    for ang in ("roll", "pitch"):
        tel[f"est_{ang}"] = zeros
    tel["est_yaw"] = np.full(n, mission.roof.psi)
    if backend == "sim":
        for k, ax in enumerate("xyz"):
            tel[ax] = p[:, k]
        tel["roll"], tel["pitch"], tel["yaw"] = zeros, zeros, np.full(n, mission.roof.psi)
        press = (t >= FIRE_T) & (t < FIRE_T + 0.2)
        tel["tip_compression"] = zeros
        tel["tip_fx_r"], tel["tip_fy_r"] = zeros, zeros
        tel["tip_fz_r"] = np.where(press, PRESS_N, 0.0)
    pts = mission.shingle.nail_points_R()
    nails = [NailResult(1, float(pts[0][0]), float(pts[0][1]), True, FIRE_T, float(pts[0][0]),
                        float(pts[0][1]), 0.0, 0.0, True, True)]  # fmt: skip
    nails += [NailResult(i + 1, float(q[0]), float(q[1]), False) for i, q in enumerate(pts[1:], 1)]
    result = ExecutiveResult(
        transitions=(
            Transition(0.0, MissionState.HOLD, MissionState.CONTACT, Reason.SETTLED, 1),
            Transition(FIRE_T, MissionState.CONTACT, MissionState.FIRED, Reason.SWITCH_PRESSED, 1),
            Transition(2.0, MissionState.FIRED, MissionState.RETRACT, Reason.PLAN_SEGMENT_DONE, 1),
        ),
        final_state=MissionState.RETRACT,
        exit_reason=ExitReason.COMPLETED_WITH_SKIPS,
        abort_reason=None,
        fires=(),
        nailer_fires=(),
        skipped=(2, 3, 4),
        attempts={1: 1},
        nail_count=len(pts),
        t_start=0.0,
        t_end=DURATION_S,
        landed=False,
        armed=True,
    )
    run = RunRecord(mission, plan, result, tel, nails, Backend(backend))
    write_run(run, out, plots=False)
    return out
