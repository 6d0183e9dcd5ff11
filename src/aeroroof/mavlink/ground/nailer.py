"""The nailer behind the autopilot (implements ``Nailer``): the vehicle script owns the relay.

The vehicle runs ``nail_interlock.lua`` (:mod:`aeroroof.vehicle_script`), which closes the
trigger relay only while armed, in GUIDED, with the tooltip switch pressed and a fresh ENABLE
from us; it reports the switch, relay, fires, last accepted sequence number and the nail of the
last fire as NAMED_VALUE_FLOAT (``NAILSW``, ``NAILRLY``, ``NAILFIRE``, ``NAILSEQ``,
``NAILNAIL``; NAMED_VALUE_INT with those names is read too).

A NAILFIRE count is **inferred, not measured**: the script counts a fire when its relay was
closed with the tooltip switch pressed for NAIL_FIRE_T (the tool's sequential-trigger hold);
nothing senses the nail leaving the gun (an empty magazine, a jam or a dead air supply still
counts).

Every relay command is a DO_SEND_SCRIPT_MESSAGE (:mod:`aeroroof.vehicle_script.protocol`) with a
new sequence number, and the decision to send it and the send itself happen under one lock: a
re-sent ENABLE can no longer reach the wire after the executive's OPEN (the script would ignore
it anyway: its sequence number is older). While the executive keeps the relay commanded closed
the ENABLE is re-sent at :data:`ENABLE_RESEND_S`, but only until ``enable_ttl_s`` (wall) after
the executive last asked for closed: a hung executive stops re-enabling, and the script opens
the relay once its enable times out (NAIL_EN_TMO). Both periods are divided by the measured
vehicle/wall clock rate (at least 1), so against a simulator at N x real time they hold in
vehicle seconds, which is how the script times the enable. OPEN is sent on every change to open and
repeated at the resend period while the executive keeps asking for open and the vehicle reports
the relay closed, or reports the tooltip switch pressed: a press the executive is steering (its
last call within ``enable_ttl_s``) is supervised, so the script's press watchdog, which sends
the vehicle home when a press goes NAIL_PRESS_TMO without a message, never acts while the ground
is alive. On a link loss the relay is commanded open at once (the script opens it by
itself on NAIL_GCS_TMO).

Fire confirmation (issue 12 item 2): :meth:`relay_reported_closed` says whether the vehicle
reports the relay closed *for the closure under way*: NAILRLY 1 together with a NAILSEQ at or
past the ENABLE that began it, so a closed report left over from a press the ground has since
opened is not taken for this one. The executive counts its press only over that
(:mod:`aeroroof.executive.interlock`), and the fires it counts must be confirmed by NAILFIRE
with NAILNAIL the nail (the executive sets :attr:`nail` for every closure, so the script also
refuses a second ENABLE for a nail it fired).
"""

from __future__ import annotations

import threading
import time
from dataclasses import dataclass

from aeroroof.interfaces import FireEvent
from aeroroof.mavlink.ground.autopilot import MavlinkAutopilot
from aeroroof.vehicle_script.protocol import (
    ENABLE_RESEND_S,
    SEQ_LIMIT,
    NailReport,
    NailRequest,
)

__all__ = ["DEFAULT_ENABLE_TTL_S", "FunctionTestResult", "MavlinkNailer"]

DEFAULT_ENABLE_TTL_S = 0.3
"""Re-send ENABLE only this long after the executive last asked for closed (s, wall); equal to
the script's NAIL_EN_TMO, so a hung executive's relay opens within 0.6 s at most."""


@dataclass(frozen=True)
class FunctionTestResult:
    """Outcome of :meth:`MavlinkNailer.function_test`.

    Attributes
    ----------
    ok : bool
        The relay was reported closed, then open; the switch stayed released; no fire counted.
    relay_closed_seen, relay_reopened : bool
        NAILRLY went 1, and after that 0.
    switch_released : bool
        NAILSW read 0 throughout (the nailer is unloaded and nothing presses the tip).
    fires_counted : int
        NAILFIRE increments during the test.
    detail : str
        What failed (empty when ``ok``).
    """

    ok: bool
    relay_closed_seen: bool
    relay_reopened: bool
    switch_released: bool
    fires_counted: int
    detail: str


