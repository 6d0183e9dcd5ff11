"""The run directory: read one back, and the writers the simulator pipeline calls.

A run directory holds ``telemetry.parquet`` (flat columns, see
:mod:`aeroroof.analysis.flight_plots`), ``events.jsonl`` (one JSON object per line with at
least ``t`` and ``kind``), ``nails.csv`` (leading columns :data:`NAILS_COLUMNS`),
``summary.json``, ``mission.yaml``, ``plan.json`` and the PNG plots.

The writers round-trip exactly: float columns keep every bit (NaN included), integer, bool
and string columns keep their kind; nails.csv floats are written with :func:`repr` (shortest
exact decimal), ``fired`` and the band flags as ``true``/``false``, and cells of nails not
fired are empty. JSON has no NaN, so non-finite floats in events are written as ``null``.
"""

from __future__ import annotations

import csv
import json
import math
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field, fields
from enum import Enum
from pathlib import Path
from typing import Any

import numpy as np

from aeroroof.analysis.errors import NAILS_COLUMNS, NAILS_EXTRA_COLUMNS, NailResult
from aeroroof.config.loader import ConfigError, load_mission, read_mission_mapping
from aeroroof.config.models import MissionConfig

__all__ = [
    "REQUIRED_SUMMARY_KEYS",
    "RunData",
    "RunDirError",
    "read_events_jsonl",
    "read_nails_csv",
    "read_run_dir",
    "read_telemetry_parquet",
    "write_events_jsonl",
    "write_nails_csv",
    "json_ready",
    "write_telemetry_parquet",
]

TELEMETRY_FILE = "telemetry.parquet"
EVENTS_FILE = "events.jsonl"
NAILS_FILE = "nails.csv"
SUMMARY_FILE = "summary.json"
MISSION_FILE = "mission.yaml"
PLAN_FILE = "plan.json"
REQUIRED_SUMMARY_KEYS = (
    "nails_attempted", "nails_deployed", "final_state", "flight_time_s", "time_per_nail_s",
)  # fmt: skip
_TRUE, _FALSE = "true", "false"
_BOOL_FIELDS = frozenset({"fired", "above_shingle_line", "below_tar_line", "air_shot"})
_INT_FIELDS = frozenset({"nail"})


class RunDirError(ConfigError):
    """A run directory that cannot be read; the message names the file and what is wrong."""


@dataclass(frozen=True)
class RunData:
    """A run directory read into memory.

    Attributes
    ----------
    path
        The directory.
    telemetry
        Flat columns (name -> 1D array), SI units, NED, radians.
    events
        One dict per line of events.jsonl.
    nails
        One :class:`NailResult` per row of nails.csv.
    summary
        summary.json.
    mission
        The mission used.
    plan
        plan.json, or None when the directory has none.
    """

    path: Path
    telemetry: dict[str, np.ndarray]
    events: list[dict[str, Any]]
    nails: list[NailResult]
    summary: dict[str, Any]
    mission: MissionConfig
    plan: dict[str, Any] | None = None
    plots: dict[str, Path] = field(default_factory=dict)


# --------------------------------------------------------------------------- telemetry


def _text(x: Any) -> str:
    """Format a telemetry cell as text: an Enum member by its value (state names), else str()."""
    return str(x.value) if isinstance(x, Enum) else str(x)


def write_telemetry_parquet(columns: Mapping[str, np.ndarray], path: Path) -> Path:
    """Write flat telemetry columns (each shape (N,), same N) to a Parquet file.

    Float, integer and bool arrays keep their dtype; anything else (e.g. state names) is
    stored as strings, Enum members by their value.
    """
    import pyarrow as pa
    import pyarrow.parquet as pq

    if "t" not in columns:
        raise ValueError(f"{path}: telemetry needs a 't' column, got {sorted(columns)}")
    n = len(columns["t"])
    arrays, names = [], []
    for name, v in columns.items():
        a = np.asarray(v)
        if a.ndim != 1 or len(a) != n:
            raise ValueError(
                f"{path}: telemetry column {name!r} has shape {a.shape}, expected ({n},)"
            )
        if a.dtype.kind in "fiub":
            arrays.append(pa.array(a))
        else:
            arrays.append(pa.array([_text(x) for x in a], type=pa.string()))
        names.append(name)
    pq.write_table(pa.Table.from_arrays(arrays, names=names), Path(path))
    return Path(path)


