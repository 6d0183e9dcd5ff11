"""Stream requests on the vehicle side: what a peer may ask for, and what it then costs a tick."""

from __future__ import annotations

import numpy as np
import pytest

from aeroroof.interfaces import FlightMode, VehicleState
from aeroroof.mavlink.link.ardupilot import mavlink2
from aeroroof.mavlink.link.channel import Channel
from aeroroof.mavlink.vehicle.messages import (
    DATA_STREAM_GROUPS,
    DEFAULT_INTERVALS_S,
    STREAM_IDS,
    NailerReport,
    TelemetryBuilder,
)
from aeroroof.mavlink.vehicle.streams import (
    MAX_DATA_STREAM_HZ,
    Peer,
    due_stream_ids,
    request_data_stream,
    set_message_interval,
)
from aeroroof.units import US_PER_S

M = mavlink2
LOOP_HZ = 400.0
"""The endpoint's default lock-step rate (Hz)."""


def _peer() -> Peer:
    return Peer(Channel(lambda b: None, 1, 1), dict(DEFAULT_INTERVALS_S), {}, 0.0, None, [])


def _state() -> VehicleState:
    z = np.zeros(3)
    return VehicleState(0.0, z, z, z, z, False, True, True, 1.0, FlightMode.STABILIZE)


def test_stream_ids_are_what_the_builder_builds() -> None:
    tm, st, rep = TelemetryBuilder(), _state(), NailerReport(False, False, 0)
    built = {i for i in range(512) if tm.by_id(i, st, False, rep, 0)}
    assert built == set(STREAM_IDS)
    grouped = {i for ids in DATA_STREAM_GROUPS.values() for i in ids}
    assert grouped | set(DEFAULT_INTERVALS_S) <= STREAM_IDS


@pytest.mark.parametrize("msg_id", [M.MAVLINK_MSG_ID_RAW_IMU, 69_999, -3])
def test_interval_for_a_message_we_do_not_send_is_denied_and_not_stored(msg_id: int) -> None:
    peer = _peer()
    assert set_message_interval(peer, msg_id, 1.0) == M.MAV_RESULT_DENIED
    assert peer.intervals == DEFAULT_INTERVALS_S
    assert peer.next_due == {}


def test_interval_requests_for_our_messages() -> None:
    peer, lpn = _peer(), M.MAVLINK_MSG_ID_LOCAL_POSITION_NED
    assert set_message_interval(peer, lpn, US_PER_S / 50.0) == M.MAV_RESULT_ACCEPTED
    assert peer.intervals[lpn] == pytest.approx(0.02)
    assert set_message_interval(peer, lpn, -1) == M.MAV_RESULT_ACCEPTED
    assert peer.intervals[lpn] == 0.0
    assert set_message_interval(peer, lpn, 0) == M.MAV_RESULT_ACCEPTED
    assert peer.intervals[lpn] == DEFAULT_INTERVALS_S[lpn]


@pytest.mark.parametrize("rate_hz", [MAX_DATA_STREAM_HZ + 1, 400, 65535])
def test_data_stream_rates_are_held_to_the_srn_range(rate_hz: int) -> None:
    peer = _peer()
    request_data_stream(peer, M.MAV_DATA_STREAM_ALL, rate_hz, True)
    for ids in DATA_STREAM_GROUPS.values():
        for msg_id in ids:
            assert peer.intervals[msg_id] == pytest.approx(1.0 / MAX_DATA_STREAM_HZ)


def test_a_greedy_peer_costs_at_most_the_capped_rate_per_second() -> None:
    """Every stream asked for at 65535 Hz: over one vehicle second each message goes out at
    most MAX_DATA_STREAM_HZ times, not once per tick."""
    peer = _peer()
    request_data_stream(peer, M.MAV_DATA_STREAM_ALL, 65535, True)
    sent: dict[int, int] = {}
    for k in range(int(LOOP_HZ)):
        for msg_id in due_stream_ids(peer, k / LOOP_HZ, False):
            sent[msg_id] = sent.get(msg_id, 0) + 1
    grouped = {i for ids in DATA_STREAM_GROUPS.values() for i in ids}
    assert grouped <= set(sent)
    assert max(sent.values()) <= MAX_DATA_STREAM_HZ
