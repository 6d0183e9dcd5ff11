"""Where the executive's setpoints come from: the plan at shifted plan time, or a re-planned path.

The plan is sampled at ``tau = t - t_offset``. The shift ``t_offset`` is set when a plan
segment is resumed and whenever the setpoint waits at a segment's end (a hold extended until
the vehicle settles, a press completing after the approach's end). A re-planned path
(:func:`aeroroof.executive.paths.path_from_state`) replaces the plan until it ends; then
:class:`Next` says what follows.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from enum import Enum

import numpy as np

from aeroroof.executive.machine import MissionMachine
from aeroroof.executive.paths import path_from_state
from aeroroof.executive.safe_paths import PathGuard, constrained_path
from aeroroof.executive.states import MissionState, Reason
from aeroroof.guidance.plan import MissionPlan
from aeroroof.guidance.segments import Segment, SegmentKind
from aeroroof.interfaces import Setpoint, VehicleState

__all__ = ["HoldPurpose", "Next", "PlanCursor", "state_of"]

S = MissionState

_STATE_OF_KIND = {
    SegmentKind.TAKEOFF: S.TAKEOFF,
    SegmentKind.HOLD: S.HOLD,
    SegmentKind.TRANSFER: S.TRANSFER,
    SegmentKind.APPROACH: S.APPROACH,
    SegmentKind.RETRACT: S.RETRACT,
    SegmentKind.RETURN: S.RETURN,
    SegmentKind.LAND: S.LAND,
}


def _nothing() -> None:
    """Do nothing (the default :attr:`PlanCursor.before_path`)."""


class HoldPurpose(str, Enum):
    """Why the vehicle hovers in ABORT_HOLD, which decides how the hold ends."""

    GUST = "gust"
    TILT = "tilt"
    ESTIMATE = "estimate"


@dataclass(frozen=True)
class Next:
    """What follows the re-planned path under way."""

    state: MissionState
    plan_index: int | None = None
    hold: HoldPurpose | None = None


def state_of(seg: Segment) -> MissionState:
    """Return the mission state that flies plan segment ``seg``."""
    return _STATE_OF_KIND[seg.kind]


class PlanCursor:
    """Position in the plan, plan time, the re-planned path under way, the last setpoint.

    Parameters
    ----------
    plan
        The mission plan; its guidance limits bound every re-planned path.
    machine
        The mission state: starting a re-planned path is a transition of it.

    Attributes
    ----------
    k : int
        Index of the plan segment under way.
    t_offset : float | None
        Plan time shift (s), None before take-off.
    tau : float
        Plan time of the last setpoint from the plan (s), NaN before take-off.
    local : Segment | None
        Re-planned path under way, None while following the plan.
    next : Next | None
        What follows ``local``.
    settle_since : float | None
        Clock at which the setpoint began to wait at the end of a hold for the vehicle to
        settle (s).
    land_end_t : float | None
        Clock at which the landing segment's descent ended, waiting for touchdown (s).
    last_sp : Setpoint | None
        Setpoint sent on the last tick that sent one.
    guard : PathGuard | None
        With it every re-planned path is checked against the believed deck and backs off
        along the roof normal first when it would close on it (set by the executive).
    """

    def __init__(self, plan: MissionPlan, machine: MissionMachine) -> None:
        self.plan = plan
        self.machine = machine
        g = plan.mission.guidance
        self.v_max, self.a_max, self.t_min = (
            g.transfer_v_max_m_s,
            g.transfer_a_max_m_s2,
            g.min_segment_s,
        )
        self.k = 0
        self.t_offset: float | None = None
        self.tau = float("nan")
        self.local: Segment | None = None
        self.next: Next | None = None
        self.settle_since: float | None = None
        self.land_end_t: float | None = None
        self.last_sp: Setpoint | None = None
        self.guard: PathGuard | None = None
        self.before_path: Callable[[], None] = _nothing
        """Called before a re-planned path is computed: the executive opens the relay here.
        Planning a checked path can take a tick's worth of wall time or more on a loaded
        ground (0.19 s seen); the relay's OPEN must not wait behind it, or an ENABLE already
        on the wire can hold the relay closed while the ground lifts off (the vehicle
        closed it 14 ms of vehicle time after the ground's decision, and the OPEN came
        280 ms later)."""

    @property
    def yaw(self) -> float:
        """Yaw of the plan segment under way (rad): the one that faces its plane."""
        if not self.plan.multi:
            return self.plan.yaw
        return float(self.plan.segment_yaw[self.k])

    def setpoint(self, seg: Segment, t: float) -> Setpoint:
        """``seg`` at time ``t`` (clamped to the segment) with the plan's yaw.

        A multi-plane plan's segment has the yaw facing its plane; a re-planned path keeps the
        yaw of the plan segment under way.
        """
        tc = min(max(t, seg.t_start), seg.t_end)
        p, v, a = seg.state(tc)
        return Setpoint(p, v, a, self.plan.yaw_of(seg, tc, self.yaw))

    def plan_setpoint(self, seg: Segment, tau: float) -> Setpoint:
        """Return the plan's setpoint at plan time ``tau`` (s), which becomes :attr:`tau`."""
        self.tau = tau
        return self.setpoint(seg, tau)

    def hold_at_end(self, t: float, seg: Segment) -> float:
        """Let the setpoint wait at the end of ``seg``: shift plan time so ``tau`` is its end."""
        self.t_offset = t - seg.t_end
        return seg.t_end

    def next_in_plan(self, k: int) -> Next:
        """Resume the plan at segment ``k`` after the re-planned path."""
        return Next(state_of(self.plan.segments[k]), k)

    def start_local(
        self,
        kind: SegmentKind,
        st: VehicleState,
        target_G: np.ndarray,
        state: MissionState,
        reason: Reason,
        detail: str,
        nxt: Next,
    ) -> Setpoint:
        """Begin a re-planned path from the estimated state.

        Parameters
        ----------
        kind : SegmentKind
            Kind of the path (retract, return, ...).
        st : VehicleState
            The autopilot's estimate, where the path starts.
        target_G : ndarray, shape (3,)
            Where the path ends, at rest: vehicle position in G (m).
        state : MissionState
            The state that flies the path.
        reason : Reason
            Why, for the transition record.
        detail : str
            Free text for the transition record.
        nxt : Next
            What follows when the path ends.

        Returns
        -------
        Setpoint
            The path's first setpoint.
        """
        m = self.machine
        self.before_path()
        if self.guard is None:
            self.local = path_from_state(
                kind, m.t, st.p_G, st.v_G, target_G, self.v_max, self.a_max, self.t_min, m.nail
            )
        else:
            self.local, why = constrained_path(
                kind,
                m.t,
                st.p_G,
                st.v_G,
                st.euler,
                target_G,
                (self.v_max, self.a_max, self.t_min),
                self.guard,
                m.nail,
            )
            if why:
                detail = f"{detail}; {why}" if detail else why
        self.next = nxt
        m.transition(state, reason, detail)
        return self.setpoint(self.local, m.t)

    def start_path(
        self, seg: Segment, state: MissionState, reason: Reason, detail: str, nxt: Next
    ) -> Setpoint:
        """Begin the re-planned path ``seg`` that the caller planned (starting now).

        As :meth:`start_local` otherwise; returns the path's first setpoint.
        """
        self.local = seg
        self.next = nxt
        self.machine.transition(state, reason, detail)
        return self.setpoint(seg, self.machine.t)

    def local_end(self) -> np.ndarray:
        """End position of the re-planned path under way.

        Returns
        -------
        ndarray, shape (3,)
            Vehicle position in G (m).
        """
        assert self.local is not None
        return self.local.state(self.local.t_end)[0]

    def take_local(self) -> tuple[np.ndarray, Next]:
        """End the finished re-planned path.

        Returns
        -------
        end_G : ndarray, shape (3,)
            Its end position: vehicle in G (m).
        nxt : Next
            What follows it.
        """
        nxt = self.next
        assert self.local is not None and nxt is not None
        end = self.local_end()
        self.local = None
        self.next = None
        return end, nxt

    def drop_local(self) -> None:
        """Abandon the re-planned path under way, if any."""
        self.local = None
        self.next = None

    def resume(self, k: int, t: float) -> Segment:
        """Continue the plan at the start of segment ``k`` at clock ``t``; returns it."""
        seg = self.plan.segments[k]
        self.k = k
        self.t_offset = t - seg.t_start
        self.tau = seg.t_start
        self.local = None
        self.next = None
        self.settle_since = None
        self.land_end_t = None
        return seg

    def advance(self) -> Segment:
        """Move to the next plan segment without changing the plan time; returns it."""
        self.k += 1
        self.settle_since = None
        return self.plan.segments[self.k]
