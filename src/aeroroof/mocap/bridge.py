"""The mocap bridge: frames of a :class:`~aeroroof.mocap.source.Source` to the autopilot's EKF.

One message per system frame (so the system's own rate): VISION_POSITION_ESTIMATE (default)
or ODOMETRY, position in G (NED) and attitude of V in G (:mod:`aeroroof.mocap.frames`).

Time stamps. The capture time is the frame time minus the system's latency
(``latency_s``). It is put on the vehicle's clock with TIMESYNC: the bridge sends TIMESYNC
(tc1 = 0, ts1 = its monotonic ns) and ArduPilot answers with tc1 = its own clock (ns) and
ts1 echoed (GCS_Common ``handle_timesync``); of :data:`TIMESYNC_SAMPLES` exchanges the one with
the shortest round trip gives the offset, to within half that round trip. ``usec`` is the
capture time on the vehicle clock. A vehicle that does not answer TIMESYNC gets the ground's
monotonic clock instead (the bridge says so). ArduPilot itself passes ``usec`` through its
jitter correction (``correct_offboard_timestamp_usec_to_ms``), which re-bases a remote clock on
the earliest arrivals and so also absorbs a constant latency: on ArduPilot the delay that
counts is VISO_DELAY_MS, which must be set to the total (the system's latency plus the link,
about 10-40 ms, realism.md sec. 1); the bridge reports it in its summary line.

EKF origin. Without GPS the EKF has no origin until one is set: the bridge sends
SET_GPS_GLOBAL_ORIGIN and SET_HOME_POSITION once at start (realism.md sec. 2).

ArduPilot set-up for this bridge (Copter 4.5+, EKF3; ArduPilot dev "Non-GPS Position
Estimation"):

=================  ======  ===========================================================
parameter          value   why
=================  ======  ===========================================================
AHRS_EKF_TYPE      3       EKF3
VISO_TYPE          1       MAVLink vision (VISION_POSITION_ESTIMATE / ODOMETRY)
EK3_SRC1_POSXY     6       ExternalNav horizontal position
EK3_SRC1_VELXY     0       none (6 with ODOMETRY velocities; VPE carries none)
EK3_SRC1_POSZ      6       ExternalNav height (a baro drifts indoors by decimetres)
EK3_SRC1_VELZ      0       none (6 with ODOMETRY velocities)
EK3_SRC1_YAW       6       ExternalNav yaw (compasses are unreliable near a steel deck)
VISO_POS_X/Y/Z     m       the body's mocap origin in V (FRD) from the vehicle's IMU;
                           0 if the rigid body is defined at the IMU
VISO_DELAY_MS      10-40   total latency: --latency-ms plus the link (summary line)
VISO_POS_M_NSE     0.1     m, the parameter's floor; Vicon is sub-millimetre, so the
                           floor (not the system) sets the EKF's weight
VISO_YAW_M_NSE     0.2     rad, the default floor
EK3_POSNE_M_NSE    0.5     m, GPS-side default; unused with ExternalNav (kept)
GPS1_TYPE          0       no GPS indoors
COMPASS_USE        0       yaw from ExternalNav
=================  ======  ===========================================================
"""

from __future__ import annotations

import json
import math
import threading
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from aeroroof.mavlink.ground.commands import mocap_message
from aeroroof.mavlink.ground.config import MocapMessage
from aeroroof.mavlink.link.ardupilot import mavlink2
from aeroroof.mocap.frames import MocapAxes, pose_in_ned
from aeroroof.mocap.source import Source

__all__ = [
    "BridgeConfig",
    "BridgeStats",
    "GeoOrigin",
    "MocapBridge",
    "TIMESYNC_SAMPLES",
    "TimeSync",
    "write_stats",
]

M = mavlink2
NS_PER_S = 1e9
US_PER_S = 1e6
E7 = 1e7
MM_PER_M = 1000.0
TIMESYNC_SAMPLES = 8
"""TIMESYNC exchanges at start; the shortest round trip gives the clock offset."""
STATS_PERIOD_S = 1.0
"""The stats file and the summary line are refreshed this often (s, wall)."""


