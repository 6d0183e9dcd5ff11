"""The safety summary of a campaign: invariant totals, per-fault counts, every crash's cause.

Read from the flight records (:mod:`aeroroof.flight.invariants` defines each count). The
totals are what ``bench/reliability.py`` prints last; the campaign writes them to
``reliability.json`` and, one line per crashed or unsafe flight, ``reliability.md``, and the
HTML report shows them.
"""

from __future__ import annotations

import json
from collections.abc import Mapping
from pathlib import Path
from typing import Any, TypedDict

from aeroroof.campaign.faults import NO_FAULT
from aeroroof.campaign.records import FlightRecord

__all__ = [
    "RELIABILITY_JSON",
    "RELIABILITY_MD",
    "FaultRow",
    "ReliabilityTotals",
    "incident_lines",
    "per_fault",
    "reliability_line",
    "totals",
    "write_reliability",
]

RELIABILITY_JSON = "reliability.json"
RELIABILITY_MD = "reliability.md"


class ReliabilityTotals(TypedDict):
    """Invariant totals over a campaign's flights."""

    flights: int
    unsafe_fires: int
    air_shots: int
    """Nails fired off the deck plus episodes of the relay closed off the deck."""
    strikes: int
    crashed: int
    landed_safe: int
    landed_safe_rate: float


class FaultRow(TypedDict):
    """The totals of the flights with one fault kind."""

    fault: str
    flights: int
    unsafe_fires: int
    air_shots: int
    strikes: int
    crashed: int
    landed_safe: int
    aborted: int
    completed: int


def _int(s: Mapping[str, Any], key: str) -> int:
    v = s.get(key)
    return int(v) if v is not None else 0


def _air(s: Mapping[str, Any]) -> int:
    return _int(s, "air_shots") + _int(s, "relay_air_closures")


def totals(records: Mapping[str, FlightRecord]) -> ReliabilityTotals:
    """Sum the invariants of ``records`` (flight id to record)."""
    sums = [r["summary"] for r in records.values()]
    n = len(sums)
    safe = sum(bool(s.get("landed_safe")) for s in sums)
    return {
        "flights": n,
        "unsafe_fires": sum(_int(s, "unsafe_fires") for s in sums),
        "air_shots": sum(_air(s) for s in sums),
        "strikes": sum(_int(s, "strikes") for s in sums),
        "crashed": sum(bool(s.get("crashed")) for s in sums),
        "landed_safe": safe,
        "landed_safe_rate": safe / n if n else float("nan"),
    }


def per_fault(records: Mapping[str, FlightRecord]) -> list[FaultRow]:
    """Totals per injected fault kind (``none`` for the flights without), sorted by kind."""
    rows: dict[str, FaultRow] = {}
    for r in records.values():
        kind = str(r["flight"].get("fault_kind", NO_FAULT))
        s = r["summary"]
        row = rows.setdefault(
            kind,
            {
                "fault": kind,
                "flights": 0,
                "unsafe_fires": 0,
                "air_shots": 0,
                "strikes": 0,
                "crashed": 0,
                "landed_safe": 0,
                "aborted": 0,
                "completed": 0,
            },
        )
        row["flights"] += 1
        row["unsafe_fires"] += _int(s, "unsafe_fires")
        row["air_shots"] += _air(s)
        row["strikes"] += _int(s, "strikes")
        row["crashed"] += int(bool(s.get("crashed")))
        row["landed_safe"] += int(bool(s.get("landed_safe")))
        exit_reason = str(s.get("exit_reason"))
        row["aborted"] += int(exit_reason == "aborted_landed")
        row["completed"] += int(exit_reason.startswith("completed"))
    return [rows[k] for k in sorted(rows)]


def incident_lines(records: Mapping[str, FlightRecord]) -> list[str]:
    """One line per flight that crashed, struck, fired unsafely or shot into the air.

    Each names the flight (id, condition, seed), its fault and what happened: the crash's
    cause line (what touched what, when, in which state) and the unsafe fires' reasons.
    """
    out = []
    for fid in sorted(records):
        r = records[fid]
        s, f = r["summary"], r["flight"]
        bad = bool(s.get("crashed")) or _int(s, "strikes") or _int(s, "unsafe_fires") or _air(s)
        if not bad:
            continue
        what = [
            x
            for x in (
                s.get("crash_cause"),
                s.get("unsafe_fire_reasons"),
                f"{_air(s)} air shots" if _air(s) else None,
                "propeller strike" if _int(s, "strikes") and not s.get("crashed") else None,
            )
            if x
        ]
        out.append(
            f"{fid} [{f['condition']}, seed {f['seed']}] fault {f.get('fault', NO_FAULT)}; "
            f"exit {s.get('exit_reason')}: " + "; ".join(str(x) for x in what)
        )
    return out


def reliability_line(t: ReliabilityTotals) -> str:
    """Format the benchmark's last line.

    ``flights= unsafe_fires= air_shots= strikes= crashed= landed_safe_rate=`` with values.
    """
    return (
        f"flights={t['flights']} unsafe_fires={t['unsafe_fires']} air_shots={t['air_shots']} "
        f"strikes={t['strikes']} crashed={t['crashed']} "
        f"landed_safe_rate={t['landed_safe_rate']:.4f}"
    )


def write_reliability(records: Mapping[str, FlightRecord], out: Path) -> ReliabilityTotals:
    """Write ``reliability.json`` (totals, per fault, incidents) and ``reliability.md``.

    Parameters
    ----------
    records : mapping of str to FlightRecord
        Every flight's record by flight id.
    out : Path
        The campaign folder.

    Returns
    -------
    ReliabilityTotals
        The totals written.
    """
    t = totals(records)
    faults = per_fault(records)
    incidents = incident_lines(records)
    doc = {"totals": t, "per_fault": faults, "incidents": incidents}
    (out / RELIABILITY_JSON).write_text(json.dumps(doc, indent=1, allow_nan=False) + "\n")
    cols = list(FaultRow.__annotations__)
    lines = [
        "# Reliability",
        "",
        reliability_line(t),
        "",
        "| " + " | ".join(cols) + " |",
        "|" + "---|" * len(cols),
        *("| " + " | ".join(str(v) for v in row.values()) + " |" for row in faults),
        "",
        "## Incidents (crashes, strikes, unsafe fires, air shots), one line per flight",
        "",
        *(f"- {x}" for x in incidents),
        *(["- none"] if not incidents else []),
        "",
    ]
    (out / RELIABILITY_MD).write_text("\n".join(lines))
    return t
