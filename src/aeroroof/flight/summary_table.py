"""Terminal summary of a simulated or flown run: a rich table per nail and one of totals.

The tables read a :class:`~aeroroof.flight.record.RunSummary` (from
:func:`~aeroroof.flight.record.summary_of`, or summary.json read back) and the run's nails.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

from rich.console import Console
from rich.table import Table

from aeroroof.analysis.errors import NailResult
from aeroroof.flight.record import RunSummary
from aeroroof.flight.shingles import ShingleRow
from aeroroof.units import CM_PER_M

__all__ = ["run_tables", "print_run_summary"]


def _cm(x: float | None, missing: str = "") -> str:
    return missing if x is None or not math.isfinite(x) else f"{x * CM_PER_M:+.1f}"


def _num(x: float | None, scale: float) -> str:
    """One decimal of ``x * scale``; 'n/a' when unknown (e.g. not measured in real flight)."""
    return "n/a" if x is None or not math.isfinite(x) else f"{x * scale:.1f}"


def _red_if(count: int) -> str:
    """Show a count, red when not zero."""
    return f"[red]{count}[/red]" if count else "0"


def _crash(summary: RunSummary) -> str:
    """``none``, or the crash in red: part, what it hit, when, how fast."""
    c = summary.get("crash")
    if not c:
        return "none"
    return f"[red]{c['part']} hit {c['other']} at t {c['t']:.2f} s, {c['speed_m_s']:.2f} m/s[/red]"


def run_tables(summary: RunSummary, nails: Sequence[NailResult]) -> tuple[Table, Table]:
    """Build the tables of a run.

    Parameters
    ----------
    summary
        The run's summary (errors in m, shown in cm).
    nails
        Its nails, in order.

    Returns
    -------
    tuple of Table
        (per-nail table, totals table).
    """
    per = Table(title="nails (roof frame; errors e_h = y_d - y_a, e_v = x_d - x_a)")
    for col in ("nail", "fired", "t_fire s", "e_h cm", "e_v cm", "above shingle line",
                "below tar line", "air shot"):  # fmt: skip
        per.add_column(col, justify="right")
    for n in nails:
        per.add_row(
            str(n.nail),
            "yes" if n.fired else "[red]no[/red]",
            "" if n.t_fire is None else f"{n.t_fire:.2f}",
            _cm(n.e_h),
            _cm(n.e_v),
            "" if n.above_shingle_line is None else ("yes" if n.above_shingle_line else "[red]no"),
            "" if n.below_tar_line is None else ("yes" if n.below_tar_line else "[yellow]no"),
            "[red]AIR SHOT[/red]" if n.air_shot else "no",
        )
    tot = Table(title="run summary", show_header=False)
    tot.add_column("what")
    tot.add_column("value", justify="right")
    counts = (summary["nails_deployed"], summary["nails_attempted"], summary["nails_planned"])
    rows = [
        ("world", str(summary.get("world", "n/a"))),
        ("nails deployed / attempted / planned", " / ".join(str(c) for c in counts)),
        ("nails within the band", str(summary["nails_in_band"])),
        ("mean e_h, e_v (cm)",
         f"{_cm(summary.get('e_h_mean'), 'n/a')}, {_cm(summary.get('e_v_mean'), 'n/a')}"),
        ("largest |error| (cm)", _cm(summary.get("abs_err_max"), "n/a").lstrip("+")),
        ("time per nail (s)", _num(summary.get("time_per_nail_s"), 1.0)),
        ("flight time (s)", _num(summary.get("flight_time_s"), 1.0)),
        ("final state", f"{summary['final_state']} ({summary['exit_reason']})"),
        ("fault that started the abort", summary.get("abort_reason") or "none"),
        ("landed / armed", f"{summary['landed']} / {summary['armed']}"),
        ("min propeller clearance (cm)", _num(summary.get("min_prop_clearance_m"), CM_PER_M)
         + (" [red]STRIKE" if summary.get("prop_strike") else "")),
        ("crash", _crash(summary)),
        ("air shots", _red_if(summary.get("air_shots") or 0)),
        ("safety violations", _red_if(summary.get("safety_violations") or 0)),
    ]  # fmt: skip
    for k, v in rows:
        tot.add_row(k, v)
    return per, tot


def print_run_summary(
    summary: RunSummary, nails: Sequence[NailResult], console: Console | None = None
) -> None:
    """Print both tables of :func:`run_tables` to ``console`` (a new one when None)."""
    console = console or Console()
    per, tot = run_tables(summary, nails)
    console.print(per)
    shingles = summary.get("shingles")
    if shingles is not None:
        console.print(shingle_table(shingles))
    console.print(tot)


def shingle_table(shingles: Sequence[ShingleRow]) -> Table:
    """Tabulate the nails per shingle of a sortie: in band / placed / planned, air shots.

    Parameters
    ----------
    shingles : sequence of ShingleRow
        summary.json's ``shingles``.

    Returns
    -------
    Table
        One row per shingle in flight order, and a total.
    """
    t = Table(title="nails per shingle (in band / placed / planned)")
    for c in ("shingle", "plane", "course", "kind", "in band", "placed", "planned", "air shots"):
        t.add_column(c, justify="left" if c in ("plane", "kind") else "right")
    tot = {"in_band": 0, "placed": 0, "planned": 0, "air_shots": 0}
    for r in shingles:
        tot["in_band"] += r["in_band"]
        tot["placed"] += r["placed"]
        tot["planned"] += r["planned"]
        tot["air_shots"] += r["air_shots"]
        t.add_row(
            str(r["shingle"]),
            r["plane"],
            str(r["course"]),
            r["kind"],
            str(r["in_band"]),
            str(r["placed"]),
            str(r["planned"]),
            _red_if(r["air_shots"]),
        )
    t.add_row(
        "all", "", "", "", *(str(tot[k]) for k in ("in_band", "placed", "planned")),
        _red_if(tot["air_shots"]),
    )  # fmt: skip
    return t
