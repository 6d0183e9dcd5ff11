"""Nails per shingle for a mission of several shingles (a sortie): nails.csv and the summary.

A one-shingle mission has none of this (its files are as they were): every function returns
None for it.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TypedDict

from aeroroof.analysis.errors import NailResult
from aeroroof.guidance.mission_plan import MissionPlan

__all__ = ["ShingleRow", "nail_targets", "shingle_rows"]


class ShingleRow(TypedDict):
    """One shingle of a sortie: its nails planned, placed (fired, no air shot) and in band."""

    shingle: int
    plane: str
    course: int
    kind: str
    planned: int
    placed: int
    in_band: int
    air_shots: int


def nail_targets(plan: MissionPlan) -> list[tuple[int, str]] | None:
    """Per planned nail (in nail order), its roof-wide shingle number and plane id.

    Parameters
    ----------
    plan : MissionPlan
        The plan flown.

    Returns
    -------
    list of (int, str) or None
        None for a one-shingle mission.
    """
    if plan.mission.targets is None:
        return None
    return [(w.shingle, plan.planes[w.plane].id) for w in plan.windows]


def shingle_rows(plan: MissionPlan, nails: Sequence[NailResult]) -> list[ShingleRow] | None:
    """Nails planned, placed and in band per shingle, in flight order.

    Parameters
    ----------
    plan : MissionPlan
        The plan flown.
    nails : sequence of NailResult
        One per planned nail (nails.csv's rows).

    Returns
    -------
    list of ShingleRow or None
        None for a one-shingle mission.
    """
    tg = plan.mission.targets
    if tg is None:
        return None
    rows: dict[int, ShingleRow] = {
        s.number: ShingleRow(
            shingle=s.number,
            plane=s.plane,
            course=s.course,
            kind=s.kind,
            planned=0,
            placed=0,
            in_band=0,
            air_shots=0,
        )
        for s in tg.shingles
    }
    for w, n in zip(plan.windows, nails, strict=True):
        r = rows[w.shingle]
        r["planned"] += 1
        r["placed"] += int(n.fired and not n.air_shot)
        r["in_band"] += int(n.in_band)
        r["air_shots"] += int(n.air_shot)
    return list(rows.values())
