"""The flight for rerun: an ``.rrd`` recording (``rerun-sdk``, the ``rrd`` extra).

Timeline ``flight_time`` (s, the run's clock). Entities, in ``world`` = G (NED; rerun's view
is told that +z is down): ``world/roof`` (the deck and shingle boxes, the shingle and tar lines
in R, posed by the roof transform), ``world/roof/nails`` (points appearing at their fire
times), ``world/vehicle`` (the recorded pose, a box for the frame), ``world/vehicle/tip``, the
paths ``world/setpoint``, ``world/estimate``, ``world/truth`` as points over time, the
plottable scalars ``plots/<source>/<x|y|z>`` and ``plots/force_R/<x|y|z>``, and
``log`` (state transitions and events as text logs).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from aeroroof.geometry.rotations import matrix_from_euler_zyx, quat_from_matrix
from aeroroof.geometry.tool import tool_axis_in_vehicle, tooltip_in_vehicle
from aeroroof.replay.deps import require
from aeroroof.replay.track import ReplayTrack

__all__ = ["TIMELINE", "write_rrd"]

TIMELINE = "flight_time"
#: Vehicle frame box drawn (m, half sizes) and the shingle thickness (m).
FRAME_HALF_M = (0.3, 0.3, 0.04)
SHINGLE_THICKNESS_M = 0.003


def _xyzw(R: np.ndarray) -> list[float]:
    w, x, y, z = quat_from_matrix(np.asarray(R, float))
    return [float(x), float(y), float(z), float(w)]


def write_rrd(track: ReplayTrack, out: Path) -> None:
    """Write ``track`` as a rerun recording to ``out`` (module docstring)."""
    rr = require("rerun", "rrd", "--rrd")
    out = Path(out)
    tmp = out.with_name(f".{out.name}.partial")
    rec = rr.RecordingStream("aeroroof_replay")
    rec.save(str(tmp))
    mission = track.mission
    roof, s = mission.roof, mission.shingle
    T = roof.T_R2G()
    rec.set_time(TIMELINE, duration=track.t0)
    rec.log("world", rr.ViewCoordinates.RIGHT_HAND_Z_DOWN, static=True)
    rec.log("world/roof", rr.Transform3D(translation=T.t, quaternion=_xyzw(T.R)), static=True)
    L, W, D = roof.deck_length_m, roof.deck_width_m, roof.deck_thickness_m
    x0, y0 = s.origin_R_m
    rec.log(
        "world/roof/deck",
        rr.Boxes3D(
            centers=[[L / 2, W / 2, D / 2]],
            half_sizes=[[L / 2, W / 2, D / 2]],
            colors=[[200, 160, 107]],
        ),
        static=True,
    )
    rec.log(
        "world/roof/shingle",
        rr.Boxes3D(
            centers=[[x0 + s.height_m / 2, y0 + s.length_m / 2, -SHINGLE_THICKNESS_M / 2]],
            half_sizes=[[s.height_m / 2, s.length_m / 2, SHINGLE_THICKNESS_M / 2]],
            colors=[[77, 77, 82]],
        ),
        static=True,
    )
    z = -SHINGLE_THICKNESS_M
    rec.log(
        "world/roof/lines",
        rr.LineStrips3D(
            [
                [[s.shingle_line_x_m, y0, z], [s.shingle_line_x_m, y0 + s.length_m, z]],
                [[s.tar_line_x_m, y0, z], [s.tar_line_x_m, y0 + s.length_m, z]],
            ],
            colors=[[230, 25, 25], [5, 5, 5]],
            labels=["shingle line", "tar line"],
        ),
        static=True,
    )
    rec.log(
        "world/vehicle/frame",
        rr.Boxes3D(half_sizes=[FRAME_HALF_M], colors=[[40, 40, 46]]),
        static=True,
    )
    tip_V = tooltip_in_vehicle(mission.tool.w_m, mission.tool.l_m, mission.tool.h_m, mission.delta)
    axis_V = tool_axis_in_vehicle(mission.delta)
    fires = sorted((n.t_fire, n) for n in track.nails if np.isfinite(n.t_fire))
    for k, (tf, _) in enumerate(fires):  # the nails driven so far, from each fire on
        rec.set_time(TIMELINE, duration=max(tf, track.t0))
        pts = [list(n.p_R) for _, n in fires[: k + 1]]
        rec.log("world/roof/nails", rr.Points3D(pts, radii=0.006, colors=[[50, 230, 255]]))
    for e in sorted(track.events, key=lambda e: e.t):
        rec.set_time(TIMELINE, duration=max(e.t, track.t0))
        rec.log("log", rr.TextLog(e.text, level="INFO"))
    # the per-sample streams as columns (one call each, not one per row)
    t = track.t
    times = [rr.TimeColumn(TIMELINE, duration=t)]
    R = matrix_from_euler_zyx(track.ypr[:, 0], track.ypr[:, 1], track.ypr[:, 2])
    q = quat_from_matrix(R)[:, [1, 2, 3, 0]]  # (w, x, y, z) -> rerun's (x, y, z, w)
    rec.send_columns(
        "world/vehicle", times, rr.Transform3D.columns(translation=track.p_G, quaternion=q)
    )
    tips = tip_V[None, :] - track.tip_compression[:, None] * axis_V[None, :]
    rec.send_columns("world/vehicle/tip", times, rr.Points3D.columns(positions=tips))
    rec.log("world/vehicle/tip", rr.Points3D.from_fields(radii=0.01, colors=[[255, 120, 10]]),
            static=True)  # fmt: skip
    series = {"setpoint": track.setpoint_G, "estimate": track.estimate_G, "truth": track.truth_G}
    series["force_R"] = track.f_tip_R
    for name, arr in series.items():
        ok = np.isfinite(arr).all(axis=1)
        if not ok.any():
            continue
        for k, ax in enumerate("xyz"):
            rec.send_columns(
                f"plots/{name}/{ax}",
                [rr.TimeColumn(TIMELINE, duration=t[ok])],
                rr.Scalars.columns(scalars=arr[ok, k]),
            )
    rec.flush()
    rec.disconnect()
    tmp.replace(out)
