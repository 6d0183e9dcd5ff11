"""MavlinkNailer speaks the script protocol: sequence numbers in wire order, ENABLE TTL.

The race of the issue was a decision taken under the lock and a send outside it: a re-sent
ENABLE decided before the executive's OPEN could reach the wire after it. Here the wire (a
recording autopilot) must see strictly increasing sequence numbers whatever the threads do,
and the last message after ``set_relay(False)`` must be the OPEN.
"""

from __future__ import annotations

import threading
import time
from collections.abc import Callable
from typing import Any, cast

from aeroroof.mavlink.ground.autopilot import MavlinkAutopilot
from aeroroof.mavlink.ground.nailer import MavlinkNailer
from aeroroof.vehicle_script.protocol import NailRequest


class WireAutopilot:
    """Records what would go on the wire, in order; slow sends widen any race window."""

    def __init__(self) -> None:
        self.wire: list[tuple[int, int, int]] = []
        self.listeners: list[Callable[[str, float, float], None]] = []
        self.link_lost = False

    def on_named_value(self, f: Callable[[str, float, float], None]) -> None:
        self.listeners.append(f)

    def on_link_lost(self, f: Callable[[], None]) -> None:
        pass

    def clock_rate(self) -> tuple[float, bool]:
        return 1.0, True

    def send_script_message(self, seq: int, request: int, nail: int) -> None:
        time.sleep(0.0002)
        self.wire.append((seq, request, nail))


def _nailer(ap: WireAutopilot, **kw: Any) -> MavlinkNailer:
    return MavlinkNailer(cast(MavlinkAutopilot, ap), **kw)


def test_wire_order_follows_sequence_numbers_under_threads() -> None:
    ap = WireAutopilot()
    nl = _nailer(ap, resend_s=0.0, enable_ttl_s=10.0)
    stop = threading.Event()

    def reports() -> None:  # the receive thread: every report may trigger a resend
        while not stop.is_set():
            for f in ap.listeners:
                f("NAILRLY", 0.0, 1.0)

    def executive() -> None:
        while not stop.is_set():
            nl.set_relay(True)

    nl.set_relay(True)
    threads = [threading.Thread(target=reports), threading.Thread(target=executive)]
    for t in threads:
        t.start()
    time.sleep(0.2)
    stop.set()
    for t in threads:
        t.join()
    nl.set_relay(False)
    seqs = [s for s, _, _ in ap.wire]
    assert len(seqs) > 50
    assert seqs == sorted(set(seqs))  # strictly increasing in wire order
    assert ap.wire[-1][1] == NailRequest.OPEN
    assert {r for _, r, _ in ap.wire[:-1]} == {NailRequest.ENABLE}


def test_enable_resends_stop_after_the_ttl() -> None:
    ap = WireAutopilot()
    ttl = 0.05
    nl = _nailer(ap, resend_s=0.0, enable_ttl_s=ttl)
    nl.set_relay(True)  # the executive asks once, then hangs
    t_ask = time.monotonic()
    while time.monotonic() - t_ask < 4 * ttl:
        for f in ap.listeners:
            f("NAILRLY", 0.0, 1.0)
        time.sleep(0.002)
    n = len(ap.wire)
    assert n >= 2  # re-sent while fresh
    for f in ap.listeners:
        f("NAILRLY", 0.0, 1.0)
    assert len(ap.wire) == n  # and no more once the TTL has passed
    assert nl.relay_closed()  # still commanded closed: only the re-enabling stopped


def test_fires_come_from_the_vehicle_report() -> None:
    ap = WireAutopilot()
    nl = _nailer(ap)
    assert not nl.reports_fires
    for name, value in (("NAILFIRE", 0.0), ("NAILNAIL", 3.0), ("NAILFIRE", 1.0)):
        for f in ap.listeners:
            f(name, 12.5, value)
    assert nl.reports_fires
    fires = nl.poll_fired()
    assert [f.t for f in fires] == [12.5]
    assert fires[0].nail is None  # nail 3 was not a number the executive gave
