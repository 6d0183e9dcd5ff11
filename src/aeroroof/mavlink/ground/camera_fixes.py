"""The ground's camera fixes (``aeroroof fly --localisation vision|both``): received, asked for.

:class:`LinkFixSource` is the :class:`aeroroof.executive.reaim.FixSource` of a flight over
MAVLink: the receive thread decodes every fix the vehicle's camera sends
(DEBUG_FLOAT_ARRAY ``AR_FIX``, :mod:`aeroroof.vision.fix_link`) into a
:class:`~aeroroof.vision.in_flight.CameraFix` stamped with its exposure on the vehicle clock
(the clock the ground's autopilot runs on) and available from its arrival; the executive's
``wanted`` becomes MAV_CMD_IMAGE_START_CAPTURE / _STOP_CAPTURE to the camera, sent when it
changes and again every :data:`REQUEST_REPEAT_S` (vehicle s) while it holds, since any one
command may be lost. :meth:`LinkFixSource.poll` hands the fixes received so far to the re-aim,
which fuses them as in ``aeroroof simulate`` (:class:`aeroroof.executive.reaim.ReaimedAutopilot`:
no approach, no press without a fresh fix).

:func:`check_camera_fixes` is the pre-flight check of ``fly`` with a camera localisation: the
camera is asked for frames on the ground and must answer with fixes (a pose or "no fix": the
shingle is on the roof, out of view; what is checked is that the node runs and its fixes
cross the link): :data:`WARMUP_FIXES` + :data:`CHECK_FIXES` of them, the last
:data:`CHECK_FIXES` at least ``MIN_RATE_FRACTION`` of the configured rate (on their exposure
stamps, vehicle clock); else the vehicle is not armed (ConfigError: exit code 2, one
message).
"""

from __future__ import annotations

import math
import threading
import time
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np

from aeroroof.config.errors import ConfigError
from aeroroof.config.models import MissionConfig
from aeroroof.config.sim_localisation import VisionFixConfig
from aeroroof.guidance.plan import MissionPlan
from aeroroof.mavlink.ground.autopilot import MavlinkAutopilot
from aeroroof.mavlink.link.ardupilot import mavlink2
from aeroroof.vision.fix_link import (
    START_CAPTURE,
    STOP_CAPTURE,
    capture_command,
    decode_fix,
    is_fix_message,
)
from aeroroof.vision.in_flight import CameraFix

if TYPE_CHECKING:
    from aeroroof.executive.reaim import ReaimedAutopilot

__all__ = [
    "CAMERA_FIXES_FILE",
    "CHECK_FIXES",
    "CHECK_WINDOW_S",
    "MIN_RATE_FRACTION",
    "REQUEST_REPEAT_S",
    "FixStats",
    "LinkFixSource",
    "camera_line",
    "check_camera_fixes",
    "ground_reaim",
]

M = mavlink2
CAMERA_FIXES_FILE = "camera_fixes.json"
"""``fly --localisation vision|both``: the camera fixes' counts and rates, in the run directory."""
REQUEST_REPEAT_S = 1.0
"""The current frame request is sent again this often (s, vehicle clock)."""
MIN_RATE_FRACTION = 0.5
"""Pre-flight: the fixes must arrive at least at this fraction of ``fix_rate_hz`` (-): the
rate is measured on exposure stamps over a few frames, and a node that drops every other
frame still gives a fresh fix well inside ``max_fix_age_s`` (4 s at 5 Hz)."""
CHECK_FIXES = 6
"""Pre-flight: fixes whose exposure stamps measure the rate (-)."""
WARMUP_FIXES = 2
"""Pre-flight: fixes before those, not timed: a camera's first frames are slow (its GL
context, shader and detector caches; seconds for the simulated one)."""
EXPOSURES_KEPT = 64
"""Exposure stamps kept for the rate of the last fixes (-)."""
CHECK_WINDOW_S = 10.0
"""Pre-flight: the longest wait for them (s, wall), on top of ``CHECK_FIXES / fix_rate_hz``
of vehicle time at the measured clock rate."""


