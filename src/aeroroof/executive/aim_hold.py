"""The hold before an approach waits for the camera's aim gate (``--localisation vision|both``).

:class:`AimHold` is what the executive asks at the end of a hold that precedes an approach:
go on (the gate of :mod:`aeroroof.executive.reaim` is open: a fresh fix, the aim converged),
keep holding (the plan time waits at the hold's end), or, after ``aim.wait_limit_s``, skip
the nail (a retract to the next safety point, logged ``no_fix``): never a blind press. It
also names the nail the camera is for (the one worked on, or in a hold the next one).
"""

from __future__ import annotations

from aeroroof.executive.cursor import PlanCursor
from aeroroof.executive.ledger import NailLedger
from aeroroof.executive.machine import MissionMachine
from aeroroof.executive.paths import PlanIndex
from aeroroof.executive.reaim import AimGate
from aeroroof.executive.states import NAILING_STATES, MissionState, Reason
from aeroroof.guidance.plan import MissionPlan
from aeroroof.guidance.segments import Segment, SegmentKind
from aeroroof.interfaces import Setpoint, VehicleState

__all__ = ["AimHold"]

S = MissionState


class AimHold:
    """The aim gate's wait at a safety point (module doc).

    Parameters
    ----------
    aim : AimGate
        The gate.
    plan, index : MissionPlan, PlanIndex
        The plan and its look-ups.
    machine, cursor, ledger
        The executive's mission state, setpoint source and nail bookkeeping.
    """

    def __init__(
        self,
        aim: AimGate,
        plan: MissionPlan,
        index: PlanIndex,
        machine: MissionMachine,
        cursor: PlanCursor,
        ledger: NailLedger,
    ) -> None:
        self.aim, self.plan, self.index = aim, plan, index
        self.machine, self.cursor, self.ledger = machine, cursor, ledger
        self.wait_since: float | None = None

    def before_approach(self) -> bool:
        """Tell whether the plan segment under way is followed by an approach."""
        k = self.cursor.k + 1
        segs = self.plan.segments
        return k < len(segs) and segs[k].kind is SegmentKind.APPROACH

    def note(self, t: float) -> None:
        """Tell the gate the state and the nail the camera is for; a wait is per hold."""
        m = self.machine
        if m.state is S.HOLD and self.before_approach():
            nail = self.plan.segments[self.cursor.k + 1].nail
        else:
            nail = m.nail if m.state in NAILING_STATES else None
            self.wait_since = None
        self.aim.note_state(t, m.state, nail)

    def step(self, t: float, st: VehicleState, seg: Segment) -> Setpoint | None:
        """At the end of hold ``seg``: None to go on, else this tick's setpoint (module doc)."""
        aim, cur, m = self.aim, self.cursor, self.machine
        if m.state is not S.HOLD or not self.before_approach() or aim.ready(t):
            self.wait_since = None
            return None
        if self.wait_since is None:
            self.wait_since = t
        if t - self.wait_since <= aim.wait_limit_s:
            return cur.plan_setpoint(seg, cur.hold_at_end(t, seg))
        self.wait_since = None
        nail = self.plan.segments[cur.k + 1].nail
        assert nail is not None
        m.nail = nail
        self.ledger.skipped.append(nail)
        detail = f"{aim.describe(t)} after {aim.wait_limit_s:.1f} s at the safety point; skip"
        return cur.start_local(
            SegmentKind.RETRACT, st, self.index.next_p[nail], S.RETRACT, Reason.NO_FIX, detail,
            cur.next_in_plan(self.index.next_resume[nail]),
        )  # fmt: skip