def read_telemetry_parquet(path: Path) -> dict[str, np.ndarray]:
    """Flat columns of a telemetry Parquet file; :class:`RunDirError` when unusable."""
    import pyarrow as pa
    import pyarrow.parquet as pq

    path = Path(path)
    _need(path)
    try:
        table = pq.read_table(path)
    except (pa.ArrowException, OSError) as err:
        raise RunDirError(f"{path}: not a readable Parquet file: {err}") from None
    out: dict[str, np.ndarray] = {}
    for name in table.column_names:
        col = table.column(name)
        if pa.types.is_string(col.type) or pa.types.is_large_string(col.type):
            out[name] = np.asarray(col.to_pylist(), dtype=object)
        else:
            out[name] = col.to_numpy(zero_copy_only=False)
    if "t" not in out:
        raise RunDirError(f"{path}: no 't' column (columns: {', '.join(table.column_names)})")
    return out


# --------------------------------------------------------------------------- events


def json_ready(x: Any) -> Any:
    """Convert ``x`` for ``json.dumps(..., allow_nan=False)``.

    NaN/inf become None, numpy scalars and arrays Python values, Enum members their values
    and mapping keys strings; nested containers are converted throughout.
    """
    if isinstance(x, np.generic):
        x = x.item()
    if isinstance(x, float) and not math.isfinite(x):
        return None
    if isinstance(x, Mapping):
        return {str(k): json_ready(v) for k, v in x.items()}
    if isinstance(x, list | tuple | np.ndarray):
        return [json_ready(v) for v in x]
    if hasattr(x, "value") and isinstance(x.value, str | int):  # Enum members
        return x.value
    return x


def write_events_jsonl(events: Iterable[Mapping[str, Any]], path: Path) -> Path:
    """Write events, one JSON object per line; each needs ``t`` (s) and ``kind``."""
    lines = []
    for i, e in enumerate(events):
        if "t" not in e or "kind" not in e:
            raise ValueError(f"{path}: event {i} lacks 't' or 'kind': {dict(e)}")
        lines.append(json.dumps(json_ready(dict(e)), allow_nan=False))
    Path(path).write_text("".join(line + "\n" for line in lines))
    return Path(path)


def read_events_jsonl(path: Path) -> list[dict[str, Any]]:
    """Events of an events.jsonl; :class:`RunDirError` naming the line when one is bad."""
    path = Path(path)
    text = _read_text(path)
    out = []
    for lineno, line in enumerate(text.splitlines(), start=1):
        if not line.strip():
            continue
        try:
            e = json.loads(line)
        except json.JSONDecodeError as err:
            raise RunDirError(f"{path}: line {lineno}: not JSON: {err.msg}") from None
        if not isinstance(e, dict) or "t" not in e or "kind" not in e:
            raise RunDirError(f"{path}: line {lineno}: expected an object with 't' and 'kind'")
        out.append(e)
    return out


# --------------------------------------------------------------------------- nails


FIRE_CONFIRMED_COLUMN = "fire_confirmed"
"""nails.csv's column after ``air_shot`` when the run's nailer reports fires (issue 12)."""
NAILS_TARGET_COLUMNS = ("shingle", "plane")
"""nails.csv's last columns for a mission of several shingles (a sortie): the nail's roof-wide
shingle number and its plane's id."""


def _cell(name: str, v: Any) -> str:
    if v is None:
        return ""
    if name in _BOOL_FIELDS:
        return _TRUE if v else _FALSE
    if name in _INT_FIELDS:
        return str(int(v))
    return repr(float(v))


def write_nails_csv(
    results: Sequence[NailResult],
    path: Path,
    fire_confirmed: Mapping[int, bool] | None = None,
    targets: Sequence[tuple[int, str]] | None = None,
) -> Path:
    """Write nails.csv: columns :data:`NAILS_COLUMNS` then ``air_shot``, a row per planned nail.

    With ``fire_confirmed`` (nail -> the vehicle's report confirmed the fire) a column
    ``fire_confirmed`` follows: true/false, empty for a nail not in it. With ``targets`` (a
    mission of several shingles: per planned nail its roof-wide shingle number and plane id)
    the last columns are :data:`NAILS_TARGET_COLUMNS`, ``shingle`` and ``plane``.
    """
    cols = NAILS_COLUMNS + NAILS_EXTRA_COLUMNS
    head = cols if fire_confirmed is None else (*cols, FIRE_CONFIRMED_COLUMN)
    if targets is not None:
        head = (*head, *NAILS_TARGET_COLUMNS)
    with Path(path).open("w", newline="") as f:
        w = csv.writer(f, lineterminator="\n")
        w.writerow(head)
        for k, r in enumerate(results):
            row = r.as_row()
            cells = [_cell(c, row[c]) for c in cols]
            if fire_confirmed is not None:
                ok = fire_confirmed.get(r.nail)
                cells.append("" if ok is None else (_TRUE if ok else _FALSE))
            if targets is not None:
                cells += [str(int(targets[k][0])), targets[k][1]]
            w.writerow(cells)
    return Path(path)


