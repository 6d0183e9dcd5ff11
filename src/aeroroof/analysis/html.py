"""Self-contained HTML pieces for the run and campaign reports.

One file, images embedded as base64 data URIs, inline CSS, no scripts and no external
references, so a page opens offline and can be mailed. The one exception is a run's flight
video (:func:`html_video`): it stays a file beside the page, linked relatively, so that a
report is not tens of megabytes; its animated poster is embedded.

:func:`html_table` (rows of mappings to an HTML table), :func:`html_image` (a PNG file or
bytes to an ``<img>`` with a data URI), :func:`html_video` (an inline player),
:func:`html_file_links`, :func:`html_section` and :func:`html_page`; the run
report (:mod:`aeroroof.analysis.report`) and the campaign report
(:mod:`aeroroof.campaign.report`) are built from them.
"""

from __future__ import annotations

import base64
import html
import math
import struct
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from typing import Any

__all__ = [
    "CSS_PX_PER_IN",
    "REPORT_FILE",
    "data_uri",
    "fmt_bytes",
    "fmt_value",
    "html_file_links",
    "html_image",
    "html_page",
    "html_section",
    "html_table",
    "html_video",
    "png_shown_width",
]

REPORT_FILE = "report.html"
"""File name of a report inside the run directory or campaign folder it describes."""
_CSS = """
*,*::before,*::after{box-sizing:border-box}
body{font-family:system-ui,Helvetica,Arial,sans-serif;margin:2em auto;max-width:1232px;
color:#222;padding:0 16px;line-height:1.35}
h1{font-size:1.6em}h2{font-size:1.25em;border-bottom:1px solid #ccc;padding-bottom:.2em}
.tw{width:fit-content;max-width:100%;overflow:auto;max-height:85vh;margin:.5em 0 1.5em;
border:1px solid #ddd}
table{border-collapse:separate;border-spacing:0}
th,td{border-right:1px solid #ccc;border-bottom:1px solid #ccc;padding:.25em .6em;
text-align:right;white-space:nowrap}
thead th{background:#eee;position:sticky;top:0;z-index:1;white-space:normal;min-width:4em;
vertical-align:bottom}
td.t{text-align:left;white-space:normal;min-width:8em;max-width:48em;overflow-wrap:anywhere}
caption{text-align:left;font-weight:bold;padding:.3em .4em;caption-side:top}
tr.bad td{background:#fde2e2}tr.good td{background:#e3f5e1}
figure{margin:1em 0}figure img,figure video{display:block;max-width:100%;height:auto;
border:1px solid #ddd}figure video{width:800px}
figcaption{font-size:.9em;color:#555}.note{color:#555;font-size:.9em;overflow-wrap:anywhere}
.files a{margin-right:1.5em}
"""
"""Inline style of every report page. Tables sit in a ``.tw`` box that scrolls (both ways,
header row sticky) so that a wide table never widens the page; figures shrink to the page.
Column titles wrap at spaces only (a title is also what tests and readers search for)."""


def fmt_value(v: Any, digits: int = 4) -> str:
    """Text for a table cell: floats with ``digits`` decimals, None/NaN as an en dash.

    Parameters
    ----------
    v : object
        The cell's value; booleans read ``yes``/``no``.
    digits : int, optional
        Decimals of a float.

    Returns
    -------
    str
        The text (not yet HTML-escaped).
    """
    if v is None:
        return "\u2013"
    if isinstance(v, bool):
        return "yes" if v else "no"
    if isinstance(v, float):
        return "\u2013" if not math.isfinite(v) else f"{v:.{digits}f}"
    return str(v)


