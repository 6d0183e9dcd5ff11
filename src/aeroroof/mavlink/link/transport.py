"""Byte transports for MAVLink links: UDP (listen or send), TCP (client or server), serial.

A transport moves datagrams or stream chunks between us and one or more peers; it knows
nothing about MAVLink. Each peer has a :class:`PeerKey` so the layer above keeps one MAVLink
parser, signing state and ``.tlog`` per peer. We do not use pymavlink's ``mavutil`` here: it
switches MAVLink versions through module-level state, which would drop a link's signing setup.
"""

from __future__ import annotations

import selectors
import socket
import time
from typing import Any, Protocol

from aeroroof.config.loader import ConfigError
from aeroroof.mavlink.link.url import LinkKind, LinkUrl

__all__ = ["PeerKey", "Transport", "open_transport"]

PeerKey = str
"""Names a peer of a transport: ``"udp:HOST:PORT"``, ``"tcp:N"`` or ``"serial"``."""

_UDP_MAX_BYTES = 65535
_STREAM_CHUNK_BYTES = 4096
_TCP_CONNECT_RETRY_S = 0.1
_LISTEN_BACKLOG = 8


class Transport(Protocol):
    """Moves bytes between us and peers."""

    def recv(self, timeout_s: float) -> list[tuple[PeerKey, bytes]]:
        """Bytes that arrived within ``timeout_s`` (s, wall), by peer; empty on timeout."""
        ...

    def send(self, data: bytes, peer: PeerKey) -> None:
        """Send to one peer (silently dropped when the peer is gone)."""
        ...

    def peers(self) -> list[PeerKey]:
        """Peers we can send to now."""
        ...

    def close(self) -> None:
        """Release the socket or device."""
        ...


def _udp_key(addr: tuple[Any, ...]) -> PeerKey:
    return f"udp:{addr[0]}:{addr[1]}"


class UdpTransport:
    """UDP: ``udpin`` binds HOST:PORT and answers senders; ``udpout`` sends to HOST:PORT.

    A ``udpout`` link also accepts datagrams from any address that answers it (the vehicle
    answers from its bound port).
    """

    def __init__(self, url: LinkUrl) -> None:
        self.url = url
        self._sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self._addrs: dict[PeerKey, tuple[str, int]] = {}
        try:
            if url.kind is LinkKind.UDPIN:
                self._sock.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
                self._sock.bind(url.address)
            else:
                target = (socket.gethostbyname(url.host), url.port)
                self._sock.bind(("", 0))
                self._addrs[_udp_key(target)] = target
        except OSError as err:
            self._sock.close()
            raise ConfigError(f"MAVLink URL {url}: cannot open UDP socket: {err}") from None
        self._sock.setblocking(False)
        self._sel = selectors.DefaultSelector()
        self._sel.register(self._sock, selectors.EVENT_READ)

    @property
    def local_address(self) -> tuple[str, int]:
        """(host, port) we are bound to; for ``udpin:HOST:0`` this gives the chosen port."""
        host, port = self._sock.getsockname()[:2]
        return (host, port)

    def recv(self, timeout_s: float) -> list[tuple[PeerKey, bytes]]:
        out: list[tuple[PeerKey, bytes]] = []
        if not self._sel.select(max(timeout_s, 0.0)):
            return out
        while True:
            try:
                data, addr = self._sock.recvfrom(_UDP_MAX_BYTES)
            except (BlockingIOError, InterruptedError):
                break
            except ConnectionError:
                continue  # ICMP port unreachable from a peer that went away
            key = _udp_key(addr)
            self._addrs.setdefault(key, (addr[0], addr[1]))
            out.append((key, data))
        return out

    def send(self, data: bytes, peer: PeerKey) -> None:
        addr = self._addrs.get(peer)
        if addr is None:
            return
        try:
            self._sock.sendto(data, addr)
        except OSError:
            return  # a full buffer or an unreachable peer: UDP may drop

    def peers(self) -> list[PeerKey]:
        return list(self._addrs)

    def forget(self, peer: PeerKey) -> None:
        """Stop sending to a peer (it re-appears when it sends again)."""
        if self.url.kind is LinkKind.UDPIN:
            self._addrs.pop(peer, None)

    def close(self) -> None:
        self._sel.close()
        self._sock.close()