def _parse(path: Path, lineno: int, name: str, s: str) -> Any:
    s = s.strip()
    if s == "":
        return None
    try:
        if name in _BOOL_FIELDS:
            low = s.lower()
            if low in (_TRUE, "1"):
                return True
            if low in (_FALSE, "0"):
                return False
            raise ValueError(s)
        if name in _INT_FIELDS:
            return int(s)
        return float(s)
    except ValueError:
        kind = "true/false" if name in _BOOL_FIELDS else "a number"
        raise RunDirError(
            f"{path}: line {lineno}, column {name!r}: got {s!r}, expected {kind}"
        ) from None


def read_nails_csv(path: Path) -> list[NailResult]:
    """Rows of a nails.csv as :class:`NailResult`; the header must start with NAILS_COLUMNS."""
    path = Path(path)
    text = _read_text(path)
    rows = list(csv.reader(text.splitlines()))
    if not rows or tuple(c.strip() for c in rows[0][: len(NAILS_COLUMNS)]) != NAILS_COLUMNS:
        got = ",".join(rows[0]) if rows else "an empty file"
        raise RunDirError(f"{path}: header must start with {','.join(NAILS_COLUMNS)}; got {got!r}")
    names = [f.name for f in fields(NailResult) if f.name in NAILS_COLUMNS]
    header = [c.strip() for c in rows[0]]
    extra = {c: header.index(c) for c in NAILS_EXTRA_COLUMNS if c in header}
    out = []
    for lineno, r in enumerate(rows[1:], start=2):
        if not any(c.strip() for c in r):
            continue
        if len(r) < len(NAILS_COLUMNS):
            raise RunDirError(
                f"{path}: line {lineno} has {len(r)} cells, expected {len(NAILS_COLUMNS)}"
            )
        vals = {c: _parse(path, lineno, c, r[i]) for i, c in enumerate(NAILS_COLUMNS)}
        for c in ("nail", "x_d", "y_d", "fired"):
            if vals[c] is None:
                raise RunDirError(f"{path}: line {lineno}: column {c!r} is empty")
        more = {c: _parse(path, lineno, c, r[j]) if j < len(r) else None for c, j in extra.items()}
        air_shot = bool(more.get("air_shot"))  # absent or empty: an older nails.csv
        out.append(NailResult(**{k: vals[k] for k in names}, air_shot=air_shot))
    return out


# --------------------------------------------------------------------------- directory


def _need(path: Path) -> None:
    if not path.is_file():
        raise RunDirError(f"{path}: missing from the run directory")


def _read_text(path: Path) -> str:
    _need(path)
    try:
        return path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as err:
        raise RunDirError(f"{path}: cannot read as text: {err}") from None


def _read_json(path: Path) -> Any:
    try:
        return json.loads(_read_text(path))
    except json.JSONDecodeError as err:
        raise RunDirError(f"{path}: not JSON: {err.msg} at line {err.lineno}") from None


def read_run_dir(path: Path) -> RunData:
    """Read a run directory; :class:`RunDirError` naming the file for any missing/bad piece.

    nails.csv may be absent when summary.json's ``nails_attempted`` is null (a real flight
    analysed without measured nails); the run then has no nails.
    """
    path = Path(path)
    if not path.is_dir():
        raise RunDirError(f"{path}: not a run directory (no such folder)")
    telemetry = read_telemetry_parquet(path / TELEMETRY_FILE)
    events = read_events_jsonl(path / EVENTS_FILE)
    summary = _read_json(path / SUMMARY_FILE)
    if not isinstance(summary, dict):
        raise RunDirError(f"{path / SUMMARY_FILE}: expected a JSON object")
    lacking = [k for k in REQUIRED_SUMMARY_KEYS if k not in summary]
    if lacking:
        raise RunDirError(f"{path / SUMMARY_FILE}: missing keys {', '.join(lacking)}")
    # ``analyze`` without measured nails writes no nails.csv and nails_attempted null
    no_nails = summary["nails_attempted"] is None and not (path / NAILS_FILE).exists()
    nails = [] if no_nails else read_nails_csv(path / NAILS_FILE)
    _need(path / MISSION_FILE)
    try:
        # A run's mission.yaml names its world; one written before the worlds was ideal.
        raw, _ = read_mission_mapping(path / MISSION_FILE)
        sim = raw.get("sim")
        named = isinstance(sim, dict) and "world" in sim
        mission = load_mission(path / MISSION_FILE, world=None if named else "ideal")
    except ConfigError as err:
        raise RunDirError(str(err)) from None
    plan = _read_json(path / PLAN_FILE) if (path / PLAN_FILE).is_file() else None
    plots = {p.stem: p for p in sorted(path.glob("*.png"))}
    return RunData(path, telemetry, events, nails, summary, mission, plan, plots)
