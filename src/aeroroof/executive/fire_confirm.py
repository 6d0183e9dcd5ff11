"""Fire confirmation (issue 12 item 2): a nail is placed only when the vehicle says it fired it.

Which nailers. A nailer that reports the vehicle's relay, ``relay_reported_closed()`` returning
True/False (:class:`~aeroroof.mavlink.ground.nailer.MavlinkNailer`: the vehicle script's
NAILRLY; :class:`~aeroroof.sim.script_nailer.ScriptLinkNailer`, the same script in process), is
*confirming*: the vehicle, not the ground, fires the tool, and the ground hears of it only
through the script's NAILFIRE (with NAILNAIL the nail). A nailer without one keeps the
ground's own count (the in-process :class:`~aeroroof.sim.backend.SimNailer`, whose reports are
every real fire; a GPIO nailer, which may report nothing): there a counted fire is recorded
at the count and only *logged* unconfirmed (``FIRE_UNCONFIRMED``) when a promised report does
not come, as before.

The rule with a confirming nailer:

1. The press count (the interlock's hold time) runs only while the vehicle reports the relay
   closed for this closure; a report of open while the ground commands closed restarts it
   (:mod:`aeroroof.executive.interlock`). A ground that stalls past the script's NAIL_EN_TMO
   (the relay opens there) thus never counts the stalled time as a press. When the vehicle
   keeps its relay open ``fire_confirm_timeout_s`` after that (the script's NAIL_HOLD, summed
   over the press, ran out: it closes again only after the switch releases), the attempt ends
   (``VEHICLE_RELAY_OPEN``): the executive lifts off and presses again by the failed-attempt
   path (``on_no_contact``, ``max_attempts_per_nail``) instead of waiting for the window's close.
2. The vehicle's fire report for the nail under press ends the press at once: FIRED, with the
   report as the fire (the script fires at NAIL_FIRE_T, before the ground's count, which has a
   link margin, and opens its relay at NAIL_HOLD anyway).
3. A count that completes with no report yet is not a fire: the relay opens, the executive
   holds where it is (CONTACT) for ``fire_confirm_timeout_s``; the report within it records the
   fire (FIRED); none: the nail is not placed, its count is forgotten and the executive lifts off
   (the retract of a failed attempt, to the nail's safety point) and flies its hold, approach and
   press again (``FIRE_REPRESS``), through the same window and interlock as the first press; after
   ``fire_confirm_represses`` of them it gives the nail up (``FIRE_GIVEN_UP``; the nail is
   skipped, nails.csv says not deployed and ``fire_confirmed`` false). A report that comes late,
   after the executive left the nail (given up, or nailing disabled by an abort), still
   records the fire (the vehicle fired it: ``NAILER_REPORTED_FIRE``), and the script refuses an
   ENABLE for a nail it fired, so a re-press after a lost report cannot set a second nail.

Every decision is logged as a transition (events.jsonl).
"""

from __future__ import annotations

from collections.abc import Callable

from aeroroof.executive.config import ExecutiveConfig
from aeroroof.executive.cursor import PlanCursor
from aeroroof.executive.interlock import Interlock
from aeroroof.executive.ledger import NailLedger
from aeroroof.executive.machine import MissionMachine
from aeroroof.executive.paths import PlanIndex
from aeroroof.executive.states import NAILING_STATES, FireSource, MissionState, Reason
from aeroroof.guidance.segments import SegmentKind
from aeroroof.interfaces import Setpoint, VehicleState

__all__ = ["FireConfirm", "relay_report_of"]

S = MissionState


def relay_report_of(nailer: object) -> Callable[[], bool | None]:
    """Return ``nailer``'s relay report (``relay_reported_closed``), or one that says None."""
    read = getattr(nailer, "relay_reported_closed", None)
    if callable(read):
        return read
    return lambda: None


