"""What the vehicle sends each peer, and when: stream intervals and the parameter trickle.

Every peer has its own message intervals (ArduPilot keeps them per link), set by
MAV_CMD_SET_MESSAGE_INTERVAL or REQUEST_DATA_STREAM and scheduled on the vehicle clock; a
PARAM_REQUEST_LIST is answered a few PARAM_VALUEs per tick.

Requests are held to what ArduPilot accepts, since every stream is paid for inside the
lock-step tick: SET_MESSAGE_INTERVAL only for messages the vehicle sends (else DENIED, and
nothing is stored), REQUEST_DATA_STREAM rates within the SRn_* range (0 to 50 Hz).
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass

from aeroroof.mavlink.link.ardupilot import mavlink2
from aeroroof.mavlink.link.channel import Channel
from aeroroof.mavlink.link.tlog import TlogWriter
from aeroroof.mavlink.vehicle.messages import DATA_STREAM_GROUPS, DEFAULT_INTERVALS_S, STREAM_IDS
from aeroroof.mavlink.vehicle.params import ParamStore
from aeroroof.units import US_PER_S

__all__ = [
    "MAX_DATA_STREAM_HZ",
    "PARAMS_PER_TICK",
    "Peer",
    "due_stream_ids",
    "param_name",
    "param_value_message",
    "request_data_stream",
    "set_message_interval",
]

M = mavlink2
_STREAM_DISABLE = -1
_STREAM_DEFAULT = 0
"""MAV_CMD_SET_MESSAGE_INTERVAL param2 values: stop the stream, back to its default rate."""
_NAME_LEN = 16
"""Length of PARAM_VALUE.param_id (chars)."""
PARAMS_PER_TICK = 4
"""PARAM_VALUEs sent per tick while a list is being sent."""
MAX_DATA_STREAM_HZ = 50
"""Highest REQUEST_DATA_STREAM rate (Hz): the range of ArduPilot's SRn_* stream rates."""


@dataclass
class Peer:
    """One GCS the vehicle talks to.

    Attributes
    ----------
    channel
        Its MAVLink channel (signing, framing, ``.tlog``).
    intervals : dict of int to float
        Stream interval by message id (s, vehicle clock; 0: off).
    next_due : dict of int to float
        When each stream is next due (s, vehicle clock).
    last_rx_wall : float
        ``time.monotonic()`` of the last packet from it (s).
    tlog
        Its ``.tlog`` (None: no record).
    params_left : list of int
        Indices of the parameters still to send for a PARAM_REQUEST_LIST.
    """

    channel: Channel
    intervals: dict[int, float]
    next_due: dict[int, float]
    last_rx_wall: float
    tlog: TlogWriter | None
    params_left: list[int]


def set_message_interval(peer: Peer, msg_id: int, interval_us: float) -> int:
    """MAV_CMD_SET_MESSAGE_INTERVAL: -1 stops the stream, 0 restores its default (us).

    Returns
    -------
    int
        The MAV_RESULT: DENIED (and nothing stored) for a message the vehicle does not send,
        as ArduPilot answers; ACCEPTED otherwise.
    """
    if msg_id not in STREAM_IDS:
        return M.MAV_RESULT_DENIED
    if interval_us == _STREAM_DISABLE:
        peer.intervals[msg_id] = 0.0
    elif interval_us == _STREAM_DEFAULT:
        peer.intervals[msg_id] = DEFAULT_INTERVALS_S.get(msg_id, 0.0)
    elif interval_us > 0:
        peer.intervals[msg_id] = interval_us / US_PER_S
    peer.next_due.pop(msg_id, None)
    return M.MAV_RESULT_ACCEPTED


def request_data_stream(peer: Peer, stream: int, rate_hz: int, start: bool) -> None:
    """REQUEST_DATA_STREAM: set every message of ``stream`` (or of all) to ``rate_hz`` (Hz).

    Rates above :data:`MAX_DATA_STREAM_HZ` are sent at that rate.
    """
    rate_hz = min(rate_hz, MAX_DATA_STREAM_HZ)
    groups = DATA_STREAM_GROUPS if stream == M.MAV_DATA_STREAM_ALL else {
        stream: DATA_STREAM_GROUPS.get(stream, ())
    }  # fmt: skip
    for ids in groups.values():
        for msg_id in ids:
            peer.intervals[msg_id] = 1.0 / rate_hz if start and rate_hz > 0 else 0.0


def due_stream_ids(peer: Peer, t: float, nailer_changed: bool) -> Iterator[int]:
    """Yield the streams due at vehicle time ``t`` (s), advancing their next slot as they go.

    A change of the nailer's state sends NAMED_VALUE_INT at once (without moving its slot), so
    the GCS sees a press or a fire within a tick.
    """
    for msg_id, interval in peer.intervals.items():
        due = peer.next_due.get(msg_id, t)
        forced = nailer_changed and msg_id == M.MAVLINK_MSG_ID_NAMED_VALUE_INT
        if interval <= 0 or (t < due and not forced):
            continue
        if t >= due:
            peer.next_due[msg_id] = max(due + interval, t)
        yield msg_id


def param_value_message(params: ParamStore, idx: int) -> mavlink2.MAVLink_message:
    """PARAM_VALUE of the parameter at ``idx``."""
    name = params.names()[idx]
    ptype = M.MAV_PARAM_TYPE_INT32 if params.is_integer(name) else M.MAV_PARAM_TYPE_REAL32
    return M.MAVLink_param_value_message(
        name.encode()[:_NAME_LEN], float(params.get(name) or 0.0), ptype, len(params), idx,
    )  # fmt: skip


def param_name(param_id: str | bytes) -> str:
    """Return a PARAM_* message's param_id as text, without its NUL padding."""
    if isinstance(param_id, bytes):
        param_id = param_id.decode("ascii", "replace")
    return param_id.rstrip("\x00")
