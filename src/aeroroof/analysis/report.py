"""Self-contained HTML reports: one file, images embedded as base64 data URIs, inline CSS,
no scripts and no external references, so it opens offline and can be mailed.

The page is built from small pieces that a campaign report reuses: :func:`html_table`
(rows of mappings to an HTML table), :func:`html_image` (a PNG file or bytes to an ``<img>``
with a data URI), :func:`html_section` and :func:`html_page`; :func:`run_sections` gives the
sections of one run directory (summary, nails with errors and band flags, plots).
"""

from __future__ import annotations

import argparse
import base64
import html
import math
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from typing import Any

from rich.console import Console

from aeroroof.analysis.rundir import RunData, read_run_dir
from aeroroof.units import MM_PER_M

__all__ = [
    "add_report_parser",
    "fmt_value",
    "html_image",
    "html_page",
    "html_section",
    "html_table",
    "nails_rows",
    "run_sections",
    "write_report",
]

REPORT_FILE = "report.html"
PLOT_ORDER = (("tracking", "Position, velocity and attitude against the reference"),
              ("nails", "Nails on the shingle (roof frame R)"),
              ("path3d", "Flight path in 3D"))  # fmt: skip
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
    """Text for a table cell: floats with ``digits`` decimals, None/NaN as an en dash."""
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
    """An HTML table of ``rows`` (one mapping per row).

    Parameters
    ----------
    columns
        Keys to show, in order (default: the first row's keys).
    headers
        Column titles by key (default: the key).
    fmt
        ``fmt(key, value) -> text``; default :func:`fmt_value`.
    row_class
        CSS class of a row (``good``/``bad`` colour it).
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
    """A ``<figure>`` with the PNG (a file or its bytes) embedded as a base64 data URI."""
    data = Path(image).read_bytes() if isinstance(image, Path) else image
    uri = "data:image/png;base64," + base64.b64encode(data).decode("ascii")
    cap = f"<figcaption>{html.escape(caption)}</figcaption>" if caption else ""
    return f'<figure><img src="{uri}" alt="{html.escape(alt)}">{cap}</figure>'


def html_section(title: str, body: str) -> str:
    """A titled section; ``body`` is HTML."""
    return f"<section><h2>{html.escape(title)}</h2>\n{body}\n</section>"


def html_page(title: str, sections: Sequence[str], subtitle: str = "") -> str:
    """A whole self-contained page (inline CSS only)."""
    sub = f'<p class="note">{html.escape(subtitle)}</p>' if subtitle else ""
    return (
        '<!DOCTYPE html>\n<html lang="en"><head><meta charset="utf-8">'
        f"<title>{html.escape(title)}</title><style>{_CSS}</style></head><body>"
        f"<h1>{html.escape(title)}</h1>{sub}\n" + "\n".join(sections) + "\n</body></html>\n"
    )


def nails_rows(run: RunData) -> list[dict[str, Any]]:
    """One row per nail: points in R (m), errors (mm) and band flags."""
    rows = []
    for n in run.nails:
        rows.append({
            "nail": n.nail, "fired": n.fired, "t_fire": n.t_fire,
            "x_d": n.x_d, "y_d": n.y_d, "x_a": n.x_a, "y_a": n.y_a,
            "e_h_mm": None if n.e_h is None else n.e_h * MM_PER_M,
            "e_v_mm": None if n.e_v is None else n.e_v * MM_PER_M,
            "above_shingle_line": n.above_shingle_line, "below_tar_line": n.below_tar_line,
            "in_band": n.in_band,
        })  # fmt: skip
    return rows


_NAIL_HEADERS = {
    "t_fire": "t_fire (s)", "x_d": "x_d (m)", "y_d": "y_d (m)", "x_a": "x_a (m)",
    "y_a": "y_a (m)", "e_h_mm": "e_h = y_d - y_a (mm)", "e_v_mm": "e_v = x_d - x_a (mm)",
    "above_shingle_line": "above shingle line", "below_tar_line": "below tar line",
    "in_band": "in band",
}  # fmt: skip


def _nail_fmt(key: str, v: Any) -> str:
    if key in ("e_h_mm", "e_v_mm") and isinstance(v, float):
        return fmt_value(v, 1)
    if key == "t_fire" and isinstance(v, float):
        return fmt_value(v, 2)
    return fmt_value(v)


def _summary_rows(summary: Mapping[str, Any]) -> list[dict[str, Any]]:
    rows = []
    for k, v in summary.items():
        if isinstance(v, Mapping | list):
            continue
        rows.append({"quantity": k, "value": v})
    return rows


def run_sections(run: RunData) -> list[str]:
    """Sections of a run's report: summary, nails table, plots (those present)."""
    s = run.mission.shingle
    out = [html_section("Summary", html_table(_summary_rows(run.summary), ["quantity", "value"]))]
    lines = (
        f"Roof slope {run.mission.roof.slope_deg:g} deg. Shingle line at x_R = "
        f"{s.shingle_line_x_m:.4f} m, tar line at x_R = {s.tar_line_x_m:.4f} m; a nail is in "
        "band when it is above the shingle line and below the tar line."
    )
    table = html_table(
        nails_rows(run), list(nails_rows(run)[0]) if run.nails else [], headers=_NAIL_HEADERS,
        fmt=_nail_fmt,
        row_class=lambda r: "" if not r["fired"] else ("good" if r["in_band"] else "bad"),
    )  # fmt: skip
    out.append(html_section("Nails (roof frame R)", f'<p class="note">{lines}</p>\n{table}'))
    figs = [html_image(run.plots[k], k, cap) for k, cap in PLOT_ORDER if k in run.plots]
    figs += [html_image(p, k, k) for k, p in run.plots.items() if k not in dict(PLOT_ORDER)]
    if figs:
        out.append(html_section("Plots", "\n".join(figs)))
    return out