class TcpTransport:
    """TCP: ``tcp`` connects to a server, ``tcpin`` listens and serves any number of clients.

    A ``tcp`` link retries the connection until ``connect_timeout_s`` (s, wall) has passed.
    """

    def __init__(self, url: LinkUrl, connect_timeout_s: float = 10.0) -> None:
        self.url = url
        self._sel = selectors.DefaultSelector()
        self._conns: dict[PeerKey, socket.socket] = {}
        self._count = 0
        self._listener: socket.socket | None = None
        if url.kind is LinkKind.TCPIN:
            s = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
            s.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
            try:
                s.bind(url.address)
            except OSError as err:
                s.close()
                raise ConfigError(f"MAVLink URL {url}: cannot listen: {err}") from None
            s.listen(_LISTEN_BACKLOG)
            s.setblocking(False)
            self._listener = s
            self._sel.register(s, selectors.EVENT_READ, "listen")
        else:
            deadline = time.monotonic() + connect_timeout_s
            while True:
                try:
                    c = socket.create_connection(url.address, timeout=connect_timeout_s)
                    break
                except OSError as err:
                    if time.monotonic() > deadline:
                        raise ConfigError(f"MAVLink URL {url}: cannot connect: {err}") from None
                    time.sleep(_TCP_CONNECT_RETRY_S)
            self._add(c)

    @property
    def local_address(self) -> tuple[str, int]:
        """(host, port) of the listening socket (``tcpin``)."""
        sock = self._listener or next(iter(self._conns.values()))
        host, port = sock.getsockname()[:2]
        return (host, port)

    def _add(self, c: socket.socket) -> None:
        c.setblocking(False)
        c.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
        key = f"tcp:{self._count}"
        self._count += 1
        self._conns[key] = c
        self._sel.register(c, selectors.EVENT_READ, key)

    def _drop(self, key: PeerKey) -> None:
        c = self._conns.pop(key, None)
        if c is not None:
            self._sel.unregister(c)
            c.close()

    def recv(self, timeout_s: float) -> list[tuple[PeerKey, bytes]]:
        out: list[tuple[PeerKey, bytes]] = []
        for sk, _ in self._sel.select(max(timeout_s, 0.0)):
            if sk.data == "listen":
                assert self._listener is not None
                try:
                    c, _ = self._listener.accept()
                except BlockingIOError:
                    continue
                self._add(c)
                continue
            key = sk.data
            try:
                data = self._conns[key].recv(_STREAM_CHUNK_BYTES)
            except (BlockingIOError, InterruptedError):
                continue
            except OSError:
                data = b""
            if not data:
                self._drop(key)
                continue
            out.append((key, data))
        return out

    def send(self, data: bytes, peer: PeerKey) -> None:
        c = self._conns.get(peer)
        if c is None:
            return
        try:
            c.sendall(data)
        except BlockingIOError:
            return  # the client does not read: drop telemetry rather than block the vehicle
        except OSError:
            self._drop(peer)

    def peers(self) -> list[PeerKey]:
        return list(self._conns)

    def close(self) -> None:
        for key in list(self._conns):
            self._drop(key)
        if self._listener is not None:
            self._listener.close()
        self._sel.close()


class SerialTransport:
    """A serial port (needs pyserial, installed with MAVProxy)."""

    PEER: PeerKey = "serial"

    def __init__(self, url: LinkUrl) -> None:
        try:
            import serial  # type: ignore[import-untyped]
        except ImportError:
            raise ConfigError(
                f"MAVLink URL {url}: serial links need pyserial (pip install pyserial)"
            ) from None
        try:
            self._port = serial.Serial(url.host, url.port, timeout=0)
        except (OSError, ValueError) as err:
            raise ConfigError(f"MAVLink URL {url}: cannot open serial port: {err}") from None
        self._sel = selectors.DefaultSelector()
        self._sel.register(self._port.fileno(), selectors.EVENT_READ)

    def recv(self, timeout_s: float) -> list[tuple[PeerKey, bytes]]:
        if not self._sel.select(max(timeout_s, 0.0)):
            return []
        data = self._port.read(_STREAM_CHUNK_BYTES)
        return [(self.PEER, bytes(data))] if data else []

    def send(self, data: bytes, peer: PeerKey) -> None:
        self._port.write(data)

    def peers(self) -> list[PeerKey]:
        return [self.PEER]

    def close(self) -> None:
        self._sel.close()
        self._port.close()


def open_transport(url: LinkUrl, connect_timeout_s: float = 10.0) -> Transport:
    """Open the transport for ``url`` (raises ConfigError when it cannot be opened)."""
    if url.kind in (LinkKind.UDPIN, LinkKind.UDPOUT):
        return UdpTransport(url)
    if url.kind in (LinkKind.TCP, LinkKind.TCPIN):
        return TcpTransport(url, connect_timeout_s)
    return SerialTransport(url)
