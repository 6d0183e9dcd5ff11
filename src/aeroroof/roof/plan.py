"""Plan a whole roof: lay out every plane, flag what the vehicle cannot nail, split sorties.

:func:`plan_roof` is the one entry point (``aeroroof roof plan`` and ``bench/roof_plan.py``
call it). A plane steeper than ``max_nailing_slope_deg``, or one where the mission's reach
check (propeller clearance with the tooltip on a nail, config/reach.py) fails at its slope, is
laid out and drawn like the others but flagged ``steep``: its nails are left to hand nailing
and counted in the summary, never silently skipped. Numbers: shingles from 1 in lay order over
the whole roof, nails from 1 in the same order.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass
from typing import Any

import numpy as np

from aeroroof.config.models import MissionConfig
from aeroroof.config.reach import nailing_prop_clearance_m
from aeroroof.geometry.transforms import Transform
from aeroroof.guidance.targets_plan import plane_top_z_G
from aeroroof.roof.checks import plane_T_R2G
from aeroroof.roof.clearance import RoofLegs
from aeroroof.roof.costs import SegmentCosts, vehicle_points_G
from aeroroof.roof.energy import PowerModel, power_model
from aeroroof.roof.layout import LaidShingle, PlaneLayout, layout_plane
from aeroroof.roof.schema import DOUBLE_UNDERLAYMENT_RISE_IN_12, RoofFile
from aeroroof.roof.sorties import NailTable, Sortie, plan_sorties

__all__ = ["PlaneStatus", "RoofPlan", "plan_roof"]


@dataclass(frozen=True)
class PlaneStatus:
    """What the planner decided about one plane.

    Attributes
    ----------
    T_R2G : Transform
        The plane's roof frame in G.
    steep : bool
        Too steep for the vehicle: laid out, left to hand nailing.
    six_nails : bool
        Six nails a shingle (high wind or the slope).
    notes : tuple of str
        Reasons, for the summary (steep, double underlayment).
    """

    T_R2G: Transform
    steep: bool
    six_nails: bool
    notes: tuple[str, ...]


@dataclass(frozen=True)
class RoofPlan:
    """A planned roof.

    Attributes
    ----------
    roof : RoofFile
        The roof.
    mission : MissionConfig
        Vehicle, tool, shingle and guidance used.
    layouts : list of PlaneLayout
        One per plane, in roof-file order.
    status : list of PlaneStatus
        One per plane.
    shingles : list of LaidShingle
        All pieces in lay order (shingle number = index + 1).
    first_nail : ndarray of int, shape (len(shingles),)
        Number of each shingle's first nail (nails numbered from 1 in lay order).
    table : NailTable
        The nails the vehicle flies to.
    table_nail_numbers : ndarray of int, shape (N,)
        Nail number of each table row.
    sorties : list of Sortie
        The flights.
    power : PowerModel
        Hover power and usable energy.
    plan_ms : float
        Wall time of :func:`plan_roof` (ms).
    """

    roof: RoofFile
    mission: MissionConfig
    layouts: list[PlaneLayout]
    status: list[PlaneStatus]
    shingles: list[LaidShingle]
    first_nail: np.ndarray
    table: NailTable
    table_nail_numbers: np.ndarray
    sorties: list[Sortie]
    power: PowerModel
    plan_ms: float

    @property
    def nail_count(self) -> int:
        """All nails laid out, steep planes included."""
        return int(sum(len(s.nails_R) for s in self.shingles))

    def summary(self) -> dict[str, Any]:
        """Return the figures of ``roof_summary.json`` (see README, roof plan outputs)."""
        flight = sum(s.flight_time_s for s in self.sorties)
        base = sum(s.baseline_time_s for s in self.sorties)
        energy = sum(s.energy_J for s in self.sorties)
        flown = int(sum(len(s.nail_rows) for s in self.sorties))
        turn = self.roof.rules.sorties.turnaround_s * max(0, len(self.sorties) - 1)
        steep = [
            {
                "plane": lay.spec.id,
                "slope_deg": round(lay.spec.slope_deg, 2),
                "shingles": len(lay.shingles),
                "nails": int(sum(len(s.nails_R) for s in lay.shingles)),
                "reason": "; ".join(st.notes),
            }
            for lay, st in zip(self.layouts, self.status, strict=True)
            if st.steep
        ]
        hand = [i + 1 for i, s in enumerate(self.shingles) if s.hand_nail]
        # deck-edge hand nails on the planes the vehicle nails (a steep plane's are all by hand)
        edge_hand = sum(
            s.hand_nail_count
            for lay, st in zip(self.layouts, self.status, strict=True)
            if not st.steep
            for s in lay.shingles
        )
        deck_area = sum(lay.deck.area for lay in self.layouts)
        return {
            "roof": self.roof.name,
            "planes": len(self.layouts),
            "deck_area_m2": round(deck_area, 2),
            "deck_area_sq_ft": round(deck_area / 0.3048**2, 1),
            "shingles": len(self.shingles),
            "shingles_full": sum(s.kind == "full" for s in self.shingles),
            "shingles_cut": sum(s.kind == "cut" for s in self.shingles),
            "starter_strips": sum(s.kind == "starter" for s in self.shingles),
            "nails": self.nail_count,
            "nails_by_vehicle": flown,
            "hand_nails": edge_hand,
            "hand_nail_margin_m": self.roof.rules.layout.deck_edge_margin_m,
            "sorties": len(self.sorties),
            "flight_time_s": round(flight, 1),
            "course_order_flight_time_s": round(base, 1),
            "energy_J": round(energy, 0),
            "energy_Wh": round(energy / 3600.0, 1),
            "hover_power_W": round(self.power.hover_power_W, 1),
            "usable_energy_per_sortie_J": round(self.power.usable_energy_J, 0),
            "world": self.power.world,
            "battery": self.power.battery,
            "usable_endurance_s": round(self.power.endurance_s, 3),
            "turnaround_s": self.roof.rules.sorties.turnaround_s,
            "nails_per_hour_airborne": round(3600.0 * flown / flight, 1) if flight else 0.0,
            "nails_per_hour_with_turnarounds": (
                round(3600.0 * flown / (flight + turn), 1) if flight else 0.0
            ),
            "roofer_nails_per_hour": [400, 800],
            "steep_regions": steep,
            "sorties_crossing_roof": [s.number for s in self.sorties if s.crosses_roof],
            "hand_nail_shingles": hand,
            "notes": sorted({n for st in self.status for n in st.notes if not st.steep}),
            "plan_ms": round(self.plan_ms, 1),
        }


def _status(roof: RoofFile, mission: MissionConfig, k: int, T_R2G: Transform) -> PlaneStatus:
    pl = roof.planes[k]
    rules = roof.rules.layout
    notes: list[str] = []
    steep = False
    if pl.slope_deg > rules.max_nailing_slope_deg:
        steep = True
        notes.append(
            f"slope {pl.slope_deg:.1f} deg above rules.layout.max_nailing_slope_deg "
            f"{rules.max_nailing_slope_deg:g}"
        )
    else:
        at = mission.model_copy(
            update={"roof": mission.roof.model_copy(update={"slope_deg": pl.slope_deg})}
        )
        clearance = nailing_prop_clearance_m(at)
        if clearance <= mission.tool.travel_m:
            steep = True
            notes.append(
                f"propellers {clearance:.3f} m from the deck at {pl.slope_deg:.1f} deg: need more "
                f"than the tool travel {mission.tool.travel_m:g} m (config/reach.py)"
            )
    if pl.rise_in_12 < DOUBLE_UNDERLAYMENT_RISE_IN_12:
        notes.append(f"plane {pl.id}: {pl.rise_in_12:.1f}/12 needs double underlayment")
    six = roof.high_wind or pl.slope_deg >= rules.six_nail_slope_deg
    return PlaneStatus(T_R2G=T_R2G, steep=steep, six_nails=six, notes=tuple(notes))


def plan_roof(roof: RoofFile, mission: MissionConfig) -> RoofPlan:
    """Lay out, flag and split a roof into sorties (module docstring).

    Parameters
    ----------
    roof : RoofFile
        The checked roof.
    mission : MissionConfig
        Vehicle, tool, shingle, guidance and ``sim.rotors`` (power) to plan with.

    Returns
    -------
    RoofPlan
        Everything the outputs are written from.
    """
    t0 = time.perf_counter()
    layouts: list[PlaneLayout] = []
    status: list[PlaneStatus] = []
    for k, pl in enumerate(roof.planes):
        st = _status(roof, mission, k, plane_T_R2G(pl))
        status.append(st)
        layouts.append(layout_plane(k, pl, mission.shingle, roof.rules.layout, st.six_nails))
    shingles = [s for lay in layouts for s in lay.shingles]
    counts = np.array([len(s.nails_R) for s in shingles], dtype=int)
    first_nail = 1 + np.concatenate([[0], np.cumsum(counts)[:-1]]).astype(int)

    rows_S, rows_B, shingle_of, numbers, plane_of = [], [], [], [], []
    entries: list[tuple[int, int, int, int]] = []
    n_rows = 0
    base = 0
    for lay, st in zip(layouts, status, strict=True):
        if st.steep:
            base += len(lay.shingles)
            continue
        # the vehicle's nails only: the deck-edge hand nails keep their numbers but no row
        nails_all = [s.vehicle_nails_R for s in lay.shingles]
        pl = lay.spec
        flat = np.concatenate(nails_all) if nails_all else np.empty((0, 2))
        S, B = vehicle_points_G(
            mission, st.T_R2G, math.radians(pl.yaw_deg), math.radians(pl.slope_deg), flat
        )
        at = 0
        for j, s in enumerate(lay.shingles):
            n = int(np.count_nonzero(s.vehicle_nail))
            if n:
                g = base + j
                entries.append((g, lay.index, s.course, n_rows))
                rows_S.append(S[at : at + n])
                rows_B.append(B[at : at + n])
                shingle_of += [g] * n
                plane_of += [lay.index] * n
                numbers += (first_nail[g] + np.flatnonzero(s.vehicle_nail)).tolist()
                n_rows += n
            at += n
        base += len(lay.shingles)
    ext = [np.ptp(np.asarray(lay.spec.outline_R_m, float), axis=0) for lay in layouts]
    table = NailTable(
        shingle_of=np.array(shingle_of, dtype=int),
        safety_G=np.concatenate(rows_S) if rows_S else np.empty((0, 3)),
        beyond_G=np.concatenate(rows_B) if rows_B else np.empty((0, 3)),
        shingles=entries,
        plane_of=np.array(plane_of, dtype=int),
        plane_psi=np.array([math.radians(lay.spec.yaw_deg) for lay in layouts]),
        plane_slope=np.array([math.radians(lay.spec.slope_deg) for lay in layouts]),
        # the rectangle each sortie file lists for a plane (roof/output.py): the outline's extent
        plane_top_z_G=np.array(
            [
                plane_top_z_G(st.T_R2G, float(e[0]), float(e[1]))
                for st, e in zip(status, ext, strict=True)
            ]
        ),
    )
    power = power_model(mission, roof.rules.sorties.reserve_fraction)
    top_z = min(
        float(
            np.min(
                (
                    st.T_R2G
                    @ np.column_stack([lay.spec.outline_R_m, np.zeros(len(lay.spec.outline_R_m))])
                )[:, 2]
            )
        )
        for lay, st in zip(layouts, status, strict=True)
    )
    sorties = plan_sorties(
        table,
        SegmentCosts(mission),
        roof.rules.sorties,
        np.asarray(roof.takeoff_sites_G_m, float),
        top_z - roof.rules.sorties.waypoint_clearance_m,
        power.hover_power_W,
        power.usable_energy_J,
        RoofLegs(
            [st.T_R2G for st in status],
            [lay.spec.outline_R_m for lay in layouts],
            mission.vehicle.arm_radius_m + mission.vehicle.prop_radius_m,
        ),
    )
    return RoofPlan(
        roof=roof,
        mission=mission,
        layouts=layouts,
        status=status,
        shingles=shingles,
        first_nail=first_nail,
        table=table,
        table_nail_numbers=np.array(numbers, dtype=int),
        sorties=sorties,
        power=power,
        plan_ms=(time.perf_counter() - t0) * 1000.0,
    )
