"""Any ``Autopilot`` + ``Nailer`` pair behind an ArduPilot-Copter-like MAVLink endpoint.

:class:`SitlServer` is what ``aeroroof sitl`` runs (with the simulator's ``SimAutopilot`` and
``SimNailer``): HEARTBEAT as an ArduPilot octorotor with Copter custom modes, COMMAND_ACK,
arming checks, GUIDED/LOITER/BRAKE/RTL/LAND, SET_POSITION_TARGET_LOCAL_NED with GUID_TIMEOUT,
SET_ATTITUDE_TARGET (GUIDED's Angle sub-mode, thrust as thrust with GUID_OPTIONS bit 3),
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

This module is the endpoint: peers, I/O, the paced lock-step loop and message dispatch. The
Copter rules live in :mod:`~aeroroof.mavlink.vehicle.copter`, GUIDED targets in
:mod:`~aeroroof.mavlink.vehicle.guided`, per-peer streams and the parameter trickle in
:mod:`~aeroroof.mavlink.vehicle.streams`, the configuration in
:mod:`~aeroroof.mavlink.vehicle.config`.
"""

from __future__ import annotations

import json
import threading
import time
from dataclasses import asdict
from pathlib import Path
from types import TracebackType
from typing import TYPE_CHECKING

from aeroroof.interfaces import Autopilot, FlightMode, Nailer, VehicleState
from aeroroof.mavlink.link.ardupilot import VEHICLE_COMPONENT_ID, mavlink2
from aeroroof.mavlink.link.channel import Channel
from aeroroof.mavlink.link.signing import SigningKey
from aeroroof.mavlink.link.tlog import TlogWriter
from aeroroof.mavlink.link.transport import (
    PeerKey,
    TcpTransport,
    Transport,
    UdpTransport,
    open_transport,
)
from aeroroof.mavlink.link.url import LinkUrl
from aeroroof.mavlink.vehicle.config import SitlConfig, SitlEvent
from aeroroof.mavlink.vehicle.copter import FORCE_MAGIC, SitlCopter
from aeroroof.mavlink.vehicle.messages import (
    DEFAULT_INTERVALS_S,
    Home,
    NailerReport,
    TelemetryBuilder,
)
from aeroroof.mavlink.vehicle.params import ParamStore
from aeroroof.mavlink.vehicle.streams import (
    PARAMS_PER_TICK,
    Peer,
    due_stream_ids,
    param_name,
    param_value_message,
    request_data_stream,
    set_message_interval,
)
from aeroroof.units import MS_PER_S, US_PER_S

if TYPE_CHECKING:
    from aeroroof.mavlink.vehicle.camera_node import SimCameraNode

# SitlConfig, SitlEvent and FORCE_MAGIC live beside this module; callers import them from here.
__all__ = ["FORCE_MAGIC", "SitlConfig", "SitlEvent", "SitlServer"]

