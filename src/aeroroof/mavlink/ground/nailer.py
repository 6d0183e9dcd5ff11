"""The nailer behind the autopilot (implements ``Nailer``): relay via MAV_CMD_DO_SET_RELAY.

For setups where the autopilot drives the nailgun's trigger relay and reads the tooltip limit
switch. The switch, the relay state and a fire counter come back as NAMED_VALUE_INT messages
``NAILSW``, ``NAILRLY`` and ``NAILFIRE`` (:class:`~aeroroof.mavlink.link.ardupilot.NailerValue`;
on a real ArduPilot a small Lua script sends them, our simulated vehicle does so itself).

A relay command is sent on every change and re-sent at ``resend_s`` (wall) while the vehicle
reports a different relay state, so one lost packet does not leave the trigger closed. On a
link loss the relay is commanded open at once (and the vehicle opens it by itself on its GCS
failsafe).
"""

from __future__ import annotations

import threading
import time

from aeroroof.interfaces import FireEvent
from aeroroof.mavlink.ground.autopilot import MavlinkAutopilot
from aeroroof.mavlink.link.ardupilot import NailerValue

__all__ = ["MavlinkNailer"]

DEFAULT_RESEND_S = 0.1
"""Re-send the relay command this often while the vehicle disagrees (s, wall)."""


class MavlinkNailer:
    """Relay through the autopilot, switch and fires from its NAMED_VALUE_INT reports.

    Parameters
    ----------
    autopilot
        The connected link.
    relay_instance
        Relay number of the trigger on the autopilot (RELAYn, from 0).
    resend_s
        Relay command repeat period while the vehicle reports another state (s, wall).
    """

    def __init__(
        self,
        autopilot: MavlinkAutopilot,
        relay_instance: int = 0,
        resend_s: float = DEFAULT_RESEND_S,
    ) -> None:
        self._ap = autopilot
        self._instance = relay_instance
        self._resend_s = resend_s
        self._lock = threading.Lock()
        self._closed = False
        self._switch = False
        self._reported_relay: bool | None = None
        self._fire_count: int | None = None
        self._fires: list[FireEvent] = []
        self._last_cmd_wall = -float("inf")
        self.relay_opened_wall: float | None = None
        """``time.monotonic()`` of the last command that opened the relay (s)."""
        self.link_loss_open_wall: float | None = None
        """``time.monotonic()`` of the open command sent at a link loss (s)."""
        autopilot.on_named_value(self._on_value)
        autopilot.on_link_lost(self._on_link_lost)

    def _on_value(self, name: str, t_s: float, value: int) -> None:
        with self._lock:
            if name == NailerValue.SWITCH.value:
                self._switch = bool(value)
            elif name == NailerValue.RELAY.value:
                self._reported_relay = bool(value)
            elif name == NailerValue.FIRES.value:
                if self._fire_count is not None and value > self._fire_count:
                    self._fires.extend(FireEvent(t_s) for _ in range(value - self._fire_count))
                self._fire_count = value
            else:
                return
            stale = self._reported_relay is not None and self._reported_relay != self._closed
        if stale and time.monotonic() - self._last_cmd_wall >= self._resend_s:
            self._command(self._closed)

    def _on_link_lost(self) -> None:
        with self._lock:
            self._closed = False
        self._command(False)
        self.link_loss_open_wall = self._last_cmd_wall

    def _command(self, closed: bool) -> None:
        self._last_cmd_wall = time.monotonic()
        if not closed:
            self.relay_opened_wall = self._last_cmd_wall
        self._ap.set_relay(self._instance, closed)

    def switch_pressed(self) -> bool:
        """Tooltip switch as last reported by the vehicle (it debounces)."""
        with self._lock:
            return self._switch and not self._ap.link_lost

    def set_relay(self, closed: bool) -> None:
        """Command the relay; sent when the command changes (and re-sent, see class doc)."""
        with self._lock:
            changed = closed != self._closed
            self._closed = closed
        if changed or not closed:
            # An open command is cheap and always safe to repeat; a close only on change.
            if changed or time.monotonic() - self._last_cmd_wall >= self._resend_s:
                self._command(closed)

    def relay_closed(self) -> bool:
        """Commanded relay state."""
        with self._lock:
            return self._closed

    def reported_relay(self) -> bool | None:
        """Relay state as the vehicle last reported it (None before its first report)."""
        with self._lock:
            return self._reported_relay

    def poll_fired(self) -> list[FireEvent]:
        """Return the fires the vehicle counted since the last poll (vehicle clock)."""
        with self._lock:
            out, self._fires = self._fires, []
        return out
