"""How big report figures are drawn, so that they stay legible in a browser at laptop width.

A PNG in a report is shown at its physical size, ``W`` inches at 96 CSS px per inch (the page
reads the DPI from the PNG, :func:`aeroroof.analysis.html.png_shown_width`), or narrower when
the page is (``max-width: 100%``). A font of ``s`` pt is then ``s * 4/3`` CSS px, less by
``shown / (96 W)`` on a narrow page: the DPI does not enter, only the figure's width in inches
against the width it is shown at. The DPI decides sharpness: at :data:`FIG_DPI` a figure has
1.56 image pixels per CSS pixel, so it is scaled down (sharp) on an ordinary display and stays
sharp on a 1.5x one.

The rule applied to every report figure: at most :data:`FIG_WIDTH_IN` wide (960 CSS px, which
fits the content of a window 1000 px wide, :data:`LAPTOP_CONTENT_PX`), no text smaller than
:data:`MIN_FONT_PT`, so every text is :data:`MIN_FONT_PX` or more at laptop width and wider.
Figures with many panels grow in height, not width. :func:`save_figure` saves a figure and
returns the size of its smallest text as shown at laptop width, which the tests check.
"""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
from matplotlib.figure import Figure
from matplotlib.text import Text

from aeroroof.analysis.html import CSS_PX_PER_IN

__all__ = [
    "CSS_PX_PER_IN",
    "FIG_DPI",
    "FIG_WIDTH_IN",
    "LAPTOP_CONTENT_PX",
    "MIN_FONT_PT",
    "MIN_FONT_PX",
    "PAGE_CONTENT_PX",
    "POINTS_PER_INCH",
    "save_figure",
    "shown_font_px",
]

POINTS_PER_INCH = 72.0
"""Typographic points per inch (matplotlib's font sizes are in points)."""
PAGE_CONTENT_PX = 1200
"""Widest content of a report page (CSS px): the page's ``max-width`` less its padding."""
LAPTOP_CONTENT_PX = 950
"""Content width (CSS px) of a report in a window 1000 CSS px wide (the body's padding off):
the narrowest page the figures are made for."""
FIG_WIDTH_IN = 10.0
"""Widest report figure (in): 960 CSS px at its physical size; 8 pt shown 950 px wide is 10.6
CSS px."""
MIN_FONT_PT = 8.0
"""Smallest text in a report figure (pt): tick labels, legends and panel titles."""
MIN_FONT_PX = 10.0
"""Smallest text as shown at :data:`LAPTOP_CONTENT_PX` (CSS px): 10 px is about the smallest
that reads without zooming (the size of a browser's small print, e.g. footnotes)."""
FIG_DPI = 150
"""DPI of report PNGs: 1.56 image pixels per CSS pixel (a 10 in figure is 1500 px shown 960
px wide): sharp on displays up to 1.5x, and a figure of a few hundred kB."""


def _texts(fig: Figure) -> list[Text]:
    """Every visible, non-empty text of a drawn figure (titles, labels, ticks, legends)."""
    out = []
    for t in fig.findobj(Text):
        if not (isinstance(t, Text) and t.get_visible() and t.get_text().strip()):
            continue
        # a text is shown only where its artist and every parent are visible (hidden axes)
        ax = t.axes
        if ax is not None and not ax.get_visible():
            continue
        out.append(t)
    return out


def shown_font_px(fig: Figure, shown_px: float = LAPTOP_CONTENT_PX) -> float:
    """Height (CSS px) of the figure's smallest text when the figure is shown ``shown_px`` wide.

    Parameters
    ----------
    fig : Figure
        A drawn figure (after ``savefig`` or ``canvas.draw``: tick labels get their text then).
    shown_px : float, optional
        The width of the page's content (CSS px); a figure narrower than that at its
        physical size (:data:`CSS_PX_PER_IN` per inch) is shown at that size instead.

    Returns
    -------
    float
        ``min(font size pt) * shown / (72 * width in)``; inf for a figure without text.
    """
    width_in = float(fig.get_size_inches()[0])
    shown = min(float(shown_px), width_in * CSS_PX_PER_IN)
    sizes = [float(t.get_fontsize()) for t in _texts(fig)]
    if not sizes:
        return float("inf")
    return min(sizes) * shown / (POINTS_PER_INCH * width_in)


def save_figure(fig: Figure, path: Path) -> float:
    """Save a report figure as PNG at :data:`FIG_DPI`, close it, return its smallest text.

    Parameters
    ----------
    fig : Figure
        The figure (at most :data:`FIG_WIDTH_IN` wide to meet the rule).
    path : Path
        The PNG file.

    Returns
    -------
    float
        :func:`shown_font_px` at :data:`LAPTOP_CONTENT_PX` (CSS px).
    """
    fig.savefig(path, dpi=FIG_DPI)
    px = shown_font_px(fig)
    plt.close(fig)
    return px
