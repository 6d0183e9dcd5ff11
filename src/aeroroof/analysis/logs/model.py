"""What a log reader returns, and the helpers every reader shares.

A :class:`FlightLog` holds telemetry in the run-directory's flat column naming (``t``,
``est_*`` from the autopilot's own estimate, ``sp_*`` from its position targets, ``x, y, z,
vx, vy, vz, roll, pitch, yaw`` from motion capture; NED, SI units, radians), the mode changes
as events (``{"t": s, "kind": "mode", "mode": name, ...}``) and notes on what was read.

Streams logged at different rates are put on one time base, the autopilot estimate's
timestamps (:func:`resample`): continuous signals are interpolated linearly (angles after
unwrapping), setpoints are held from the last one sent (zero-order hold, as the controller
holds them), and samples outside a stream's time span are NaN, never extrapolated.
"""

from __future__ import annotations

import contextlib
import io
import os
import sys
import tempfile
from collections.abc import Generator, Mapping
from dataclasses import dataclass, field
from enum import Enum
from pathlib import Path
from typing import Literal, TypedDict

import numpy as np

from aeroroof.config.loader import ConfigError

__all__ = [
    "EST_COLUMNS",
    "SP_COLUMNS",
    "TRUTH_COLUMNS",
    "FlightLog",
    "Interp",
    "LogError",
    "LogFormat",
    "ModeEvent",
    "Stream",
    "quiet",
    "resample",
]

EST_COLUMNS = tuple(f"est_{c}" for c in ("x", "y", "z", "vx", "vy", "vz", "roll", "pitch", "yaw"))
"""Estimate columns a reader fills (NED m, m/s, rad)."""
SP_COLUMNS = ("sp_x", "sp_y", "sp_z", "sp_vx", "sp_vy", "sp_vz", "sp_ax", "sp_ay", "sp_az",
              "sp_yaw")  # fmt: skip
"""Setpoint columns a reader fills when the log has position targets (NED m, m/s, m/s^2, rad)."""
TRUTH_COLUMNS = ("x", "y", "z", "vx", "vy", "vz", "roll", "pitch", "yaw")
"""Motion-capture ("flown") columns (NED m, m/s, rad)."""
ANGLE_COLUMNS = frozenset({"roll", "pitch", "yaw"})
"""Base names of columns that are angles (interpolated on the unwrapped signal)."""


class LogError(ConfigError):
    """A flight log or motion-capture file that cannot be used; the message names the file.

    A :class:`~aeroroof.config.loader.ConfigError` so that the command line reports it as bad
    input (one message, exit code 2).
    """


class LogFormat(str, Enum):
    """Flight log formats the readers understand."""

    DATAFLASH = "dataflash"
    TLOG = "tlog"
    ULOG = "ulog"


class ModeEvent(TypedDict):
    """A flight-mode change read from a log (a line of events.jsonl)."""

    t: float
    """Time on the autopilot's clock since boot (s)."""
    kind: Literal["mode"]
    mode: str
    """Mode name (ArduCopter mode, or PX4 navigation state)."""
    mode_num: int
    """The autopilot's mode number."""


class Interp(str, Enum):
    """How a stream is put on another time base."""

    LINEAR = "linear"
    HOLD = "hold"


@dataclass(frozen=True)
class Stream:
    """One logged message stream: sample times ``t`` (s, shape (N,)) and columns of shape (N,).

    ``columns`` use the flat run-directory names (``est_x``, ``sp_vx``, ...).
    """

    t: np.ndarray
    columns: Mapping[str, np.ndarray]

    def __post_init__(self) -> None:
        """Sort the samples by time (stably) and make every column a float array."""
        t = np.asarray(self.t, float)
        order = np.argsort(t, kind="stable")
        # Sort once here so that every consumer can rely on increasing time.
        object.__setattr__(self, "t", t[order])
        object.__setattr__(
            self, "columns", {k: np.asarray(v, float)[order] for k, v in self.columns.items()}
        )

    def __len__(self) -> int:
        """Return the number of samples N."""
        return len(self.t)


@dataclass(frozen=True)
class FlightLog:
    """A flight log read into flat columns.

    Attributes
    ----------
    source
        The log file.
    format
        Its format.
    telemetry
        Flat columns, each shape (N,): ``t`` (s, the autopilot's clock since boot), ``est_*``,
        optional ``sp_*`` and, with motion capture, ``x, y, z, vx, vy, vz, roll, pitch, yaw``.
        NED, SI units, radians.
    events
        Mode changes, in time order.
    notes
        What the reader did that a user should know (skipped messages, time alignment).
    meta
        Numbers about the reading (e.g. ``mocap_time_offset_s``).
    """

    source: Path
    format: LogFormat
    telemetry: dict[str, np.ndarray]
    events: tuple[ModeEvent, ...] = ()
    notes: tuple[str, ...] = ()
    meta: dict[str, float | str] = field(default_factory=dict)

    @property
    def duration_s(self) -> float:
        """Time from the first to the last telemetry sample (s)."""
        t = self.telemetry["t"]
        return float(t[-1] - t[0]) if len(t) else 0.0

    @property
    def has_setpoints(self) -> bool:
        """Whether the log carried position targets."""
        return "sp_x" in self.telemetry and bool(np.isfinite(self.telemetry["sp_x"]).any())


def _is_angle(name: str) -> bool:
    return name.removeprefix("est_").removeprefix("sp_") in ANGLE_COLUMNS


