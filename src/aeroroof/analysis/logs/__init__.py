"""Real-flight logs, read into the run directory's flat telemetry columns.

ArduPilot DataFlash ``.bin``, MAVLink ``.tlog``, PX4 ``.ulg`` and OptiTrack Motive CSV.

:func:`read_flight_log` picks the reader by file suffix and, with a motion-capture file,
adds the flown-state columns ``x, y, z, vx, vy, vz, roll, pitch, yaw`` time-aligned to the
autopilot's clock (see :mod:`aeroroof.analysis.logs.motive`). Every problem with a file is
a :class:`LogError` whose message names the file and what is wrong.
"""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

from aeroroof.analysis.logs.dataflash import read_dataflash
from aeroroof.analysis.logs.model import FlightLog, LogError, LogFormat
from aeroroof.analysis.logs.motive import (
    ALIGN_WARN_RMS_M,
    MIN_ALIGN_SAMPLES,
    MIN_ALIGN_SPAN_S,
    MocapTrack,
    align_mocap,
    mocap_columns,
    read_motive_csv,
)
from aeroroof.analysis.logs.tlog import read_tlog
from aeroroof.analysis.logs.ulog import read_ulog

__all__ = [
    "FlightLog",
    "LogError",
    "LogFormat",
    "MocapTrack",
    "SUFFIXES",
    "add_mocap",
    "read_dataflash",
    "read_flight_log",
    "read_motive_csv",
    "read_tlog",
    "read_ulog",
]

SUFFIXES = {".bin": LogFormat.DATAFLASH, ".tlog": LogFormat.TLOG, ".ulg": LogFormat.ULOG}
"""File suffixes (lower case) and the format each one means."""
_READERS = {LogFormat.DATAFLASH: read_dataflash, LogFormat.TLOG: read_tlog,
            LogFormat.ULOG: read_ulog}  # fmt: skip


def add_mocap(log: FlightLog, track: MocapTrack, offset_s: float | None = None) -> FlightLog:
    """``log`` with motion-capture columns added on its time base.

    ``offset_s`` (s) gives ``t_log = t_mocap + offset_s``; None estimates it from the paths
    (:func:`aeroroof.analysis.logs.motive.align_mocap`). The offset, the alignment residual
    (m) and the mean estimate-minus-mocap translation (m) go to ``meta``. The take must
    overlap the log's valid estimate by at least
    :data:`~aeroroof.analysis.logs.motive.MIN_ALIGN_SPAN_S` and
    :data:`~aeroroof.analysis.logs.motive.MIN_ALIGN_SAMPLES` samples (:class:`LogError`).
    """
    import numpy as np

    tel = log.telemetry
    p_est = np.column_stack([tel["est_x"], tel["est_y"], tel["est_z"]])
    notes = list(log.notes)
    meta = dict(log.meta)
    if offset_s is None:
        offset_s, rms, shift = align_mocap(tel["t"], p_est, track)
        meta["mocap_align"] = "estimated"
        meta["mocap_align_rms_m"] = rms
        if rms > ALIGN_WARN_RMS_M:
            notes.append(
                f"mocap time alignment is poor: residual {rms:.3f} m after shifting by "
                f"{offset_s:.3f} s; give the offset with --mocap-offset"
            )
    else:
        meta["mocap_align"] = "given"
        shift = None
    cols = mocap_columns(tel["t"], track, offset_s)
    both = np.isfinite(cols["x"]) & np.all(np.isfinite(p_est), axis=1)
    if not both.any():
        raise LogError(
            f"{track.source}: no mocap frame overlaps the log {log.source} after shifting by "
            f"{offset_s:.3f} s"
        )
    span = float(np.ptp(tel["t"][both]))
    if both.sum() < MIN_ALIGN_SAMPLES or span < MIN_ALIGN_SPAN_S:
        raise LogError(
            f"{track.source}: after shifting by {offset_s:.3f} s the take overlaps the log "
            f"{log.source} for {span:.2f} s ({int(both.sum())} estimate samples): at least "
            f"{MIN_ALIGN_SPAN_S:g} s and {MIN_ALIGN_SAMPLES} samples are needed"
        )
    meta["mocap_time_offset_s"] = float(offset_s)
    meta["mocap_body"] = track.body
    if shift is not None:
        meta["mocap_translation_m"] = ",".join(f"{v:.4f}" for v in shift)
    return replace(log, telemetry={**tel, **cols}, notes=tuple(notes), meta=meta)


def read_flight_log(
    path: Path,
    mocap: Path | None = None,
    mocap_body: str | None = None,
    mocap_offset_s: float | None = None,
    mocap_up_axis: str = "Y",
    strict: bool = True,
) -> FlightLog:
    """Read a flight log (by suffix: ``.bin``, ``.tlog``, ``.ulg``) and optional Motive CSV.

    Parameters
    ----------
    path
        The autopilot log.
    mocap, mocap_body, mocap_up_axis
        A Motive CSV export, the rigid body to use (None: the only one) and its up axis.
    mocap_offset_s
        ``t_log = t_mocap + offset`` (s); None estimates it.
    strict
        Damaged or cut-off logs raise :class:`LogError` (True) or are read as far as they go
        with a note (False).
    """
    path = Path(path)
    fmt = SUFFIXES.get(path.suffix.lower())
    if fmt is None:
        raise LogError(
            f"{path}: unknown log type {path.suffix!r}: expected one of "
            f"{', '.join(sorted(SUFFIXES))} (DataFlash, MAVLink tlog, PX4 ULog)"
        )
    log = _READERS[fmt](path, strict=strict)
    if mocap is not None:
        track = read_motive_csv(Path(mocap), mocap_body, mocap_up_axis)
        log = add_mocap(log, track, mocap_offset_s)
    return log