M = mavlink2
_MAX_IO_PACKETS = 256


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
    camera
        The companion's camera node (``sitl --localisation vision|both``): it answers the
        frame requests and its fixes go to every peer (None: no camera, frame requests are
        UNSUPPORTED).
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
        camera: SimCameraNode | None = None,
    ) -> None:
        self.ap = autopilot
        self.camera = camera
        self.nailer = nailer
        self.url = url
        self.params = params or ParamStore()
        self.config = config or SitlConfig()
        self._key = signing_key
        self.tlog_dir = Path(tlog_dir) if tlog_dir is not None else None
        c = self.config
        self._tm = TelemetryBuilder(Home(c.home_lat_deg, c.home_lon_deg, c.home_alt_m))
        self.transport: Transport = open_transport(url)
        self._peers: dict[PeerKey, Peer] = {}
        self._dt = 1.0 / c.loop_hz
        self.rejected_packets = 0
        self._stop = threading.Event()
        self._thread: threading.Thread | None = None
        self.copter = SitlCopter(autopilot, nailer, self.params, c, self._broadcast)
        self._last_report: NailerReport | None = None
        self.ticks = 0

    # The vehicle-side state lives in the SitlCopter; these keep the server's attributes.
    @property
    def failsafe(self) -> bool:
        """The GCS failsafe has triggered (cleared by arming)."""
        return self.copter.failsafe

    @failsafe.setter
    def failsafe(self, value: bool) -> None:
        self.copter.failsafe = value

    @property
    def fires(self) -> int:
        """Nailer fires seen so far."""
        return self.copter.fires

    @fires.setter
    def fires(self, value: int) -> None:
        self.copter.fires = value

    @property
    def events(self) -> list[SitlEvent]:
        """What the vehicle did (vehicle clock ``t`` in s)."""
        return self.copter.events

    # ------------------------------------------------------------------ lifecycle
    @property
    def local_address(self) -> tuple[str, int]:
        """(host, port) the server is bound to (UDP or TCP listeners).

        Raises
        ------
        AttributeError
            The transport is a serial port, which has no address.
        """
        if isinstance(self.transport, UdpTransport | TcpTransport):
            return self.transport.local_address
        raise AttributeError(
            f"local_address: expected a UDP or TCP transport, got {type(self.transport).__name__}"
        )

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
        """Start serving (:meth:`start`) and return the server for the ``with`` block."""
        return self.start()

    def __exit__(
        self,
        exc_type: type[BaseException] | None,
        exc: BaseException | None,
        tb: TracebackType | None,
    ) -> None:
        """Stop serving on leaving the block (also by an exception)."""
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
        if self.camera is not None:
            self.camera.close()
        self.transport.close()
        for peer in self._peers.values():
            if peer.tlog is not None:
                peer.tlog.close()

    def _event(self, kind: str, detail: str = "") -> None:
        self.copter.event(kind, detail)

    def write_events(self, path: str | Path) -> None:
        """Vehicle-side events as JSON lines (vehicle clock ``t`` in s)."""
        with Path(path).open("w") as f:
            for e in self.events:
                f.write(json.dumps(asdict(e)) + "\n")

    # ------------------------------------------------------------------ I/O
    def _peer(self, key: PeerKey) -> Peer:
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
            peer = Peer(channel, dict(DEFAULT_INTERVALS_S), {}, time.monotonic(), tlog, [])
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

    def _send(self, peer: Peer, msg: mavlink2.MAVLink_message) -> None:
        peer.channel.send(msg)

    def _broadcast(self, msg: mavlink2.MAVLink_message) -> None:
        for peer in self._peers.values():
            peer.channel.send(msg)

    # ------------------------------------------------------------------ the tick
    def _tick(self) -> None:
        # Lock-step: the GUIDED target is held over one whole controller tick.
        t = self.ap.time_s()
        self.copter.hold_guided(t)
        self.ap.wait_until(t + self._dt)
        self.ticks += 1
        t = self.ap.time_s()
        st = self.copter.after_tick(t)
        self._streams(t, st)
        if self.camera is not None:
            for msg in self.camera.tick(t):
                self._broadcast(msg)

    def _streams(self, t: float, st: VehicleState) -> None:
        copter = self.copter
        rep = copter.report()
        relay = copter.relay_pin()
        changed = rep != self._last_report
        self._last_report = rep
        for peer in self._peers.values():
            for msg_id in due_stream_ids(peer, t, changed):
                for msg in self._tm.by_id(msg_id, st, copter.failsafe, rep, relay):
                    peer.channel.send(msg)
            # A few per tick, as ArduPilot trickles the list out without starving telemetry.
            for _ in range(min(len(peer.params_left), PARAMS_PER_TICK)):
                self._send(peer, param_value_message(self.params, peer.params_left.pop(0)))

    # ------------------------------------------------------------------ messages in
    def _handle(self, peer: Peer, msg: mavlink2.MAVLink_message) -> None:
        # Dispatch on the dialect's message classes (what the channel decodes into; each
        # declares its fields), not on get_type() strings, so every field read is typed.
        mine = int(self.params.get("SYSID_THISMAV") or 1)
        target = getattr(msg, "target_system", None)
        if target not in (None, 0, mine):
            return
        if isinstance(msg, M.MAVLink_heartbeat_message):
            self.copter.gcs_heartbeat(msg.get_srcSystem())
        elif isinstance(msg, M.MAVLink_command_long_message):
            if self.copter.command_long_to_script(msg):
                return  # the script blocked it from ArduPilot: no COMMAND_ACK
            self._command(peer, int(msg.command), [msg.param1, msg.param2, msg.param3,
                          msg.param4, msg.param5, msg.param6, msg.param7])  # fmt: skip
        elif isinstance(msg, M.MAVLink_command_int_message):
            self._command(peer, int(msg.command), [msg.param1, msg.param2, msg.param3,
                          msg.param4, float(msg.x), float(msg.y), float(msg.z)])  # fmt: skip
        elif isinstance(msg, M.MAVLink_set_mode_message):
            self.copter.set_mode(int(msg.custom_mode))
        elif isinstance(msg, M.MAVLink_set_position_target_local_ned_message):
            self.copter.position_target(msg)
        elif isinstance(msg, M.MAVLink_set_attitude_target_message):
            self.copter.attitude_target(msg)
        elif isinstance(msg, M.MAVLink_request_data_stream_message):
            request_data_stream(peer, int(msg.req_stream_id), int(msg.req_message_rate),
                                bool(msg.start_stop))  # fmt: skip
        elif isinstance(msg, M.MAVLink_param_request_list_message):
            peer.params_left = list(range(len(self.params)))
        elif isinstance(msg, M.MAVLink_param_request_read_message):
            name = param_name(msg.param_id)
            idx = self.params.index(name) if msg.param_index < 0 else int(msg.param_index)
            if 0 <= idx < len(self.params):
                self._send(peer, param_value_message(self.params, idx))
        elif isinstance(msg, M.MAVLink_param_set_message):
            name = param_name(msg.param_id)
            if self.params.set(name, float(msg.param_value)) is not None:
                self._event("param", f"{name} = {self.params.get(name)}")
            idx = self.params.index(name)
            if idx >= 0:
                self._broadcast(param_value_message(self.params, idx))
        elif isinstance(msg, M.MAVLink_timesync_message) and msg.tc1 == 0:
            now_ns = int(self.ap.time_s() * US_PER_S * MS_PER_S)
            self._send(peer, M.MAVLink_timesync_message(now_ns, msg.ts1))

    # ------------------------------------------------------------------ commands
    def _ack(self, peer: Peer, command: int, result: int) -> None:
        self._send(peer, M.MAVLink_command_ack_message(command, result))

    def _command(self, peer: Peer, command: int, p: list[float]) -> None:
        try:
            result = self._dispatch(peer, command, p)
        except (ValueError, OverflowError):
            # A NaN or infinite parameter where an integer is meant (a mode, an id, a relay):
            # refuse the command rather than let it end the serving thread.
            result = M.MAV_RESULT_DENIED
        self._ack(peer, command, result)

    def _dispatch(self, peer: Peer, command: int, p: list[float]) -> int:
        copter = self.copter
        result = M.MAV_RESULT_UNSUPPORTED
        answer = self.camera.command(command, p) if self.camera is not None else None
        if answer is not None:
            return answer
        if command == M.MAV_CMD_COMPONENT_ARM_DISARM:
            result = copter.arm_disarm(p)
        elif command == M.MAV_CMD_DO_SET_MODE:
            if int(p[0]) & M.MAV_MODE_FLAG_CUSTOM_MODE_ENABLED:
                result = copter.set_mode(int(p[1]))
        elif command == M.MAV_CMD_NAV_TAKEOFF:
            result = copter.takeoff(p[6])
        elif command == M.MAV_CMD_NAV_RETURN_TO_LAUNCH:
            result = copter.set_mode(FlightMode.RTL.ardupilot_number)
        elif command == M.MAV_CMD_NAV_LAND:
            result = copter.set_mode(FlightMode.LAND.ardupilot_number)
        elif command == M.MAV_CMD_DO_SET_RELAY:
            result = copter.relay(int(p[0]), p[1] >= 1.0)
        elif command == M.MAV_CMD_SET_MESSAGE_INTERVAL:
            result = set_message_interval(peer, int(p[0]), p[1])
        elif command == M.MAV_CMD_REQUEST_MESSAGE:
            msgs = self._tm.by_id(int(p[0]), copter.st, copter.failsafe, copter.report(),
                                  copter.relay_pin())  # fmt: skip
            result = M.MAV_RESULT_ACCEPTED if msgs else M.MAV_RESULT_UNSUPPORTED
            for m in msgs:
                self._send(peer, m)
        elif command == M.MAV_CMD_REQUEST_AUTOPILOT_CAPABILITIES:
            self._send(peer, self._tm.autopilot_version())
            result = M.MAV_RESULT_ACCEPTED
        return result
