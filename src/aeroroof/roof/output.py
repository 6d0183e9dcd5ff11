"""Write a planned roof's files and print its summary table.

Files: ``layout.svg``, ``layout.png``, ``sorties.json``, ``sortie_NNN.yaml``,
``roof_summary.json`` (README, "aeroroof roof plan outputs").
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np
from rich.console import Console
from rich.table import Table

from aeroroof.roof.plan import RoofPlan
from aeroroof.roof.sortie_file import SORTIE_FORMAT, SortieFile, dump_sortie
from aeroroof.roof.sorties import Sortie

__all__ = ["print_summary", "sortie_file", "write_outputs"]

SORTIE_NOTE = (
    "one flight: aeroroof simulate, campaign (its mission) and fly take this file as the mission"
)


def _r(x: Any) -> Any:
    return np.round(np.asarray(x, float), 4).tolist()


def sortie_file(plan: RoofPlan, sortie: Sortie) -> SortieFile:
    """Build the validated sortie file of one sortie (format: :mod:`aeroroof.roof.sortie_file`).

    Parameters
    ----------
    plan : RoofPlan
        The planned roof.
    sortie : Sortie
        One of its sorties.

    Returns
    -------
    SortieFile
        The sortie file.
    """
    m = plan.mission
    site = plan.roof.takeoff_sites_G_m[sortie.site]
    guidance = m.guidance.model_copy(
        update={
            "takeoff_G_m": list(site),
            "hold_waypoint_G_m": np.asarray(sortie.waypoint_G, float).tolist(),
        }
    )
    numbers = plan.table_nail_numbers[sortie.nail_rows]
    order_of = {int(n): k + 1 for k, n in enumerate(numbers)}
    used: dict[int, None] = {}
    shingles = []
    for g in sortie.shingle_order:
        s = plan.shingles[g]
        used[s.plane] = None
        first = int(plan.first_nail[g])
        nails = [
            {
                "nail": first + j,
                "order": order_of[first + j],
                "p_R_m": np.asarray(p, float).tolist(),  # unrounded: the flown = the costed
            }
            for j, p in enumerate(s.nails_R)
            if s.vehicle_nail[j]  # hand nails (deck-edge margin) stay off the vehicle's file
        ]
        nails.sort(key=lambda n: n["order"])
        shingles.append(
            {
                "number": g + 1,
                "plane": plan.layouts[s.plane].spec.id,
                "course": s.course,
                "kind": str(s.kind),
                "origin_R_m": _r(s.origin_R),
                "length_m": s.length_m,
                "height_m": s.height_m,
                "nails": nails,
            }
        )
    planes = []
    for k in used:
        spec = plan.layouts[k].spec
        pts = np.asarray(spec.outline_R_m, float)
        ext = pts.max(axis=0) - pts.min(axis=0)
        planes.append(
            {
                "id": spec.id,
                "corner_G_m": list(spec.corner_G_m),
                "yaw_deg": spec.yaw_deg,
                # unrounded, as the costs (roof/costs.py) used them: the plan of this file
                # is the plan the sortie was sized by
                "slope_deg": spec.slope_deg,
                "roll_deg": 0.0,
                "length_m": float(ext[0]),
                "width_m": float(ext[1]),
                "outline_R_m": _r(pts),
            }
        )
    return SortieFile.model_validate(
        {
            "format": SORTIE_FORMAT,
            "note": SORTIE_NOTE,
            "roof": plan.roof.name,
            "sortie": sortie.number,
            "vehicle": m.vehicle,
            "tool": m.tool,
            "shingle": m.shingle,
            "guidance": guidance,
            "planes": planes,
            "shingles": shingles,
            "estimate": {
                "flight_time_s": sortie.flight_time_s,  # unrounded: plan_mission of this file
                "course_order_time_s": sortie.baseline_time_s,
                "energy_J": round(sortie.energy_J, 1),
                "nails": len(sortie.nail_rows),
            },
        }
    )


def _sized_for(plan: RoofPlan) -> str:
    """Return the sortie files' header line: which world's battery sized them."""
    pm = plan.power
    return (
        f"Sized for the {pm.world} world's {pm.battery} battery: {pm.endurance_s:.1f} s of "
        f"flight to the {pm.reserve_fraction:.0%} reserve (roof plan --world)."
    )


def write_outputs(plan: RoofPlan, out: Path, progress: Any = None) -> None:
    """Write every output file of ``roof plan`` into ``out``.

    Parameters
    ----------
    plan : RoofPlan
        The planned roof.
    out : Path
        An existing, empty folder.
    progress : callable, optional
        ``progress(text)`` for a status line while writing.
    """
    from aeroroof.roof.draw import draw_png, draw_svg

    say = progress or (lambda _text: None)
    say("drawing layout.svg")
    draw_svg(plan, out / "layout.svg")
    say("drawing layout.png")
    draw_png(plan, out / "layout.png")
    rows = []
    for k, s in enumerate(plan.sorties):
        if k % 25 == 0:
            last = min(k + 25, len(plan.sorties))
            say(f"writing sortie files {k + 1}-{last} of {len(plan.sorties)}")
        name = f"sortie_{s.number:03d}.yaml"
        (out / name).write_text(dump_sortie(sortie_file(plan, s), sized_for=_sized_for(plan)))
        rows.append(
            {
                "sortie": s.number,
                "file": name,
                "takeoff_site": s.site,
                "takeoff_G_m": list(plan.roof.takeoff_sites_G_m[s.site]),
                "planes": sorted(
                    {plan.layouts[plan.shingles[g].plane].spec.id for g in s.shingle_order}
                ),
                "shingles": [g + 1 for g in s.shingle_order],
                "nails": len(s.nail_rows),
                "flight_time_s": round(s.flight_time_s, 6),
                "course_order_time_s": round(s.baseline_time_s, 6),
                "energy_J": round(s.energy_J, 1),
            }
        )
    pm = plan.power
    head = {"world": pm.world, "battery": pm.battery, "usable_endurance_s": pm.endurance_s}
    (out / "sorties.json").write_text(json.dumps({**head, "sorties": rows}, indent=1) + "\n")
    (out / "roof_summary.json").write_text(json.dumps(plan.summary(), indent=1) + "\n")


def print_summary(plan: RoofPlan, console: Console) -> None:
    """Print the summary table.

    Parameters
    ----------
    plan : RoofPlan
        The planned roof.
    console : Console
        Where to print.
    """
    s = plan.summary()
    t = Table(title=f"roof plan: {s['roof']}")
    t.add_column("quantity")
    t.add_column("value", justify="right")
    rows = [
        ("planes", s["planes"]),
        ("deck area", f"{s['deck_area_m2']:.1f} m^2 ({s['deck_area_sq_ft']:.0f} sq ft)"),
        (
            "shingles (full / cut / starter)",
            f"{s['shingles']} ({s['shingles_full']} / {s['shingles_cut']} / {s['starter_strips']})",
        ),
        ("nails (by the vehicle)", f"{s['nails']} ({s['nails_by_vehicle']})"),
        ("sorties", s["sorties"]),
        (
            "battery (world)",
            f"{s['usable_endurance_s']:.0f} s a sortie, {s['battery']} ({s['world']} world)",
        ),
        (
            "flight time",
            f"{s['flight_time_s'] / 3600:.1f} h "
            f"(course order {s['course_order_flight_time_s'] / 3600:.1f} h)",
        ),
        ("energy", f"{s['energy_Wh'] / 1000:.1f} kWh at {s['hover_power_W']:.0f} W"),
        (
            "nails per hour (airborne / with turnarounds)",
            f"{s['nails_per_hour_airborne']:.0f} / {s['nails_per_hour_with_turnarounds']:.0f}",
        ),
        ("a roofer's nails per hour", "400-800"),
        (
            f"hand nails (within {100 * s['hand_nail_margin_m']:.0f} cm of a deck edge)",
            s["hand_nails"],
        ),
        ("pieces flagged for hand nailing", len(s["hand_nail_shingles"])),
        ("plan time", f"{s['plan_ms']:.0f} ms"),
    ]
    for k, v in rows:
        t.add_row(k, str(v))
    console.print(t)
    for st in s["steep_regions"]:
        console.print(
            f"[red]steep region[/red]: plane {st['plane']} ({st['slope_deg']} deg): "
            f"{st['shingles']} shingles, {st['nails']} nails left to hand nailing: {st['reason']}"
        )
    if s["sorties_crossing_roof"]:
        n = s["sorties_crossing_roof"]
        console.print(
            f"[red]{len(n)} sorties[/red] (first: {n[:5]}) have no take-off site whose straight "
            "transfer or return misses the roof: add takeoff_sites_G_m on that side"
        )
    for note in s["notes"]:
        console.print(f"note: {note}")
