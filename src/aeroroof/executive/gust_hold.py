"""The executive's reaction to a gust beyond the limits: step out to a standoff, hold, go back.

:class:`GustHold` carries out the ``RETRACT_HOLD_UNTIL_CALM`` outcome (a gust, or a hold that
does not settle) with the standoff geometry of :mod:`aeroroof.executive.gust_standoff`:

1. ABORT_RETRACT: the setpoint steps from the estimated position out along the roof normal to
   the standoff height (a step, as :meth:`AbortHandler.abort_away` does: the autopilot climbs
   and backs off as fast as its limits let it, instead of lagging a path).
2. ABORT_HOLD: hover at the anchor, which gives way to the blown vehicle
   (:func:`~aeroroof.executive.gust_standoff.leash_anchor`); calm for ``calm_s`` (tracking
   within the settle tolerances, tilt within ``max_tilt_deg``) ends it.
3. Calm, and a gust resume left (``max_gust_resumes``): TRANSFER via the next nail's standoff
   point, in along the roof normal to its safety point, and the plan resumes there; no nail
   left or nailing disabled: RETURN via the hold waypoint's standoff point, then LAND. Resumes
   used up, or not calm within ``gust_hold_timeout_s``: ABORT_RETURN the same way, ABORT_LAND.

A gust also blows through the other aborts: in a gust the vehicle often tilts past
``max_tilt_deg``, or its predicted clearance trips, before the tracking error has lasted
``gust_persist_s``. A tilt abort near the deck (APPROACH to RETRACT) therefore steps out to the
standoff too, with nailing disabled (its hold ends in ABORT_RETURN): its retract to the safety
point passed 7-8 cm from the deck by the path check, and a 12 m/s gust put an arm on a 10 deg
deck 0.6 s into it (tuning seed 44963). Elsewhere the timed hover of those aborts (25 cm off
the deck, or 0.3 m back) and their return may meet the rest of the gust.
:meth:`GustHold.escalation` watches their abort states for the same tracking error
(:data:`ESCALATION_SCOPE`); the hold it starts never resumes nailing (those aborts disabled
it) and ends in ABORT_RETURN via the standoff points.
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np

from aeroroof.executive.config import ExecutiveConfig
from aeroroof.executive.cursor import HoldPurpose, Next, PlanCursor
from aeroroof.executive.faults import Fault
from aeroroof.executive.gust_standoff import GustStandoff, leash_anchor, standoff_path
from aeroroof.executive.hazards import path_hazard
from aeroroof.executive.ledger import NailLedger
from aeroroof.executive.machine import MissionMachine
from aeroroof.executive.monitors import tracking_error
from aeroroof.executive.paths import PlanIndex
from aeroroof.executive.states import MissionState, Reason
from aeroroof.geometry.rotations import matrix_from_euler_zyx
from aeroroof.guidance.segments import SegmentKind
from aeroroof.interfaces import Setpoint, VehicleState

__all__ = ["ESCALATION_SCOPE", "GustHold"]

S = MissionState

ESCALATION_SCOPE = frozenset({S.ABORT_RETRACT, S.ABORT_HOLD, S.ABORT_RETURN})
"""Abort states in which a gust turns the abort's hover (or return) into the gust hold: the
timed hover (HoldPurpose.TILT, after excessive tilt or a predicted strike), its retract, and
every abort return; not the loss hold (HoldPurpose.ESTIMATE) or the gust hold's own step. In
the retract only the position error counts: a retract from a tilted, moving vehicle lags its
path in velocity without any wind (set1 at 15 deg in the ideal world: 0.19 m, 0.67 m/s), a
blown one leaves it by metres."""


class GustHold:
    """The gust abort, its hold at the standoff and the way back.

    Parameters
    ----------
    standoff
        Standoff geometry (believed deck, height, roof normal).
    index
        Plan look-ups (safety points, hold waypoint, landing segment).
    config
        ``calm_s``, settle tolerances, ``max_tilt_deg``, ``max_gust_resumes``,
        ``gust_hold_timeout_s``, ``gust_leash_m``.
    machine, cursor, ledger
        The executive's mission state, setpoint source and nail bookkeeping.

    Attributes
    ----------
    resumes : int
        Times the mission has continued after a gust hold.
    """

    def __init__(
        self,
        standoff: GustStandoff,
        index: PlanIndex,
        config: ExecutiveConfig,
        machine: MissionMachine,
        cursor: PlanCursor,
        ledger: NailLedger,
    ) -> None:
        self.standoff = standoff
        self.index = index
        self.config = config
        self.machine = machine
        self.cursor = cursor
        self.ledger = ledger
        self.resumes = 0
        self._calm_since: float | None = None
        self._blown_since: float | None = None
        # The path the escalation watches and whether the vehicle has tracked it within the
        # gust limits yet: a gust blows a vehicle off a path it was following; a deliberate
        # setpoint step (the way out after an estimate loss) starts beyond the limits and is
        # no gust until it has once been caught up with.
        self._watched_path: object | None = None
        self._acquired = False

    def escalation(
        self,
        t: float,
        st: VehicleState,
        state: MissionState,
        purpose: HoldPurpose | None,
        last_sp: Setpoint | None,
    ) -> Fault | None:
        """Detect a gust during another abort: a lasting tracking error beyond the gust limits.

        Parameters
        ----------
        t : float
            Autopilot clock (s).
        st : VehicleState
            The estimate.
        state : MissionState
            Executive state before this tick's step.
        purpose : HoldPurpose or None
            What the hover of the abort under way is for (the retract's next hold, or the
            hold's purpose); ignored on an abort return.
        last_sp : Setpoint or None
            Setpoint sent on the previous tick.

        Returns
        -------
        Fault or None
            Reason GUST with the numbers, once the error has lasted ``gust_persist_s``.
        """
        c = self.config
        watched = state is S.ABORT_RETURN or (
            state in ESCALATION_SCOPE and purpose is HoldPurpose.TILT
        )
        if not watched or last_sp is None:
            self._blown_since = None
            return None
        if self.cursor.local is not self._watched_path:
            self._watched_path, self._acquired = self.cursor.local, False
        ep, ev = tracking_error(last_sp, st)
        v_limit = math.inf if state is S.ABORT_RETRACT else c.max_velocity_error_m_s
        if ep <= c.max_position_error_m and ev <= v_limit:
            self._blown_since = None
            self._acquired = True
            return None
        if not self._acquired:
            return None
        if self._blown_since is None:
            self._blown_since = t
        if t - self._blown_since < c.gust_persist_s:
            return None
        self._blown_since = None
        detail = (
            f"in {state.value}: tracking error {ep:.3f} m (limit {c.max_position_error_m}), "
            f"{ev:.3f} m/s (limit {c.max_velocity_error_m_s}) for {c.gust_persist_s} s"
        )
        return Fault(Reason.GUST, detail)

    def abort(self, reason: Reason, detail: str, st: VehicleState) -> None:
        """Leave nominal flight for the gust hold: step the setpoint out to the standoff."""
        m, cur = self.machine, self.cursor
        m.note_abort(reason)
        self._calm_since = None
        target = self.standoff.point(np.asarray(st.p_G, float))
        out = float(np.linalg.norm(target - np.asarray(st.p_G, float)))
        step = replace(st, p_G=target, v_G=np.zeros(3))
        detail += (
            f"; setpoint stepped {out:.2f} m out along the roof normal to the standoff "
            f"(altitude {self.standoff.height_m:.2f} m)"
        )
        nxt = Next(S.ABORT_HOLD, None, HoldPurpose.GUST)
        cur.start_local(SegmentKind.RETRACT, step, target, S.ABORT_RETRACT, reason, detail, nxt)

    def hold(
        self, t: float, st: VehicleState, anchor_G: np.ndarray, held_s: float
    ) -> tuple[Setpoint | None, np.ndarray]:
        """One tick of the gust hold.

        Parameters
        ----------
        t : float
            Autopilot clock (s).
        st : VehicleState
            The estimate.
        anchor_G : ndarray, shape (3,)
            The hold's anchor (G, m).
        held_s : float
            Time in ABORT_HOLD so far (s).

        Returns
        -------
        (Setpoint | None, ndarray)
            The setpoint (the hold's, or the first of the path that ends the hold), and the
            anchor after this tick (G, m, shape (3,)).
        """
        c = self.config
        anchor = leash_anchor(anchor_G, np.asarray(st.p_G, float), self.standoff, c.gust_leash_m)
        sp = Setpoint(anchor.copy(), np.zeros(3), np.zeros(3), self.cursor.yaw)
        ep, ev = tracking_error(sp, st)
        calm = (
            ep <= c.settle_position_tol_m
            and ev <= c.settle_velocity_tol_m_s
            and st.tilt <= c.max_tilt
        )
        if not calm:
            self._calm_since = None
        elif self._calm_since is None:
            self._calm_since = t
        if self._calm_since is not None and t - self._calm_since >= c.calm_s:
            if not self.machine.nailing_enabled:  # a hold that another abort's gust began
                detail = f"calm for {c.calm_s} s; nailing disabled"
                return self._home(st, S.ABORT_RETURN, Reason.CALM, detail), anchor
            if self.resumes < c.max_gust_resumes:
                self.resumes += 1
                return self._resume(st), anchor
            detail = f"calm, but {c.max_gust_resumes} gust resumes used"
            return self._home(st, S.ABORT_RETURN, Reason.CALM, detail), anchor
        if held_s >= c.gust_hold_timeout_s:
            detail = f"not calm after {held_s:.2f} s"
            return self._home(st, S.ABORT_RETURN, Reason.HOLD_TIMEOUT, detail), anchor
        return sp, anchor

    # ----------------------------------------------------------------------------- the way back
    def _resume(self, st: VehicleState) -> Setpoint:
        m = self.machine
        done = self.ledger.fired_or_given_up()
        remaining = [i for i in self.index.nails if i not in done]
        detail = f"calm for {self.config.calm_s} s"
        m.nail = None
        if not remaining:
            return self._home(st, S.RETURN, Reason.CALM, detail + "; no nails left")
        j = remaining[0]
        safety = self.index.safety_p[j]
        via = [self.standoff.point(st.p_G), self.standoff.point(safety), safety]
        nxt = self.cursor.next_in_plan(self.index.retry_resume[j])
        detail += f"; continue with nail {j} via its standoff point"
        return self._fly(SegmentKind.TRANSFER, st, via, S.TRANSFER, Reason.CALM, detail, nxt)

    def _home(self, st: VehicleState, state: MissionState, reason: Reason, detail: str) -> Setpoint:
        """RETURN (then LAND) or ABORT_RETURN (then ABORT_LAND) via the waypoint's standoff."""
        w = self.index.waypoint_p
        via = [self.standoff.point(st.p_G), self.standoff.point(w), w]
        land = S.LAND if state is S.RETURN else S.ABORT_LAND
        detail += "; home via the hold waypoint's standoff point"
        nxt = Next(land, self.index.land)
        return self._fly(SegmentKind.RETURN, st, via, state, reason, detail, nxt)

    def _fly(
        self,
        kind: SegmentKind,
        st: VehicleState,
        via: list[np.ndarray],
        state: MissionState,
        reason: Reason,
        detail: str,
        nxt: Next,
    ) -> Setpoint:
        cur = self.cursor
        limits = (cur.v_max, cur.a_max, cur.t_min)
        seg = standoff_path(kind, self.machine.t, st.p_G, st.v_G, via, limits)
        R = matrix_from_euler_zyx(*(float(a) for a in st.euler))
        why = path_hazard(seg, R, self.standoff.deck, self.config)
        if why is not None:  # by construction it should not; say so if it does (never silent)
            detail += f"; path check: {why}"
        return cur.start_path(seg, state, reason, detail, nxt)
