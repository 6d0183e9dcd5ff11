"""Analyse a real flight the way the paper did: ``aeroroof analyze LOG -o DIR``.

Reads the autopilot log (ArduPilot ``.bin``/``.tlog``, PX4 ``.ulg``), optionally the motion
capture (OptiTrack Motive CSV) as the flown state, and optionally the nail positions measured
on the shingle after the flight, and writes a run directory like ``aeroroof simulate`` does:
``telemetry.parquet``, ``events.jsonl`` (mode changes), ``mission.yaml``, ``plan.json``,
``summary.json``, ``tracking.png``, ``path3d.png`` and, with measured nails, ``nails.csv``,
``nails.png`` and ``report.html``.

Measured-nails CSV (one header row, then a row per nail)::

    nail,x_a,y_a[,x_d,y_d][,t_fire]
    1,0.2451,0.1790
    2,,            <- nail 2 not deployed (empty cells)

``nail`` counts from 1 in the mission's nail order; ``x_a, y_a`` where the nail went in, in
the roof frame R (m: x_R up the slope from the lower-left deck corner, y_R along the eave);
``x_d, y_d`` the commanded point (m, R) when it differs from the mission's; ``t_fire`` (s, the
log's clock) if known. Nails of the mission that the file does not list count as not deployed.
"""

from __future__ import annotations

import argparse
import csv
import json
import math
import textwrap
from dataclasses import replace
from pathlib import Path
from typing import Any

import numpy as np
import yaml
from rich.console import Console
from rich.table import Table

from aeroroof.analysis.errors import NailHitR, NailResult, nail_results, summarize_errors
from aeroroof.analysis.logs import SUFFIXES, FlightLog, read_flight_log
from aeroroof.analysis.rundir import (
    json_ready,
    write_events_jsonl,
    write_nails_csv,
    write_telemetry_parquet,
)
from aeroroof.cliargs import add_overwrite_arg, finite_float
from aeroroof.config.loader import ConfigError, load_mission
from aeroroof.config.models import MissionConfig
from aeroroof.flight.record import RUN_STATUS_COMPLETE
from aeroroof.outdir import StagedDir

__all__ = [
    "MEASURED_REQUIRED",
    "add_analyze_parser",
    "analyze_flight",
    "read_measured_nails",
]

MEASURED_REQUIRED = ("nail", "x_a", "y_a")
"""Columns a measured-nails CSV must have."""
MEASURED_OPTIONAL = ("x_d", "y_d", "t_fire")
HELP_WIDTH = 78
"""Characters per line of the command's description."""
MIN_PLOT_ROWS = 2
"""Fewest samples a path needs to be drawn."""


class MeasuredNailsError(ConfigError):
    """A measured-nails CSV that cannot be used."""


def _float(path: Path, lineno: int, col: str, s: str) -> float | None:
    s = s.strip()
    if not s:
        return None
    try:
        v = float(s)
    except ValueError:
        raise MeasuredNailsError(
            f"{path}: line {lineno}, column {col!r}: got {s!r}, expected a number (m or s)"
        ) from None
    if not math.isfinite(v):
        raise MeasuredNailsError(f"{path}: line {lineno}, column {col!r}: got {s!r}")
    return v