def html_table(
    rows: Sequence[Mapping[str, Any]],
    columns: Sequence[str] | None = None,
    caption: str = "",
    headers: Mapping[str, str] | None = None,
    fmt: Callable[[str, Any], str] | None = None,
    row_class: Callable[[Mapping[str, Any]], str] | None = None,
) -> str:
    """Render ``rows`` (one mapping per row) as an HTML table.

    Parameters
    ----------
    rows
        One mapping per row, column key to value; a missing key is an empty cell.
    columns
        Keys to show, in order (default: the first row's keys).
    headers
        Column titles by key (default: the key).
    fmt
        ``fmt(key, value) -> text``; default :func:`fmt_value`.
    caption
        Table caption (plain text).
    row_class
        CSS class of a row (``good``/``bad`` colour it).

    Returns
    -------
    str
        The ``<table>`` inside a ``<div class="tw">`` that scrolls when the table is wider
        (or taller) than the page allows; all text escaped.
    """
    cols = list(columns if columns is not None else (rows[0].keys() if rows else []))
    headers = headers or {}
    fmt = fmt or (lambda _k, v: fmt_value(v))
    out = ['<div class="tw"><table>']
    if caption:
        out.append(f"<caption>{html.escape(caption)}</caption>")
    out.append("<thead><tr>" + "".join(f"<th>{html.escape(headers.get(c, c))}</th>" for c in cols)
               + "</tr></thead><tbody>")  # fmt: skip
    for r in rows:
        cls = row_class(r) if row_class else ""
        cells = []
        for c in cols:
            v = r.get(c)
            klass = ' class="t"' if isinstance(v, str) else ""
            cells.append(f"<td{klass}>{html.escape(fmt(c, v))}</td>")
        attr = f' class="{html.escape(cls)}"' if cls else ""
        out.append(f"<tr{attr}>" + "".join(cells) + "</tr>")
    out.append("</tbody></table></div>")
    return "\n".join(out)


def _mime(data: bytes) -> str:
    """MIME type of an embedded image from its magic bytes (PNG or GIF)."""
    if data.startswith(b"GIF8"):
        return "image/gif"
    return "image/png"


def data_uri(data: bytes) -> str:
    """Encode an image's bytes as a base64 ``data:`` URI (PNG, or GIF by its magic bytes).

    Parameters
    ----------
    data : bytes
        The image file's bytes.

    Returns
    -------
    str
        ``data:image/png;base64,...`` or ``data:image/gif;base64,...``.
    """
    return f"data:{_mime(data)};base64," + base64.b64encode(data).decode("ascii")


CSS_PX_PER_IN = 96.0
"""CSS pixels per inch (the CSS reference pixel: 1 in = 96 px, 1 pt = 4/3 px)."""
_PNG_MAGIC = b"\x89PNG\r\n\x1a\n"
_M_PER_IN = 0.0254


def png_shown_width(data: bytes) -> int | None:
    """Width (CSS px) that shows a PNG at its physical size, from its pixels and its DPI.

    A figure saved ``W`` inches wide at ``D`` DPI (matplotlib writes the DPI in the PNG's
    ``pHYs`` chunk, in pixels per metre) is ``W * 96`` CSS px wide at its physical size: its
    text is then exactly its point size (:mod:`aeroroof.analysis.figures`).

    Parameters
    ----------
    data : bytes
        The PNG file's bytes.

    Returns
    -------
    int or None
        The width, or None for an image without a DPI (not a PNG, or no ``pHYs`` in metres).
    """
    if not data.startswith(_PNG_MAGIC) or len(data) < 24:
        return None
    (width_px,) = struct.unpack(">I", data[16:20])  # IHDR, the first chunk
    i = data.find(b"pHYs", 8)
    if i < 0 or len(data) < i + 13:
        return None
    ppm_x, _ppm_y, unit = struct.unpack(">IIB", data[i + 4 : i + 13])
    if unit != 1 or ppm_x == 0:  # 1: pixels per metre; 0 gives only an aspect ratio
        return None
    return round(width_px * CSS_PX_PER_IN / (ppm_x * _M_PER_IN))


