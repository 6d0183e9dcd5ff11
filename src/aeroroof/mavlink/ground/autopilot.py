"""The executive's :class:`~aeroroof.interfaces.Autopilot` over MAVLink (ArduPilot GUIDED).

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

The parts live beside this module: the transport, receive thread, HEARTBEAT and link-loss
latch in :mod:`~aeroroof.mavlink.ground.connection`, telemetry decoding in
:mod:`~aeroroof.mavlink.ground.telemetry`, the clock in :mod:`~aeroroof.mavlink.ground.clock` and
the outgoing messages and ACK waits in :mod:`~aeroroof.mavlink.ground.commands`.
"""

from __future__ import annotations

import math
import threading
import time
from collections.abc import Callable
from pathlib import Path
from types import TracebackType

import numpy as np

from aeroroof.config.loader import ConfigError
from aeroroof.flight.events import LinkEvent, LinkEventKind
from aeroroof.interfaces import FlightMode, Setpoint, VehicleState
from aeroroof.mavlink.ground.clock import VehicleClock
from aeroroof.mavlink.ground.commands import (
    CommandAcks,
    attitude_target_message,
    command_long_message,
    mocap_message,
    setpoint_due,
    setpoint_message,
)
from aeroroof.mavlink.ground.config import GcsConfig
from aeroroof.mavlink.ground.connection import GcsLink, LinkLoss
from aeroroof.mavlink.ground.hover import HoverThrottleReader
from aeroroof.mavlink.ground.telemetry import (
    Telemetry,
    decode_telemetry,
    named_value_name,
    stream_rates_hz,
    vehicle_state_from_telemetry,
)
from aeroroof.mavlink.link.ardupilot import mavlink2
from aeroroof.mavlink.link.signing import SigningKey
from aeroroof.mavlink.link.tlog import TlogWriter
from aeroroof.mavlink.link.url import LinkUrl, parse_url
from aeroroof.units import MS_PER_S, US_PER_S
from aeroroof.vehicle_script.protocol import NAIL_MSG_ID

NAMED_VALUE_TYPES = (
    mavlink2.MAVLink_named_value_int_message,
    mavlink2.MAVLink_named_value_float_message,
)
"""The nailer's reports arrive as NAMED_VALUE_FLOAT (``gcs:send_named_float``); INT is read too."""

# LinkEvent (flight.events, the one link-event type of the run record) is re-exported here.
__all__ = ["LinkEvent", "MavlinkAutopilot"]


