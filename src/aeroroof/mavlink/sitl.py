"""Any ``Autopilot`` + ``Nailer`` pair behind an ArduPilot-Copter-like MAVLink endpoint.

:class:`SitlServer` is what ``aeroroof sitl`` runs (with the simulator's ``SimAutopilot`` and
``SimNailer``): HEARTBEAT as an ArduPilot octorotor with Copter custom modes, COMMAND_ACK,
arming checks, GUIDED/LOITER/BRAKE/RTL/LAND, SET_POSITION_TARGET_LOCAL_NED with GUID_TIMEOUT,
streams at the requested intervals (SET_MESSAGE_INTERVAL, REQUEST_DATA_STREAM), parameters
(PARAM_REQUEST_LIST/READ/SET: the controller gains and the vehicle's own), the relay command
driving the nailer, MAVLink2 signing, one ``.tlog`` per peer and the GCS failsafe.

Time is lock-step: the vehicle clock advances in whole controller ticks (``loop_hz``) and is
paced to ``speedup`` x wall time; when the simulator is slower than that, the clock simply
runs slower (never skips). All vehicle behaviour (streams, GUID_TIMEOUT, FS_GCS_TIMEOUT) is on
the vehicle clock, as in ArduPilot SITL.

GUIDED targets are advanced between messages as ArduPilot does (``p + v dt + a dt^2 / 2``,
``v + a dt``) from the message's time_boot_ms when that lies within GUID_TIMEOUT in the past
(else from its arrival); after GUID_TIMEOUT the velocity and acceleration are zeroed and the
vehicle holds the advanced position. The nailer's relay is opened by the vehicle itself when
it is disarmed, leaves GUIDED or enters the GCS failsafe (heartbeats from SYSID_MYGCS missing
for FS_GCS_TIMEOUT).
"""

from __future__ import annotations

import json
import math
import threading
import time
from dataclasses import asdict, dataclass
from pathlib import Path
from types import TracebackType

import numpy as np
from pydantic import Field

from aeroroof.config.models import Frozen
from aeroroof.executive.protocols import Autopilot, FlightMode, Nailer, Setpoint, VehicleState
from aeroroof.mavlink.ardupilot import (
    ARMABLE_MODES,
    MS_PER_S,
    US_PER_S,
    VEHICLE_COMPONENT_ID,
    flight_mode_from_number,
    mavlink2,
)
from aeroroof.mavlink.channel import Channel
from aeroroof.mavlink.params import FsGcsAction, ParamStore
from aeroroof.mavlink.signing import SigningKey
from aeroroof.mavlink.tlog import TlogWriter
from aeroroof.mavlink.transport import PeerKey, Transport, UdpTransport, open_transport
from aeroroof.mavlink.url import LinkUrl
from aeroroof.mavlink.vehicle_messages import (
    DATA_STREAM_GROUPS,
    DEFAULT_INTERVALS_S,
    Home,
    NailerReport,
    TelemetryBuilder,
)

__all__ = ["SitlConfig", "SitlEvent", "SitlServer"]

M = mavlink2
FORCE_MAGIC = 21196
"""param2 of MAV_CMD_COMPONENT_ARM_DISARM that skips checks (ArduPilot's magic number)."""
_STREAM_DISABLE = -1
_STREAM_DEFAULT = 0
_MAX_IO_PACKETS = 256
_NAME_LEN = 16


class SitlConfig(Frozen):
    """How the simulated vehicle serves MAVLink."""

    speedup: float = Field(1.0, gt=0.0, le=1000.0, description="vehicle clock / wall clock")
    loop_hz: float = Field(400.0, ge=50.0, le=2000.0, description="lock-step tick rate (Hz)")
    peer_timeout_s: float = Field(
        10.0, gt=0.0, le=600.0, description="stop sending to a silent UDP peer (s, wall)"
    )
    max_lag_s: float = Field(
        0.2, gt=0.0, le=10.0, description="behind the paced clock by more: stop catching up (s)"
    )
    min_battery_fraction: float = Field(
        0.2, ge=0.0, le=1.0, description="arming check: battery at least this (0..1)"
    )
    home_lat_deg: float = Field(-35.363261, ge=-90.0, le=90.0, description="home latitude (deg)")
    home_lon_deg: float = Field(149.165230, ge=-180.0, le=180.0, description="home longitude")
    home_alt_m: float = Field(584.0, ge=-500.0, le=9000.0, description="home altitude AMSL (m)")


