"""Campaign plots: error box plots per slope, nails on the shingle per test, rates vs slope.

Every figure follows the report rule of :mod:`aeroroof.analysis.figures` (at most
``FIG_WIDTH_IN`` wide, no text under ``MIN_FONT_PT``) and grows in height, not width, with
the number of tests: "nails on the shingle per test" is a grid of :data:`PANELS_PER_ROW`
panels per row, each a third of the page (about 310 CSS px at laptop width).
"""

from __future__ import annotations

import textwrap
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

from aeroroof.analysis.figures import FIG_WIDTH_IN, MIN_FONT_PT, save_figure
from aeroroof.campaign.analysis import group_stats
from aeroroof.config.models import MissionConfig
from aeroroof.units import CM_PER_M

__all__ = [
    "PANELS_PER_ROW",
    "campaign_plots",
    "plot_error_boxes",
    "plot_nails_per_test",
    "plot_rates",
]

PANELS_PER_ROW = 3
"""Panels per row of "nails on the shingle per test": 3 in a 10 in figure leaves each panel
3.3 in, where a 9 pt title of about 45 characters (a condition's label) still fits."""
PANEL_HEIGHT_IN = 2.6
"""Height of one such panel (in): the band (shingle to tar line, 4-5 cm) plus 4 cm either side
stays readable under the title."""
_TITLE_PT = 9.0
_TITLE_CHARS = 44
"""Characters per line of a panel title at ``_TITLE_PT`` in a third of the figure."""
BOX_PANELS_PER_ROW = 4
"""Box-plot panels per row (all tests, then one per test): 2.5 in each in a 10 in figure."""


