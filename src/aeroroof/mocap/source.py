"""Where mocap frames come from: the ``motioncapture`` library, or a UDP stand-in for tests.

A :class:`Source` hands the bridge one :class:`MocapFrame` per system frame: the body's pose in
the mocap world frame W and the frame time on the ground's monotonic clock (s). The frame time
is when the frame reached us; the capture happened the system's latency earlier, which the
bridge subtracts (:mod:`aeroroof.mocap.bridge`).

``motioncapture`` 1.1's Python binding gives only ``waitForNextFrame()`` and ``rigidBodies``
(name -> position (3,), rotation Quaternion w, x, y, z): no frame number, no timestamp and no
latency estimate (the C++ library has ``latency()`` for Vicon, not bound). So the frame time
is the receive time, the latency is ``--latency-ms`` (defaults per system in
:data:`DEFAULT_LATENCY_MS`), and a frame without the body is a dropout. ``connect`` of an
unreachable Vicon or OptiTrack host blocks, so it runs in a thread with a timeout.
"""

from __future__ import annotations

import importlib
import socket
import struct
import threading
import time
from dataclasses import dataclass
from enum import StrEnum
from typing import Any, Protocol

import numpy as np

from aeroroof.config.errors import ConfigError

__all__ = [
    "DEFAULT_LATENCY_MS",
    "MOCK_BODY",
    "STANDIN_FORMAT",
    "MocapFrame",
    "MocapSystem",
    "MotionCaptureSource",
    "Source",
    "UdpStandInSource",
    "standin_packet",
]


class MocapSystem(StrEnum):
    """The systems of ``aeroroof mocap --system`` (motioncapture's type names)."""

    VICON = "vicon"
    OPTITRACK = "optitrack"
    QUALISYS = "qualisys"
    VRPN = "vrpn"
    MOCK = "mock"
    """motioncapture's built-in mock (for trying the bridge without a system)."""


MOCK_BODY = "mock"
"""The one rigid body of ``--system mock`` (at the origin, level, facing x)."""

DEFAULT_LATENCY_MS: dict[MocapSystem, float] = {
    MocapSystem.VICON: 5.0,
    MocapSystem.OPTITRACK: 5.6,
    MocapSystem.QUALISYS: 7.0,
    MocapSystem.VRPN: 10.0,
    MocapSystem.MOCK: 0.0,
}
"""Camera-to-client latency (ms) when ``--latency-ms`` is not given, realism.md sec. 1: Vicon
MX shutter 1 ms + readout 2.4 ms + centroiding 0.5 ms + solve and network (about 5 ms);
OptiTrack PrimeX camera stage 5.56 ms at 20-180 Hz; Qualisys 6-7 ms end of chain at 200 Hz;
VRPN adds a relay hop to one of those (10 ms, an assumption)."""


@dataclass(frozen=True)
class MocapFrame:
    """One frame of one rigid body.

    Attributes
    ----------
    t_s : float
        Frame time on the ground's monotonic clock (s): when the frame reached us.
    p_W : ndarray, shape (3,)
        Position in the mocap world frame (m).
    q_B2W : ndarray, shape (4,)
        Attitude of the body in W, scalar-first.
    """

    t_s: float
    p_W: np.ndarray
    q_B2W: np.ndarray


class Source(Protocol):
    """A stream of frames of one body."""

    def next_frame(self, timeout_s: float) -> MocapFrame | None:
        """Return the next frame, or None if the body was not in it or none came in time."""
        ...

    def close(self) -> None:
        """Release the connection."""
        ...