@dataclass(frozen=True)
class GeoOrigin:
    """The EKF origin (and home) the bridge sets: where G's origin is on the Earth.

    Attributes
    ----------
    lat_deg, lon_deg : float
        WGS84 latitude and longitude (deg).
    alt_m : float
        Altitude AMSL (m).
    """

    lat_deg: float = -35.363261
    lon_deg: float = 149.165230
    alt_m: float = 584.0


@dataclass(frozen=True)
class BridgeConfig:
    """What the bridge sends and how it stamps it.

    Attributes
    ----------
    axes : MocapAxes
        The mocap world's axis layout.
    latency_s : float
        The system's latency: capture time = frame time - latency (s).
    message : MocapMessage
        VISION_POSITION_ESTIMATE or ODOMETRY.
    origin : GeoOrigin
        EKF origin and home.
    frame_timeout_s : float
        No frame of the body for this long (s, wall) counts as a dropout.
    """

    axes: MocapAxes = MocapAxes.ZUP
    latency_s: float = 0.005
    message: MocapMessage = MocapMessage.VISION_POSITION_ESTIMATE
    origin: GeoOrigin = field(default_factory=GeoOrigin)
    frame_timeout_s: float = 0.5


class TimeSync:
    """Ground-monotonic to vehicle clock offset from TIMESYNC exchanges (the min-RTT sample)."""

    def __init__(self) -> None:
        self._cond = threading.Condition()
        self._replies: dict[int, tuple[int, int]] = {}
        self.offset_s: float | None = None
        """vehicle time - ground monotonic time (s); None: the vehicle did not answer."""
        self.rtt_s: float = math.inf
        """Round trip of the sample the offset is from (s); the offset is good to rtt / 2."""

    def on_message(self, msg: M.MAVLink_message) -> None:
        """Receive-thread hook: keep replies (tc1 != 0) by the ts1 we sent."""
        if isinstance(msg, M.MAVLink_timesync_message) and msg.tc1 != 0:
            with self._cond:
                self._replies[int(msg.ts1)] = (int(msg.tc1), time.monotonic_ns())
                self._cond.notify_all()

    def measure(self, send: Any, samples: int = TIMESYNC_SAMPLES, timeout_s: float = 0.5) -> None:
        """Exchange ``samples`` TIMESYNCs through ``send(msg)``; set the offset (or leave None)."""
        for _ in range(samples):
            ts1 = time.monotonic_ns()
            send(M.MAVLink_timesync_message(0, ts1))
            with self._cond:
                self._cond.wait_for(lambda t=ts1: t in self._replies, timeout_s)
                reply = self._replies.get(ts1)
            if reply is None:
                continue
            tc1, t_recv = reply
            rtt = (t_recv - ts1) / NS_PER_S
            if rtt < self.rtt_s:
                self.rtt_s = rtt
                self.offset_s = (tc1 - (ts1 + t_recv) / 2.0) / NS_PER_S


@dataclass
class BridgeStats:
    """What the bridge measured (source clock for rates, so wall-clock jitter does not count).

    Attributes
    ----------
    frames : int
        Messages sent (one per frame with the body).
    dropouts : int
        Frames without the body, and frame timeouts.
    first_t_s, last_t_s : float
        Frame times of the first and last frame sent (s, source clock).
    max_gap_s : float
        Longest interval between sent frames (s, source clock).
    """

    frames: int = 0
    dropouts: int = 0
    first_t_s: float = math.nan
    last_t_s: float = math.nan
    max_gap_s: float = 0.0

    @property
    def rate_hz(self) -> float:
        """Frames per second of source time (0 before two frames)."""
        span = self.last_t_s - self.first_t_s
        return (self.frames - 1) / span if self.frames > 1 and span > 0 else 0.0

    def add(self, t_s: float) -> None:
        """Count a frame sent with frame time ``t_s`` (s)."""
        if self.frames == 0:
            self.first_t_s = t_s
        else:
            self.max_gap_s = max(self.max_gap_s, t_s - self.last_t_s)
        self.last_t_s = t_s
        self.frames += 1


