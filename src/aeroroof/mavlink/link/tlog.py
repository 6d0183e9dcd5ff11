"""``.tlog`` writer: every MAVLink message of a connection, both directions, as MAVProxy does.

A tlog is a plain sequence of records, each an 8-byte big-endian Unix time in microseconds
followed by the raw MAVLink packet (signature included); pymavlink reads it back with
``mavutil.mavlink_connection(path)``. The writer is thread-safe (receive and send threads share
one link).
"""

from __future__ import annotations

import struct
import threading
import time
from pathlib import Path
from types import TracebackType

from aeroroof.units import US_PER_S

__all__ = ["TlogWriter"]

_STAMP = struct.Struct(">Q")


class TlogWriter:
    """Append MAVLink packets with wall-clock stamps to a ``.tlog`` file.

    Parameters
    ----------
    path
        File to create (parent folders are created); an existing file is replaced.
    """

    def __init__(self, path: str | Path) -> None:
        self.path = Path(path)
        self.path.parent.mkdir(parents=True, exist_ok=True)
        self._file = self.path.open("wb")
        self._lock = threading.Lock()
        self.packets = 0

    def write(self, packet: bytes | bytearray, t_unix_s: float | None = None) -> None:
        """Record one packet; ``t_unix_s`` defaults to now (s since the Unix epoch)."""
        t = time.time() if t_unix_s is None else t_unix_s
        # pymavlink clears the two low bits of the stamp; do the same for identical files.
        usec = int(t * US_PER_S) & ~3
        with self._lock:
            if self._file.closed:
                return
            self._file.write(_STAMP.pack(usec) + bytes(packet))
            self.packets += 1

    def flush(self) -> None:
        """Flush buffered records to disk."""
        with self._lock:
            if not self._file.closed:
                self._file.flush()

    def close(self) -> None:
        """Flush and close (idempotent)."""
        with self._lock:
            if not self._file.closed:
                self._file.close()

    def __enter__(self) -> TlogWriter:
        """Return the writer for the ``with`` block."""
        return self

    def __exit__(
        self,
        exc_type: type[BaseException] | None,
        exc: BaseException | None,
        tb: TracebackType | None,
    ) -> None:
        """Close the file on leaving the block (also by an exception)."""
        self.close()