@dataclass
class FixStats:
    """What came over the link (guarded by the source's lock).

    Attributes
    ----------
    received, with_pose, bad : int
        Fixes decoded, those with a pose, and messages named ``AR_FIX`` that did not decode.
    lost : int
        Frames missing from the camera's counter (gaps in ``array_id``).
    t_first, t_last : float
        Exposure of the first and last fix (s, vehicle clock).
    acks : dict of int to int
        Last COMMAND_ACK result of the start and stop requests.
    asked_s : float
        Vehicle time the ground asked for frames (s), up to the last change of ``wanted``.
    """

    received: int = 0
    with_pose: int = 0
    bad: int = 0
    lost: int = 0
    t_first: float = math.inf
    t_last: float = -math.inf
    acks: dict[int, int] = field(default_factory=dict)
    asked_s: float = 0.0
    exposures: list[float] = field(default_factory=list)
    """The last :data:`EXPOSURES_KEPT` exposure stamps (s, vehicle clock)."""
    _last_frame: int | None = None

    def last_rate_hz(self, n: int) -> float:
        """Return the rate of the last ``n`` fixes (Hz; 0 with fewer than ``n`` or n < 2)."""
        e = sorted(self.exposures)[-n:]
        span = e[-1] - e[0] if len(e) >= max(n, 2) else 0.0
        return (len(e) - 1) / span if span > 0 else 0.0

    def rate_hz(self) -> float:
        """Return the fixes per second between the first and last exposure (Hz; 0: < 2 fixes)."""
        span = self.t_last - self.t_first
        return (self.received - 1) / span if self.received > 1 and span > 0 else 0.0

    def as_dict(self) -> dict[str, float]:
        """Return the counts and the rate, for the run directory."""
        return {
            "received": float(self.received),
            "with_pose": float(self.with_pose),
            "bad": float(self.bad),
            "lost": float(self.lost),
            "rate_hz": self.rate_hz(),
            "asked_s": self.asked_s,
            "rate_asked_hz": self.received / self.asked_s if self.asked_s > 0 else 0.0,
        }


class LinkFixSource:
    """Camera fixes received over MAVLink; frame requests sent (module doc).

    Parameters
    ----------
    ap : MavlinkAutopilot
        The connected link (its receive thread calls :meth:`on_message`).
    cfg : VisionFixConfig
        The camera's rate (the interval asked for).
    """

    def __init__(self, ap: MavlinkAutopilot, cfg: VisionFixConfig) -> None:
        self.ap = ap
        self.cfg = cfg
        self._lock = threading.Condition()
        self._ready: list[CameraFix] = []
        self._wanted = False
        self._wanted_since = math.nan
        self._last_request_t = -math.inf
        self.stats = FixStats()
        ap.on_message(self.on_message)

    # -- receive thread ------------------------------------------------------------------
    def on_message(self, msg: M.MAVLink_message) -> None:
        """Decode a fix (or the camera's COMMAND_ACK) of the vehicle."""
        if isinstance(msg, M.MAVLink_command_ack_message):
            if int(msg.command) in (START_CAPTURE, STOP_CAPTURE):
                with self._lock:
                    self.stats.acks[int(msg.command)] = int(msg.result)
                    self._lock.notify_all()
            return
        if not is_fix_message(msg):
            return
        try:
            fix, frame = decode_fix(msg, self.ap.time_s())
        except ValueError:
            with self._lock:
                self.stats.bad += 1
            return
        with self._lock:
            s = self.stats
            if s._last_frame is not None:
                s.lost += max((frame - s._last_frame - 1) % 2**16, 0)
            s._last_frame = frame
            s.received += 1
            s.with_pose += int(fix.ok)
            s.t_first = min(s.t_first, fix.t_exposure)
            s.t_last = max(s.t_last, fix.t_exposure)
            s.exposures = [*s.exposures[-(EXPOSURES_KEPT - 1) :], fix.t_exposure]
            self._ready.append(fix)
            self._lock.notify_all()

    # -- FixSource -----------------------------------------------------------------------
    @property
    def wanted(self) -> bool:
        """Whether the executive asks for frames; setting it tells the camera on a change."""
        return self._wanted

    @wanted.setter
    def wanted(self, value: bool) -> None:
        if bool(value) != self._wanted:
            t = self.ap.time_s()
            self._wanted = bool(value)
            if self._wanted:
                self._wanted_since = t
            else:
                with self._lock:
                    self.stats.asked_s += t - self._wanted_since
            self._request(t)

    def _request(self, t: float) -> None:
        self._last_request_t = t
        system = self.ap.target_system or 0
        self.ap.send(capture_command(system, self._wanted, 1.0 / self.cfg.fix_rate_hz))

    def poll(self, t: float) -> list[CameraFix]:
        """Return the fixes that arrived by vehicle time ``t`` (s); re-send the request if due."""
        if t - self._last_request_t >= REQUEST_REPEAT_S:
            self._request(t)
        with self._lock:
            ready = [f for f in self._ready if f.t_available <= t]
            self._ready = [f for f in self._ready if f.t_available > t]
        return ready

    def reset(self) -> None:
        """Forget what came so far (after the pre-flight check) and stop asking."""
        self.wanted = False
        with self._lock:
            self._ready = []
            self.stats = FixStats()

    def snapshot(self) -> tuple[dict[str, float], dict[int, int]]:
        """Return the counts and rates, and the camera's last ACKs.

        The counts are :meth:`FixStats.as_dict`'s, with ``last_rate_hz``: the rate of the last
        :data:`CHECK_FIXES`.
        """
        with self._lock:
            d = self.stats.as_dict()
            d["last_rate_hz"] = self.stats.last_rate_hz(CHECK_FIXES)
            return d, dict(self.stats.acks)

    def wait_fixes(self, n: int, timeout_s: float) -> bool:
        """Wait up to ``timeout_s`` (s, wall) for ``n`` fixes in all; True when they came."""
        with self._lock:
            return self._lock.wait_for(lambda: self.stats.received >= n, timeout_s)