class MocapBridge:
    """Frames of ``source`` to the vehicle through ``send(msg)``.

    Parameters
    ----------
    source
        The mocap frames.
    send
        Sends one MAVLink message to the vehicle.
    target_system
        The vehicle's system id (SET_GPS_GLOBAL_ORIGIN / SET_HOME_POSITION target).
    config
        Frames, latency, message kind, origin.
    timesync
        The clock offset (measured by the caller; an unmeasured one stamps the ground clock).
    """

    def __init__(
        self,
        source: Source,
        send: Any,
        target_system: int,
        config: BridgeConfig,
        timesync: TimeSync,
    ) -> None:
        self.source = source
        self._send = send
        self.target_system = target_system
        self.config = config
        self.timesync = timesync
        self.stats = BridgeStats()
        self._stop = threading.Event()

    def stop(self) -> None:
        """Ask :meth:`run` to return after the current frame."""
        self._stop.set()

    def set_origin(self) -> None:
        """Send SET_GPS_GLOBAL_ORIGIN and SET_HOME_POSITION (once, at start)."""
        o = self.config.origin
        lat, lon, alt = round(o.lat_deg * E7), round(o.lon_deg * E7), round(o.alt_m * MM_PER_M)
        now_us = int(time.monotonic() * US_PER_S)
        self._send(
            M.MAVLink_set_gps_global_origin_message(self.target_system, lat, lon, alt, now_us)
        )
        self._send(
            M.MAVLink_set_home_position_message(
                self.target_system, lat, lon, alt, 0.0, 0.0, 0.0, [1.0, 0.0, 0.0, 0.0],
                0.0, 0.0, 0.0, now_us,
            )
        )  # fmt: skip

    def vehicle_time_s(self, frame_t_s: float) -> float:
        """Capture time of a frame with frame time ``frame_t_s`` on the vehicle clock (s)."""
        return frame_t_s - self.config.latency_s + (self.timesync.offset_s or 0.0)

    def run(
        self,
        max_frames: int | None = None,
        duration_s: float | None = None,
        on_stats: Any = None,
    ) -> BridgeStats:
        """Forward frames until :meth:`stop`, ``max_frames`` sent or ``duration_s`` (wall).

        ``on_stats(stats)`` is called about once a second (the live display, the stats file).
        """
        cfg = self.config
        end = math.inf if duration_s is None else time.monotonic() + duration_s
        next_stats = time.monotonic() + STATS_PERIOD_S
        while not self._stop.is_set() and time.monotonic() < end:
            if max_frames is not None and self.stats.frames >= max_frames:
                break
            frame = self.source.next_frame(cfg.frame_timeout_s)
            if frame is None:
                self.stats.dropouts += 1
            else:
                pose = pose_in_ned(cfg.axes, frame.p_W, frame.q_B2W)
                t_v = self.vehicle_time_s(frame.t_s)
                self._send(mocap_message(cfg.message, t_v, pose.p_G, pose.euler))
                self.stats.add(frame.t_s)
            if on_stats is not None and time.monotonic() >= next_stats:
                next_stats += STATS_PERIOD_S
                on_stats(self.stats)
        return self.stats

    def summary(self) -> str:
        """One line: rate, latency, dropouts, clock sync and the VISO_DELAY_MS to set."""
        s, ts = self.stats, self.timesync
        link_ms = ts.rtt_s / 2 * 1e3 if math.isfinite(ts.rtt_s) else math.nan
        total_ms = self.config.latency_s * 1e3 + (0.0 if math.isnan(link_ms) else link_ms)
        sync = f"timesync +-{link_ms:.2f} ms" if ts.offset_s is not None else "no TIMESYNC"
        return (
            f"{s.frames} frames at {s.rate_hz:.1f} Hz, max gap {s.max_gap_s * 1e3:.1f} ms, "
            f"{s.dropouts} dropouts, latency {self.config.latency_s * 1e3:.1f} ms, {sync}; "
            f"VISO_DELAY_MS ~ {max(1, round(total_ms))}"
        )


def write_stats(path: Path, stats: BridgeStats) -> None:
    """Write ``stats`` as JSON (what ``aeroroof preflight --mocap-stats`` reads), atomically."""
    tmp = path.with_name(f".{path.name}.tmp")
    tmp.write_text(
        json.dumps(
            {
                "rate_hz": stats.rate_hz,
                "frames": stats.frames,
                "dropouts": stats.dropouts,
                "max_gap_s": stats.max_gap_s,
                "wall_time_s": time.time(),
            }
        )
    )
    tmp.replace(path)