def read_measured_nails(path: Path, mission: MissionConfig) -> list[NailResult]:
    """Nail results from a measured-nails CSV (format in the module docstring)."""
    path = Path(path)
    if not path.is_file():
        raise MeasuredNailsError(f"{path}: measured-nails file not found")
    try:
        text = path.read_text(encoding="utf-8-sig")
    except (OSError, UnicodeDecodeError) as err:
        raise MeasuredNailsError(f"{path}: cannot read as text: {err}") from None
    rows = [r for r in csv.reader(text.splitlines()) if any(c.strip() for c in r)]
    if not rows:
        raise MeasuredNailsError(f"{path}: empty; expected a header {','.join(MEASURED_REQUIRED)}")
    header = [c.strip() for c in rows[0]]
    lacking = [c for c in MEASURED_REQUIRED if c not in header]
    if lacking:
        raise MeasuredNailsError(
            f"{path}: header {','.join(header)!r} lacks {', '.join(lacking)}; expected "
            f"{','.join(MEASURED_REQUIRED)}[,x_d,y_d][,t_fire] (R frame, metres)"
        )
    col = {c: header.index(c) for c in (*MEASURED_REQUIRED, *MEASURED_OPTIONAL) if c in header}
    planned = [list(p[:2]) for p in mission.nail_points_R()]
    hits: list[NailHitR] = []
    t_fire: dict[int, float | None] = {}
    seen: set[int] = set()
    for lineno, r in enumerate(rows[1:], start=2):
        cell = {c: (r[i] if i < len(r) else "") for c, i in col.items()}
        try:
            nail = int(cell["nail"].strip())
        except ValueError:
            raise MeasuredNailsError(
                f"{path}: line {lineno}: nail {cell['nail']!r} is not an integer"
            ) from None
        if nail < 1 or nail in seen:
            raise MeasuredNailsError(
                f"{path}: line {lineno}: nail {nail}: expected a new index from 1"
            )
        seen.add(nail)
        xd, yd = (_float(path, lineno, c, cell.get(c, "")) for c in ("x_d", "y_d"))
        if nail > len(planned):
            if xd is None or yd is None:
                raise MeasuredNailsError(
                    f"{path}: line {lineno}: nail {nail} is not in the mission (it has "
                    f"{len(planned)}); give its x_d, y_d"
                )
            planned += [[math.nan, math.nan]] * (nail - len(planned))
        if xd is not None and yd is not None:
            planned[nail - 1] = [xd, yd]
        xa, ya = (_float(path, lineno, c, cell[c]) for c in ("x_a", "y_a"))
        if (xa is None) != (ya is None):
            raise MeasuredNailsError(
                f"{path}: line {lineno}: nail {nail}: give both x_a and y_a, or neither "
                "(not deployed)"
            )
        if xa is not None and ya is not None:
            tf = _float(path, lineno, "t_fire", cell.get("t_fire", ""))
            t_fire[nail] = tf
            hits.append(NailHitR(nail, math.nan if tf is None else tf, xa, ya))
    if any(math.isnan(p[0]) for p in planned):
        missing = [i + 1 for i, p in enumerate(planned) if math.isnan(p[0])]
        raise MeasuredNailsError(f"{path}: nails {missing} have no commanded point (x_d, y_d)")
    lines = mission.nail_lines_x_m() if mission.targets is not None else None
    if lines is not None and len(lines) != len(planned):
        lines = None  # nails beyond the sortie's: judged by the template shingle's lines
    results = nail_results(np.asarray(planned), hits, mission.shingle, (), lines)
    return [replace(r, t_fire=t_fire.get(r.nail)) if r.fired else r for r in results]


