"""The GCS end of the link: transport, receive thread, our HEARTBEAT, link events and loss.

:class:`GcsLink` opens the transport, binds the vehicle's peer (the first to speak on a
``udpin`` listener), feeds its bytes through a :class:`~aeroroof.mavlink.link.channel.Channel` on a
receive thread and sends our HEARTBEAT at ``heartbeat_hz``. What the messages mean is the
autopilot's business; the link only hands them over.

Link loss is declared when no HEARTBEAT or no LOCAL_POSITION_NED arrived for
``link_timeout_s`` of wall time. :class:`LinkLoss` latches it and decides which mode command is
due: BRAKE at once and then every heartbeat period, and once ``brake_s`` has passed the
configured action (RTL or LAND), repeated while the link is down, since any one command may be
lost on a failing link.
"""

from __future__ import annotations

import math
import threading
import time
from collections.abc import Callable
from dataclasses import dataclass

from aeroroof.interfaces import FlightMode
from aeroroof.mavlink.ground.config import GcsConfig, LinkLossAction
from aeroroof.mavlink.link.ardupilot import mavlink2
from aeroroof.mavlink.link.channel import Channel
from aeroroof.mavlink.link.signing import SigningKey
from aeroroof.mavlink.link.tlog import TlogWriter
from aeroroof.mavlink.link.transport import PeerKey, Transport, UdpTransport, open_transport
from aeroroof.mavlink.link.url import LinkKind, LinkUrl

__all__ = ["GcsLink", "LinkLoss", "heartbeat_message"]

_RECV_POLL_S = 0.005
"""How long one receive poll waits (s): bounds the heartbeat and link-watch latency."""
_MAVLINK_VERSION = 3
"""HEARTBEAT.mavlink_version (the protocol revision every MAVLink 1/2 sender reports)."""


def heartbeat_message() -> mavlink2.MAVLink_message:
    """Our HEARTBEAT as an active GCS (ArduPilot's GCS failsafe counts these)."""
    return mavlink2.MAVLink_heartbeat_message(
        mavlink2.MAV_TYPE_GCS,
        mavlink2.MAV_AUTOPILOT_INVALID,
        0,
        0,
        mavlink2.MAV_STATE_ACTIVE,
        _MAVLINK_VERSION,
    )


class GcsLink:
    """Transport, peer, channel and receive thread of the GCS end of one link.

    Parameters
    ----------
    url
        Where the vehicle is.
    config
        Link parameters (ids, signing policy, timeouts, ``heartbeat_hz``).
    signing_key
        MAVLink2 signing key for outgoing packets (None: unsigned).
    tlog
        Where the channel records the link (None: no record).
    on_message
        Called from the receive thread with every message from the bound peer.
    on_poll
        Called from the receive thread after every receive poll with ``time.monotonic()`` (s).
    vehicle_time
        The newest vehicle time (s), for the heartbeat schedule.
    """

    def __init__(
        self,
        url: LinkUrl,
        config: GcsConfig,
        signing_key: SigningKey | None,
        tlog: TlogWriter | None,
        on_message: Callable[[mavlink2.MAVLink_message], None],
        on_poll: Callable[[float], None],
        vehicle_time: Callable[[], float],
    ) -> None:
        self.url = url
        self.config = config
        self._key = signing_key
        self._tlog = tlog
        self._on_message = on_message
        self._on_poll = on_poll
        self._vehicle_time = vehicle_time
        self._transport: Transport | None = None
        self._channel: Channel | None = None
        self._peer: PeerKey | None = None
        self._send_lock = threading.Lock()
        self._stop = threading.Event()
        self._thread: threading.Thread | None = None

    def open(self) -> None:
        """Open the transport and start the receive thread (ConfigError: cannot open)."""
        self._transport = open_transport(self.url, self.config.connect_timeout_s)
        if self.url.kind is not LinkKind.UDPIN:
            self._bind_peer(self._transport.peers()[0])
        self._thread = threading.Thread(target=self._run, name="mavlink-gcs", daemon=True)
        self._thread.start()

    def close(self) -> None:
        """Stop the receive thread and close the transport."""
        self._stop.set()
        if self._thread is not None and self._thread is not threading.current_thread():
            self._thread.join(timeout=2.0)
        if self._transport is not None:
            self._transport.close()

    def send(self, msg: mavlink2.MAVLink_message) -> None:
        """Send ``msg`` to the vehicle (dropped while no peer is bound)."""
        if self._channel is None:
            return
        with self._send_lock:
            self._channel.send(msg)

    def rebind_as(self, system_id: int) -> None:
        """Send as ``system_id`` from now on (e.g. a companion taking its vehicle's id)."""
        self.config = self.config.model_copy(update={"system_id": int(system_id)})
        with self._send_lock:
            if self._peer is not None:
                self._bind_peer(self._peer)

    def _bind_peer(self, peer: PeerKey) -> None:
        assert self._transport is not None
        transport = self._transport
        self._peer = peer
        self._channel = Channel(
            lambda b: transport.send(b, peer),
            self.config.system_id,
            self.config.component_id,
            self._tlog,
            self._key,
            require_signed=self.config.require_signed,
            datagram=isinstance(transport, UdpTransport),
        )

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
                    self._on_message(msg)
            now = time.monotonic()
            # heartbeat_hz on whichever clock is faster: a vehicle at N x real time counts
            # its GCS failsafe on its own clock.
            vehicle_t = self._vehicle_time()
            due = now - last_hb_wall >= period or vehicle_t - last_hb_vehicle >= period
            if due and self._channel is not None:
                self.send(heartbeat_message())
                last_hb_wall, last_hb_vehicle = now, vehicle_t
            self._on_poll(now)


@dataclass
class LinkLoss:
    """The latched link loss and the mode commands that follow it (wall clock).

    Attributes
    ----------
    lost : bool
        A loss was detected (latched: it stays set when messages come back).
    since_wall : float
        ``time.monotonic()`` when the loss was detected (s; inf before).
    action_sent : bool
        The configured action (RTL or LAND) has been commanded at least once.
    last_command_wall : float
        ``time.monotonic()`` of the last mode command (s).
    """

    lost: bool = False
    since_wall: float = math.inf
    action_sent: bool = False
    last_command_wall: float = -math.inf

    def latch(self, now: float) -> None:
        """Declare the link lost at wall time ``now`` (s)."""
        self.lost = True
        self.since_wall = now

    def command_due(self, now: float, cfg: GcsConfig) -> tuple[FlightMode, bool] | None:
        """Return the mode to command at wall time ``now`` (s) while lost, and mark it sent.

        Returns
        -------
        tuple of (FlightMode, bool) or None
            The mode, and whether this is the first command of the configured action; None
            when nothing is due (or the link is not lost).
        """
        if not self.lost:
            return None
        if not (
            now - self.last_command_wall >= 1.0 / cfg.heartbeat_hz
            or (not self.action_sent and now - self.since_wall >= cfg.brake_s)
        ):
            return None
        mode, first = FlightMode.BRAKE, False
        if now - self.since_wall >= cfg.brake_s:
            mode = FlightMode.RTL if cfg.link_loss_action is LinkLossAction.RTL else FlightMode.LAND
            first = not self.action_sent
            self.action_sent = True
        self.last_command_wall = now
        return mode, first