def _result_name(result: int) -> str:
    entry = M.enums["MAV_RESULT"].get(result)
    return entry.name if entry is not None else f"MAV_RESULT {result}"


def check_camera_fixes(ap: MavlinkAutopilot, source: LinkFixSource, asked: str) -> dict[str, float]:
    """Ask the camera for frames on the ground; its fixes must arrive at the rate (module doc).

    Parameters
    ----------
    ap : MavlinkAutopilot
        The connected, disarmed vehicle.
    source : LinkFixSource
        The flight's fix source (reset afterwards).
    asked : str
        What asked for the camera (``--localisation vision``), for the message.

    Returns
    -------
    dict
        The check's counts and measured rate (:meth:`FixStats.as_dict`).

    Raises
    ------
    ConfigError
        Too few fixes, or too slow: the vehicle must not be armed.
    """
    cfg = source.cfg
    rate, _ = ap.clock_rate()
    want = WARMUP_FIXES + CHECK_FIXES
    wait = CHECK_WINDOW_S + want / cfg.fix_rate_hz / max(rate, 1e-3)
    t0 = time.monotonic()
    source.wanted = True
    while not source.wait_fixes(want, REQUEST_REPEAT_S / max(rate, 1e-3)):
        refused = source.snapshot()[1].get(START_CAPTURE, M.MAV_RESULT_ACCEPTED)
        if time.monotonic() - t0 > wait or refused != M.MAV_RESULT_ACCEPTED:
            break
        source.poll(ap.time_s())  # re-sends the request every REQUEST_REPEAT_S
    stats, acks = source.snapshot()
    source.reset()
    need = MIN_RATE_FRACTION * cfg.fix_rate_hz
    n, hz = int(stats["received"]), stats["last_rate_hz"]
    if n >= want and hz >= need:
        return stats
    ack = acks.get(START_CAPTURE)
    answer = "no answer to" if ack is None else f"{_result_name(ack)} to"
    raise ConfigError(
        f"{asked}: the vehicle sent {n} camera fixes (AR_FIX) in {time.monotonic() - t0:.1f} s "
        f"(the last {CHECK_FIXES} at {hz:.2f} Hz), need {want} and those at >= {need:g} Hz "
        f"({answer} "
        f"IMAGE_START_CAPTURE); is the camera node running (sitl --localisation)? not armed"
    )


def ground_reaim(
    ap: MavlinkAutopilot, source: LinkFixSource, mission: MissionConfig, plan: MissionPlan
) -> ReaimedAutopilot:
    """Return the executive's autopilot re-aimed from ``source``'s fixes, as ``simulate`` builds it.

    The nail points in S come from the believed shingle, the planned ones in G from the plan,
    the camera's mount from its calibration (:func:`aeroroof.vision.in_flight.flight_camera`
    of the mission's ``sim.localisation.vision``: the same module and mount the vehicle flies).
    """
    from aeroroof.executive.reaim import ReaimedAutopilot
    from aeroroof.vision.in_flight import flight_camera
    from aeroroof.vision.shingle import shingle_model

    cfg = mission.sim.localisation.vision
    cam = flight_camera(mission, cfg)
    origin = shingle_model(mission.shingle).origin_R
    nails_S = {w.nail: np.asarray(w.p_nail_R, float) - origin for w in plan.windows}
    nails_G = {w.nail: np.asarray(w.p_nail_G, float) for w in plan.windows}
    return ReaimedAutopilot(
        ap, source, cfg, nails_S, nails_G, cam.R_C2V(), np.asarray(cam.mount_pos_V_m, float),
        np.asarray(plan.p_tip_V, float),
    )  # fmt: skip


def camera_line(stats: dict[str, float]) -> str:
    """Return one line on a flight's camera fixes (``fly``'s ``camera_stats``)."""
    g = stats.get
    return (
        f"camera fixes {g('received', 0):.0f} received ({g('with_pose', 0):.0f} with a pose, "
        f"{g('used', 0):.0f} used, {g('lost', 0):.0f} frames lost), {g('rate_asked_hz', 0):.2f} "
        f"Hz over the {g('asked_s', 0):.1f} s asked for; pre-flight "
        f"{g('check_received', 0):.0f} at {g('check_rate_hz', 0):.2f} Hz"
    )