def _finite_path_rows(tel: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
    """Rows of ``tel`` where the flown path (and the reference, if kept) is finite.

    A real log has NaN where a stream has not started or has ended (no setpoint yet, outside
    the mocap take), and the 3D plot scales its axes on the whole path; the reference is
    dropped when it would leave fewer than two rows.
    """
    pre = "" if "x" in tel else "est_"
    flown = np.all([np.isfinite(tel[f"{pre}{a}"]) for a in "xyz"], axis=0)
    keep = flown
    sp = [f"sp_{a}" for a in "xyz"]
    drop: set[str] = set()
    if all(c in tel for c in sp):
        both = flown & np.all([np.isfinite(tel[c]) for c in sp], axis=0)
        if both.sum() >= MIN_PLOT_ROWS:
            keep = both
        else:
            drop = set(sp)
    return {k: np.asarray(v)[keep] for k, v in tel.items() if k not in drop}


def _summary(log: FlightLog, nails: list[NailResult] | None) -> dict[str, Any]:
    modes = [e for e in log.events if e.get("kind") == "mode"]
    flight = log.duration_s
    deployed = sum(n.fired for n in nails) if nails is not None else None
    out: dict[str, Any] = {
        "status": RUN_STATUS_COMPLETE,  # the directory is renamed into place only when complete
        "source": "real flight",
        "log": str(log.source),
        "log_format": log.format.value,
        "nails_attempted": len(nails) if nails is not None else None,
        "nails_deployed": deployed,
        "final_state": modes[-1]["mode"] if modes else "UNKNOWN",
        "flight_time_s": flight,
        "time_per_nail_s": flight / deployed if deployed else None,
        "has_setpoints": log.has_setpoints,
        "has_mocap": "x" in log.telemetry,
    }
    if "vehicle" in log.meta:
        out["vehicle"] = log.meta["vehicle"]
    out.update({k: v for k, v in log.meta.items() if k.startswith("mocap_")})
    if nails is not None:
        out.update(summarize_errors(nails))
    out["notes"] = list(log.notes)
    return json_ready(out)


def analyze_flight(
    log: Path,
    out: Path,
    mocap: Path | None,
    nails_measured: Path | None,
    mission: MissionConfig,
    mocap_body: str | None = None,
    mocap_offset_s: float | None = None,
    mocap_up_axis: str = "Y",
    strict: bool = True,
) -> dict[str, Any]:
    """Analyse one real flight into the run directory ``out``; returns summary.json's content.

    Parameters
    ----------
    log
        Autopilot log (``.bin``, ``.tlog`` or ``.ulg``).
    out
        Output directory (created).
    mocap, mocap_body, mocap_offset_s, mocap_up_axis
        Motive CSV export, rigid body name, ``t_log = t_mocap + offset`` (s; None:
        estimated) and the export's up axis; see :mod:`aeroroof.analysis.logs.motive`.
    nails_measured
        Measured-nails CSV (module docstring), or None for trajectory plots only.
    mission
        The mission flown (roof pose, shingle, nail points).
    strict
        Damaged logs are an error (True) or read as far as they go (False).
    """
    from aeroroof.analysis.flight_plots import plot_nails_on_shingle, plot_path_3d, plot_tracking
    from aeroroof.guidance.export import write_plan_json
    from aeroroof.guidance.plan import plan_mission

    flight = read_flight_log(Path(log), mocap, mocap_body, mocap_offset_s, mocap_up_axis, strict)
    nails = read_measured_nails(nails_measured, mission) if nails_measured else None
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    write_telemetry_parquet(flight.telemetry, out / "telemetry.parquet")
    write_events_jsonl(list(flight.events), out / "events.jsonl")
    (out / "mission.yaml").write_text(yaml.safe_dump(mission.model_dump(mode="json"),
                                                     sort_keys=False))  # fmt: skip
    write_plan_json(plan_mission(mission), out / "plan.json")
    title = f"{Path(log).name}: {mission.name}, slope {mission.roof.slope_deg:g} deg"
    plot_tracking(flight.telemetry, out / "tracking.png", title=title)
    plot_path_3d(mission, _finite_path_rows(flight.telemetry), out / "path3d.png", nails or ())
    summary = _summary(flight, nails)
    if nails is not None:
        write_nails_csv(nails, out / "nails.csv")
        plot_nails_on_shingle(mission, nails, out / "nails.png", title=title)
    (out / "summary.json").write_text(json.dumps(summary, indent=2) + "\n")
    if nails is not None:
        from aeroroof.analysis.report import write_run_report

        write_run_report(out)
    return summary


def _print_summary(summary: dict[str, Any], out: Path, console: Console) -> None:
    table = Table(title=f"flight {Path(summary['log']).name}")
    table.add_column("quantity")
    table.add_column("value", justify="right")
    for k, v in summary.items():
        if k in ("notes", "log"):
            continue
        shown = f"{v:.4g}" if isinstance(v, float) else ("-" if v is None else str(v))
        table.add_row(k, shown)
    console.print(table)
    for note in summary.get("notes", []):
        console.print(f"note: {note}")
    console.print(f"wrote {out}")


def _cmd_analyze(args: argparse.Namespace, console: Console) -> int:
    mission = load_mission(args.mission, args.slope)
    staged = StagedDir(args.output, args.overwrite)
    tmp = staged.check()
    try:
        summary = analyze_flight(
            args.log, tmp, args.mocap, args.nails, mission,
            mocap_body=args.mocap_body, mocap_offset_s=args.mocap_offset,
            mocap_up_axis=args.mocap_up, strict=not args.lenient,
        )  # fmt: skip
        staged.commit()
    finally:
        staged.discard()
    _print_summary(summary, args.output, console)
    return 0


def _paragraphs(*pars: str) -> str:
    """Help text paragraphs wrapped to the terminal-friendly width argparse uses."""
    return "\n\n".join(textwrap.fill(p, HELP_WIDTH) for p in pars)


def add_analyze_parser(subparsers: argparse._SubParsersAction) -> argparse.ArgumentParser:
    """Register ``aeroroof analyze LOG [--mocap CSV] [--nails CSV] [mission options] -o DIR``."""
    p = subparsers.add_parser(
        "analyze",
        help="analyse a real flight log (and motion capture, measured nails) like a simulation",
        description=_paragraphs(
            "Read a real flight's autopilot log (ArduPilot DataFlash .bin or MAVLink .tlog, PX4 "
            ".ulg), optionally an OptiTrack Motive CSV of the vehicle's rigid body (the flown "
            "state, time-aligned to the log) and the nail positions measured on the shingle, "
            "and write the run directory DIR: telemetry.parquet, events.jsonl (mode changes), "
            "tracking.png, path3d.png, summary.json and, with --nails, nails.csv (errors in the "
            "roof frame, e_h = y_d - y_a, e_v = x_d - x_a, shingle/tar line flags), nails.png "
            "and report.html.",
            "Measured-nails CSV: a header 'nail,x_a,y_a' (optionally "
            "x_d,y_d,t_fire) and a row per nail, nail from 1 in the mission's order, x_a/y_a in "
            "the roof frame R in metres (x_R up the slope, y_R along the eave), empty for a "
            "nail not deployed.",
        ),
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument("log", type=Path, metavar="LOG",
                   help=f"flight log ({', '.join(sorted(SUFFIXES))})")  # fmt: skip
    p.add_argument("--mocap", type=Path, metavar="CSV", help="OptiTrack Motive CSV export")
    p.add_argument(
        "--mocap-body", metavar="NAME", help="rigid body in the Motive CSV (default: the only one)"
    )
    p.add_argument(
        "--mocap-offset", type=finite_float, metavar="S",
        help="time offset in seconds with t_log = t_mocap + S (default: estimated from the paths)",
    )  # fmt: skip
    p.add_argument(
        "--mocap-up", choices=("Y", "Z"), default="Y",
        help="up axis of the Motive export (default Y, Motive's default)",
    )  # fmt: skip
    p.add_argument("--nails", type=Path, metavar="MEASURED.csv",
                   help="nail positions measured on the shingle (format above)")  # fmt: skip
    p.add_argument("--mission", type=Path, metavar="FILE",
                   help="mission YAML flown (default: the bundled paper mission; an empty "
                   "file is an error)")  # fmt: skip
    p.add_argument(
        "--slope", type=finite_float, metavar="DEG",
        help="override the roof slope alpha in degrees; the mount angle follows it unless the "
        "mission fixes tool.mount_angle_deg",
    )  # fmt: skip
    p.add_argument(
        "--lenient", action="store_true",
        help="read a damaged or cut-off log as far as it goes (default: refuse it)",
    )  # fmt: skip
    p.add_argument("-o", "--output", type=Path, required=True, metavar="DIR", help="output folder")
    add_overwrite_arg(p)
    p.set_defaults(func=_cmd_analyze)
    return p
