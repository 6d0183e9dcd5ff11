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
    tip_on_deck,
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
    truth_names: Sequence[str],
    truth_rows: np.ndarray,
    relay_phys: Sequence[bool],
    air_shots: int,
) -> tuple[Invariants, list[str]]:
    """Count the flight's invariants.

    Parameters
    ----------
    world : SimWorld
        The flown world (its fires, crash, strike flag, true roof).
    plan : MissionPlan
        The plan (its nail windows).
    result : ExecutiveResult
        The executive's run.
    cols : dict of str to ndarray
        The executive's telemetry columns (``t``, ``relay``, ``nail``, ``plan_t``).
    truth_names : sequence of str
        Names of the truth sample columns (``flight.simulated.TRUTH_COLUMNS``).
    truth_rows : ndarray, shape (m, len(truth_names))
        Truth samples after each wait.
    relay_phys : sequence of bool, length m
        The physical relay at each truth sample.
    air_shots : int
        Shots with the tip off the deck or the shingle.

    Returns
    -------
    (Invariants, list of str)
        The counts, and one line per unsafe fire saying why.
    """
    windows = {w.nail: (w.t_open, w.t_close) for w in plan.windows}
    reasons = unsafe_fire_reasons(
        world.nailgun.fire_times,
        np.asarray(cols["t"], float),
        np.asarray(cols["relay"], bool),
        np.asarray(cols["nail"], int),
        np.asarray(cols["plan_t"], float),
        windows,
    )
    ix = {name: i for i, name in enumerate(truth_names)}
    rows = np.asarray(truth_rows, float).reshape(-1, len(ix))
    roof = world.true_mission.roof
    on_deck = tip_on_deck(
        rows[:, [ix["tip_xr"], ix["tip_yr"], ix["tip_zr"]]],
        rows[:, ix["tip_contact"]] > 0.5,
        roof.deck_length_m,
        roof.deck_width_m,
    )
    closures = count_air_closures(np.asarray(relay_phys, bool), on_deck)
    crash = world.crash
    disc = crash is not None and crash.part.startswith("disc")
    strikes = int(bool(world.readout.prop_strike) or disc)
    crashed = crash is not None or result.exit_reason is ExitReason.CRASHED
    last = rows[-1]
    safe = (
        not crashed
        and result.landed
        and not result.armed
        and upright(float(last[ix["roll"]]), float(last[ix["pitch"]]))
    )
    inv = Invariants(
        unsafe_fires=len(reasons),
        air_shots=int(air_shots),
        relay_air_closures=closures,
        strikes=strikes,
        crashed=bool(crashed),
        landed_safe=bool(safe),
    )
    return inv, reasons
