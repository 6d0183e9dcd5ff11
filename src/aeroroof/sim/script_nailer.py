"""In-process flights with the vehicle script in the loop (``sim.command.vehicle_script``).

:class:`ScriptLinkNailer` is what the executive talks to (``Nailer``): a ground-side adapter
that speaks the script protocol (:mod:`aeroroof.vehicle_script.protocol`: ENABLE on a change
to closed and re-sent every :data:`~aeroroof.vehicle_script.protocol.ENABLE_RESEND_S` of sim
time while the executive keeps asking, OPEN on a change to open, strictly increasing sequence
numbers) to the same ``nail_interlock.lua`` a real ArduPilot runs, through ``lupa``
(:class:`~aeroroof.vehicle_script.host.NailScriptHost`). The script drives the
:class:`~aeroroof.sim.backend.SimNailer`'s relay; its update runs on the vehicle clock from
:attr:`SimAutopilot.tick_hooks <aeroroof.sim.backend.SimAutopilot.tick_hooks>` at its own
schedule, so it keeps running when the executive stops ticking. The switch, relay and fires
the executive sees are the script's NAMED_VALUE_FLOAT reports. Messages reach the script at
its next update and reports the ground at once, unless the link is down
(:class:`~aeroroof.sim.ground_link.GroundLinkAutopilot`): then both are lost.

It is a *confirming* nailer (:mod:`aeroroof.executive.fire_confirm`), as
:class:`~aeroroof.mavlink.ground.nailer.MavlinkNailer` is over MAVLink: every ENABLE carries the
executive's nail number, :meth:`ScriptLinkNailer.relay_reported_closed` is the script's NAILRLY
for the closure under way (NAILSEQ at or past its ENABLE), and a fire is the script's NAILFIRE,
labelled by its NAILNAIL. The executive then counts the press only while the vehicle says its
relay is closed and places a nail only when the vehicle says it fired it.
"""

from __future__ import annotations

from aeroroof.interfaces import FireEvent, FlightMode
from aeroroof.sim.backend import SimAutopilot, SimNailer
from aeroroof.sim.ground_link import GroundLinkAutopilot
from aeroroof.vehicle_script.host import NailScriptHost
from aeroroof.vehicle_script.protocol import (
    ENABLE_RESEND_S,
    SEQ_LIMIT,
    NailReport,
    NailRequest,
)

__all__ = ["ScriptLinkNailer"]

_MODE_BY_NUMBER = {m.ardupilot_number: m for m in FlightMode}
"""Copter mode numbers (what the script's ``vehicle:set_mode`` takes) to modes."""