class MavlinkAutopilot:
    """ArduPilot Copter in GUIDED mode behind a MAVLink link (implements ``Autopilot``).

    Parameters
    ----------
    url
        Connection URL (see :mod:`aeroroof.mavlink.link.url`), e.g. ``udpout:127.0.0.1:14550``.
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
        self.tlog = TlogWriter(tlog_path) if tlog_path is not None else None
        # The lambdas look _handle and _watch_link up at call time (tests wrap _handle).
        self._link = GcsLink(
            self.url,
            self.config,
            signing_key,
            self.tlog,
            lambda msg: self._handle(msg),
            lambda now: self._watch_link(now),
            lambda: self._clock.vehicle_t,
        )
        self._lock = threading.Condition()
        self._tel = Telemetry()
        self._clock = VehicleClock()
        self._acks = CommandAcks(self._lock)
        self._named: dict[str, tuple[float, float]] = {}
        self._named_listeners: list[Callable[[str, float, float], None]] = []
        self._message_listeners: list[Callable[[mavlink2.MAVLink_message], None]] = []
        self._loss_handlers: list[Callable[[], None]] = []
        self.events: list[LinkEvent] = []
        self.target_system = self.config.target_system
        self.target_component = mavlink2.MAV_COMP_ID_AUTOPILOT1
        self._connected = False
        self._loss = LinkLoss()
        self._last_sp_t = -math.inf
        self._hover = HoverThrottleReader(
            self._send,
            lambda: (self.target_system or 0, self.target_component),
            self.config.command_timeout_s,
            self.config.command_retries,
        )
        self._message_listeners.append(self._hover.on_message)

    # ------------------------------------------------------------------ connection
    def connect(self) -> MavlinkAutopilot:
        """Open the link, wait for the vehicle and its first position, request streams.

        Raises
        ------
        ConfigError
            The link cannot be opened or no vehicle answered within ``connect_timeout_s``.
        """
        cfg = self.config
        self._link.open()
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
        self._event(LinkEventKind.CONNECTED, f"system {self.target_system} over {self.url}")
        return self

    def _request_streams(self) -> None:
        if self.target_system is None:
            return
        for msg_id, hz in stream_rates_hz(self.config):
            self._command_nowait(mavlink2.MAV_CMD_SET_MESSAGE_INTERVAL, msg_id, US_PER_S / hz)

    def close(self) -> None:
        """Stop the receive thread, close the link and the ``.tlog``."""
        self._link.close()
        if self.tlog is not None:
            self.tlog.close()

    def __enter__(self) -> MavlinkAutopilot:
        """Connect (:meth:`connect`) and return the autopilot for the ``with`` block."""
        return self.connect()

    def __exit__(
        self,
        exc_type: type[BaseException] | None,
        exc: BaseException | None,
        tb: TracebackType | None,
    ) -> None:
        """Close the link and the ``.tlog`` on leaving the block (also by an exception)."""
        self.close()

    @property
    def link_lost(self) -> bool:
        """A link loss was detected (latched for the rest of the connection)."""
        return self._loss.lost

    def on_link_lost(self, handler: Callable[[], None]) -> None:
        """Run ``handler()`` (from the receive thread) the moment a link loss is detected."""
        self._loss_handlers.append(handler)

    def on_named_value(self, listener: Callable[[str, float, float], None]) -> None:
        """Call ``listener(name, vehicle_t_s, value)`` for every NAMED_VALUE_INT or _FLOAT."""
        self._named_listeners.append(listener)

    def on_message(self, listener: Callable[[mavlink2.MAVLink_message], None]) -> None:
        """Call ``listener(msg)`` (from the receive thread) for every message of the vehicle.

        For clients of messages the autopilot does not decode itself (PARAM_VALUE, TIMESYNC).
        """
        self._message_listeners.append(listener)

    def send(self, msg: mavlink2.MAVLink_message) -> None:
        """Send any message to the vehicle (dropped while no peer is bound)."""
        self._send(msg)

    def named_value(self, name: str) -> tuple[float, float] | None:
        """Latest (vehicle time (s), value) of a NAMED_VALUE_INT or _FLOAT (None: never seen).

        What ``gcs:send_named_float`` sends is a NAMED_VALUE_FLOAT.
        """
        with self._lock:
            return self._named.get(name)

    # ------------------------------------------------------------------ receive thread
    def _handle(self, msg: mavlink2.MAVLink_message) -> None:
        # Dispatch on the dialect's message classes (what the channel decodes into; each
        # declares its fields), not on get_type() strings, so every field read is typed.
        src = msg.get_srcSystem()
        if isinstance(msg, mavlink2.MAVLink_heartbeat_message):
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
                self._clock.observe(now, boot_ms / MS_PER_S, self.config.rate_window_s)
            decode_telemetry(t, msg, now)
            if isinstance(msg, mavlink2.MAVLink_command_ack_message):
                self._acks.record(int(msg.command), int(msg.result))
            elif isinstance(msg, NAMED_VALUE_TYPES):
                self._named[named_value_name(msg)] = (msg.time_boot_ms / MS_PER_S, float(msg.value))
            self._lock.notify_all()
        for message_listener in self._message_listeners:
            message_listener(msg)
        if isinstance(msg, NAMED_VALUE_TYPES):
            name = named_value_name(msg)
            for listener in self._named_listeners:
                listener(name, msg.time_boot_ms / MS_PER_S, float(msg.value))
        elif isinstance(msg, mavlink2.MAVLink_statustext_message):
            self._event(LinkEventKind.STATUSTEXT, str(msg.text).rstrip("\x00"))

    def _watch_link(self, now: float) -> None:
        if not self._connected:
            return
        t, cfg, loss = self._tel, self.config, self._loss
        silent = max(now - t.last_hb_wall, now - t.last_pos_wall)
        if not loss.lost and silent > cfg.link_timeout_s:
            with self._lock:
                loss.latch(now)
                self._clock.floor = self._vehicle_now(now)
                self._lock.notify_all()
            self._event(LinkEventKind.LINK_LOST, f"no HEARTBEAT/position for {silent:.3f} s")
            for handler in self._loss_handlers:
                handler()
            self._set_mode_nowait(FlightMode.BRAKE)
            loss.last_command_wall = now
            return
        # Keep trying: BRAKE until brake_s has passed, then the configured action.
        due = loss.command_due(now, cfg)
        if due is None:
            return
        mode, first = due
        if first:
            self._event(LinkEventKind.COMMAND, f"link loss: {mode.value}")
        self._set_mode_nowait(mode)

    def _event(self, kind: LinkEventKind, detail: str) -> None:
        self.events.append(LinkEvent(time.monotonic(), self.time_s(), kind, detail))

    # ------------------------------------------------------------------ sending
    def _send(self, msg: mavlink2.MAVLink_message) -> None:
        self._link.send(msg)

    def _command_nowait(self, command: int, *params: float, confirmation: int = 0) -> None:
        self._send(
            command_long_message(
                self.target_system or 0,
                self.target_component,
                command,
                *params,
                confirmation=confirmation,
            )
        )

    def _set_mode_nowait(self, mode: FlightMode) -> None:
        self._command_nowait(
            mavlink2.MAV_CMD_DO_SET_MODE,
            mavlink2.MAV_MODE_FLAG_CUSTOM_MODE_ENABLED,
            mode.ardupilot_number,
        )

    def command(self, command: int, *params: float) -> int | None:
        """Send COMMAND_LONG and wait for its ACK (retrying); the MAV_RESULT or None."""
        cfg = self.config
        for attempt in range(cfg.command_retries):
            self._acks.clear(command)
            self._command_nowait(command, *params, confirmation=attempt)
            result = self._acks.wait(command, cfg.command_timeout_s)
            if result is not None:
                self._event(LinkEventKind.COMMAND, f"{command} -> {result}")
                return result
        self._event(LinkEventKind.COMMAND, f"{command}: no COMMAND_ACK")
        return None

    def set_relay(self, instance: int, closed: bool) -> None:
        """MAV_CMD_DO_SET_RELAY without waiting for the ACK (the executive must not block).

        Not for the nailgun: its relay belongs to the vehicle script (:meth:`send_script_message`).
        """
        self._command_nowait(mavlink2.MAV_CMD_DO_SET_RELAY, instance, 1.0 if closed else 0.0)

    def send_script_message(self, seq: int, request: int, nail: int) -> None:
        """MAV_CMD_DO_SEND_SCRIPT_MESSAGE to the nail interlock script, without waiting.

        Parameters
        ----------
        seq : int
            Sequence number (param2; the script ignores one not above the last it accepted).
        request : int
            :class:`~aeroroof.vehicle_script.protocol.NailRequest` (param3).
        nail : int
            Nail number (param4).
        """
        self._command_nowait(
            mavlink2.MAV_CMD_DO_SEND_SCRIPT_MESSAGE, NAIL_MSG_ID, float(seq), request, nail
        )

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
        self._send(mocap_message(self.config.mocap_message, t_s, p_G, euler, v_G))

    # ------------------------------------------------------------------ Autopilot
    def _vehicle_now(self, now: float) -> float:
        t, loss = self._tel, self._loss
        if loss.lost and now - t.last_msg_wall > self.config.link_timeout_s:
            return self._clock.extrapolated(now, max(t.last_msg_wall, loss.since_wall))
        return self._clock.latest()

    def clock_rate(self) -> tuple[float, bool]:
        """Return the vehicle clock's rate against the wall clock and whether it is measured.

        Returns
        -------
        rate : float
            Vehicle seconds per wall second (> 1 for a simulator running faster than real
            time); 1.0 until it is measured.
        known : bool
            Enough time_boot_ms arrivals span the rate window for ``rate`` to be measured.
        """
        with self._lock:
            return self._clock.rate(), self._clock.rate_known()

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
                self._lock.wait(min((t_s - v) / self._clock.rate(), self.config.link_timeout_s))

    def state(self) -> VehicleState:
        """Latest telemetry as a :class:`VehicleState` (the vehicle's estimate).

        Modes outside :class:`FlightMode` (ALT_HOLD, AUTO, ...) are reported as STABILIZE, a
        pilot-controlled mode, so the executive treats them as "not GUIDED".
        """
        with self._lock:
            return vehicle_state_from_telemetry(
                self._tel, time.monotonic(), self.config.link_timeout_s, self.link_lost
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

    def hover_throttle(self) -> float:
        """Return the vehicle's learned hover throttle, MOT_THST_HOVER (0..1), read now.

        Raises
        ------
        ValueError
            The vehicle does not report it (see :class:`HoverThrottleReader`).
        """
        return self._hover.read()

    def send_setpoint(self, sp: Setpoint) -> None:
        """Queue a GUIDED target; sent when the ``setpoint_hz`` slot is due (vehicle clock).

        A setpoint with an ``attitude`` goes as SET_ATTITUDE_TARGET (attitude and thrust),
        any other as SET_POSITION_TARGET_LOCAL_NED, in the same slots. time_boot_ms of the
        message is the vehicle time the target is for (the executive's tick), so a vehicle
        can advance a position target by ``v dt + a dt^2 / 2`` from that instant.
        """
        t = self.time_s()
        if not setpoint_due(t, self._last_sp_t, self.config.setpoint_hz):
            return
        self._last_sp_t = t
        system, component = self.target_system or 0, self.target_component
        if sp.attitude is not None:
            self._send(attitude_target_message(t, system, component, sp.attitude))
        else:
            self._send(setpoint_message(t, system, component, sp))