class MavlinkNailer:
    """Relay through the vehicle script; switch and fires from its reports.

    Parameters
    ----------
    autopilot
        The connected link.
    relay_instance
        Kept for callers that name it; the script's NAIL_RELAY picks the relay now.
    resend_s
        ENABLE re-send period while commanded closed, and OPEN repeat period (s, wall).
    enable_ttl_s
        ENABLE re-sends stop this long after the last :meth:`set_relay(True)` (s, wall).

    Attributes
    ----------
    nail : int or None
        Nail number for the next ENABLE (the executive may set it, as on ``SimNailer``); None:
        a counter that advances on every close.
    """

    def __init__(
        self,
        autopilot: MavlinkAutopilot,
        relay_instance: int = 0,
        resend_s: float = ENABLE_RESEND_S,
        enable_ttl_s: float = DEFAULT_ENABLE_TTL_S,
    ) -> None:
        self._ap = autopilot
        self._instance = relay_instance
        self._resend_s = resend_s
        self._ttl_s = enable_ttl_s
        self._lock = threading.Condition()
        self._closed = False
        self._switch = False
        self._reported_relay: bool | None = None
        self._fire_count: int | None = None
        self._last_nail = 0
        self._reported_seq: int | None = None
        self._fires: list[FireEvent] = []
        self._seq = 0
        self._close_seq = 0
        self._nail_counter = 0
        self._cur_nail = 0
        self._labels: dict[int, int | None] = {}
        self._last_send_wall = -float("inf")
        self._last_ask_wall = -float("inf")
        self._last_call_wall = -float("inf")
        self._test_log: list[tuple[str, float]] | None = None
        self.nail: int | None = None
        self.relay_opened_wall: float | None = None
        """``time.monotonic()`` of the last OPEN sent (s)."""
        self.link_loss_open_wall: float | None = None
        """``time.monotonic()`` of the OPEN sent at a link loss (s)."""
        autopilot.on_named_value(self._on_value)
        autopilot.on_link_lost(self._on_link_lost)

    # ------------------------------------------------------------------ sending (lock held)
    def _send_locked(self, request: NailRequest, nail: int) -> None:
        # Above the script's last accepted number too (NAILSEQ): the script keeps it for its
        # whole boot, so a second ground session (a pre-flight, then the flight) starting again
        # at 1 would have every message ignored as stale.
        self._seq = max(self._seq, self._reported_seq or 0) + 1
        if self._seq >= SEQ_LIMIT:
            raise RuntimeError(f"script message sequence number reached {SEQ_LIMIT}")
        now = time.monotonic()
        self._last_send_wall = now
        if request is NailRequest.OPEN:
            self.relay_opened_wall = now
        self._ap.send_script_message(self._seq, int(request), nail)

    def _resend_locked(self, now: float) -> None:
        # Periods are vehicle seconds: against a simulator at N x real time they shrink N-fold
        # in wall time (the script times its enable on the vehicle clock).
        rate = max(self._ap.clock_rate()[0], 1.0)
        if now - self._last_send_wall < self._resend_s / rate:
            return
        if self._closed:
            if now - self._last_ask_wall <= self._ttl_s / rate:
                self._send_locked(NailRequest.ENABLE, self._cur_nail)
        elif self._reported_relay:
            self._send_locked(NailRequest.OPEN, 0)
        elif self._switch and now - self._last_call_wall <= self._ttl_s / rate:
            # a press the executive is steering is supervised: the script's press watchdog
            # hears from us every resend period (a hung executive stops it, as the ENABLE)
            self._send_locked(NailRequest.OPEN, 0)

    # ------------------------------------------------------------------ receiving
    def _on_value(self, name: str, t_s: float, value: float) -> None:
        with self._lock:
            if self._test_log is not None:
                self._test_log.append((name, value))
            if name == NailReport.SWITCH.value:
                self._switch = value >= 0.5
            elif name == NailReport.RELAY.value:
                self._reported_relay = value >= 0.5
            elif name == NailReport.NAIL.value:
                self._last_nail = int(value)
            elif name == NailReport.SEQ.value:
                self._reported_seq = int(value)
            elif name == NailReport.FIRES.value:
                count = int(value)
                if self._fire_count is not None and count > self._fire_count:
                    # Label a fire only with a nail number the executive gave (self.nail).
                    nail = self._labels.get(self._last_nail)
                    self._fires.extend(
                        FireEvent(t_s, nail) for _ in range(count - self._fire_count)
                    )
                self._fire_count = count
            else:
                return
            self._resend_locked(time.monotonic())
            self._lock.notify_all()

    def _on_link_lost(self) -> None:
        with self._lock:
            self._closed = False
            self._send_locked(NailRequest.OPEN, 0)
            self.link_loss_open_wall = self._last_send_wall

    # ------------------------------------------------------------------ Nailer
    def switch_pressed(self) -> bool:
        """Tooltip switch as last reported by the vehicle."""
        with self._lock:
            return self._switch and not self._ap.link_lost

    def set_relay(self, closed: bool) -> None:
        """Command the relay: ENABLE (a new nail on a change to closed) or OPEN; see module doc."""
        with self._lock:
            now = time.monotonic()
            self._last_call_wall = now
            if closed:
                self._last_ask_wall = now
                if not self._closed:
                    self._closed = True
                    self._nail_counter += 1
                    self._cur_nail = self.nail if self.nail is not None else self._nail_counter
                    self._labels[self._cur_nail] = self.nail
                    self._send_locked(NailRequest.ENABLE, self._cur_nail)
                    self._close_seq = self._seq
                    return
            elif self._closed:
                self._closed = False
                self._send_locked(NailRequest.OPEN, 0)
                return
            self._resend_locked(now)

    def relay_closed(self) -> bool:
        """Commanded relay state."""
        with self._lock:
            return self._closed

    def reported_relay(self) -> bool | None:
        """Relay state as the vehicle last reported it (None before its first report)."""
        with self._lock:
            return self._reported_relay

    def relay_reported_closed(self) -> bool | None:
        """Whether the vehicle reports the relay closed for the closure under way.

        True: commanded closed, NAILRLY 1 and NAILSEQ at or past the ENABLE that began this
        closure (the report is about it, not about an earlier press); False otherwise; None
        before the vehicle's first NAILRLY (no relay report: the executive counts its own).
        """
        with self._lock:
            if self._reported_relay is None:
                return None
            fresh = (self._reported_seq or 0) >= self._close_seq
            return self._closed and self._reported_relay and fresh

    @property
    def reports_fires(self) -> bool:
        """The vehicle sends fire reports (a NAILFIRE arrived): a fire can be inferred.

        NAILFIRE is the script's inference (relay and switch held together for NAIL_FIRE_T),
        not a measured discharge.
        """
        with self._lock:
            return self._fire_count is not None

    @property
    def last_sequence(self) -> int:
        """The sequence number of the last script message sent (0: none yet)."""
        with self._lock:
            return self._seq

    def poll_fired(self) -> list[FireEvent]:
        """Return the fires the vehicle counted since the last poll (vehicle clock)."""
        with self._lock:
            out, self._fires = self._fires, []
        return out

    # ------------------------------------------------------------------ pre-flight
    def function_test(self, timeout_s: float = 2.0) -> FunctionTestResult:
        """Pulse the relay with a TEST request (disarmed, nailer unloaded) and check the reports.

        Parameters
        ----------
        timeout_s : float
            How long to wait for the relay to be reported closed and open again (s, wall).
        """
        with self._lock:
            fires0 = self._fire_count
            self._test_log = []
            self._send_locked(NailRequest.TEST, 0)
            deadline = time.monotonic() + timeout_s
            closed_seen = reopened = False
            while not reopened:
                for name, value in self._test_log:
                    if name == NailReport.RELAY.value:
                        if value >= 0.5:
                            closed_seen = True
                        elif closed_seen:
                            reopened = True
                left = deadline - time.monotonic()
                if reopened or left <= 0:
                    break
                self._lock.wait(left)
            log, self._test_log = self._test_log, None
            fires = (self._fire_count or 0) - (fires0 or 0)
        switch_released = all(v < 0.5 for n, v in log if n == NailReport.SWITCH.value)
        problems = []
        if not closed_seen:
            problems.append("relay never reported closed")
        elif not reopened:
            problems.append("relay not reported open again")
        if not switch_released:
            problems.append("switch reported pressed")
        if fires:
            problems.append(f"{fires} fire(s) counted")
        return FunctionTestResult(
            not problems, closed_seen, reopened, switch_released, fires, "; ".join(problems)
        )
