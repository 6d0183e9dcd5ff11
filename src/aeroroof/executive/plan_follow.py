"""Flying the plan between re-planned paths: segment ends, holds that wait to settle, resumes.

:class:`PlanFollower` is the executive's nominal-flight step: it samples the plan at the plan
time, hands the nailing states to :class:`~aeroroof.executive.nailing.NailSteps`, moves on at
each segment's end (a hold only once the vehicle has settled at it, or the camera's aim gate
lets it: :class:`~aeroroof.executive.aim_hold.AimHold`), freezes the plan time while a hold
waits (a gust hold when it waits too long), and resumes the plan after a re-planned path
(:meth:`PlanFollower.finish_local`). Every change of state goes through the shared
:class:`~aeroroof.executive.machine.MissionMachine`.
"""

from __future__ import annotations

from aeroroof.executive.aborts import AbortHandler
from aeroroof.executive.aim_hold import AimHold
from aeroroof.executive.config import ExecutiveConfig
from aeroroof.executive.cursor import HoldPurpose, Next, PlanCursor, state_of
from aeroroof.executive.ledger import NailLedger
from aeroroof.executive.machine import MissionMachine
from aeroroof.executive.monitors import tracking_error
from aeroroof.executive.nailing import NailSteps
from aeroroof.executive.states import NAILING_STATES, MissionState, Reason
from aeroroof.guidance.plan import MissionPlan
from aeroroof.guidance.segments import Segment, SegmentKind
from aeroroof.interfaces import Setpoint, VehicleState

__all__ = ["PlanFollower"]

S = MissionState


class PlanFollower:
    """The plan-following step of the executive (module doc).

    Parameters
    ----------
    plan, config
        The mission plan and the executive's limits (settle tolerances, extension).
    machine, cursor, ledger
        The executive's mission state, setpoint source and nail bookkeeping.
    nailing, aborts
        The nailing states' steps and the abort handler (landing, holds, returns).
    aim
        The camera's aim gate at the hold before an approach, or None (motion capture).
    """

    def __init__(
        self,
        plan: MissionPlan,
        config: ExecutiveConfig,
        machine: MissionMachine,
        cursor: PlanCursor,
        ledger: NailLedger,
        nailing: NailSteps,
        aborts: AbortHandler,
        aim: AimHold | None,
    ) -> None:
        self.plan, self.config = plan, config
        self.machine, self.cursor, self.ledger = machine, cursor, ledger
        self.nailing, self.aborts, self.aim = nailing, aborts, aim

    def resume(self, k: int, state: MissionState, reason: Reason, detail: str = "") -> None:
        """Resume the plan at the start of segment ``k`` in ``state``."""
        m = self.machine
        seg = self.cursor.resume(k, m.t)
        m.nail = seg.nail
        if state is S.APPROACH:
            self.ledger.begin_attempt(m.nail)
        m.transition(state, reason, detail)

    def finish_local(self, st: VehicleState) -> None:
        """End the re-planned path under way: back to the plan, a hold, or the return."""
        end, nxt = self.cursor.take_local()
        if nxt.plan_index is not None:
            self.resume(nxt.plan_index, nxt.state, Reason.PLAN_SEGMENT_DONE)
        elif nxt.state is S.ABORT_HOLD:
            self.aborts.enter_hold(end, nxt.hold)
        else:
            self.aborts.start_return(st, Reason.PLAN_SEGMENT_DONE, "")

    def step(self, t: float, st: VehicleState, switch: bool) -> Setpoint | None:
        """One tick of nominal flight along the plan: this tick's setpoint (None: none)."""
        m, cur = self.machine, self.cursor
        assert cur.t_offset is not None
        seg = self.plan.segments[cur.k]
        tau = t - cur.t_offset
        if m.state in NAILING_STATES:
            return self.nailing.step(t, st, switch, seg, tau)
        if tau >= seg.t_end:
            if seg.kind is SegmentKind.LAND:
                return self.aborts.landing(t, st, seg)
            wait = self.aim.step(t, st, seg) if self.aim is not None else None
            if wait is not None:
                return wait
            if seg.kind is SegmentKind.HOLD and not self._settled(seg, st):
                tau = self._extend_hold(t, st, seg)
                if m.state is not S.HOLD:
                    return cur.setpoint(cur.local, t) if cur.local is not None else None
            else:
                settled = seg.kind is SegmentKind.HOLD
                seg = self._advance(Reason.SETTLED if settled else Reason.PLAN_SEGMENT_DONE)
        return cur.plan_setpoint(seg, tau)

    def _advance(self, reason: Reason) -> Segment:
        """Move to the next plan segment without changing the plan time; returns it.

        ``reason`` is SETTLED at the end of a hold (logged with detail ``"settled"``), else
        PLAN_SEGMENT_DONE.
        """
        m = self.machine
        seg = self.cursor.advance()
        state = state_of(seg)
        m.nail = seg.nail
        if state is S.APPROACH:
            self.ledger.begin_attempt(m.nail)
        m.transition(state, reason, "settled" if reason is Reason.SETTLED else "")
        return seg

    def _settled(self, seg: Segment, st: VehicleState) -> bool:
        sp = self.cursor.setpoint(seg, seg.t_end)
        ep, ev = tracking_error(sp, st)
        c = self.config
        return ep <= c.settle_position_tol_m and ev <= c.settle_velocity_tol_m_s

    def _extend_hold(self, t: float, st: VehicleState, seg: Segment) -> float:
        """Wait at the hold's end (plan time frozen) until settled; a gust hold if too long."""
        cur = self.cursor
        if cur.settle_since is None:
            cur.settle_since = t
        cur.hold_at_end(t, seg)
        waited = t - cur.settle_since
        if waited > self.config.max_settle_extension_s:
            sp = cur.setpoint(seg, seg.t_end)
            ep, ev = tracking_error(sp, st)
            detail = f"not settled after {waited:.2f} s: error {ep:.3f} m, {ev:.3f} m/s"
            self.aborts.abort(
                Reason.NOT_SETTLED, detail, st, Next(S.ABORT_HOLD, None, HoldPurpose.GUST)
            )
        return seg.t_end
