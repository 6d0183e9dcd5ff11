"""``plan.png``: the planned mission in 3D and the 1D nailing profile."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")  # headless by default; plots are written to files
import matplotlib.pyplot as plt
import numpy as np
from mpl_toolkits.mplot3d.art3d import Poly3DCollection

from aeroroof.guidance.export import sample_times
from aeroroof.guidance.plan import MissionPlan
from aeroroof.guidance.segments import SegmentKind

__all__ = ["deck_outline_R", "plot_plan", "shingle_outline_R", "to_display"]


def to_display(p_G: np.ndarray) -> np.ndarray:
    """NED points (n, 3) to a right-handed display frame (north, east, up) for 3D plots."""
    p = np.atleast_2d(p_G)
    return np.column_stack([p[:, 0], p[:, 1], -p[:, 2]])


def deck_outline_R(plan: MissionPlan) -> np.ndarray:
    """Deck corners in R (4, 3), counter-clockwise from the origin."""
    r = plan.mission.roof
    return np.array(
        [
            [0, 0, 0],
            [r.deck_length_m, 0, 0],
            [r.deck_length_m, r.deck_width_m, 0],
            [0, r.deck_width_m, 0],
        ],
        dtype=float,
    )


def shingle_outline_R(plan: MissionPlan) -> np.ndarray:
    """Shingle corners in R (4, 3)."""
    s = plan.mission.shingle
    x0, y0 = s.origin_R_m
    return np.array(
        [
            [x0, y0, 0],
            [x0 + s.height_m, y0, 0],
            [x0 + s.height_m, y0 + s.length_m, 0],
            [x0, y0 + s.length_m, 0],
        ],
        dtype=float,
    )


def plot_plan(plan: MissionPlan, path: Path, rate_hz: float = 50.0) -> None:
    """Write plan.png: 3D scene (deck, shingle, nails, vehicle and tip paths) and s, s', s''."""
    fig = plt.figure(figsize=(14, 7.5))
    ax = fig.add_subplot(1, 2, 1, projection="3d")
    T = plan.T_R2G
    deck = to_display(T @ deck_outline_R(plan))
    ax.add_collection3d(Poly3DCollection([deck], facecolor="burlywood", alpha=0.5, edgecolor="k"))
    sh = to_display(T @ shingle_outline_R(plan))
    ax.add_collection3d(Poly3DCollection([sh], facecolor="dimgray", alpha=0.6, edgecolor="k"))
    s_cfg = plan.mission.shingle
    y0, y1 = s_cfg.origin_R_m[1], s_cfg.origin_R_m[1] + s_cfg.length_m
    for x, color, label in (
        (s_cfg.shingle_line_x_m, "tab:red", "shingle line"),
        (s_cfg.tar_line_x_m, "tab:orange", "tar line"),
    ):
        ln = to_display(T @ np.array([[x, y0, 0.0], [x, y1, 0.0]]))
        ax.plot(ln[:, 0], ln[:, 1], ln[:, 2], color=color, lw=1.5, label=label)

    samples = plan.sample(sample_times(plan, rate_hz))
    veh = to_display(samples.p)
    tip = to_display(samples.p_tip_G)
    ax.plot(
        veh[:, 0],
        veh[:, 1],
        veh[:, 2],
        color="tab:blue",
        lw=1.2,
        label="vehicle (rotor-plane centre)",
    )
    ax.plot(tip[:, 0], tip[:, 1], tip[:, 2], color="tab:green", lw=1.0, label="tooltip")
    nails = to_display(np.array([w.p_nail_G for w in plan.windows]))
    ax.scatter(nails[:, 0], nails[:, 1], nails[:, 2], color="gold", edgecolor="k", s=60, marker="X",
               label="nail points", depthshade=False)  # fmt: skip
    for w, p in zip(plan.windows, nails, strict=True):
        ax.text(p[0], p[1], p[2] + 0.05, str(w.nail), fontsize=8)
    ax.scatter([0], [0], [0], color="k", marker="^", s=40, label="take-off point")
    ax.set_xlabel("north (m)")
    ax.set_ylabel("east (m)")
    ax.set_zlabel("up (m)")
    pts = np.vstack([veh, tip, deck, [[0, 0, 0]]])
    mid, half = (pts.max(0) + pts.min(0)) / 2, (pts.max(0) - pts.min(0)).max() / 2
    ax.set_xlim(mid[0] - half, mid[0] + half)
    ax.set_ylim(mid[1] - half, mid[1] + half)
    ax.set_zlim(max(0.0, mid[2] - half), mid[2] + half)
    ax.view_init(elev=20, azim=-120)
    ax.set_title(
        f"{plan.mission.name}: slope {np.degrees(plan.mission.roof.alpha):.1f} deg, "
        f"{plan.nail_count} nails, {plan.duration:.1f} s"
    )
    ax.legend(loc="upper left", fontsize=7)

    approach = next(s for s in plan.segments if s.kind is SegmentKind.APPROACH)
    prof = approach.profile
    assert prof is not None
    tt = np.linspace(0.0, prof.t_f, 400)
    g = plan.mission.guidance
    t_contact = prof.time_at(g.d_s_m)
    for k, (vals, name, unit) in enumerate(
        ((prof.s(tt), "s", "m"), (prof.s_dot(tt), "s'", "m/s"), (prof.s_ddot(tt), "s''", "m/s^2"))
    ):
        a = fig.add_subplot(3, 2, 2 * (k + 1))
        a.plot(tt, vals, color="tab:blue")
        a.axvline(prof.t1, color="gray", ls="--", lw=0.8)
        a.axvline(t_contact, color="tab:red", ls=":", lw=0.8)
        a.set_ylabel(f"{name} ({unit})")
        a.grid(alpha=0.3)
        if k == 0:
            a.axhline(g.d_s_m, color="tab:red", ls=":", lw=0.8)
            a.set_title(
                f"nailing profile: v_f={prof.v_f:.3g} m/s, a_max={prof.a_max:.3g} m/s^2, "
                f"t1={prof.t1:.3g} s, t_f={prof.t_f:.3g} s\n(dashed: t1, dotted: planned contact)",
                fontsize=10,
            )
    a.set_xlabel("time since the start of the approach (s)")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
