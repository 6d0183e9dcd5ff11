"""Run the nailing executive to the end: the one place both backends build and run it.

``aeroroof simulate`` (:func:`aeroroof.flight.simulated.simulate_mission`) and ``aeroroof fly``
(:func:`aeroroof.mavlink.ground.fly.fly_mission`) hand their :class:`~aeroroof.interfaces.Autopilot`
and :class:`~aeroroof.interfaces.Nailer` to :func:`run_executive`; what differs between them
(the autopilot, the nailer, the relay-hold margin) is an argument.
"""

from __future__ import annotations

from aeroroof.executive.config import ExecutiveConfig
from aeroroof.executive.executive import NailingExecutive
from aeroroof.executive.reaim import AimGate
from aeroroof.executive.record import ExecutiveResult
from aeroroof.guidance.plan import MissionPlan
from aeroroof.interfaces import Autopilot, Nailer

__all__ = ["MAX_TIME_FACTOR", "run_executive"]

MAX_TIME_FACTOR = 3.0
"""Default time limit of a run in planned durations (retries and abort paths included)."""


def run_executive(
    plan: MissionPlan,
    autopilot: Autopilot,
    nailer: Nailer,
    config: ExecutiveConfig | None = None,
    max_time_s: float | None = None,
    aim: AimGate | None = None,
) -> ExecutiveResult:
    """Build the :class:`~aeroroof.executive.executive.NailingExecutive` and run it to the end.

    Parameters
    ----------
    plan
        The mission plan the executive follows.
    autopilot
        The vehicle (simulated or over MAVLink); its clock paces the run.
    nailer
        The nailgun's relay and switch.
    config
        Executive limits; :class:`~aeroroof.executive.config.ExecutiveConfig` defaults when
        None.
    max_time_s
        Stop after this long on the autopilot clock (s) from the first tick if no terminal
        state was reached; default :data:`MAX_TIME_FACTOR` x ``plan.duration``.
    aim
        The camera's aim gate (``--localisation vision|both``); None: none.

    Returns
    -------
    ExecutiveResult
        Transitions, fires, telemetry and the outcome of the run.
    """
    executive = NailingExecutive(plan, autopilot, nailer, config or ExecutiveConfig(), aim)
    limit = max_time_s if max_time_s is not None else MAX_TIME_FACTOR * plan.duration
    return executive.run(limit)
