"""The executive's :class:`~aeroroof.executive.protocols.Autopilot` over MAVLink (ArduPilot GUIDED).

:class:`MavlinkAutopilot` connects by URL, waits for the vehicle's HEARTBEAT, sends its own as
a GCS (system id 255 by default, which ArduPilot's GCS failsafe counts), requests streams with
MAV_CMD_SET_MESSAGE_INTERVAL, and streams SET_POSITION_TARGET_LOCAL_NED (position, velocity,
acceleration, yaw) at ``setpoint_hz`` on the vehicle clock.

Clock: :meth:`time_s` is the vehicle's time_boot_ms (the newest seen in any message), so the
executive runs at whatever speed the vehicle does (a simulated vehicle at N x real time).

Link loss (no HEARTBEAT or no LOCAL_POSITION_NED for ``link_timeout_s`` of wall time): the
registered link-loss handlers run at once (the nailer opens its relay), BRAKE is commanded,
then after ``brake_s`` RTL or LAND; the commands repeat while the link is down. From then on
the state reports ``position_healthy=False`` (latched: the executive's own estimate-loss path
takes over and nailing stops) and, while no messages arrive, the clock is extrapolated at the
measured vehicle/wall rate so the executive keeps ticking.
"""

from __future__ import annotations

import math
import threading
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from types import TracebackType

import numpy as np

from aeroroof.config.loader import ConfigError
from aeroroof.executive.protocols import FlightMode, Setpoint, VehicleState
from aeroroof.geometry.rotations import quat_from_euler_zyx
from aeroroof.mavlink.ardupilot import (
    MS_PER_S,
    POS_VEL_ACC_YAW_MASK,
    US_PER_S,
    flight_mode_from_number,
    mavlink2,
)
from aeroroof.mavlink.channel import Channel
from aeroroof.mavlink.gcs_config import GcsConfig, LinkLossAction, MocapMessage
from aeroroof.mavlink.signing import SigningKey
from aeroroof.mavlink.tlog import TlogWriter
from aeroroof.mavlink.transport import PeerKey, Transport, UdpTransport, open_transport
from aeroroof.mavlink.url import LinkKind, LinkUrl, parse_url

__all__ = ["LinkEvent", "MavlinkAutopilot"]

_RECV_POLL_S = 0.005
_PERCENT = 100.0
_EKF_POSITION_OK = mavlink2.EKF_ATTITUDE | mavlink2.EKF_VELOCITY_HORIZ | mavlink2.EKF_POS_HORIZ_REL
_MIN_RATE_SPAN_S = 0.2
_MIN_CLOCK_RATE = 0.1
_UNKNOWN_BATTERY = -1
_TELEMETRY_IDS = (
    mavlink2.MAVLINK_MSG_ID_LOCAL_POSITION_NED,
    mavlink2.MAVLINK_MSG_ID_ATTITUDE,
)
_STATUS_IDS = (
    mavlink2.MAVLINK_MSG_ID_SYS_STATUS,
    mavlink2.MAVLINK_MSG_ID_BATTERY_STATUS,
    mavlink2.MAVLINK_MSG_ID_EXTENDED_SYS_STATE,
    mavlink2.MAVLINK_MSG_ID_EKF_STATUS_REPORT,
    mavlink2.MAVLINK_MSG_ID_SYSTEM_TIME,
)


@dataclass(frozen=True)
class LinkEvent:
    """Something that happened on the link (for events.jsonl).

    Attributes
    ----------
    wall_s : float
        ``time.monotonic()`` at the event (s).
    vehicle_s : float
        Vehicle clock at the event (s, extrapolated while the link is down).
    kind : str
        ``connected``, ``link_lost``, ``link_back``, ``command``, ``statustext``.
    detail : str
        Human-readable detail.
    """

    wall_s: float
    vehicle_s: float
    kind: str
    detail: str = ""


