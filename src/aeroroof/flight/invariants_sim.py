"""The invariants of a simulated flight (:mod:`aeroroof.flight.invariants`) from its world.

Reads the simulator's truth (fires, the physical relay, the tip, the crash) next to the
executive's record (its relay command, nail and plan time per tick) and counts.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np

from aeroroof.executive.record import ExecutiveResult
from aeroroof.executive.states import ExitReason
from aeroroof.flight.invariants import (
    Invariants,
    count_air_closures,
    unsafe_fire_reasons,
    upright,
)
from aeroroof.guidance.plan import MissionPlan

if TYPE_CHECKING:
    from aeroroof.sim.world import SimWorld

__all__ = ["flight_invariants"]


def flight_invariants(
    world: SimWorld,
    plan: MissionPlan,
    result: ExecutiveResult,
    cols: dict[str, np.ndarray],
    truth: tuple[Sequence[float], Sequence[bool], np.ndarray],
    final_roll_pitch: tuple[float, float],
    air_shots: int,
    grace_s: float = 0.0,
) -> tuple[Invariants, list[str]]:
    """Count the flight's invariants.

    Parameters
    ----------
    world : SimWorld
        The flown world (its fires, crash, strike flag).
    plan : MissionPlan
        The plan (its nail windows).
    result : ExecutiveResult
        The executive's run.
    cols : dict of str to ndarray
        The executive's telemetry columns (``t``, ``relay``, ``nail``, ``plan_t``).
    truth : (sequence of float, sequence of bool, ndarray of bool)
        The truth samples taken after each wait: sim time (s), the physical relay, and
        :func:`~aeroroof.flight.invariants.tip_on_deck` (each of length m).
    final_roll_pitch : (float, float)
        The true roll and pitch at the end (rad).
    air_shots : int
        Shots with the tip off the deck or the shingle.
    grace_s : float
        The executive's ``window_grace_s`` (s): the window is judged on the autopilot clock
        as its length plus this from the tick it opened (:func:`unsafe_fire_reasons`).

    Returns
    -------
    (Invariants, list of str)
        The counts, and one line per unsafe fire saying why.
    """
    windows = {w.nail: (w.t_open, w.t_close) for w in plan.windows}
    exec_t = np.asarray(cols["t"], float)
    exec_relay = np.asarray(cols["relay"], bool)
    reasons = unsafe_fire_reasons(
        world.nailgun.fire_times,
        exec_t,
        exec_relay,
        np.asarray(cols["nail"], int),
        np.asarray(cols["plan_t"], float),
        windows,
        grace_s,
    )
    t_truth, relay_phys, on_deck = truth
    k = np.searchsorted(exec_t, np.asarray(t_truth, float) + 1e-9, side="right") - 1
    commanded = np.where(k >= 0, exec_relay[np.maximum(k, 0)], False)  # the command in force
    closures = count_air_closures(np.asarray(relay_phys, bool) & commanded, on_deck)
    crash = world.crash
    # A rotor part (a disc or the arm carrying it) meeting anything is a strike: the crash
    # record names the first part in contact only, so an arm first with a disc in the same
    # tick still counts.
    rotor_part = crash is not None and crash.part.startswith(("disc", "arm"))
    strikes = int(bool(world.readout.prop_strike) or rotor_part)
    crashed = crash is not None or result.exit_reason is ExitReason.CRASHED
    # the truth, not the executive's last report: a dead ground station's reads are stale
    safe = not crashed and world.landed and not world.armed and upright(*final_roll_pitch)
    inv = Invariants(
        unsafe_fires=len(reasons),
        air_shots=int(air_shots),
        relay_air_closures=closures,
        strikes=strikes,
        crashed=bool(crashed),
        landed_safe=bool(safe),
    )
    return inv, reasons