def write_report(run_dir: Path, out_html: Path | None = None) -> Path:
    """Write one self-contained HTML report of a run directory; returns its path.

    ``out_html`` defaults to ``run_dir/report.html``. :class:`RunDirError` when the directory
    is not a readable run directory.
    """
    run_dir = Path(run_dir)
    if (run_dir / "results").is_dir() and not (run_dir / "telemetry.parquet").exists():
        from aeroroof.campaign.report import write_campaign_report

        return write_campaign_report(run_dir, out_html)
    run = read_run_dir(run_dir)
    out = Path(out_html) if out_html is not None else run_dir / REPORT_FILE
    title = f"aeroroof run: {run.mission.name}"
    sub = f"run directory {run_dir.resolve().name}; final state {run.summary['final_state']}"
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(html_page(title, run_sections(run), sub), encoding="utf-8")
    return out


def _cmd_report(args: argparse.Namespace, console: Console) -> int:
    out = write_report(args.run_dir, args.output)
    console.print(f"wrote {out}")
    return 0


def add_report_parser(subparsers: argparse._SubParsersAction) -> argparse.ArgumentParser:
    """Register ``aeroroof report DIR [-o FILE]``."""
    p = subparsers.add_parser(
        "report",
        help="turn a run directory into one self-contained HTML report",
        description=(
            "Write one HTML file for a run directory (from `aeroroof simulate`, `aeroroof fly` "
            "or `aeroroof analyze`) or a campaign folder (from `aeroroof campaign`: statistics "
            "per condition, error box plots per slope, rates, nails per test, bias corrections). "
            "For a run: the summary, a table of the nails with their errors in the "
            "roof frame (e_h = y_d - y_a, e_v = x_d - x_a) and the shingle-line/tar-line flags, "
            "and the plots, embedded as images. It needs no network and no other files."
        ),
    )
    p.add_argument("run_dir", type=Path, metavar="DIR", help="run directory")
    p.add_argument(
        "-o", "--output", type=Path, metavar="FILE", help="HTML file (default: DIR/report.html)"
    )
    p.set_defaults(func=_cmd_report)
    return p