def plot_error_boxes(nails: pd.DataFrame, path: Path, title: str = "") -> float:
    """Box plots of e_h and e_v (cm) per slope: all tests together, then per test.

    Returns the smallest text as shown at laptop width (CSS px, ``save_figure``).
    """
    fired = nails[nails["fired"].fillna(False).astype(bool)]
    slopes = sorted(nails["slope_deg"].unique())
    stages = sorted(nails["stage"].unique())
    panels = [None, *stages]
    ncol = min(BOX_PANELS_PER_ROW, len(panels))
    blocks = int(np.ceil(len(panels) / ncol))  # a block: an e_h row above an e_v row
    fig, axes = plt.subplots(
        2 * blocks, ncol, figsize=(FIG_WIDTH_IN, 3.2 * 2 * blocks), sharey="row", squeeze=False
    )
    for i in range(len(panels), blocks * ncol):  # the unused cells of the last block
        axes[2 * (i // ncol), i % ncol].set_visible(False)
        axes[2 * (i // ncol) + 1, i % ncol].set_visible(False)
    for row, (col, name) in enumerate((("e_h", "horizontal e_h"), ("e_v", "vertical e_v"))):
        for i, stage in enumerate(panels):
            ax = axes[2 * (i // ncol) + row, i % ncol]
            sel = fired if stage is None else fired[fired["stage"] == stage]
            data = [sel.loc[sel["slope_deg"] == s, col].to_numpy(float) * CM_PER_M for s in slopes]
            ax.boxplot(data, tick_labels=[f"{s:g}" for s in slopes], showfliers=True)
            ax.axhline(0.0, color="k", lw=0.6)
            ax.set_xlabel("slope (deg)")
            ax.set_ylabel(f"{name} (cm)")
            ax.set_title("all tests" if stage is None else f"test {stage}")
            ax.grid(alpha=0.3)
    fig.suptitle(title or "nail errors per slope (fired nails)")
    fig.tight_layout()
    return save_figure(fig, path)


def plot_nails_per_test(
    nails: pd.DataFrame, mission: MissionConfig, path: Path, title: str = ""
) -> float:
    """Per test (condition x stage): the shingle band with the targets and where nails went.

    A grid of :data:`PANELS_PER_ROW` panels per row (fewer when there are fewer tests), the
    figure ``FIG_WIDTH_IN`` wide whatever the count, so that a panel never shrinks on the
    page; rows add height. Returns the smallest text as shown at laptop width (CSS px).
    """
    s = mission.shingle
    groups = list(nails.groupby(["condition", "stage"], sort=True))
    ncol = PANELS_PER_ROW
    nrow = max(1, int(np.ceil(len(groups) / ncol)))
    head_in = 0.4  # the suptitle
    fig, axes = plt.subplots(
        nrow, ncol, figsize=(FIG_WIDTH_IN, PANEL_HEIGHT_IN * nrow + head_in), squeeze=False
    )
    y0 = s.origin_R_m[1]
    for ax, (key, g) in zip(axes.flat, groups, strict=False):
        assert isinstance(key, tuple)  # grouped by a list of columns, so the key is a tuple
        cond, stage = key
        ax.axhspan(
            s.shingle_line_x_m * CM_PER_M, s.tar_line_x_m * CM_PER_M, color="tab:green", alpha=0.12
        )
        ax.axhline(s.shingle_line_x_m * CM_PER_M, color="tab:red", lw=1.0)
        ax.axhline(s.tar_line_x_m * CM_PER_M, color="tab:orange", lw=1.0)
        ax.scatter(g["y_d"] * CM_PER_M, g["x_d"] * CM_PER_M, marker="x", color="k", s=40)
        f = g[g["fired"].fillna(False).astype(bool)]
        inb = f["above_shingle_line"].astype(bool) & f["below_tar_line"].astype(bool)
        ax.scatter(
            f.loc[inb, "y_a"] * CM_PER_M, f.loc[inb, "x_a"] * CM_PER_M, s=20, color="tab:green"
        )
        ax.scatter(
            f.loc[~inb, "y_a"] * CM_PER_M, f.loc[~inb, "x_a"] * CM_PER_M, s=20, color="tab:red"
        )
        ax.set_xlim(y0 * CM_PER_M - 3, (y0 + s.length_m) * CM_PER_M + 3)
        ax.set_ylim(s.shingle_line_x_m * CM_PER_M - 4, s.tar_line_x_m * CM_PER_M + 4)
        label = textwrap.fill(f"{cond}, test {stage}", _TITLE_CHARS)
        ax.set_title(label, fontsize=_TITLE_PT)
        ax.tick_params(labelsize=MIN_FONT_PT)
        ax.grid(alpha=0.3)
    for ax in list(axes.flat)[len(groups) :]:
        ax.set_visible(False)
    fig.suptitle(
        title or "nails on the shingle per test (x_R up the slope, y_R along the eave, cm)"
    )
    fig.tight_layout(rect=(0.0, 0.0, 1.0, 1.0 - head_in / fig.get_size_inches()[1]))
    return save_figure(fig, path)


def plot_rates(nails: pd.DataFrame, path: Path, title: str = "") -> float:
    """Deployment and within-band rate against slope, a line per condition and test.

    The legend goes under the plots, two columns, so that many conditions add height, not
    cover the lines. Returns the smallest text as shown at laptop width (CSS px).
    """
    # A table written before the worlds existed has no world column: its flights are ideal.
    nails = nails if "world" in nails.columns else nails.assign(world="ideal")
    st = group_stats(nails, ("world", "gains", "wind", "stage", "slope_deg"))
    lines = st.groupby(["world", "gains", "wind", "stage"], sort=True).ngroups
    legend_in = 0.2 * int(np.ceil(lines / 2)) + 0.12
    fig, axes = plt.subplots(1, 2, figsize=(FIG_WIDTH_IN, 4.0 + legend_in), sharey=True)
    for key, g in st.groupby(["world", "gains", "wind", "stage"], sort=True):
        assert isinstance(key, tuple)  # grouped by a list of columns, so the key is a tuple
        world, gains, wind, stage = key
        lab = f"{world} {gains} {wind} test {stage}"
        axes[0].plot(g["slope_deg"], g["deployment_rate"], marker="o", label=lab)
        axes[1].plot(g["slope_deg"], g["within_band_rate"], marker="o", label=lab)
    for ax, name in zip(axes, ("deployment rate", "within-band rate"), strict=True):
        ax.set_xlabel("slope (deg)")
        ax.set_ylabel(name)
        ax.set_ylim(-0.05, 1.05)
        ax.grid(alpha=0.3)
    handles, labels = axes[0].get_legend_handles_labels()
    if handles:
        fig.legend(handles, labels, loc="lower center", ncol=2, fontsize=MIN_FONT_PT)
    fig.suptitle(title or "rates per slope and condition")
    fig.tight_layout(rect=(0.0, legend_in / fig.get_size_inches()[1], 1.0, 1.0))
    return save_figure(fig, path)


def campaign_plots(nails: pd.DataFrame, mission: MissionConfig, out: Path) -> dict[str, Path]:
    """All three plots into ``out``; returns the paths."""
    out.mkdir(parents=True, exist_ok=True)
    paths = {
        "boxes": out / "errors_per_slope.png",
        "nails": out / "nails_per_test.png",
        "rates": out / "rates_per_slope.png",
    }
    plot_error_boxes(nails, paths["boxes"])
    plot_nails_per_test(nails, mission, paths["nails"])
    plot_rates(nails, paths["rates"])
    return paths
