"""The executive's per-deck parts pointed at one plane of a multi-plane plan (a sortie).

The nail steps (roof normal, the tip-on-face deck, the thrust press's roof frame), the aborts'
roof normal and believed deck (hazards, deck footprint), the path guard and the gust standoff
each hold one deck. In a
multi-plane plan (:mod:`aeroroof.guidance.targets_plan`) the executive points them at the
plane of the plan segment under way: the nail's own plane while nailing, the next plane from
the turn above the roof on. Believed geometry only (the plan's planes).
"""

from __future__ import annotations

import numpy as np

from aeroroof.executive.aborts import AbortHandler
from aeroroof.executive.config import ExecutiveConfig
from aeroroof.executive.cursor import PlanCursor
from aeroroof.executive.guards import BelievedDeck
from aeroroof.executive.gust_standoff import GustStandoff
from aeroroof.executive.nailing import NailSteps
from aeroroof.executive.safe_paths import PathGuard
from aeroroof.guidance.plan import MissionPlan

__all__ = ["use_plane"]


def use_plane(
    plan: MissionPlan,
    k: int,
    nailing: NailSteps,
    aborts: AbortHandler,
    cursor: PlanCursor,
    config: ExecutiveConfig,
) -> None:
    """Point the per-deck parts at plane ``k`` of ``plan`` (module docstring).

    Parameters
    ----------
    plan : MissionPlan
        A multi-plane plan.
    k : int
        Index into ``plan.planes``.
    nailing, aborts, cursor : NailSteps, AbortHandler, PlanCursor
        The executive's parts, changed in place.
    config : ExecutiveConfig
        For the new path guard and gust standoff.
    """
    pl = plan.planes[k]
    n_G = np.asarray(pl.T_R2G.R[:, 2], float)
    nailing.roof_n_G, nailing.T_R2G = n_G, pl.T_R2G
    nailing.deck_length_m, nailing.deck_width_m = float(pl.length_m), float(pl.width_m)
    aborts.roof_n_G = n_G
    if nailing.press is not None:  # the thrust press pushes on this plane (same slope: sortie rule)
        nailing.press.R_R2G = np.asarray(pl.T_R2G.R, float)
    if aborts.deck is not None:
        deck = BelievedDeck.from_plan(plan, k)
        aborts.deck = deck
        cursor.guard = PathGuard(deck, config)
        if aborts.gust is not None:
            aborts.gust.standoff = GustStandoff(deck, config)
