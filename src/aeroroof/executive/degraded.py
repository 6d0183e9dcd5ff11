"""Loss of thrust authority (a lost motor, a sagging battery): detect it, and the way out.

A multirotor that has lost a motor, or whose pack sags under load, first shows it as a sink:
the estimate descends faster than the setpoint asks and falls below it, although the
position loop is asking for more thrust. ArduCopter's own check (``Copter::thrust_loss_check``
in ArduCopter/crash_check.cpp) waits for a full second of descent at >= 90 % throttle before
it sets the mixer's thrust boost; next to a roof that is too late, and the throttle is not in
the telemetry a ground station reads here. :class:`SinkMonitor` therefore watches what the
ground station does see: the estimate's vertical velocity and height against the setpoint it
sent (``reference/ardupilot.md``, controller chain: the vertical loop is position P ->
velocity P -> acceleration PID, so a sustained sink below the setpoint means the thrust the
loop asks for is not there).

The way out (:func:`away_target`) is *away* from the roof along the horizontal, at the height
the vehicle has now: a degraded vehicle cannot be asked to climb (the safety point and the
roof normal both lie above it on a steep roof), and the retract to the safety point goes back
toward the roof side. Moving horizontally by ``d`` away from a roof of slope alpha adds
``d sin(alpha)`` of clearance from the deck's plane whatever the height does; a sink of ``h``
takes ``h cos(alpha)`` away, so at 45 deg a horizontal step larger than the sink keeps the
rotors clear.
"""

from __future__ import annotations

import math

import numpy as np

from aeroroof.executive.config import ExecutiveConfig
from aeroroof.executive.faults import Fault
from aeroroof.executive.states import MissionState, Reason
from aeroroof.interfaces import Setpoint, VehicleState

__all__ = [
    "MAX_DEGRADED_ABORTS",
    "MIN_HORIZONTAL_NORMAL",
    "SINK_SCOPE",
    "SinkMonitor",
    "away_target",
]

S = MissionState

SINK_SCOPE = frozenset({S.HOLD, S.TRANSFER, S.APPROACH, S.RETURN})
"""States in which a sink below the setpoint is a loss of authority. Not TAKEOFF (ground
effect and the gear leaving the ground), not CONTACT or FIRED (the deck pushes back on the
tip), not RETRACT (after a press the vertical integrator, wound down against the deck, lets
a healthy vehicle sag ~10 cm below the retract: ideal world, set2, 30 deg, seed 0), not the
abort states (already the way out; watching the abort return changed the ideal world's
estimate_loss flight, whose return follows a reacquired estimate, not a lost thrust).
A low battery takes the degraded way out from every nominal state (aborts.py)."""

MAX_DEGRADED_ABORTS = 2
"""Lost-authority faults per flight: each steps further away; more would never reach home."""

MIN_HORIZONTAL_NORMAL = math.sin(math.radians(10.0))
"""Below this horizontal share of the roof normal (a roof flatter than 10 deg) a horizontal
step gains too little clearance (< 17 % of the step): :func:`away_target` gives None and the
abort falls back to its usual path."""


def away_target(p_G: np.ndarray, roof_normal_G: np.ndarray, distance_m: float) -> np.ndarray | None:
    """Where a degraded vehicle goes: ``distance_m`` horizontally away from the roof, same height.

    Parameters
    ----------
    p_G : ndarray, shape (3,)
        Estimated vehicle position in G, NED (m).
    roof_normal_G : ndarray, shape (3,)
        Unit roof normal z_R in G (into the roof).
    distance_m : float
        Horizontal distance to move (m), > 0.

    Returns
    -------
    ndarray, shape (3,) or None
        The target in G (m), at the height of ``p_G`` (no climb asked); None when the roof is
        flatter than :data:`MIN_HORIZONTAL_NORMAL` allows (no horizontal way away).
    """
    n = np.asarray(roof_normal_G, float)
    h = -n[:2]  # away from the roof, in the horizontal plane
    nh = float(math.hypot(h[0], h[1]))
    if nh < MIN_HORIZONTAL_NORMAL:
        return None
    p = np.array(p_G, float)
    p[0] += distance_m * h[0] / nh
    p[1] += distance_m * h[1] / nh
    return p


class SinkMonitor:
    """Detects a sink below the setpoint that lasts: the vehicle lacks the thrust it asks for.

    Parameters
    ----------
    config
        ``degraded_sink_m_s``, ``degraded_low_m``, ``degraded_persist_s``.
    """

    def __init__(self, config: ExecutiveConfig) -> None:
        self.config = config
        self._since: float | None = None
        self._count = 0

    def sinking(self, est: VehicleState, last_sp: Setpoint | None) -> bool:
        """Whether the estimate sinks faster than the setpoint by ``degraded_sink_m_s`` now."""
        c = self.config
        if not c.degraded_monitor or last_sp is None or not est.position_healthy:
            return False
        return float(est.v_G[2] - last_sp.v_G[2]) > c.degraded_sink_m_s

    def check(
        self, state: MissionState, t: float, est: VehicleState, last_sp: Setpoint | None
    ) -> Fault | None:
        """One tick: the fault LOST_AUTHORITY once the sink has lasted, else None.

        Parameters
        ----------
        state
            Executive state before this tick's step; only :data:`SINK_SCOPE` is watched.
        t
            Autopilot clock now (s).
        est
            The autopilot's estimate (a stale or unhealthy one is the other monitors').
        last_sp
            The setpoint sent on the previous tick (G, NED), None if none.
        """
        c = self.config
        if (
            not c.degraded_monitor
            or state not in SINK_SCOPE
            or self._count >= MAX_DEGRADED_ABORTS
            or last_sp is None
            or not est.position_healthy
        ):
            self._since = None
            return None
        # NED: down is positive, so both are positive when the vehicle sinks below the setpoint
        sink = float(est.v_G[2] - last_sp.v_G[2])
        low = float(est.p_G[2] - last_sp.p_G[2])
        if sink <= c.degraded_sink_m_s or low <= c.degraded_low_m:
            self._since = None
            return None
        if self._since is None:
            self._since = t
        if t - self._since < c.degraded_persist_s:
            return None
        detail = (
            f"sinking {sink:.2f} m/s faster than the setpoint (limit {c.degraded_sink_m_s}) "
            f"and {low:.3f} m below it (limit {c.degraded_low_m}) for {t - self._since:.2f} s"
        )
        self._since = None
        self._count += 1
        return Fault(Reason.LOST_AUTHORITY, detail)
