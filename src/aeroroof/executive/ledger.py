"""Per-nail bookkeeping of a run: attempts, failures, fires (counted and reported), skips.

The interlock counts a press to a fire; the nailer may also report fires of its own (a
remote nailer, a press that completed its count on the tool). Both end up in the ledger, and a
nail the nailer reported is never armed again.

With a nailer that reports the vehicle's relay (:mod:`aeroroof.executive.fire_confirm`) a
counted press is not yet a fire: it waits in :attr:`NailLedger.awaiting` for the vehicle's
report, and only the report records it; one not confirmed in time is re-pressed
(:attr:`NailLedger.represses`) or given up.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from aeroroof.executive.record import NailFire
from aeroroof.executive.states import FireSource
from aeroroof.interfaces import FireEvent, Nailer

__all__ = ["Attempt", "NailLedger"]


@dataclass
class Attempt:
    """Contact bookkeeping of one approach."""

    tip0_G: np.ndarray | None = None
    pressed: bool = False
    grace_start: float | None = None
    press_t: float | None = None
    """Autopilot clock when the ground saw this press's switch close (s)."""
    clear0_m: float | None = None
    """Believed rotor-disc clearance to the deck when this press began (m)."""
    near_tip0_G: np.ndarray | None = None
    """Estimated tip (G, m) when it last came within ``approach_slip_range_m`` of the deck."""
    window_deadline_t: float | None = None
    """Autopilot clock after which the relay may not close for this approach (s), fixed when
    its window opens: the window's nominal length plus ``window_grace_s``."""
    vehicle_closed: bool = False
    """The vehicle reported the relay closed for this closure at the last update (a nailer
    with a relay report)."""
    report_seen: bool = False
    """The vehicle's fire report for the nail was seen while pressing (the press ends at the
    next tick)."""
    late_slip: bool = False
    """A slip past the press's point of no return was seen and the press went on."""
    vehicle_open_since: float | None = None
    """Autopilot clock (s) since which the vehicle reports the relay open while the ground
    commands it closed, after it had closed in this press; None when not."""


class NailLedger:
    """What has happened to each nail so far.

    Parameters
    ----------
    nails
        The plan's nails in flying order.

    Attributes
    ----------
    attempts : dict[int, int]
        Nail -> approaches begun.
    failures : dict[int, int]
        Nail -> attempts that ended without a counted fire.
    fires : list[NailFire]
        Fires counted by the interlock or reported by the nailer, in order.
    nailer_fires : list[FireEvent]
        Fires the nailer reported, with the nail filled in from the armed nail if missing.
    skipped : list[int]
        Nails given up.
    blocked : set[int]
        Nails the nailer reported fired without a completed count: never armed again.
    reported : set[int]
        Nails the nailer reported fired.
    armed_nail : int | None
        Nail for which the relay was last closed.
    awaiting : dict[int, tuple[float, float, float]]
        Nail -> (count time, press held, give-up time) (s) of a counted press that waits for
        the vehicle's fire report (a nailer with a relay report only).
    represses : dict[int, int]
        Nail -> re-presses after a counted press the vehicle did not confirm.
    attempt : Attempt
        Contact bookkeeping of the approach under way.
    """

    def __init__(self, nails: tuple[int, ...]) -> None:
        self.attempts: dict[int, int] = dict.fromkeys(nails, 0)
        self.failures: dict[int, int] = dict.fromkeys(nails, 0)
        self.fires: list[NailFire] = []
        self.nailer_fires: list[FireEvent] = []
        self.skipped: list[int] = []
        self.blocked: set[int] = set()
        self.reported: set[int] = set()
        self.confirmed: dict[int, bool] = {}
        self._pending: dict[int, float] = {}
        self.awaiting: dict[int, tuple[float, float, float]] = {}
        self.represses: dict[int, int] = dict.fromkeys(nails, 0)
        self.armed_nail: int | None = None
        self.attempt = Attempt()

    def begin_attempt(self, nail: int | None) -> None:
        """Count an approach of ``nail`` and start fresh contact bookkeeping."""
        if nail is not None:
            self.attempts[nail] += 1
        self.attempt = Attempt()

    def record_fire(
        self, nail: int, t: float, press_s: float, source: FireSource, p_G: np.ndarray
    ) -> None:
        """Record a fire of ``nail``.

        Parameters
        ----------
        nail : int
            The nail, from 1.
        t : float
            Autopilot clock at the fire (s).
        press_s : float
            How long the tip had been pressed with the relay closed (s).
        source : FireSource
            What counted the fire (the executive's press count or the nailer's report).
        p_G : ndarray, shape (3,)
            Estimated vehicle position in G (m), copied.
        """
        p = np.array(p_G, float)
        self.fires.append(NailFire(nail, t, press_s, self.attempts.get(nail, 0), source, p))

    def await_confirmation(self, nail: int, t_give_up: float) -> None:
        """Let a counted fire of ``nail`` wait for the nailer's report until ``t_give_up`` (s)."""
        if nail in self.reported:
            self.confirmed[nail] = True
        else:
            self._pending[nail] = t_give_up

    def unconfirmed_now(self, t: float) -> list[int]:
        """Settle the waiting fires at clock ``t`` (s); returns the nails that just timed out."""
        late: list[int] = []
        for nail, t_give_up in list(self._pending.items()):
            if nail in self.reported:
                self.confirmed[nail] = True
                del self._pending[nail]
            elif t > t_give_up:
                self.confirmed[nail] = False
                del self._pending[nail]
                late.append(nail)
        return late

    def fired_or_given_up(self) -> set[int]:
        """Nails that are done: fired or skipped."""
        return {f.nail for f in self.fires} | set(self.skipped)

    def collect_reports(self, nailer: Nailer) -> None:
        """Take the fires ``nailer`` reported since the last call."""
        for ev in nailer.poll_fired():
            nail = ev.nail if ev.nail is not None else self.armed_nail
            self.nailer_fires.append(FireEvent(ev.t, nail))
            if nail is not None:
                self.reported.add(nail)
