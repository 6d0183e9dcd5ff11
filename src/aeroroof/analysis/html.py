"""Self-contained HTML pieces for the run and campaign reports.

One file, images embedded as base64 data URIs, inline CSS, no scripts and no external
references, so a page opens offline and can be mailed.

:func:`html_table` (rows of mappings to an HTML table), :func:`html_image` (a PNG file or
bytes to an ``<img>`` with a data URI), :func:`html_section` and :func:`html_page`; the run
report (:mod:`aeroroof.analysis.report`) and the campaign report
(:mod:`aeroroof.campaign.report`) are built from them.
"""

from __future__ import annotations

import base64
import html
import math
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from typing import Any

__all__ = [
    "REPORT_FILE",
    "fmt_value",
    "html_image",
    "html_page",
    "html_section",
    "html_table",
]

REPORT_FILE = "report.html"
"""File name of a report inside the run directory or campaign folder it describes."""
_CSS = """
body{font-family:system-ui,Helvetica,Arial,sans-serif;margin:2em auto;max-width:1200px;
color:#222;padding:0 1em}
h1{font-size:1.6em}h2{font-size:1.25em;border-bottom:1px solid #ccc;padding-bottom:.2em}
table{border-collapse:collapse;margin:.5em 0 1.5em}
th,td{border:1px solid #bbb;padding:.25em .6em;text-align:right}
th{background:#eee}td.t{text-align:left}caption{text-align:left;font-weight:bold;padding:.3em 0}
tr.bad td{background:#fde2e2}tr.good td{background:#e3f5e1}
figure{margin:1em 0}figure img{max-width:100%;border:1px solid #ddd}
figcaption{font-size:.9em;color:#555}.note{color:#555;font-size:.9em}
"""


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
        The ``<table>`` element; all text escaped.
    """
    cols = list(columns if columns is not None else (rows[0].keys() if rows else []))
    headers = headers or {}
    fmt = fmt or (lambda _k, v: fmt_value(v))
    out = ["<table>"]
    if caption:
        out.append(f"<caption>{html.escape(caption)}</caption>")
    out.append("<tr>" + "".join(f"<th>{html.escape(headers.get(c, c))}</th>" for c in cols)
               + "</tr>")  # fmt: skip
    for r in rows:
        cls = row_class(r) if row_class else ""
        cells = []
        for c in cols:
            v = r.get(c)
            klass = ' class="t"' if isinstance(v, str) else ""
            cells.append(f"<td{klass}>{html.escape(fmt(c, v))}</td>")
        attr = f' class="{html.escape(cls)}"' if cls else ""
        out.append(f"<tr{attr}>" + "".join(cells) + "</tr>")
    out.append("</table>")
    return "\n".join(out)


def html_image(image: Path | bytes, alt: str, caption: str = "") -> str:
    """Embed a PNG in a ``<figure>`` as a base64 data URI.

    Parameters
    ----------
    image : Path or bytes
        The PNG file or its bytes.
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
    uri = "data:image/png;base64," + base64.b64encode(data).decode("ascii")
    cap = f"<figcaption>{html.escape(caption)}</figcaption>" if caption else ""
    return f'<figure><img src="{uri}" alt="{html.escape(alt)}">{cap}</figure>'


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
        f"<title>{html.escape(title)}</title><style>{_CSS}</style></head><body>"
        f"<h1>{html.escape(title)}</h1>{sub}\n" + "\n".join(sections) + "\n</body></html>\n"
    )