class FireConfirm:
    """The confirming nailer's side of a press (module doc).

    Parameters
    ----------
    index, config, interlock, machine, cursor, ledger
        The executive's plan look-ups, limits, interlock, mission state, setpoint source and
        nail bookkeeping.

    Attributes
    ----------
    relay_report : callable
        The nailer's relay report (:func:`relay_report_of`), set by the executive; by default
        None (no report: not confirming).
    """

    def __init__(
        self,
        index: PlanIndex,
        config: ExecutiveConfig,
        interlock: Interlock,
        machine: MissionMachine,
        cursor: PlanCursor,
        ledger: NailLedger,
    ) -> None:
        self.index = index
        self.config = config
        self.interlock = interlock
        self.machine = machine
        self.cursor = cursor
        self.ledger = ledger
        self.relay_report: Callable[[], bool | None] = lambda: None
        self.report: bool | None = None
        """This tick's relay report (:meth:`read`), for the interlock."""

    def read(self) -> None:
        """Read the relay report at the start of a tick (:attr:`report`, :attr:`active`)."""
        self.report = self.relay_report()

    @property
    def active(self) -> bool:
        """Whether the nailer reported the vehicle's relay at this tick's :meth:`read`."""
        return self.report is not None

    def counted(self, nail: int, t: float, held_s: float) -> bool:
        """Take a completed press count of ``nail`` at ``t`` (s); True when it now waits.

        It waits (not recorded as a fire) when the nailer is confirming and has not reported
        the nail fired yet.
        """
        book = self.ledger
        if not self.active or nail in book.reported:
            return False
        book.awaiting[nail] = (t, held_s, t + self.config.fire_confirm_timeout_s)
        return True

    def settle(self, t: float, st: VehicleState) -> None:
        """Record the waiting counts the vehicle has now confirmed; drop the left-behind ones.

        Called every tick after the nailer's reports are collected. A confirmed count under
        way (the nail still pressed) ends in FIRED; a timed-out count of a nail the executive
        has left (an abort) is logged unconfirmed here, the others in :meth:`waiting_step`.
        """
        m, book = self.machine, self.ledger
        for nail, (t_count, held, t_give_up) in list(book.awaiting.items()):
            here = m.state in NAILING_STATES and m.nail == nail
            if nail in book.reported:
                del book.awaiting[nail]
                book.confirmed[nail] = True
                book.blocked.add(nail)
                book.record_fire(nail, t_count, held, FireSource.INTERLOCK_COUNT, st.p_G)
                if here:
                    detail = f"press {held:.3f} s counted, confirmed by the vehicle's report"
                    m.transition(S.FIRED, Reason.NAIL_FIRED, detail)
            elif t > t_give_up and not here:
                del book.awaiting[nail]
                book.confirmed[nail] = False
                self.interlock.rearm(nail)
                detail = f"no fire report for nail {nail}; the executive had left it"
                m.transition(m.state, Reason.FIRE_UNCONFIRMED, detail)
        fired = {f.nail for f in book.fires}
        for nail, ok in list(book.confirmed.items()):
            here = m.state in NAILING_STATES and m.nail == nail
            if ok or here or nail not in book.reported or nail in fired:
                continue
            if nail not in book.skipped and m.nailing_enabled:
                continue  # to be pressed again: its approach takes the report (NailSteps.step)
            # A late report of a count given up as unconfirmed: the vehicle did fire it.
            book.confirmed[nail] = True
            book.blocked.add(nail)
            if nail in book.skipped:
                book.skipped.remove(nail)
            # At the report's own time: where the tip was then, not where the vehicle is now.
            t_fire = min((ev.t for ev in book.nailer_fires if ev.nail == nail), default=t)
            book.record_fire(nail, t_fire, 0.0, FireSource.NAILER_REPORT, st.p_G)
            detail = f"late fire report for nail {nail}, after its count was given up"
            m.transition(m.state, Reason.NAILER_REPORTED_FIRE, detail)

    def waiting_step(self, t: float, st: VehicleState) -> Setpoint | None:
        """One tick of the nail under way while its count waits: hold, re-press or give up."""
        m, book = self.machine, self.ledger
        nail = m.nail
        assert nail is not None
        t_count, _, t_give_up = book.awaiting[nail]
        if t <= t_give_up:
            return self.cursor.last_sp
        del book.awaiting[nail]
        book.confirmed[nail] = False
        self.interlock.rearm(nail)
        timeout = self.config.fire_confirm_timeout_s
        detail = f"no fire report for nail {nail} {timeout} s after the count at {t_count:.3f} s"
        done, most = book.represses[nail], self.config.fire_confirm_represses
        if done < most:
            book.represses[nail] = done + 1
            target, k = self.index.safety_p[nail], self.index.retry_resume[nail]
            reason, detail = Reason.FIRE_REPRESS, f"{detail}; re-press {done + 1} of {most}"
        else:
            book.skipped.append(nail)
            target, k = self.index.next_p[nail], self.index.next_resume[nail]
            reason, detail = Reason.FIRE_GIVEN_UP, f"{detail}; given up after {done} re-presses"
        return self.cursor.start_local(
            SegmentKind.RETRACT, st, target, S.RETRACT, reason, detail, self.cursor.next_in_plan(k)
        )
