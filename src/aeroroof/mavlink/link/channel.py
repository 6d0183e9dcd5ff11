"""One MAVLink channel to one peer: parser, packer, MAVLink2 signing and the ``.tlog``.

Malformed bytes, bad CRCs and bad or missing signatures (when signing is required) never
raise: they are counted in :attr:`Channel.rejected` and dropped, so a noisy or hostile peer
cannot stop a link.
"""

from __future__ import annotations

from collections.abc import Callable

from aeroroof.mavlink.link.ardupilot import mavlink2
from aeroroof.mavlink.link.signing import SigningKey, signing_timestamp_now
from aeroroof.mavlink.link.tlog import TlogWriter

__all__ = ["Channel"]

_BAD_DATA = "BAD_DATA"
_UNKNOWN_PREFIX = "UNKNOWN_"
UNSIGNED_ALLOWED_IDS = frozenset(
    {mavlink2.MAVLINK_MSG_ID_RADIO_STATUS, mavlink2.MAVLINK_MSG_ID_RADIO}
)
"""Unsigned messages a signing vehicle still accepts (ArduPilot: the radio's own reports)."""


class _MAVLink(mavlink2.MAVLink):
    """pymavlink's MAVLink with one fix: a failed signature does not move the replay timestamp.

    pymavlink records a stream's timestamp before checking the hash, so a sender with a wrong
    key and a future timestamp could make the real GCS's packets look like replays (a denial
    of service).
    """

    def check_signature(self, msgbuf: bytearray, srcSystem: int, srcComponent: int) -> bool:
        stream = (msgbuf[-13], srcSystem, srcComponent)
        before = self.signing.stream_timestamps.get(stream)
        ok = bool(super().check_signature(msgbuf, srcSystem, srcComponent))
        if not ok:
            if before is None:
                self.signing.stream_timestamps.pop(stream, None)
            else:
                self.signing.stream_timestamps[stream] = before
        return ok


class _Writer:
    """File-like adapter so pymavlink's ``MAVLink.send`` writes to our transport."""

    def __init__(self, send_bytes: Callable[[bytes], None]) -> None:
        self._send = send_bytes

    def write(self, data: bytes) -> None:
        self._send(bytes(data))


class Channel:
    """MAVLink 2 to one peer.

    Parameters
    ----------
    send_bytes
        Writes a packet to the peer.
    system_id, component_id
        Our ids in outgoing packets.
    tlog
        Records every good packet in and every packet out (None: no record).
    key
        Signing key; None for an unsigned link.
    require_signed
        With a key: drop incoming packets that are unsigned or signed with another key
        (except :data:`UNSIGNED_ALLOWED_IDS`). Outgoing packets are signed whenever a key is
        given.
    link_id
        MAVLink2 signing link id of our outgoing packets.
    datagram
        Every :meth:`feed` holds whole packets (UDP): a partial packet left at the end of
        one is noise and is dropped, so it cannot swallow the next datagram's packets.
    """

    def __init__(
        self,
        send_bytes: Callable[[bytes], None],
        system_id: int,
        component_id: int,
        tlog: TlogWriter | None = None,
        key: SigningKey | None = None,
        require_signed: bool = True,
        link_id: int = 0,
        datagram: bool = False,
    ) -> None:
        self.datagram = datagram
        self.mav = _MAVLink(_Writer(send_bytes), system_id, component_id)
        self.mav.robust_parsing = True
        self.tlog = tlog
        self.rejected = 0
        self.received = 0
        self.signed = key is not None
        if key is not None:
            self.mav.signing.secret_key = key.secret
            self.mav.signing.sign_outgoing = True
            self.mav.signing.link_id = link_id
            self.mav.signing.timestamp = signing_timestamp_now()
            self.mav.signing.allow_unsigned_callback = (
                _allow_radio_only if require_signed else _allow_any
            )
        if tlog is not None:
            self.mav.set_send_callback(self._log_sent)

    def _log_sent(self, msg: mavlink2.MAVLink_message) -> None:
        assert self.tlog is not None
        self.tlog.write(msg.get_msgbuf())

    def _reset_parser(self) -> None:
        self.mav.buf = bytearray()
        self.mav.buf_index = 0
        self.mav.expected_length = mavlink2.HEADER_LEN_V1 + 2

    def feed(self, data: bytes) -> list[mavlink2.MAVLink_message]:
        """Parse bytes from the peer; good messages in order (bad ones counted, dropped)."""
        try:
            msgs = self.mav.parse_buffer(data) or []
        except (mavlink2.MAVError, ValueError, IndexError, TypeError):
            # robust_parsing turns most errors into BAD_DATA; anything left is noise too.
            self._reset_parser()
            self.rejected += 1
            return []
        if self.datagram and len(self.mav.buf) > self.mav.buf_index:
            self._reset_parser()
            self.rejected += 1
        good = []
        for m in msgs:
            kind = m.get_type()
            if kind == _BAD_DATA or kind.startswith(_UNKNOWN_PREFIX):
                self.rejected += 1
                continue
            self.received += 1
            if self.tlog is not None:
                self.tlog.write(m.get_msgbuf())
            good.append(m)
        return good

    def send(self, msg: mavlink2.MAVLink_message) -> None:
        """Pack (and sign) a message and send it to the peer."""
        self.mav.send(msg)


def _allow_radio_only(_mav: mavlink2.MAVLink, msg_id: int) -> bool:
    return msg_id in UNSIGNED_ALLOWED_IDS


def _allow_any(_mav: mavlink2.MAVLink, _msg_id: int) -> bool:
    return True
