"""One self-contained HTML report of a campaign folder (tables, plots, bias corrections)."""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

import pandas as pd
import yaml

from aeroroof.analysis.html import REPORT_FILE, html_image, html_page, html_section, html_table
from aeroroof.campaign.analysis import SAFETY_COLUMNS, group_stats, stats_by_slope
from aeroroof.campaign.plots import campaign_plots
from aeroroof.campaign.runner import MISSION_FILE
from aeroroof.campaign.store import ResultTable, read_tables
from aeroroof.config.loader import ConfigError, load_mission
from aeroroof.units import CM_PER_M

__all__ = ["write_campaign_report", "is_campaign_dir"]

_STAT_COLS = ("flights", "nails_planned", "nails_deployed", "deployment_rate",
              "within_band_rate", "e_h_median", "e_h_iqr", "e_h_bias", "e_v_median",
              "e_v_min", "e_v_max", "e_v_iqr", "e_v_bias", *SAFETY_COLUMNS)  # fmt: skip


def _unsafe(row: Any) -> str:
    """``bad`` (a red row) for a group with an air shot, a crash or another safety violation."""
    counts = [row.get(c) for c in SAFETY_COLUMNS]
    return "bad" if any(isinstance(c, int | float) and c > 0 for c in counts) else ""


def is_campaign_dir(path: Path) -> bool:
    """Tell whether ``path`` is a folder written by ``aeroroof campaign``."""
    return (path / "campaign.yaml").is_file() and (path / "results").is_dir()


def _fmt(key: str, v: Any) -> str:
    if v is None or (isinstance(v, float) and not math.isfinite(v)):
        return "\u2013"
    if key.endswith("_rate"):
        return f"{v:.0%}"
    if key.startswith(("e_h", "e_v", "shift")):
        return f"{v * CM_PER_M:+.2f}"
    if isinstance(v, float):
        return f"{v:g}"
    return str(v)


def _rows(df: pd.DataFrame) -> list[dict[str, Any]]:
    return [{k: (None if pd.isna(v) else v) for k, v in r.items()} for r in df.to_dict("records")]


def write_campaign_report(folder: Path, out_html: Path | None = None) -> Path:
    """Write ``folder/report.html`` (or ``out_html``) for a campaign folder; returns its path."""
    folder = Path(folder)
    if not is_campaign_dir(folder):
        raise ConfigError(f"{folder}: not a campaign folder (no campaign.yaml and results/)")
    try:
        tables = read_tables(folder)
    except (OSError, ValueError) as err:
        raise ConfigError(f"{folder}/results: cannot read the campaign tables: {err}") from None
    spec = yaml.safe_load((folder / "campaign.yaml").read_text())
    mission_file = folder / MISSION_FILE
    mission = load_mission(mission_file if mission_file.is_file() else None)
    nails, flights = tables[ResultTable.NAILS], tables[ResultTable.FLIGHTS]
    summaries = tables[ResultTable.SUMMARIES]
    plots = campaign_plots(nails, mission, folder / "plots")
    stats = group_stats(nails, summaries=summaries)
    cond_cols = [
        *(["world"] if "world" in nails.columns else []),
        "slope_deg",
        "gains",
        "wind",
        "mount_angle_deg",
        "guidance",
        "stage",
    ]
    shifts = (
        flights.groupby(["condition", "stage"], sort=True)[["shift_x", "shift_y"]]
        .first()
        .reset_index()
    )
    overview = [
        {"what": "campaign", "value": spec.get("name")},
        {"what": "description", "value": spec.get("description", "")},
        {"what": "flights", "value": len(flights)},
        {"what": "conditions", "value": flights["condition_key"].nunique()},
        {
            "what": "worlds",
            "value": ", ".join(sorted(flights["world"].unique()))
            if "world" in flights.columns
            else "ideal (written before the worlds)",
        },
        {"what": "tests per condition", "value": int(flights["stage"].max())},
        {"what": "campaign hash", "value": flights["campaign_hash"].iloc[0]},
        {"what": "aeroroof version", "value": flights["aeroroof_version"].iloc[0]},
    ]
    sections = [
        html_section("Campaign", html_table(overview, ["what", "value"])),
        html_section(
            "Errors per slope",
            html_image(
                plots["boxes"],
                "box plots of e_h and e_v per slope",
                "horizontal e_h = y_d - y_a and vertical e_v = x_d - x_a (cm), fired nails",
            )
            + html_table(
                _rows(stats_by_slope(nails, summaries)),
                ["slope_deg", *_STAT_COLS],
                fmt=_fmt,
                caption=(
                    "per slope, all conditions and tests (errors in cm; red: air shots, "
                    "crashes or other safety violations)"
                ),
                row_class=_unsafe,
            ),
        ),
        html_section(
            "Deployment and within-band rates",
            html_image(plots["rates"], "rates per slope", "per slope and condition"),
        ),
        html_section(
            "Nails on the shingle per test",
            html_image(
                plots["nails"],
                "nails per test",
                "targets (x), nails in the band (green) and outside it (red)",
            ),
        ),
        html_section(
            "Per condition and test",
            html_table(
                _rows(stats),
                [*cond_cols, *_STAT_COLS],
                fmt=_fmt,
                caption="errors in cm; rates over planned nails; red: a safety violation",
                row_class=_unsafe,
            ),
        ),
        html_section(
            "Bias correction",
            html_table(
                _rows(shifts),
                ["condition", "stage", "shift_x", "shift_y"],
                fmt=_fmt,
                caption="commanded-point shift in R (cm) applied to each test",
            ),
        ),
    ]
    sections.extend(_reliability_sections(folder))
    out = Path(out_html) if out_html is not None else folder / REPORT_FILE
    out.write_text(
        html_page(f"aeroroof campaign: {spec.get('name')}", sections, str(folder.resolve())),
        encoding="utf-8",
    )
    return out


def _reliability_sections(folder: Path) -> list[str]:
    """Build the safety section (``reliability.json``): totals, per fault, incidents."""
    path = folder / "reliability.json"
    if not path.is_file():
        return []
    doc = json.loads(path.read_text())
    t = doc["totals"]
    rows = [{"what": k, "value": v} for k, v in t.items()]
    incidents = doc["incidents"] or ["none"]
    per_fault = doc["per_fault"]
    cols = list(per_fault[0]) if per_fault else ["fault"]
    return [
        html_section(
            "Safety invariants",
            html_table(rows, ["what", "value"], caption="aeroroof.flight.invariants")
            + html_table(per_fault, cols, caption="per injected fault")
            + html_table(
                [{"incident": x} for x in incidents],
                ["incident"],
                caption="every crash, strike, unsafe fire or air shot, one line per flight "
                "(flight, fault, what touched what, when, in which state)",
            ),
        )
    ]