def html_image(image: Path | bytes, alt: str, caption: str = "") -> str:
    """Embed a PNG (or GIF) in a ``<figure>`` as a base64 data URI.

    A PNG with a DPI is shown at its physical size (:func:`png_shown_width`), narrower when
    the page is; one without at its pixel size, also at most the page's width.

    Parameters
    ----------
    image : Path or bytes
        The image file or its bytes.
    alt : str
        Alternative text.
    caption : str, optional
        Figure caption (plain text).

    Returns
    -------
    str
        The ``<figure>`` element.
    """
    data = Path(image).read_bytes() if isinstance(image, Path) else image
    cap = f"<figcaption>{html.escape(caption)}</figcaption>" if caption else ""
    w = png_shown_width(data)
    size = f' width="{w}"' if w is not None else ""
    return f'<figure><img src="{data_uri(data)}"{size} alt="{html.escape(alt)}">{cap}</figure>'


def html_video(src: str, caption: str = "", poster: str = "") -> str:
    """Build a ``<video>`` that plays inline, muted, loading only its metadata until played.

    Parameters
    ----------
    src : str
        The MP4's URL, relative to the page (a file beside it; not embedded, to keep the page
        small).
    caption : str, optional
        Figure caption (plain text).
    poster : str, optional
        URL of the still shown before playing (relative, or a data URI).

    Returns
    -------
    str
        The ``<figure>`` element.
    """
    pos = f' poster="{html.escape(poster)}"' if poster else ""
    cap = f"<figcaption>{html.escape(caption)}</figcaption>" if caption else ""
    return (
        f'<figure><video controls muted playsinline preload="metadata"{pos}>'
        f'<source src="{html.escape(src)}" type="video/mp4"></video>{cap}</figure>'
    )


def fmt_bytes(n: int) -> str:
    """Format a file size for people: ``812 B``, ``45.3 kB``, ``2.10 MB`` (SI prefixes).

    Parameters
    ----------
    n : int
        Size in bytes.

    Returns
    -------
    str
        The size with its unit.
    """
    if n < 1000:
        return f"{n} B"
    if n < 1_000_000:
        return f"{n / 1e3:.1f} kB"
    return f"{n / 1e6:.2f} MB"


def html_file_links(files: Sequence[tuple[str, str, int]]) -> str:
    """Links to files beside the page, each with its size.

    Parameters
    ----------
    files : sequence of (str, str, int)
        ``(relative URL, name shown, size in bytes)`` per file.

    Returns
    -------
    str
        A ``<p class="files">`` of links (empty string for no files).
    """
    if not files:
        return ""
    links = [
        f'<a href="{html.escape(url)}">{html.escape(name)}</a> ({fmt_bytes(size)})'
        for url, name, size in files
    ]
    return '<p class="files">' + " ".join(links) + "</p>"


def html_section(title: str, body: str) -> str:
    """Wrap ``body`` in a titled ``<section>``.

    Parameters
    ----------
    title : str
        Heading (plain text).
    body : str
        Content, already HTML.

    Returns
    -------
    str
        The ``<section>`` element.
    """
    return f"<section><h2>{html.escape(title)}</h2>\n{body}\n</section>"


def html_page(title: str, sections: Sequence[str], subtitle: str = "") -> str:
    """Assemble a whole self-contained page (inline CSS only, no scripts, no external references).

    Parameters
    ----------
    title : str
        Page title and top heading (plain text).
    sections : sequence of str
        The body's sections, HTML (:func:`html_section`).
    subtitle : str, optional
        A note under the heading (plain text).

    Returns
    -------
    str
        The HTML document.
    """
    sub = f'<p class="note">{html.escape(subtitle)}</p>' if subtitle else ""
    return (
        '<!DOCTYPE html>\n<html lang="en"><head><meta charset="utf-8">'
        '<meta name="viewport" content="width=device-width, initial-scale=1">'
        f"<title>{html.escape(title)}</title><style>{_CSS}</style></head><body>"
        f"<h1>{html.escape(title)}</h1>{sub}\n" + "\n".join(sections) + "\n</body></html>\n"
    )
