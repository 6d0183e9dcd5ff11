"""MAVLink connection URLs, in pymavlink's spellings.

The kinds are ``udpin:HOST:PORT``, ``udpout:HOST:PORT``, ``tcp:HOST:PORT``,
``tcpin:HOST:PORT`` and ``serial:DEVICE[:BAUD]``.

``udp:`` is an alias of ``udpin:`` (listen, answer whoever sends), as in pymavlink and MAVProxy;
a bare device path (``/dev/ttyACM0[:BAUD]``) is a serial port. Bad URLs raise
:class:`aeroroof.config.loader.ConfigError` naming what was given and what is allowed.
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import Enum

from aeroroof.config.loader import ConfigError

__all__ = ["DEFAULT_BAUD", "LinkKind", "LinkUrl", "parse_url"]

DEFAULT_BAUD = 115200
"""Serial baud rate when the URL gives none (bit/s)."""
_MAX_PORT = 65535
_MAX_BAUD = 12_000_000


class LinkKind(str, Enum):
    """Transport and direction of a MAVLink link."""

    UDPIN = "udpin"
    """Bind HOST:PORT and answer the peers that send to it."""
    UDPOUT = "udpout"
    """Send to HOST:PORT from an ephemeral port."""
    TCP = "tcp"
    """Connect to a TCP server at HOST:PORT."""
    TCPIN = "tcpin"
    """Listen for TCP clients on HOST:PORT."""
    SERIAL = "serial"
    """A serial device at a baud rate."""


_ALIASES = {"udp": LinkKind.UDPIN}


@dataclass(frozen=True)
class LinkUrl:
    """A parsed connection URL.

    Attributes
    ----------
    kind : LinkKind
        Transport and direction.
    host : str
        Host name or address (network links) or device path (serial).
    port : int
        UDP/TCP port, or the baud rate (bit/s) of a serial link.
    """

    kind: LinkKind
    host: str
    port: int

    def __str__(self) -> str:
        """Spell the URL as ``KIND:HOST:PORT`` (the baud rate as PORT for serial)."""
        return f"{self.kind.value}:{self.host}:{self.port}"

    @property
    def pymavlink(self) -> str:
        """The same link as :func:`pymavlink.mavutil.mavlink_connection` spells it."""
        if self.kind is LinkKind.SERIAL:
            return self.host
        return str(self)

    @property
    def address(self) -> tuple[str, int]:
        """(host, port) of a network link."""
        return (self.host, self.port)


def _number(text: str, url: str, what: str, lo: int, hi: int) -> int:
    try:
        value = int(text)
    except ValueError:
        raise ConfigError(f"MAVLink URL {url!r}: {what} {text!r} is not an integer") from None
    if not lo <= value <= hi:
        raise ConfigError(f"MAVLink URL {url!r}: {what} {value} must be in {lo}..{hi}")
    return value


def parse_url(url: str) -> LinkUrl:
    """Parse a connection URL (see the module docstring).

    Raises
    ------
    ConfigError
        Unknown scheme, missing host or port, non-numeric or out-of-range port or baud.
    """
    text = url.strip()
    allowed = "udpin:HOST:PORT, udpout:HOST:PORT, udp:HOST:PORT, tcp:HOST:PORT, " + (
        "tcpin:HOST:PORT or serial:DEVICE[:BAUD]"
    )
    if text.startswith("/"):
        text = "serial:" + text
    scheme, sep, rest = text.partition(":")
    if not sep:
        raise ConfigError(f"MAVLink URL {url!r}: expected {allowed}")
    scheme = scheme.lower()
    if scheme in _ALIASES:
        kind = _ALIASES[scheme]
    else:
        try:
            kind = LinkKind(scheme)
        except ValueError:
            raise ConfigError(
                f"MAVLink URL {url!r}: unknown scheme {scheme!r}; expected {allowed}"
            ) from None
    if kind is LinkKind.SERIAL:
        device, _, baud = rest.partition(":")
        if not device:
            raise ConfigError(f"MAVLink URL {url!r}: serial needs a device path")
        rate = _number(baud, url, "baud rate", 1, _MAX_BAUD) if baud else DEFAULT_BAUD
        return LinkUrl(kind, device, rate)
    host, sep, port = rest.rpartition(":")
    if not sep or not port:
        raise ConfigError(f"MAVLink URL {url!r}: {kind.value} needs HOST:PORT; expected {allowed}")
    if not host:
        if kind in (LinkKind.UDPIN, LinkKind.TCPIN):
            host = "0.0.0.0"
        else:
            raise ConfigError(f"MAVLink URL {url!r}: {kind.value} needs a host")
    # Port 0 asks a listener for an ephemeral port (tests); a sender needs a real one.
    lo = 0 if kind in (LinkKind.UDPIN, LinkKind.TCPIN) else 1
    return LinkUrl(kind, host, _number(port, url, "port", lo, _MAX_PORT))
