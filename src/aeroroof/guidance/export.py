"""Writing a mission plan: ``trajectory.csv`` and ``plan.json``."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np

from aeroroof.guidance.plan import MissionPlan
from aeroroof.guidance.segments import SegmentKind

__all__ = [
    "TRAJECTORY_COLUMNS",
    "plan_to_dict",
    "sample_times",
    "write_plan_json",
    "write_trajectory_csv",
]

TRAJECTORY_COLUMNS = (
    "t", "x", "y", "z", "vx", "vy", "vz", "ax", "ay", "az", "yaw",
    "tip_x", "tip_y", "tip_z", "tip_xr", "tip_yr", "tip_zr", "segment", "nail",
)  # fmt: skip
"""Leading columns of trajectory.csv (vehicle in G, tooltip in G and R; SI units)."""

_NAILED_KINDS = (SegmentKind.APPROACH, SegmentKind.RETRACT)


def sample_times(plan: MissionPlan, rate_hz: float) -> np.ndarray:
    """Uniform sample times from 0 to the end of the plan inclusive.

    Parameters
    ----------
    plan : MissionPlan
        The plan.
    rate_hz : float
        Sample rate (Hz), positive.

    Returns
    -------
    ndarray, shape (n,)
        Times (s) at ``1 / rate_hz`` spacing, with the plan's end appended when the grid
        misses it.
    """
    if rate_hz <= 0:
        raise ValueError(f"rate_hz must be positive, got {rate_hz}")
    n = int(np.floor(plan.duration * rate_hz + 1e-9)) + 1
    t = np.arange(n) / rate_hz
    return t if t[-1] >= plan.duration - 1e-12 else np.append(t, plan.duration)


def write_trajectory_csv(plan: MissionPlan, path: Path, rate_hz: float = 100.0) -> int:
    """Write the plan sampled at ``rate_hz`` to ``path``; returns the number of rows."""
    s = plan.sample(sample_times(plan, rate_hz))
    kinds = [seg.kind for seg in plan.segments]
    nails = [seg.nail for seg in plan.segments]
    num = np.column_stack([s.t, s.p, s.v, s.a, s.yaw, s.p_tip_G, s.p_tip_R])
    lines = [",".join(TRAJECTORY_COLUMNS)]
    for row, k in zip(num, s.segment_index, strict=True):
        nail = nails[k] if kinds[k] in _NAILED_KINDS and nails[k] is not None else ""
        lines.append(",".join(f"{x:.9g}" for x in row) + f",{kinds[k].value},{nail}")
    path.write_text("\n".join(lines) + "\n")
    return len(num)


def plan_to_dict(plan: MissionPlan) -> dict[str, Any]:
    """JSON-ready description: frames, segments with boundary conditions, nails, windows.

    Parameters
    ----------
    plan : MissionPlan
        The plan.

    Returns
    -------
    dict of str to object
        plan.json's content (SI units, positions in G NED); JSON-shaped for ``json.dump``.
    """
    segs = []
    for seg in plan.segments:
        d: dict[str, Any] = {"kind": seg.kind.value, "nail": seg.nail, **seg.boundary()}
        if seg.profile is not None:
            pr = seg.profile
            d["profile"] = {
                "type": "constant_velocity_from_rest",
                "v_f": pr.v_f,
                "a_max": pr.a_max,
                "delta_s": pr.delta_s,
                "b3": pr.b3,
                "b4": pr.b4,
                "t1": pr.t1,
                "s1": pr.s1,
                "t_f": pr.t_f,
            }
        else:
            d["profile"] = {"type": "quintic" if seg.kind is not SegmentKind.HOLD else "hold"}
        d["coefficients"] = [pc.coeffs.tolist() for pc in seg.pieces]
        segs.append(d)
    out = {
        "mission": plan.mission.name,
        "units": "SI (m, s, rad); positions in G are NED",
        "duration_s": plan.duration,
        "time_per_nail_s": plan.time_per_nail,
        "slope_rad": plan.mission.roof.alpha,
        "delta_rad": plan.mission.delta,
        "T_R2G": {"R": plan.T_R2G.R.tolist(), "t": plan.T_R2G.t.tolist()},
        "R_V2G_hover": plan.R_V2G.tolist(),
        "p_tip_V": plan.p_tip_V.tolist(),
        "yaw": plan.yaw,
        "nails": [
            {
                "nail": w.nail,
                "p_nail_R": w.p_nail_R.tolist(),
                "p_nail_G": w.p_nail_G.tolist(),
                "p_safety_R": w.p_safety_R.tolist(),
                "p_beyond_R": w.p_beyond_R.tolist(),
                "window": {"t_open": w.t_open, "t_contact": w.t_contact, "t_close": w.t_close},
            }
            for w in plan.windows
        ],
        "segments": segs,
        "config": plan.mission.model_dump(mode="json"),
    }
    if plan.multi:  # a sortie: every plane, each nail's plane and shingle, each segment's yaw
        _add_targets(out, plan)
    return out


def _add_targets(out: dict[str, Any], plan: MissionPlan) -> None:
    """Add a multi-plane plan's planes, per-nail targets and per-segment yaw and plane."""
    out["planes"] = [
        {"id": pl.id, "T_R2G": {"R": pl.T_R2G.R.tolist(), "t": pl.T_R2G.t.tolist()},
         "length_m": pl.length_m, "width_m": pl.width_m, "yaw": pl.psi}
        for pl in plan.planes
    ]  # fmt: skip
    for d, w in zip(out["nails"], plan.windows, strict=True):
        d.update(plane=plan.planes[w.plane].id, shingle=w.shingle, roof_nail=w.roof_nail)
    for k, d in enumerate(out["segments"]):
        d.update(
            plane=plan.planes[int(plan.segment_plane[k])].id,
            yaw_start=float(plan.segment_yaw_start[k]),
            yaw=float(plan.segment_yaw[k]),
        )


def write_plan_json(plan: MissionPlan, path: Path) -> None:
    """Write :func:`plan_to_dict` to ``path``."""
    path.write_text(json.dumps(plan_to_dict(plan), indent=2) + "\n")