class MotionCaptureSource:
    """Frames of ``body`` from a mocap system through the ``motioncapture`` library.

    Parameters
    ----------
    system
        Which system (motioncapture type).
    host
        Hostname or address of the system's server.
    body
        Rigid-body name as the system calls it.
    connect_timeout_s
        Give up connecting after this long (s, wall).
    """

    def __init__(
        self, system: MocapSystem, host: str, body: str, connect_timeout_s: float = 10.0
    ) -> None:
        try:
            # A compiled module without type stubs: imported by name so the checker need not
            # resolve it (it is an optional extra).
            motioncapture: Any = importlib.import_module("motioncapture")
        except ImportError:
            raise ConfigError(
                "aeroroof mocap needs the motioncapture library: pip install 'aeroroof[mocap]'"
            ) from None
        self.body = body
        box: dict[str, Any] = {}

        def connect() -> None:
            try:
                options = {"hostname": host}
                if system is MocapSystem.MOCK:
                    options = {"rigid_bodies": f"{MOCK_BODY}(0,0,0,1,0,0,0)"}
                box["mc"] = motioncapture.connect(system.value, options)
            except RuntimeError as err:
                box["err"] = err

        thread = threading.Thread(target=connect, name="mocap-connect", daemon=True)
        thread.start()
        thread.join(connect_timeout_s)
        if "mc" not in box:
            why = box.get("err", f"no answer within {connect_timeout_s:g} s")
            raise ConfigError(f"--host {host!r}: cannot connect to {system.value}: {why}")
        self._mc: Any = box["mc"]

    def wait_for_body(self, timeout_s: float) -> None:
        """Wait for a frame that has the body; ConfigError naming the bodies seen if none does.

        A misspelt ``--body`` would otherwise stream nothing and count only dropouts.
        """
        deadline = time.monotonic() + timeout_s
        seen: set[str] = set()
        box: dict[str, bool] = {}

        def look() -> None:
            while time.monotonic() < deadline and not box.get("found"):
                self._mc.waitForNextFrame()
                names = set(self._mc.rigidBodies)
                seen.update(names)
                box["found"] = self.body in names

        thread = threading.Thread(target=look, name="mocap-body", daemon=True)
        thread.start()
        thread.join(timeout_s + 1.0)
        if not box.get("found"):
            raise ConfigError(
                f"--body {self.body!r}: not among the rigid bodies the system sent within "
                f"{timeout_s:g} s: {sorted(seen)[:20]}"
            )

    def next_frame(self, timeout_s: float) -> MocapFrame | None:
        """Block for the system's next frame (``timeout_s`` is not supported by the library)."""
        self._mc.waitForNextFrame()
        t = time.monotonic()
        rb = self._mc.rigidBodies.get(self.body)
        if rb is None:
            return None
        r = rb.rotation
        return MocapFrame(t, np.asarray(rb.position, float), np.array([r.w, r.x, r.y, r.z]))

    def close(self) -> None:
        """Drop the library's connection."""
        self._mc = None


STANDIN_FORMAT = "<d3d4d"
"""A stand-in datagram: frame time (s, the ground's monotonic clock), p_W (3, m), q_B2W (4)."""


def standin_packet(t_s: float, p_W: np.ndarray, q_B2W: np.ndarray) -> bytes:
    """Pack one stand-in frame (:data:`STANDIN_FORMAT`); NaN position: the body was lost."""
    return struct.pack(STANDIN_FORMAT, t_s, *(float(x) for x in p_W), *(float(x) for x in q_B2W))


class UdpStandInSource:
    """A mocap stand-in: frames as UDP datagrams (:func:`standin_packet`) on ``host:port``.

    It carries its own frame times, so a test controls the source clock (rates are counted on
    it, not on the wall clock).

    Parameters
    ----------
    host, port
        Where to listen (port 0: any free port, see :attr:`address`).
    """

    def __init__(self, host: str = "127.0.0.1", port: int = 0) -> None:
        self._sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self._sock.bind((host, port))
        self.address: tuple[str, int] = self._sock.getsockname()
        self._size = struct.calcsize(STANDIN_FORMAT)

    def next_frame(self, timeout_s: float) -> MocapFrame | None:
        """Wait up to ``timeout_s`` (s) for a datagram; None on timeout or a lost body."""
        self._sock.settimeout(timeout_s)
        try:
            data = self._sock.recv(self._size + 1)
        except (TimeoutError, OSError):
            return None
        if len(data) != self._size:
            return None
        v = struct.unpack(STANDIN_FORMAT, data)
        p = np.array(v[1:4])
        if not np.all(np.isfinite(p)):
            return None
        return MocapFrame(float(v[0]), p, np.array(v[4:8]))

    def close(self) -> None:
        """Close the socket."""
        self._sock.close()
