"""Flight plots like the paper's: tracking against the reference, nails on the shingle, 3D path.

They read telemetry as flat columns (a mapping of name -> 1D array): ``t``; the setpoint
``sp_x, sp_y, sp_z, sp_vx, sp_vy, sp_vz, sp_yaw``; the flown state ``x, y, z, vx, vy, vz,
roll, pitch, yaw`` (truth in simulation, motion capture for real flights) and/or the
autopilot's estimate ``est_*``; optionally ``state`` (executive state names). NED, SI units.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
from matplotlib.figure import Figure

from aeroroof.analysis.errors import NailResult
from aeroroof.analysis.figures import FIG_WIDTH_IN, save_figure
from aeroroof.analysis.plan_plot import to_display
from aeroroof.config.models import MissionConfig

__all__ = ["plot_tracking", "plot_nails_on_shingle", "plot_path_3d", "flown_prefix"]

Columns = Mapping[str, np.ndarray]
_STATE_COLORS = {"APPROACH": "tab:green", "CONTACT": "tab:red", "FIRED": "tab:purple"}


def flown_prefix(tel: Columns) -> str:
    """'' when true-state columns are present, else 'est_' (the autopilot's estimate)."""
    return "" if "x" in tel else "est_"


def _shade_states(ax: plt.Axes, tel: Columns) -> None:
    if "state" not in tel:
        return
    t, st = np.asarray(tel["t"]), np.char.upper(np.asarray(tel["state"]).astype(str))
    for name, color in _STATE_COLORS.items():
        on = st == name
        if not on.any():
            continue
        edges = np.flatnonzero(np.diff(np.r_[0, on.astype(int), 0]))
        for a, b in zip(edges[::2], edges[1::2], strict=True):
            ax.axvspan(t[a], t[min(b, len(t) - 1)], color=color, alpha=0.12, lw=0)


def plot_tracking(tel: Columns, path: Path, title: str = "") -> float:
    """Position, velocity and attitude against the reference over the whole flight.

    Returns the smallest text as shown at laptop width (CSS px, :func:`save_figure`).
    """
    pre = flown_prefix(tel)
    t = np.asarray(tel["t"])
    fig, axes = plt.subplots(3, 3, figsize=(FIG_WIDTH_IN, 7.5), sharex=True)
    axis_names = ("north", "east", "down")
    for k, ax_name in enumerate("xyz"):
        for row, (kind, unit) in enumerate((("", "m"), ("v", "m/s"))):
            ax = axes[row, k]
            _shade_states(ax, tel)
            ref = f"sp_{kind}{ax_name}"
            if ref in tel:
                ax.plot(t, tel[ref], color="k", lw=1.0, ls="--", label="reference")
            col = f"{pre}{kind}{ax_name}"
            if col in tel:
                ax.plot(
                    t, tel[col], color="tab:blue", lw=1.0, label="flown" if not pre else "estimate"
                )
            if pre == "" and f"est_{kind}{ax_name}" in tel:
                ax.plot(t, tel[f"est_{kind}{ax_name}"], color="tab:orange", lw=0.6, alpha=0.7,
                        label="estimate")  # fmt: skip
            label = "position" if kind == "" else "velocity"
            ax.set_ylabel(f"{label} {axis_names[k]} ({unit})")
            ax.grid(alpha=0.3)
    for k, ang in enumerate(("roll", "pitch", "yaw")):
        ax = axes[2, k]
        _shade_states(ax, tel)
        if ang == "yaw" and "sp_yaw" in tel:
            ax.plot(t, np.degrees(tel["sp_yaw"]), color="k", ls="--", lw=1.0, label="reference")
        col = f"{pre}{ang}"
        if col in tel:
            ax.plot(t, np.degrees(tel[col]), color="tab:blue", lw=1.0, label="flown")
        ax.set_ylabel(f"{ang} (deg)")
        ax.set_xlabel("time (s)")
        ax.grid(alpha=0.3)
    axes[0, 0].legend(loc="best", fontsize=8)
    fig.suptitle(title or "tracking (shaded: approach green, contact red)")
    fig.tight_layout()
    return save_figure(fig, path)


def plot_nails_on_shingle(
    mission: MissionConfig, nails: Sequence[NailResult], path: Path, title: str = ""
) -> float:
    """Plot the shingle in R: cutouts, shingle and tar lines, commanded and actual nails.

    Parameters
    ----------
    mission : MissionConfig
        For the shingle's geometry in R (m).
    nails : sequence of NailResult
        Commanded points and, for fired nails, where they went (R, m).
    path : Path
        The PNG file to write.
    title : str, optional
        Figure title (default: a description of the plot).

    Returns
    -------
    float
        The smallest text as shown at laptop width (CSS px, :func:`save_figure`).
    """
    s = mission.shingle
    x0, y0 = s.origin_R_m
    fig, ax = plt.subplots(figsize=(FIG_WIDTH_IN, 4.6))
    ax.add_patch(plt.Rectangle((y0, x0), s.length_m, s.height_m, facecolor="0.55", alpha=0.5,
                               edgecolor="k"))  # fmt: skip
    for yc in s.cutout_y_m():
        ax.add_patch(plt.Rectangle((yc - s.cutout_width_m / 2, x0), s.cutout_width_m, s.exposure_m,
                                   facecolor="white", edgecolor="k", lw=0.5))  # fmt: skip
    ax.axhline(s.shingle_line_x_m, color="tab:red", lw=1.5, label="shingle line")
    ax.axhline(s.tar_line_x_m, color="tab:orange", lw=1.5, label="tar line")
    xd = np.array([n.x_d for n in nails])
    yd = np.array([n.y_d for n in nails])
    ax.scatter(yd, xd, marker="x", color="k", s=80, label="commanded", zorder=3)
    fired = [n for n in nails if n.fired]
    if fired:
        good = [n for n in fired if n.in_band]
        bad = [n for n in fired if not n.in_band]
        for group, color, lab in (
            (good, "tab:green", "nail (in band)"),
            (bad, "tab:red", "nail (out of band)"),
        ):
            if group:
                ax.scatter([n.y_a for n in group], [n.x_a for n in group], color=color, s=50,
                           edgecolor="k", label=lab, zorder=4)  # fmt: skip
        for n in fired:
            ax.annotate("", (n.y_a, n.x_a), (n.y_d, n.x_d),
                        arrowprops={"arrowstyle": "->", "color": "0.2", "lw": 0.8})  # fmt: skip
    for n in nails:
        ax.text(n.y_d, n.x_d + 0.012, str(n.nail), ha="center", fontsize=9)
        if not n.fired:
            ax.text(n.y_d, n.x_d - 0.02, "not fired", ha="center", fontsize=8, color="tab:red")
    ax.set_xlim(y0 - 0.03, y0 + s.length_m + 0.03)
    ax.set_ylim(x0 - 0.02, x0 + s.height_m + 0.02)
    ax.set_aspect("equal")
    ax.set_xlabel("y_R along the eave (m)")
    ax.set_ylabel("x_R up the slope (m)")
    ax.legend(loc="upper right", fontsize=8, ncol=3)
    ax.set_title(title or "nails on the shingle (roof frame)")
    fig.tight_layout()
    return save_figure(fig, path)


def plot_path_3d(
    mission: MissionConfig, tel: Columns, path: Path, nails: Sequence[NailResult] = ()
) -> float:
    """3D view: deck, shingle, reference and flown vehicle paths, nails.

    Returns the smallest text as shown at laptop width (CSS px, :func:`save_figure`).
    """
    T = mission.roof.T_R2G()
    r, s = mission.roof, mission.shingle
    deck_R = np.array([[0, 0, 0], [r.deck_length_m, 0, 0], [r.deck_length_m, r.deck_width_m, 0],
                       [0, r.deck_width_m, 0]], float)  # fmt: skip
    x0, y0 = s.origin_R_m
    sh_R = np.array([[x0, y0, 0], [x0 + s.height_m, y0, 0], [x0 + s.height_m, y0 + s.length_m, 0],
                     [x0, y0 + s.length_m, 0]], float)  # fmt: skip
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection

    fig = plt.figure(figsize=(8, 6.8))
    ax = fig.add_subplot(projection="3d")
    if mission.targets is not None:  # a sortie: every plane and every shingle
        return _path_3d_sortie(fig, ax, mission, tel, path, nails)
    ax.add_collection3d(Poly3DCollection([to_display(T @ deck_R)], facecolor="burlywood", alpha=0.5,
                                         edgecolor="k"))  # fmt: skip
    ax.add_collection3d(Poly3DCollection([to_display(T @ sh_R)], facecolor="dimgray", alpha=0.6,
                                         edgecolor="k"))  # fmt: skip
    pre = flown_prefix(tel)
    pts = [to_display(T @ deck_R)]
    if "sp_x" in tel:
        ref = to_display(np.column_stack([tel["sp_x"], tel["sp_y"], tel["sp_z"]]))
        ax.plot(*ref.T, color="k", ls="--", lw=0.8, label="reference")
        pts.append(ref)
    flown = to_display(np.column_stack([tel[f"{pre}x"], tel[f"{pre}y"], tel[f"{pre}z"]]))
    ax.plot(*flown.T, color="tab:blue", lw=1.0, label="flown")
    pts.append(flown)
    if "tip_xr" in tel:  # the tooltip as flown (simulation), from R to G
        tip_R = np.column_stack([tel["tip_xr"], tel["tip_yr"], tel["tip_zr"]])
        tip = to_display(T @ tip_R)
        ax.plot(*tip.T, color="tab:green", lw=0.8, label="tooltip")
        pts.append(tip)
    fired = [n for n in nails if n.fired]
    if fired:
        hits = to_display(T @ np.array([[n.x_a, n.y_a, 0.0] for n in fired]))
        ax.scatter(*hits.T, color="gold", edgecolor="k", s=40, label="nails", depthshade=False)
    allp = np.vstack(pts)
    allp = allp[np.isfinite(allp).all(axis=1)]  # streams may start late or end early (NaN)
    hi, lo = allp.max(0), allp.min(0)
    mid, half = (hi + lo) / 2, (hi - lo).max() / 2
    ax.set_xlim(mid[0] - half, mid[0] + half)
    ax.set_ylim(mid[1] - half, mid[1] + half)
    ax.set_zlim(max(0.0, mid[2] - half), mid[2] + half)
    ax.set_xlabel("north (m)")
    ax.set_ylabel("east (m)")
    ax.set_zlabel("up (m)")
    ax.view_init(elev=20, azim=-120)
    ax.legend(fontsize=8)
    fig.tight_layout()
    return save_figure(fig, path)


def _rect_R(x0: float, y0: float, dx: float, dy: float) -> np.ndarray:
    """Corners of a rectangle on the surface z_R = 0, shape (4, 3) (m, R)."""
    return np.array([[x0, y0, 0], [x0 + dx, y0, 0], [x0 + dx, y0 + dy, 0], [x0, y0 + dy, 0]], float)


def _path_3d_sortie(
    fig: Figure,
    ax: Any,
    mission: MissionConfig,
    tel: Columns,
    path: Path,
    nails: Sequence[NailResult],
) -> float:
    """:func:`plot_path_3d` of a sortie: every plane, every shingle, each nail on its plane.

    The tooltip path is left out: a multi-plane run's ``tip_*r`` columns are in the R of the
    plane nearest the tip at each sample (:mod:`aeroroof.sim.active_plane`).
    """
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection

    tg = mission.targets
    assert tg is not None
    frames = mission.plane_frames()
    pts = []
    for pl in frames:
        deck = to_display(pl.T_R2G @ _rect_R(0.0, 0.0, pl.length_m, pl.width_m))
        ax.add_collection3d(Poly3DCollection([deck], facecolor="burlywood", alpha=0.4,
                                             edgecolor="k"))  # fmt: skip
        pts.append(deck)
    for sh in tg.shingles:
        T = frames[tg.plane_index(sh.plane)].T_R2G
        poly = to_display(T @ _rect_R(*sh.origin_R_m, sh.height_m, sh.length_m))
        ax.add_collection3d(Poly3DCollection([poly], facecolor="dimgray", alpha=0.6,
                                             edgecolor="k"))  # fmt: skip
    pre = flown_prefix(tel)
    if "sp_x" in tel:
        ref = to_display(np.column_stack([tel["sp_x"], tel["sp_y"], tel["sp_z"]]))
        ax.plot(*ref.T, color="k", ls="--", lw=0.8, label="reference")
        pts.append(ref)
    flown = to_display(np.column_stack([tel[f"{pre}x"], tel[f"{pre}y"], tel[f"{pre}z"]]))
    ax.plot(*flown.T, color="tab:blue", lw=1.0, label="flown")
    pts.append(flown)
    planes = mission.nail_planes()
    hits = [
        frames[planes[n.nail - 1]].T_R2G @ np.array([n.x_a, n.y_a, 0.0])
        for n in nails
        if n.fired and n.x_a is not None and n.y_a is not None and n.nail <= len(planes)
    ]
    if hits:
        h = to_display(np.array(hits))
        ax.scatter(*h.T, color="gold", edgecolor="k", s=25, label="nails", depthshade=False)
    allp = np.vstack(pts)
    allp = allp[np.isfinite(allp).all(axis=1)]
    hi, lo = allp.max(0), allp.min(0)
    mid, half = (hi + lo) / 2, (hi - lo).max() / 2
    ax.set_xlim(mid[0] - half, mid[0] + half)
    ax.set_ylim(mid[1] - half, mid[1] + half)
    ax.set_zlim(max(0.0, mid[2] - half), mid[2] + half)
    ax.set_xlabel("north (m)")
    ax.set_ylabel("east (m)")
    ax.set_zlabel("up (m)")
    ax.view_init(elev=20, azim=-120)
    ax.set_title(f"sortie {tg.sortie} of {tg.roof}: {len(tg.shingles)} shingles on "
                 f"{len(tg.planes)} plane(s)")  # fmt: skip
    ax.legend(fontsize=8)
    fig.tight_layout()
    return save_figure(fig, path)