@dataclass(frozen=True)
class SitlEvent:
    """Something the vehicle did: ``t`` vehicle clock (s), ``wall_s`` time.monotonic() (s)."""

    t: float
    wall_s: float
    kind: str
    detail: str = ""


@dataclass
class _Peer:
    channel: Channel
    intervals: dict[int, float]
    next_due: dict[int, float]
    last_rx_wall: float
    tlog: TlogWriter | None
    params_left: list[int]


@dataclass
class _Guided:
    """The last GUIDED target and the vehicle time it refers to."""

    p: np.ndarray
    v: np.ndarray
    a: np.ndarray
    yaw: float
    t_ref: float


class SitlServer:
    """Serve ``autopilot`` and ``nailer`` as an ArduPilot Copter over ``url``.

    Parameters
    ----------
    autopilot, nailer
        The vehicle (``wait_until`` must advance it: a simulator or the kinematic stand-in).
    url
        Where to serve (``udpin:127.0.0.1:14550``, ``tcpin:...``, ``udpout:...``).
    params
        Parameter store (vehicle parameters and, with a simulator, its gains).
    config
        Serving parameters.
    signing_key
        When given, signing is required: unsigned or wrongly signed packets are ignored
        (except radio status) and everything we send is signed.
    tlog_dir
        Folder for one ``.tlog`` per peer (None: no records).
    """

    def __init__(
        self,
        autopilot: Autopilot,
        nailer: Nailer,
        url: LinkUrl,
        params: ParamStore | None = None,
        config: SitlConfig | None = None,
        signing_key: SigningKey | None = None,
        tlog_dir: str | Path | None = None,
    ) -> None:
        self.ap = autopilot
        self.nailer = nailer
        self.url = url
        self.params = params or ParamStore()
        self.config = config or SitlConfig()
        self._key = signing_key
        self.tlog_dir = Path(tlog_dir) if tlog_dir is not None else None
        c = self.config
        self._tm = TelemetryBuilder(Home(c.home_lat_deg, c.home_lon_deg, c.home_alt_m))
        self.transport: Transport = open_transport(url)
        self._peers: dict[PeerKey, _Peer] = {}
        self._dt = 1.0 / c.loop_hz
        self._guided: _Guided | None = None
        self._last_gcs_hb_t: float | None = None
        self.failsafe = False
        self.fires = 0
        self.events: list[SitlEvent] = []
        self.rejected_packets = 0
        self._stop = threading.Event()
        self._thread: threading.Thread | None = None
        self._st: VehicleState = autopilot.state()
        self._last_mode = self._st.mode
        self._last_report: NailerReport | None = None
        self.ticks = 0

    # ------------------------------------------------------------------ lifecycle
    @property
    def local_address(self) -> tuple[str, int]:
        """(host, port) the server is bound to (UDP or TCP listeners)."""
        if isinstance(self.transport, UdpTransport):
            return self.transport.local_address
        return self.transport.local_address  # type: ignore[attr-defined]

    def start(self) -> SitlServer:
        """Serve in a background thread."""
        self._thread = threading.Thread(target=self.serve, name="aeroroof-sitl", daemon=True)
        self._thread.start()
        return self

    def stop(self) -> None:
        """Stop serving (from any thread) and close the link and the records."""
        self._stop.set()
        if self._thread is not None and self._thread is not threading.current_thread():
            self._thread.join(timeout=5.0)

    def __enter__(self) -> SitlServer:
        return self.start()

    def __exit__(
        self,
        exc_type: type[BaseException] | None,
        exc: BaseException | None,
        tb: TracebackType | None,
    ) -> None:
        self.stop()

    def serve(self, max_vehicle_s: float | None = None) -> None:
        """Run until :meth:`stop` (or for ``max_vehicle_s`` of vehicle time)."""
        c = self.config
        t0 = self.ap.time_s()
        wall0 = time.monotonic()
        try:
            while not self._stop.is_set():
                t = self.ap.time_s()
                if max_vehicle_s is not None and t - t0 >= max_vehicle_s:
                    break
                target = wall0 + (t - t0) / c.speedup
                now = time.monotonic()
                if now < target:
                    self._io(target - now)
                    continue
                if now - target > c.max_lag_s:
                    wall0 += now - target - c.max_lag_s
                self._io(0.0)
                self._tick()
        finally:
            self._close()

    def _close(self) -> None:
        self.nailer.set_relay(False)
        self.transport.close()
        for peer in self._peers.values():
            if peer.tlog is not None:
                peer.tlog.close()

    def _event(self, kind: str, detail: str = "") -> None:
        self.events.append(SitlEvent(self.ap.time_s(), time.monotonic(), kind, detail))

    def write_events(self, path: str | Path) -> None:
        """Vehicle-side events as JSON lines (vehicle clock ``t`` in s)."""
        with Path(path).open("w") as f:
            for e in self.events:
                f.write(json.dumps(asdict(e)) + "\n")

    # ------------------------------------------------------------------ I/O
    def _peer(self, key: PeerKey) -> _Peer:
        peer = self._peers.get(key)
        if peer is None:
            tlog = None
            if self.tlog_dir is not None:
                safe = key.replace(":", "_").replace(".", "-")
                tlog = TlogWriter(self.tlog_dir / f"sitl-{len(self._peers)}-{safe}.tlog")
            transport = self.transport
            channel = Channel(
                lambda b: transport.send(b, key),
                int(self.params.get("SYSID_THISMAV") or 1),
                VEHICLE_COMPONENT_ID,
                tlog,
                self._key,
                require_signed=True,
                datagram=isinstance(transport, UdpTransport),
            )
            peer = _Peer(channel, dict(DEFAULT_INTERVALS_S), {}, time.monotonic(), tlog, [])
            self._peers[key] = peer
            self._event("peer", key)
        return peer

    def _io(self, timeout_s: float) -> None:
        chunks = self.transport.recv(timeout_s)
        now = time.monotonic()
        for key, data in chunks[:_MAX_IO_PACKETS]:
            peer = self._peer(key)
            peer.last_rx_wall = now
            before = peer.channel.rejected
            for msg in peer.channel.feed(data):
                self._handle(peer, msg)
            self.rejected_packets += peer.channel.rejected - before
        for key in [
            k for k, p in self._peers.items() if now - p.last_rx_wall > self.config.peer_timeout_s
        ]:
            if isinstance(self.transport, UdpTransport):
                self.transport.forget(key)
            peer = self._peers.pop(key)
            if peer.tlog is not None:
                peer.tlog.close()
        # Peers known to the transport (udpout target, TCP clients) get telemetry at once.
        for key in self.transport.peers():
            if key not in self._peers:
                self._peer(key)

    def _send(self, peer: _Peer, msg: mavlink2.MAVLink_message) -> None:
        peer.channel.send(msg)

    def _broadcast(self, msg: mavlink2.MAVLink_message) -> None:
        for peer in self._peers.values():
            peer.channel.send(msg)

    def _statustext(self, severity: int, text: str) -> None:
        self._event("statustext", text)
        self._broadcast(M.MAVLink_statustext_message(severity, text.encode()[:50]))

    # ------------------------------------------------------------------ the tick
    def _tick(self) -> None:
        t = self.ap.time_s()
        st = self._st
        if st.mode is FlightMode.GUIDED and self._guided is not None:
            self.ap.send_setpoint(self._advance(self._guided, t))
        self.ap.wait_until(t + self._dt)
        self.ticks += 1
        t = self.ap.time_s()
        self.fires += len(self.nailer.poll_fired())
        self._st = st = self.ap.state()
        if st.mode is not self._last_mode:
            self._event("mode", f"{self._last_mode.value} -> {st.mode.value}")
            if st.mode is not FlightMode.GUIDED:
                self._guided = None
            self._last_mode = st.mode
        self._gcs_failsafe(t, st)
        if self.nailer.relay_closed() and (not st.armed or st.mode is not FlightMode.GUIDED):
            self.nailer.set_relay(False)
            self._event("relay", "open: not armed in GUIDED")
        self._streams(t, st)

    def _advance(self, g: _Guided, t: float) -> Setpoint:
        timeout = float(self.params.get("GUID_TIMEOUT") or 0.0)
        dt = t - g.t_ref
        if dt > timeout:
            # ArduPilot zeroes the velocity and acceleration targets after GUID_TIMEOUT.
            p = g.p + g.v * timeout + 0.5 * g.a * timeout**2
            return Setpoint(p, np.zeros(3), np.zeros(3), g.yaw)
        return Setpoint(g.p + g.v * dt + 0.5 * g.a * dt**2, g.v + g.a * dt, g.a, g.yaw)

    def _gcs_failsafe(self, t: float, st: VehicleState) -> None:
        action = int(self.params.get("FS_GCS_ENABLE") or 0)
        timeout = float(self.params.get("FS_GCS_TIMEOUT") or 0.0)
        last = self._last_gcs_hb_t
        if self.failsafe or action == FsGcsAction.DISABLED or last is None or not st.armed:
            return
        if t - last <= timeout:
            return
        self.failsafe = True
        self.nailer.set_relay(False)
        self._event("gcs_failsafe", f"no GCS heartbeat for {t - last:.3f} s; relay open")
        mode = FlightMode.LAND if action == FsGcsAction.LAND or st.landed else FlightMode.RTL
        if self.ap.set_mode(mode):
            self._event("mode_command", f"failsafe {mode.value}")
        self._statustext(M.MAV_SEVERITY_CRITICAL, f"GCS Failsafe: {mode.value}")

    def _report(self) -> NailerReport:
        return NailerReport(self.nailer.switch_pressed(), self.nailer.relay_closed(), self.fires)

    def _streams(self, t: float, st: VehicleState) -> None:
        rep = self._report()
        relay = int(self.params.get("RELAY_PIN_NAIL") or 0)
        changed = rep != self._last_report
        self._last_report = rep
        for peer in self._peers.values():
            for msg_id, interval in peer.intervals.items():
                due = peer.next_due.get(msg_id, t)
                forced = changed and msg_id == M.MAVLINK_MSG_ID_NAMED_VALUE_INT
                if interval <= 0 or (t < due and not forced):
                    continue
                if t >= due:
                    peer.next_due[msg_id] = max(due + interval, t)
                for msg in self._tm.by_id(msg_id, st, self.failsafe, rep, relay):
                    peer.channel.send(msg)
            self._send_params(peer)

    # ------------------------------------------------------------------ messages in
    def _handle(self, peer: _Peer, msg: mavlink2.MAVLink_message) -> None:
        kind = msg.get_type()
        mine = int(self.params.get("SYSID_THISMAV") or 1)
        target = getattr(msg, "target_system", None)
        if target not in (None, 0, mine):
            return
        if kind == "HEARTBEAT":
            if msg.get_srcSystem() == int(self.params.get("SYSID_MYGCS") or 0):
                self._last_gcs_hb_t = self.ap.time_s()
        elif kind == "COMMAND_LONG":
            self._command(peer, int(msg.command), [msg.param1, msg.param2, msg.param3,
                          msg.param4, msg.param5, msg.param6, msg.param7])  # fmt: skip
        elif kind == "COMMAND_INT":
            self._command(peer, int(msg.command), [msg.param1, msg.param2, msg.param3,
                          msg.param4, float(msg.x), float(msg.y), float(msg.z)])  # fmt: skip
        elif kind == "SET_MODE":
            self._set_mode(int(msg.custom_mode))
        elif kind == "SET_POSITION_TARGET_LOCAL_NED":
            self._position_target(msg)
        elif kind == "REQUEST_DATA_STREAM":
            self._data_stream(peer, int(msg.req_stream_id), int(msg.req_message_rate),
                              bool(msg.start_stop))  # fmt: skip
        elif kind == "PARAM_REQUEST_LIST":
            peer.params_left = list(range(len(self.params)))
        elif kind == "PARAM_REQUEST_READ":
            name = _name(msg.param_id)
            idx = self.params.index(name) if msg.param_index < 0 else int(msg.param_index)
            if 0 <= idx < len(self.params):
                self._send(peer, self._param_value(idx))
        elif kind == "PARAM_SET":
            name = _name(msg.param_id)
            if self.params.set(name, float(msg.param_value)) is not None:
                self._event("param", f"{name} = {self.params.get(name)}")
            idx = self.params.index(name)
            if idx >= 0:
                self._broadcast(self._param_value(idx))
        elif kind == "TIMESYNC" and msg.tc1 == 0:
            now_ns = int(self.ap.time_s() * US_PER_S * MS_PER_S)
            self._send(peer, M.MAVLink_timesync_message(now_ns, msg.ts1))

    def _param_value(self, idx: int) -> mavlink2.MAVLink_message:
        name = self.params.names()[idx]
        ptype = M.MAV_PARAM_TYPE_INT32 if self.params.is_integer(name) else M.MAV_PARAM_TYPE_REAL32
        return M.MAVLink_param_value_message(
            name.encode()[:_NAME_LEN], float(self.params.get(name) or 0.0), ptype,
            len(self.params), idx,
        )  # fmt: skip

    def _send_params(self, peer: _Peer) -> None:
        # A few per tick, as ArduPilot trickles the list out without starving telemetry.
        for _ in range(min(len(peer.params_left), 4)):
            self._send(peer, self._param_value(peer.params_left.pop(0)))

    def _data_stream(self, peer: _Peer, stream: int, rate_hz: int, start: bool) -> None:
        groups = DATA_STREAM_GROUPS if stream == M.MAV_DATA_STREAM_ALL else {
            stream: DATA_STREAM_GROUPS.get(stream, ())
        }  # fmt: skip
        for ids in groups.values():
            for msg_id in ids:
                peer.intervals[msg_id] = 1.0 / rate_hz if start and rate_hz > 0 else 0.0

    def _position_target(self, msg: mavlink2.MAVLink_message) -> None:
        st = self._st
        if st.mode is not FlightMode.GUIDED or msg.coordinate_frame != M.MAV_FRAME_LOCAL_NED:
            return
        mask = int(msg.type_mask)
        pos_ignored = mask & 0b111 == 0b111
        p = st.p_G.copy() if pos_ignored else np.array([msg.x, msg.y, msg.z], float)
        v = np.zeros(3) if mask & 0b111000 == 0b111000 else np.array([msg.vx, msg.vy, msg.vz])
        a = (
            np.zeros(3)
            if mask & 0b111000000 == 0b111000000
            else np.array([msg.afx, msg.afy, msg.afz])
        )
        yaw_ignored = bool(mask & M.POSITION_TARGET_TYPEMASK_YAW_IGNORE)
        yaw = float(st.euler[0]) if yaw_ignored else float(msg.yaw)
        if not all(math.isfinite(x) for x in (*p, *v, *a, yaw)):
            return
        t = self.ap.time_s()
        t_msg = msg.time_boot_ms / MS_PER_S
        timeout = float(self.params.get("GUID_TIMEOUT") or 0.0)
        t_ref = t_msg if t - timeout <= t_msg <= t else t
        self._guided = _Guided(p, v.astype(float), a.astype(float), yaw, t_ref)

    # ------------------------------------------------------------------ commands
    def _ack(self, peer: _Peer, command: int, result: int) -> None:
        self._send(peer, M.MAVLink_command_ack_message(command, result))

    def _set_mode(self, number: int) -> int:
        mode = flight_mode_from_number(number)
        if mode is None:
            return M.MAV_RESULT_UNSUPPORTED
        if mode is FlightMode.GUIDED and not self._st.position_healthy:
            return M.MAV_RESULT_FAILED
        ok = self.ap.set_mode(mode)
        if ok:
            self._event("mode_command", mode.value)
            if mode is FlightMode.GUIDED:
                self._guided = None
            self._st = self.ap.state()
        return M.MAV_RESULT_ACCEPTED if ok else M.MAV_RESULT_FAILED

    def _arm_checks(self) -> str | None:
        st = self._st
        if int(self.params.get("ARMING_CHECK") or 0) == 0:
            return None
        if st.mode not in ARMABLE_MODES:
            return f"Arm: mode {st.mode.value} not armable"
        if not st.position_healthy and st.mode is not FlightMode.STABILIZE:
            return "Arm: position estimate unhealthy"
        if st.battery_fraction < self.config.min_battery_fraction:
            return (
                f"Arm: battery {st.battery_fraction:.2f} below {self.config.min_battery_fraction}"
            )
        return None

    def _command(self, peer: _Peer, command: int, p: list[float]) -> None:
        result = M.MAV_RESULT_UNSUPPORTED
        if command == M.MAV_CMD_COMPONENT_ARM_DISARM:
            result = self._arm_disarm(p)
        elif command == M.MAV_CMD_DO_SET_MODE:
            if int(p[0]) & M.MAV_MODE_FLAG_CUSTOM_MODE_ENABLED:
                result = self._set_mode(int(p[1]))
        elif command == M.MAV_CMD_NAV_TAKEOFF:
            ok = self._st.armed and self._st.mode is FlightMode.GUIDED and self.ap.takeoff(p[6])
            result = M.MAV_RESULT_ACCEPTED if ok else M.MAV_RESULT_FAILED
            if ok:
                self._event("takeoff", f"{p[6]:.3f} m")
        elif command == M.MAV_CMD_NAV_RETURN_TO_LAUNCH:
            result = self._set_mode(FlightMode.RTL.ardupilot_number)
        elif command == M.MAV_CMD_NAV_LAND:
            result = self._set_mode(FlightMode.LAND.ardupilot_number)
        elif command == M.MAV_CMD_DO_SET_RELAY:
            result = self._relay(int(p[0]), p[1] >= 1.0)
        elif command == M.MAV_CMD_SET_MESSAGE_INTERVAL:
            msg_id, interval_us = int(p[0]), p[1]
            if interval_us == _STREAM_DISABLE:
                peer.intervals[msg_id] = 0.0
            elif interval_us == _STREAM_DEFAULT:
                peer.intervals[msg_id] = DEFAULT_INTERVALS_S.get(msg_id, 0.0)
            elif interval_us > 0:
                peer.intervals[msg_id] = interval_us / US_PER_S
            peer.next_due.pop(msg_id, None)
            result = M.MAV_RESULT_ACCEPTED
        elif command == M.MAV_CMD_REQUEST_MESSAGE:
            msgs = self._tm.by_id(int(p[0]), self._st, self.failsafe, self._report(),
                                  int(self.params.get("RELAY_PIN_NAIL") or 0))  # fmt: skip
            result = M.MAV_RESULT_ACCEPTED if msgs else M.MAV_RESULT_UNSUPPORTED
            for m in msgs:
                self._send(peer, m)
        elif command == M.MAV_CMD_REQUEST_AUTOPILOT_CAPABILITIES:
            self._send(peer, self._tm.autopilot_version())
            result = M.MAV_RESULT_ACCEPTED
        self._ack(peer, command, result)

    def _arm_disarm(self, p: list[float]) -> int:
        forced = int(p[1]) == FORCE_MAGIC
        if p[0] >= 1.0:
            if self._st.armed:
                return M.MAV_RESULT_ACCEPTED
            why = None if forced else self._arm_checks()
            if why is None and self.ap.arm():
                self.failsafe = False
                self._event("armed")
                self._st = self.ap.state()
                return M.MAV_RESULT_ACCEPTED
            self._statustext(M.MAV_SEVERITY_CRITICAL, why or "Arm: refused by the vehicle")
            return M.MAV_RESULT_FAILED
        if not self._st.landed and not forced:
            self._statustext(M.MAV_SEVERITY_WARNING, "Disarm: vehicle in the air")
            return M.MAV_RESULT_FAILED
        self.nailer.set_relay(False)
        self.ap.disarm()
        self._event("disarmed")
        self._st = self.ap.state()
        return M.MAV_RESULT_ACCEPTED

    def _relay(self, instance: int, closed: bool) -> int:
        if instance != int(self.params.get("RELAY_PIN_NAIL") or 0):
            return M.MAV_RESULT_DENIED
        st = self._st
        if closed and (not st.armed or st.mode is not FlightMode.GUIDED or self.failsafe):
            return M.MAV_RESULT_TEMPORARILY_REJECTED
        if closed != self.nailer.relay_closed():
            self._event("relay", "closed" if closed else "open")
        self.nailer.set_relay(closed)
        return M.MAV_RESULT_ACCEPTED


def _name(param_id: str | bytes) -> str:
    if isinstance(param_id, bytes):
        param_id = param_id.decode("ascii", "replace")
    return param_id.rstrip("\x00")
