"""The ground's fix source (mavlink.ground.camera_fixes.LinkFixSource) without a network.

A stand-in link records what the source sends and feeds it messages as the receive thread
would; the references are the messages' own fields and the frame counter's arithmetic.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from aeroroof.config.sim_localisation import VisionFixConfig
from aeroroof.mavlink.ground.camera_fixes import REQUEST_REPEAT_S, LinkFixSource
from aeroroof.mavlink.link.ardupilot import mavlink2
from aeroroof.vision.fix_link import START_CAPTURE, STOP_CAPTURE, encode_fix_message
from aeroroof.vision.in_flight import CameraFix


class _Link:
    """What LinkFixSource uses of MavlinkAutopilot: on_message, send, time_s, target_system."""

    def __init__(self) -> None:
        self.t = 10.0
        self.sent: list[Any] = []
        self.listeners: list[Any] = []
        self.target_system = 1

    def on_message(self, listener: Any) -> None:
        self.listeners.append(listener)

    def send(self, msg: Any) -> None:
        self.sent.append(msg)

    def time_s(self) -> float:
        return self.t

    def deliver(self, msg: Any) -> None:
        for f in self.listeners:
            f(msg)


def _fix(t: float, ok: bool = False) -> CameraFix:
    if ok:
        return CameraFix(t, t + 0.06, True, "", np.eye(3), np.array([0.0, 0.0, 1.0]), np.eye(6))
    return CameraFix(t, t + 0.06, False, "out of view")


def test_requests_follow_wanted_and_repeat() -> None:
    link = _Link()
    src = LinkFixSource(link, VisionFixConfig(fix_rate_hz=4.0))  # type: ignore[arg-type]
    src.wanted = True
    src.wanted = True  # no change: nothing new sent
    assert [m.command for m in link.sent] == [START_CAPTURE]
    assert link.sent[0].param2 == 0.25 and link.sent[0].target_component == 100
    link.t += REQUEST_REPEAT_S / 2
    src.poll(link.t)
    assert len(link.sent) == 1
    link.t += REQUEST_REPEAT_S / 2
    src.poll(link.t)
    assert [m.command for m in link.sent] == [START_CAPTURE] * 2
    link.t += 0.5
    src.wanted = False
    assert link.sent[-1].command == STOP_CAPTURE
    assert src.snapshot()[0]["asked_s"] == REQUEST_REPEAT_S + 0.5


def test_fixes_arrive_in_order_and_gaps_count_as_lost() -> None:
    link = _Link()
    src = LinkFixSource(link, VisionFixConfig())  # type: ignore[arg-type]
    for frame, t in ((65_534, 9.0), (65_535, 9.2), (2, 9.8)):  # wraps; frames 0 and 1 lost
        link.deliver(encode_fix_message(_fix(t, ok=frame == 2), frame))
    link.deliver(mavlink2.MAVLink_debug_float_array_message(0, b"AR_FIX", 0, [9.0] * 58))
    link.deliver(mavlink2.MAVLink_command_ack_message(START_CAPTURE, 3))
    got = src.poll(link.t)
    assert [f.t_exposure for f in got] == [9.0, 9.2, 9.8]
    assert all(f.t_available == link.t for f in got) and [f.ok for f in got] == [0, 0, 1]
    assert src.poll(link.t) == []  # handed over once
    stats, acks = src.snapshot()
    assert (stats["received"], stats["with_pose"], stats["lost"], stats["bad"]) == (3, 1, 2, 1)
    assert stats["rate_hz"] == 2 / (9.8 - 9.0)
    assert acks == {START_CAPTURE: 3}


def test_a_fix_that_arrives_after_the_tick_waits_for_the_next() -> None:
    link = _Link()
    src = LinkFixSource(link, VisionFixConfig())  # type: ignore[arg-type]
    link.t = 12.0
    link.deliver(encode_fix_message(_fix(11.9), 7))  # the receive thread is ahead
    assert src.poll(11.99) == []
    assert [f.t_exposure for f in src.poll(12.0)] == [11.9]