@dataclass
class _Telemetry:
    """Latest values from the vehicle (guarded by the autopilot's lock)."""

    p_G: np.ndarray = field(default_factory=lambda: np.zeros(3))
    v_G: np.ndarray = field(default_factory=lambda: np.zeros(3))
    euler: np.ndarray = field(default_factory=lambda: np.zeros(3))
    omega_V: np.ndarray = field(default_factory=lambda: np.zeros(3))
    pos_t: float = -math.inf
    armed: bool = False
    custom_mode: int = 0
    landed_state: int = mavlink2.MAV_LANDED_STATE_UNDEFINED
    ekf_flags: int | None = None
    battery_fraction: float = 1.0
    vehicle_t: float = 0.0
    last_hb_wall: float = -math.inf
    last_pos_wall: float = -math.inf
    last_msg_wall: float = -math.inf
    rate_samples: list[tuple[float, float]] = field(default_factory=list)


class MavlinkAutopilot:
    """ArduPilot Copter in GUIDED mode behind a MAVLink link (implements ``Autopilot``).

    Parameters
    ----------
    url
        Connection URL (see :mod:`aeroroof.mavlink.url`), e.g. ``udpout:127.0.0.1:14550``.
    config
        Link parameters.
    signing_key
        MAVLink2 signing key; outgoing packets are signed. With ``config.require_signed``
        unsigned or wrongly signed telemetry is dropped.
    tlog_path
        Where to write the link's ``.tlog`` (None: no record).

    Call :meth:`connect` (or use the object as a context manager) before anything else.
    """

    def __init__(
        self,
        url: str | LinkUrl,
        config: GcsConfig | None = None,
        signing_key: SigningKey | None = None,
        tlog_path: str | Path | None = None,
    ) -> None:
        self.url = parse_url(url) if isinstance(url, str) else url
        self.config = config or GcsConfig()
        self._key = signing_key
        self.tlog = TlogWriter(tlog_path) if tlog_path is not None else None
        self._transport: Transport | None = None
        self._channel: Channel | None = None
        self._peer: PeerKey | None = None
        self._lock = threading.Condition()
        self._send_lock = threading.Lock()
        self._tel = _Telemetry()
        self._acks: dict[int, int] = {}
        self._named: dict[str, tuple[float, int]] = {}
        self._named_listeners: list[Callable[[str, float, int], None]] = []
        self._loss_handlers: list[Callable[[], None]] = []
        self.events: list[LinkEvent] = []
        self.target_system = self.config.target_system
        self.target_component = mavlink2.MAV_COMP_ID_AUTOPILOT1
        self._stop = threading.Event()
        self._thread: threading.Thread | None = None
        self._connected = False
        self.link_lost = False
        self._loss_wall = math.inf
        self._loss_action_sent = False
        self._last_sp_t = -math.inf
        self._last_loss_cmd_wall = -math.inf
        self._clock_floor = 0.0

    # ------------------------------------------------------------------ connection
    def connect(self) -> MavlinkAutopilot:
        """Open the link, wait for the vehicle and its first position, request streams.

        Raises
        ------
        ConfigError
            The link cannot be opened or no vehicle answered within ``connect_timeout_s``.
        """
        cfg = self.config
        self._transport = open_transport(self.url, cfg.connect_timeout_s)
        if self.url.kind is not LinkKind.UDPIN:
            self._bind_peer(self._transport.peers()[0])
        self._thread = threading.Thread(target=self._run, name="mavlink-gcs", daemon=True)
        self._thread.start()
        deadline = time.monotonic() + cfg.connect_timeout_s
        with self._lock:
            while not (self._tel.last_hb_wall > -math.inf and self._tel.last_pos_wall > -math.inf):
                left = deadline - time.monotonic()
                if left <= 0:
                    self.close()
                    raise ConfigError(
                        f"--connect {self.url}: no vehicle HEARTBEAT and LOCAL_POSITION_NED "
                        f"within {cfg.connect_timeout_s:g} s"
                    )
                self._lock.wait(min(left, cfg.command_timeout_s))
                self._request_streams()
            self._connected = True
        self._event("connected", f"system {self.target_system} over {self.url}")
        return self

    def _bind_peer(self, peer: PeerKey) -> None:
        assert self._transport is not None
        transport = self._transport
        self._peer = peer
        self._channel = Channel(
            lambda b: transport.send(b, peer),
            self.config.system_id,
            self.config.component_id,
            self.tlog,
            self._key,
            require_signed=self.config.require_signed,
            datagram=isinstance(transport, UdpTransport),
        )

    def _request_streams(self) -> None:
        if self.target_system is None:
            return
        for ids, hz in (
            (_TELEMETRY_IDS, self.config.telemetry_hz),
            (_STATUS_IDS, self.config.status_hz),
        ):
            for msg_id in ids:
                self._command_nowait(mavlink2.MAV_CMD_SET_MESSAGE_INTERVAL, msg_id, US_PER_S / hz)

    def close(self) -> None:
        """Stop the receive thread, close the link and the ``.tlog``."""
        self._stop.set()
        if self._thread is not None and self._thread is not threading.current_thread():
            self._thread.join(timeout=2.0)
        if self._transport is not None:
            self._transport.close()
        if self.tlog is not None:
            self.tlog.close()

    def __enter__(self) -> MavlinkAutopilot:
        return self.connect()

    def __exit__(
        self,
        exc_type: type[BaseException] | None,
        exc: BaseException | None,
        tb: TracebackType | None,
    ) -> None:
        self.close()

    def on_link_lost(self, handler: Callable[[], None]) -> None:
        """Run ``handler()`` (from the receive thread) the moment a link loss is detected."""
        self._loss_handlers.append(handler)

    def on_named_value(self, listener: Callable[[str, float, int], None]) -> None:
        """Call ``listener(name, vehicle_t_s, value)`` for every NAMED_VALUE_INT received."""
        self._named_listeners.append(listener)

    def named_value(self, name: str) -> tuple[float, int] | None:
        """Latest (vehicle time (s), value) of a NAMED_VALUE_INT, None if never received."""
        with self._lock:
            return self._named.get(name)

    # ------------------------------------------------------------------ receive thread
    def _run(self) -> None:
        assert self._transport is not None
        last_hb_wall = last_hb_vehicle = -math.inf
        period = 1.0 / self.config.heartbeat_hz
        while not self._stop.is_set():
            try:
                chunks = self._transport.recv(_RECV_POLL_S)
            except OSError:
                chunks = []
            for peer, data in chunks:
                if self._peer is None:
                    self._bind_peer(peer)
                if peer != self._peer or self._channel is None:
                    continue
                for msg in self._channel.feed(data):
                    self._handle(msg)
            now = time.monotonic()
            # heartbeat_hz on whichever clock is faster: a vehicle at N x real time counts
            # its GCS failsafe on its own clock.
            vehicle_t = self._tel.vehicle_t
            due = now - last_hb_wall >= period or vehicle_t - last_hb_vehicle >= period
            if due and self._channel is not None:
                self._send_heartbeat()
                last_hb_wall, last_hb_vehicle = now, vehicle_t
            self._watch_link(now)

    def _send_heartbeat(self) -> None:
        self._send(
            mavlink2.MAVLink_heartbeat_message(
                mavlink2.MAV_TYPE_GCS,
                mavlink2.MAV_AUTOPILOT_INVALID,
                0,
                0,
                mavlink2.MAV_STATE_ACTIVE,
                3,
            )
        )

    def _handle(self, msg: mavlink2.MAVLink_message) -> None:
        kind = msg.get_type()
        src = msg.get_srcSystem()
        if kind == "HEARTBEAT":
            if msg.type == mavlink2.MAV_TYPE_GCS or msg.autopilot == mavlink2.MAV_AUTOPILOT_INVALID:
                return
            if self.target_system is None:
                self.target_system = src
                self.target_component = msg.get_srcComponent()
        if self.target_system is None or src != self.target_system:
            return
        now = time.monotonic()
        t = self._tel
        with self._lock:
            t.last_msg_wall = now
            boot_ms = getattr(msg, "time_boot_ms", None)
            if boot_ms is not None:
                self._clock(now, boot_ms / MS_PER_S)
            if kind == "HEARTBEAT":
                t.last_hb_wall = now
                t.armed = bool(msg.base_mode & mavlink2.MAV_MODE_FLAG_SAFETY_ARMED)
                t.custom_mode = int(msg.custom_mode)
            elif kind == "LOCAL_POSITION_NED":
                t.p_G = np.array([msg.x, msg.y, msg.z])
                t.v_G = np.array([msg.vx, msg.vy, msg.vz])
                t.pos_t = msg.time_boot_ms / MS_PER_S
                t.last_pos_wall = now
            elif kind == "ATTITUDE":
                t.euler = np.array([msg.yaw, msg.pitch, msg.roll])
                t.omega_V = np.array([msg.rollspeed, msg.pitchspeed, msg.yawspeed])
            elif kind == "EXTENDED_SYS_STATE":
                t.landed_state = int(msg.landed_state)
            elif kind == "EKF_STATUS_REPORT":
                t.ekf_flags = int(msg.flags)
            elif (
                kind in ("SYS_STATUS", "BATTERY_STATUS")
                and msg.battery_remaining != _UNKNOWN_BATTERY
            ):
                t.battery_fraction = msg.battery_remaining / _PERCENT
            elif kind == "COMMAND_ACK":
                self._acks[int(msg.command)] = int(msg.result)
            elif kind == "NAMED_VALUE_INT":
                name = msg.name.rstrip("\x00") if isinstance(msg.name, str) else msg.name
                self._named[name] = (msg.time_boot_ms / MS_PER_S, int(msg.value))
            self._lock.notify_all()
        if kind == "NAMED_VALUE_INT":
            name = self._named_name(msg)
            for listener in self._named_listeners:
                listener(name, msg.time_boot_ms / MS_PER_S, int(msg.value))
        elif kind == "STATUSTEXT":
            self._event("statustext", str(msg.text).rstrip("\x00"))

    @staticmethod
    def _named_name(msg: mavlink2.MAVLink_message) -> str:
        name = msg.name
        if isinstance(name, bytes):
            name = name.decode("ascii", "replace")
        return name.rstrip("\x00")

    def _clock(self, now: float, vehicle_t: float) -> None:
        t = self._tel
        t.vehicle_t = max(t.vehicle_t, vehicle_t)
        t.rate_samples.append((now, vehicle_t))
        while t.rate_samples and now - t.rate_samples[0][0] > self.config.rate_window_s:
            t.rate_samples.pop(0)

    def _rate(self) -> float:
        s = self._tel.rate_samples
        if len(s) < 2 or s[-1][0] - s[0][0] < _MIN_RATE_SPAN_S:
            return 1.0
        return max((s[-1][1] - s[0][1]) / (s[-1][0] - s[0][0]), _MIN_CLOCK_RATE)

    def _watch_link(self, now: float) -> None:
        if not self._connected:
            return
        t, cfg = self._tel, self.config
        silent = max(now - t.last_hb_wall, now - t.last_pos_wall)
        if not self.link_lost and silent > cfg.link_timeout_s:
            with self._lock:
                self.link_lost = True
                self._loss_wall = now
                self._clock_floor = self._vehicle_now(now)
                self._lock.notify_all()
            self._event("link_lost", f"no HEARTBEAT/position for {silent:.3f} s")
            for handler in self._loss_handlers:
                handler()
            self._command_nowait(
                mavlink2.MAV_CMD_DO_SET_MODE,
                mavlink2.MAV_MODE_FLAG_CUSTOM_MODE_ENABLED,
                FlightMode.BRAKE.ardupilot_number,
            )
            self._last_loss_cmd_wall = now
            return
        if not self.link_lost:
            return
        # Keep trying: BRAKE until brake_s has passed, then the configured action.
        if now - self._last_loss_cmd_wall >= 1.0 / cfg.heartbeat_hz or (
            not self._loss_action_sent and now - self._loss_wall >= cfg.brake_s
        ):
            mode = FlightMode.BRAKE
            if now - self._loss_wall >= cfg.brake_s:
                mode = (
                    FlightMode.RTL
                    if cfg.link_loss_action is LinkLossAction.RTL
                    else FlightMode.LAND
                )
                if not self._loss_action_sent:
                    self._event("command", f"link loss: {mode.value}")
                self._loss_action_sent = True
            self._command_nowait(
                mavlink2.MAV_CMD_DO_SET_MODE,
                mavlink2.MAV_MODE_FLAG_CUSTOM_MODE_ENABLED,
                mode.ardupilot_number,
            )
            self._last_loss_cmd_wall = now

    def _event(self, kind: str, detail: str) -> None:
        self.events.append(LinkEvent(time.monotonic(), self.time_s(), kind, detail))

    # ------------------------------------------------------------------ sending
    def _send(self, msg: mavlink2.MAVLink_message) -> None:
        if self._channel is None:
            return
        with self._send_lock:
            self._channel.send(msg)

    def _command_nowait(self, command: int, *params: float, confirmation: int = 0) -> None:
        p = [float(x) for x in params] + [0.0] * (7 - len(params))
        self._send(
            mavlink2.MAVLink_command_long_message(
                self.target_system or 0, self.target_component, command, confirmation, *p
            )
        )

    def command(self, command: int, *params: float) -> int | None:
        """Send COMMAND_LONG and wait for its ACK (retrying); the MAV_RESULT or None."""
        cfg = self.config
        for attempt in range(cfg.command_retries):
            with self._lock:
                self._acks.pop(command, None)
            self._command_nowait(command, *params, confirmation=attempt)
            deadline = time.monotonic() + cfg.command_timeout_s
            with self._lock:
                while command not in self._acks:
                    left = deadline - time.monotonic()
                    if left <= 0:
                        break
                    self._lock.wait(left)
                if command in self._acks:
                    result = self._acks[command]
                    self._event("command", f"{command} -> {result}")
                    return result
        self._event("command", f"{command}: no COMMAND_ACK")
        return None

    def set_relay(self, instance: int, closed: bool) -> None:
        """MAV_CMD_DO_SET_RELAY without waiting for the ACK (the executive must not block)."""
        self._command_nowait(mavlink2.MAV_CMD_DO_SET_RELAY, instance, 1.0 if closed else 0.0)

    def send_mocap_pose(
        self,
        t_s: float,
        p_G: np.ndarray,
        euler: np.ndarray,
        v_G: np.ndarray | None = None,
    ) -> None:
        """Forward a motion-capture pose to the EKF as ODOMETRY or VISION_POSITION_ESTIMATE.

        Parameters
        ----------
        t_s
            Capture time (s, any monotonic clock; sent in microseconds).
        p_G : ndarray, shape (3,)
            Position in G, NED (m).
        euler : ndarray, shape (3,)
            ZYX Euler angles (yaw, pitch, roll) of V in G (rad).
        v_G : ndarray, shape (3,), optional
            Velocity in G, NED (m/s); ODOMETRY only (NaN when not given).
        """
        usec = int(t_s * US_PER_S)
        yaw, pitch, roll = (float(x) for x in euler)
        x, y, z = (float(c) for c in p_G)
        if self.config.mocap_message is MocapMessage.VISION_POSITION_ESTIMATE:
            self._send(
                mavlink2.MAVLink_vision_position_estimate_message(
                    usec, x, y, z, roll, pitch, yaw, [math.nan] * 21, 0
                )
            )
            return
        q = [float(c) for c in quat_from_euler_zyx(yaw, pitch, roll)]
        v = [math.nan] * 3 if v_G is None else [float(c) for c in v_G]
        self._send(
            mavlink2.MAVLink_odometry_message(
                usec,
                mavlink2.MAV_FRAME_LOCAL_FRD,
                mavlink2.MAV_FRAME_BODY_FRD,
                x,
                y,
                z,
                q,
                *v,
                math.nan,
                math.nan,
                math.nan,
                [math.nan] * 21,
                [math.nan] * 21,
                0,
                mavlink2.MAV_ESTIMATOR_TYPE_VISION,
                0,
            )
        )

    # ------------------------------------------------------------------ Autopilot
    def _vehicle_now(self, now: float) -> float:
        t = self._tel
        if self.link_lost and now - t.last_msg_wall > self.config.link_timeout_s:
            base = max(t.vehicle_t, self._clock_floor)
            return base + (now - max(t.last_msg_wall, self._loss_wall)) * self._rate()
        return max(t.vehicle_t, self._clock_floor)

    def time_s(self) -> float:
        """Vehicle clock (s): the newest time_boot_ms, extrapolated while the link is down."""
        with self._lock:
            return self._vehicle_now(time.monotonic())

    def wait_until(self, t_s: float) -> None:
        """Block until the vehicle clock reaches ``t_s`` (s)."""
        with self._lock:
            while True:
                now = time.monotonic()
                v = self._vehicle_now(now)
                if v >= t_s:
                    return
                self._lock.wait(min((t_s - v) / self._rate(), self.config.link_timeout_s))

    def state(self) -> VehicleState:
        """Latest telemetry as a :class:`VehicleState` (the vehicle's estimate).

        Modes outside :class:`FlightMode` (ALT_HOLD, AUTO, ...) are reported as STABILIZE, a
        pilot-controlled mode, so the executive treats them as "not GUIDED".
        """
        with self._lock:
            t = self._tel
            now = time.monotonic()
            fresh = now - t.last_pos_wall <= self.config.link_timeout_s
            ekf_ok = t.ekf_flags is None or (t.ekf_flags & _EKF_POSITION_OK) == _EKF_POSITION_OK
            landed = t.landed_state in (
                mavlink2.MAV_LANDED_STATE_ON_GROUND,
                mavlink2.MAV_LANDED_STATE_UNDEFINED,
            )
            return VehicleState(
                t=t.pos_t,
                p_G=t.p_G.copy(),
                v_G=t.v_G.copy(),
                euler=t.euler.copy(),
                omega_V=t.omega_V.copy(),
                armed=t.armed,
                landed=landed,
                position_healthy=bool(fresh and ekf_ok and not self.link_lost),
                battery_fraction=t.battery_fraction,
                mode=flight_mode_from_number(t.custom_mode) or FlightMode.STABILIZE,
            )

    @property
    def custom_mode(self) -> int:
        """The vehicle's raw custom_mode number from its last HEARTBEAT."""
        with self._lock:
            return self._tel.custom_mode

    def arm(self) -> bool:
        """Arm (MAV_CMD_COMPONENT_ARM_DISARM); True once the HEARTBEAT shows armed."""
        result = self.command(mavlink2.MAV_CMD_COMPONENT_ARM_DISARM, 1.0)
        if result != mavlink2.MAV_RESULT_ACCEPTED:
            return False
        deadline = time.monotonic() + self.config.arm_confirm_timeout_s
        with self._lock:
            while not self._tel.armed:
                left = deadline - time.monotonic()
                if left <= 0:
                    return False
                self._lock.wait(left)
        return True

    def disarm(self) -> None:
        """Disarm (MAV_CMD_COMPONENT_ARM_DISARM, param1 = 0)."""
        self.command(mavlink2.MAV_CMD_COMPONENT_ARM_DISARM, 0.0)

    def set_mode(self, mode: FlightMode) -> bool:
        """MAV_CMD_DO_SET_MODE with the custom mode number; True when accepted."""
        result = self.command(
            mavlink2.MAV_CMD_DO_SET_MODE,
            mavlink2.MAV_MODE_FLAG_CUSTOM_MODE_ENABLED,
            mode.ardupilot_number,
        )
        return result == mavlink2.MAV_RESULT_ACCEPTED

    def takeoff(self, altitude_m: float) -> bool:
        """MAV_CMD_NAV_TAKEOFF to ``altitude_m`` above home (m); True when accepted."""
        result = self.command(mavlink2.MAV_CMD_NAV_TAKEOFF, 0, 0, 0, 0, 0, 0, altitude_m)
        return result == mavlink2.MAV_RESULT_ACCEPTED

    def send_setpoint(self, sp: Setpoint) -> None:
        """Queue a GUIDED target; sent when the ``setpoint_hz`` slot is due (vehicle clock).

        time_boot_ms of the message is the vehicle time the target is for (the executive's
        tick), so a vehicle can advance it by ``v dt + a dt^2 / 2`` from that instant.
        """
        t = self.time_s()
        if t - self._last_sp_t < 1.0 / self.config.setpoint_hz - 0.5 / MS_PER_S:
            return
        self._last_sp_t = t
        p, v, a = (np.asarray(x, float) for x in (sp.p_G, sp.v_G, sp.a_G))
        self._send(
            mavlink2.MAVLink_set_position_target_local_ned_message(
                round(t * MS_PER_S),
                self.target_system or 0,
                self.target_component,
                mavlink2.MAV_FRAME_LOCAL_NED,
                POS_VEL_ACC_YAW_MASK,
                *(float(x) for x in p),
                *(float(x) for x in v),
                *(float(x) for x in a),
                float(sp.yaw),
                0.0,
            )
        )