def resample(base_t: np.ndarray, stream: Stream, how: Interp) -> dict[str, np.ndarray]:
    """Put ``stream`` on the time base ``base_t`` (s, shape (M,), increasing).

    Linear interpolation unwraps angles first and wraps the result to (-pi, pi]; a hold takes
    the last sample at or before each time. Times before the first or after the last sample of
    the stream give NaN.
    """
    base_t = np.asarray(base_t, float)
    out: dict[str, np.ndarray] = {}
    if len(stream) == 0:
        return {k: np.full(len(base_t), np.nan) for k in stream.columns}
    outside = (base_t < stream.t[0]) | (base_t > stream.t[-1])
    idx = np.clip(np.searchsorted(stream.t, base_t, side="right") - 1, 0, len(stream) - 1)
    for name, v in stream.columns.items():
        if how is Interp.HOLD:
            r = v[idx].copy()
        elif _is_angle(name):
            ok = np.isfinite(v)
            r = np.full(len(base_t), np.nan)
            if ok.sum() >= 1:
                un = np.unwrap(v[ok])
                r = np.interp(base_t, stream.t[ok], un)
                r = np.angle(np.exp(1j * r))
        else:
            ok = np.isfinite(v)
            r = np.full(len(base_t), np.nan)
            if ok.any():
                r = np.interp(base_t, stream.t[ok], v[ok])
        r[outside] = np.nan
        out[name] = r
    return out


@contextlib.contextmanager
def quiet() -> Generator[io.StringIO, None, None]:
    """Silence what a third-party parser prints (pymavlink and pyulog print on bad data).

    Both Python-level output and output written straight to file descriptors 1 and 2 (the
    compiled DataFlash indexer of pymavlink prints from C) are captured; the Python-level
    text is yielded so a reader can turn it into a note or an error.
    """
    buf = io.StringIO()
    for stream in (sys.stdout, sys.stderr):
        stream.flush()
    saved: list[tuple[int, int]] = []
    with tempfile.TemporaryFile() as sink:
        try:
            for fd in (1, 2):
                try:
                    saved.append((fd, os.dup(fd)))
                    os.dup2(sink.fileno(), fd)
                except OSError:
                    continue  # no such descriptor (embedded interpreter): nothing to silence
            with contextlib.redirect_stdout(buf), contextlib.redirect_stderr(buf):
                yield buf
        finally:
            for fd, copy in saved:
                os.dup2(copy, fd)
                os.close(copy)


def check_file(path: Path, what: str) -> int:
    """Size of ``path`` in bytes; :class:`LogError` when it is missing, unreadable or empty."""
    if not path.exists():
        raise LogError(f"{path}: {what} not found")
    if not path.is_file():
        raise LogError(f"{path}: expected a {what} file, got a directory or special file")
    try:
        size = path.stat().st_size
    except OSError as err:
        raise LogError(f"{path}: cannot read {what}: {err.strerror}") from None
    if size == 0:
        raise LogError(f"{path}: empty file (0 bytes), expected a {what}")
    return size


MAX_PLAUSIBLE_POSITION_M = 1.0e5
"""Largest |position| (m) from the local origin believed in a log (damaged bytes give more)."""
MAX_PLAUSIBLE_SPEED_M_S = 1.0e3
"""Largest |velocity| component (m/s) believed in a log."""


def _check_plausible(source: Path, base: Stream) -> None:
    """:class:`LogError` for estimate values no flight has: the bytes were damaged.

    DataFlash and ULog carry no checksums, so damage inside a message is only visible in the
    values it produces.
    """
    limits = {"est_x": MAX_PLAUSIBLE_POSITION_M, "est_y": MAX_PLAUSIBLE_POSITION_M,
              "est_z": MAX_PLAUSIBLE_POSITION_M, "est_vx": MAX_PLAUSIBLE_SPEED_M_S,
              "est_vy": MAX_PLAUSIBLE_SPEED_M_S, "est_vz": MAX_PLAUSIBLE_SPEED_M_S}  # fmt: skip
    if not np.all(np.isfinite(base.t)):
        raise LogError(f"{source}: timestamps are not finite: the log is damaged")
    for name, lim in limits.items():
        v = base.columns.get(name)
        if v is None:
            continue
        # NaN is how an autopilot logs an invalid estimate (PX4 before a position lock):
        # allowed, as long as some samples are valid.
        if not np.isfinite(v).any():
            raise LogError(f"{source}: {name} is never valid (all NaN): no estimate to analyse")
        bad = np.abs(v) > lim
        if bad.any():
            k = int(np.flatnonzero(bad)[0])
            raise LogError(
                f"{source}: implausible {name} = {v[k]!r} at t = {base.t[k]:.3f} s "
                f"(limit {lim:g}): the log is damaged"
            )


def assemble(
    source: Path,
    base: Stream,
    others: list[tuple[Stream, Interp]],
    what: str,
) -> dict[str, np.ndarray]:
    """Flat telemetry on the time base of ``base`` with the other streams resampled onto it.

    Raises :class:`LogError` when ``base`` is empty (``what`` names the missing messages).
    """
    if len(base) == 0:
        raise LogError(f"{source}: no {what} found: nothing to analyse")
    _check_plausible(source, base)
    tel: dict[str, np.ndarray] = {"t": base.t.copy()}
    tel.update({k: np.asarray(v, float) for k, v in base.columns.items()})
    for stream, how in others:
        if len(stream):
            tel.update(resample(base.t, stream, how))
    return tel