class ScriptLinkNailer:
    """Ground-side adapter to the interlock script on the simulated vehicle (``Nailer``).

    Parameters
    ----------
    autopilot
        The vehicle (its tick hooks run the script).
    physical
        The nailgun's relay and switch.
    link
        The faulty link, if any (None: always up, heartbeats every tick).
    hold_s
        The tool's fire hold (s): the script's NAIL_FIRE_T, and NAIL_HOLD = hold + 0.2 s.
    """

    def __init__(
        self,
        autopilot: SimAutopilot,
        physical: SimNailer,
        link: GroundLinkAutopilot | None = None,
        hold_s: float = 0.5,
    ) -> None:
        self._ap = autopilot
        self._link = link
        self.physical = physical
        self._reports: dict[str, float] = {}
        self._fire_count: int | None = None
        self._fires: list[FireEvent] = []
        self._closed = False
        self._seq = 0
        self._close_seq = 0
        self._nail = 0
        self._closures = 0
        self._labels: dict[int, int | None] = {}
        self._last_send_t = -float("inf")
        self.host = NailScriptHost(
            physical,
            0,
            self._on_report,
            lambda severity, text: None,
            {"NAIL_FIRE_T": hold_s, "NAIL_HOLD": hold_s + 0.2},
            t0_s=autopilot.time_s(),
            switch=lambda: autopilot.world.nailgun.switch_at_last_tick,
            set_mode=self._script_set_mode,
        )
        autopilot.tick_hooks.append(self._on_tick)

    @property
    def nail(self) -> int | None:
        """Label of the physical fires (as :attr:`SimNailer.nail`)."""
        return self.physical.nail

    @nail.setter
    def nail(self, value: int | None) -> None:
        self.physical.nail = value

    def _up(self) -> bool:
        return self._link is None or self._link.up()

    def _script_set_mode(self, number: int) -> bool:
        """``vehicle:set_mode`` from the script: on the vehicle itself, whatever the link."""
        mode = _MODE_BY_NUMBER.get(int(number))
        return mode is not None and bool(self._ap.set_mode(mode))

    def _on_tick(self, t: float) -> None:
        w = self._ap.world
        last = t if self._link is None else self._link.last_heartbeat_s
        self.host.step(t, w.armed, self._ap.mode.ardupilot_number, last)

    def _on_report(self, name: str, value: float) -> None:
        if not self._up():
            return
        self._reports[name] = value
        if name == NailReport.FIRES.value:
            count = int(value)
            if self._fire_count is not None and count > self._fire_count:
                t = self._ap.time_s()
                # labelled with the nail number the executive gave the fired ENABLE (NAILNAIL)
                nail = self._labels.get(int(self._reports.get(NailReport.NAIL.value, 0.0)))
                self._fires.extend(FireEvent(t, nail) for _ in range(count - self._fire_count))
            self._fire_count = count

    def _send(self, request: NailRequest, nail: int) -> None:
        self._seq += 1
        if self._seq >= SEQ_LIMIT:
            raise RuntimeError(f"script message sequence number reached {SEQ_LIMIT}")
        self._last_send_t = self._ap.time_s()
        if self._up():
            self.host.script_message(self._seq, int(request), nail)

    # -- Nailer protocol -----------------------------------------------------------------
    def switch_pressed(self) -> bool:
        """Tooltip switch as the script last reported it."""
        return self._reports.get(NailReport.SWITCH.value, 0.0) >= 0.5

    def set_relay(self, closed: bool) -> None:
        """Send ENABLE or OPEN as the executive commands the relay.

        ENABLE: on a change to closed, with the executive's nail number (:attr:`nail`; a
        counter of closures where it has none), re-sent at 10 Hz. OPEN: on a change to open,
        re-sent at 10 Hz while the switch reads pressed (the press watchdog's supervision).
        """
        t = self._ap.time_s()
        if closed:
            if not self._closed:
                self._closed = True
                self._closures += 1
                self._nail = self.nail if self.nail is not None else self._closures
                self._labels[self._nail] = self.nail
                self._send(NailRequest.ENABLE, self._nail)
                self._close_seq = self._seq
            elif t - self._last_send_t >= ENABLE_RESEND_S:
                self._send(NailRequest.ENABLE, self._nail)
        elif self._closed:
            self._closed = False
            self._send(NailRequest.OPEN, 0)
        elif self.switch_pressed() and t - self._last_send_t >= ENABLE_RESEND_S:
            # the press is supervised: the script's press watchdog hears from us every 0.1 s
            self._send(NailRequest.OPEN, 0)

    def relay_closed(self) -> bool:
        """Commanded relay state."""
        return self._closed

    def relay_reported_closed(self) -> bool | None:
        """Whether the script reports the relay closed for the closure under way.

        True: commanded closed, NAILRLY 1 and NAILSEQ at or past the ENABLE that began this
        closure; False otherwise; None before the script's first NAILRLY.
        """
        relay = self._reports.get(NailReport.RELAY.value)
        if relay is None:
            return None
        fresh = int(self._reports.get(NailReport.SEQ.value, 0.0)) >= self._close_seq
        return self._closed and relay >= 0.5 and fresh

    @property
    def reports_fires(self) -> bool:
        """The vehicle sends fire reports (always, once the script has reported)."""
        return self._fire_count is not None

    def poll_fired(self) -> list[FireEvent]:
        """Return the fires the script counted since the last poll."""
        out, self._fires = self._fires, []
        return out
