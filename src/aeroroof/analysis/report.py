"""The HTML report of one run directory: summary, nails with errors and band flags, plots.

:func:`run_sections` gives the sections (built from :mod:`aeroroof.analysis.html`),
:func:`write_run_report` the whole self-contained page. ``aeroroof report`` (which also
takes campaign folders) is :mod:`aeroroof.report`.
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import Any

from aeroroof.analysis.html import (
    REPORT_FILE,
    fmt_value,
    html_image,
    html_page,
    html_section,
    html_table,
)
from aeroroof.analysis.report_replay import replay_section
from aeroroof.analysis.rundir import RunData, read_run_dir
from aeroroof.units import MM_PER_M

__all__ = ["PLOT_ORDER", "nails_rows", "run_sections", "write_run_report"]

PLOT_ORDER = (("tracking", "Position, velocity and attitude against the reference"),
              ("nails", "Nails on the shingle (roof frame R)"),
              ("path3d", "Flight path in 3D"))  # fmt: skip
"""Plots of a run directory shown first, in this order, with their captions."""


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
            "in_band": n.in_band, "air_shot": n.air_shot,
        })  # fmt: skip
    return rows


_NAIL_HEADERS = {
    "t_fire": "t_fire (s)", "x_d": "x_d (m)", "y_d": "y_d (m)", "x_a": "x_a (m)",
    "y_a": "y_a (m)", "e_h_mm": "e_h = y_d - y_a (mm)", "e_v_mm": "e_v = x_d - x_a (mm)",
    "above_shingle_line": "above shingle line", "below_tar_line": "below tar line",
    "in_band": "in band", "air_shot": "air shot",
}  # fmt: skip


def _nail_class(r: Mapping[str, Any]) -> str:
    """``bad`` (red) for an air shot or a nail outside the band, ``good`` in it."""
    if r["air_shot"]:
        return "bad"
    return "" if not r["fired"] else ("good" if r["in_band"] else "bad")


def safety_rows(summary: Mapping[str, Any]) -> list[dict[str, Any]]:
    """Return the run's safety record: crash (what hit what, where, when, how fast), air shots.

    Summaries from before these fields existed give an empty crash and no counts.
    """
    crash = summary.get("crash")
    if isinstance(crash, Mapping):
        p = ", ".join(f"{float(x):.3f}" for x in crash.get("p_R", ()))
        what = (
            f"{crash.get('part')} hit {crash.get('other')} at t = {float(crash['t']):.2f} s, "
            f"{float(crash.get('speed_m_s', float('nan'))):.2f} m/s, at ({p}) m in R "
            f"({crash.get('source')})"
        )
    else:
        what = "none"
    return [
        {"what": "crash", "value": what, "bad": isinstance(crash, Mapping)},
        {"what": "propeller strike", "value": summary.get("prop_strike"),
         "bad": bool(summary.get("prop_strike"))},
        {"what": "air shots", "value": summary.get("air_shots"),
         "bad": bool(summary.get("air_shots"))},
        {"what": "safety violations", "value": summary.get("safety_violations"),
         "bad": bool(summary.get("safety_violations"))},
    ]  # fmt: skip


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
    safety = html_table(
        safety_rows(run.summary), ["what", "value"], row_class=lambda r: "bad" if r["bad"] else ""
    )
    out.append(html_section("Safety", safety))
    lines = (
        f"Roof slope {run.mission.roof.slope_deg:g} deg. Shingle line at x_R = "
        f"{s.shingle_line_x_m:.4f} m, tar line at x_R = {s.tar_line_x_m:.4f} m; a nail is in "
        "band when it is above the shingle line and below the tar line."
    )
    table = html_table(
        nails_rows(run), list(nails_rows(run)[0]) if run.nails else [], headers=_NAIL_HEADERS,
        fmt=_nail_fmt,
        row_class=_nail_class,
    )  # fmt: skip
    if not run.nails:
        table = '<p class="note">No nail results: the run directory has no nails.csv (a flight '
        table += "analysed without measured nails, aeroroof analyze without --nails).</p>"
    shingles = run.summary.get("shingles")
    if shingles:  # a sortie: each shingle judged by its own lines
        lines = (
            f"A sortie of {len(shingles)} shingles. Each nail is judged by its own shingle's "
            f"lines: the shingle line {s.exposure_m:.4f} m above the shingle's butt, the tar "
            f"line {s.band_m:.4f} m above it (a starter strip: a {s.band_m:.4f} m band centred "
            "on its nail line); x_R, y_R in the R of the nail's plane."
        )
        cols = ["shingle", "plane", "course", "kind", "in_band", "placed", "planned", "air_shots"]
        out.append(html_section("Nails per shingle", html_table(list(shingles), cols)))
    out.append(html_section("Nails (roof frame R)", f'<p class="note">{lines}</p>\n{table}'))
    figs = [html_image(run.plots[k], k, cap) for k, cap in PLOT_ORDER if k in run.plots]
    figs += [html_image(p, k, k) for k, p in run.plots.items() if k not in dict(PLOT_ORDER)]
    if figs:
        out.append(html_section("Plots", "\n".join(figs)))
    return out


def write_run_report(run_dir: Path, out_html: Path | None = None) -> Path:
    """Write one self-contained HTML report of a run directory.

    Parameters
    ----------
    run_dir : Path
        The run directory (from ``simulate``, ``fly`` or ``analyze``).
    out_html : Path, optional
        The HTML file; default ``run_dir/report.html``.

    Returns
    -------
    Path
        The file written.

    Raises
    ------
    RunDirError
        ``run_dir`` is not a readable run directory.
    """
    run_dir = Path(run_dir)
    run = read_run_dir(run_dir)
    out = Path(out_html) if out_html is not None else run_dir / REPORT_FILE
    title = f"aeroroof run: {run.mission.name}"
    sub = f"run directory {run_dir.resolve().name}; final state {run.summary['final_state']}"
    out.parent.mkdir(parents=True, exist_ok=True)
    sections = run_sections(run)
    replay = replay_section(run_dir, out.parent)
    if replay is not None:  # after the summary and safety: what people look at first
        sections.insert(2, replay)
    out.write_text(html_page(title, sections, sub), encoding="utf-8")
    return out
