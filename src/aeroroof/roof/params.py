"""The trade's rules and the sortie rules, every value a parameter (a roof file's ``rules:``).

Values are from ``shared/reference/roofing.md`` (cited per field); the shingle itself (size,
exposure, tabs, end offset, nail line, six-nail offsets) is the mission's ``shingle`` section.
"""

from __future__ import annotations

from pydantic import Field

from aeroroof.config.base import Frozen

__all__ = ["LayoutRules", "RoofRules", "SortieRules"]

_IN = 0.0254
"""One inch (m)."""


class LayoutRules(Frozen):
    """How shingles are laid and nailed on a plane (roofing.md, Laying pattern and Nailing)."""

    starter_strip: bool = Field(True, description="lay a starter strip along every eave")
    starter_overhang_m: float = Field(
        0.5 * _IN,
        ge=0.0,
        le=0.05,
        description="starter strip past the eave (m): 1/4 to 3/4 in past the drip edge; 1/2 in",
    )
    starter_nail_above_butt_m: float = Field(
        3.0 * _IN,
        gt=0.0,
        le=0.3,
        description="starter nail line above its eave edge (m): ASSUMPTION 3 in, above the "
        "adhesive near the eave (roofing.md gives no value)",
    )
    overhang_m: float = Field(
        5.0 / 16.0 * _IN,
        ge=0.0,
        le=0.05,
        description="first course past the eave and every course past the rakes (m): 1/4 to "
        "3/8 in; 5/16 in",
    )
    course_offset_m: float = Field(
        6.0 * _IN,
        ge=0.0,
        le=1.0,
        description="joint offset between courses (m): 6 in (half tab) or 5 in; 4 in is too little",
    )
    centre_start_length_m: float = Field(
        30.0 * 12 * _IN,
        gt=0.0,
        le=1000.0,
        description="planes longer than this along the eave (m) start at the centre from a "
        "vertical chalk line: 30 ft (roofing.md, Laying pattern)",
    )
    cut_edge_margin_m: float = Field(
        1.0 * _IN,
        gt=0.0,
        le=0.1,
        description="nails at least this far from a cut edge (m): end nails about 1 in "
        "(25-40 mm) from each end",
    )
    deck_edge_margin_m: float = Field(
        0.03,
        ge=0.0,
        le=0.5,
        description="nails closer than this to the plane's deck outline (every edge) are hand "
        "nails (m): the executive's last relay gate (ExecutiveConfig.tip_face_margin_m, 3 cm: "
        "the estimate's 1-2 cm error plus margin) never fires there, so the vehicle is not "
        "given them; the layout's cut-edge margin is measured from the grown outline (the "
        "overhang), which leaves rake-end nails about 17 mm inside the deck",
    )
    obstacle_clearance_m: float = Field(
        1.0 * _IN,
        ge=0.0,
        le=0.5,
        description="nails at least this far from an obstacle's outline (m): ASSUMPTION, the "
        "end-nail distance",
    )
    min_nails_per_piece: int = Field(
        2,
        ge=1,
        le=6,
        description="a cut piece with fewer nails than this is flagged for hand nailing "
        "(ASSUMPTION: a strip needs a nail at each end to stay put)",
    )
    six_nail_slope_deg: float = Field(
        60.26,
        gt=0.0,
        le=90.0,
        description="six nails a shingle at or above this slope (deg): 21/12, mansard "
        "(roofing.md, Slopes and Nailing)",
    )
    max_nailing_slope_deg: float = Field(
        45.0,
        gt=0.0,
        lt=90.0,
        description="steepest plane the vehicle nails (deg): the paper flew 0 to 45; the "
        "mission's reach check (config/reach.py) must pass too. Steeper planes are laid out, "
        "flagged and left to hand nailing",
    )


class SortieRules(Frozen):
    """How the nails are split into flights (sorties) and ordered."""

    magazine_nails: int = Field(
        120, ge=1, le=1000, description="nails in the nailer: a coil of about 120 (unsure)"
    )
    crew_lead_courses: int = Field(
        2,
        ge=1,
        le=50,
        description="courses the crew has laid ahead of the lowest un-nailed course: a sortie "
        "nails only laid shingles, so its shingles lie within this many courses of a plane",
    )
    reserve_fraction: float = Field(
        0.2,
        ge=0.0,
        lt=1.0,
        description="battery energy kept in reserve (-): 20 % (config/sim_rotor.py LipoConfig: "
        "12 min to a 20 % reserve)",
    )
    waypoint_clearance_m: float = Field(
        2.0,
        gt=0.0,
        le=20.0,
        description="hold waypoint above a take-off site, this far above the roof's highest "
        "point (m): ASSUMPTION",
    )
    turnaround_s: float = Field(
        180.0,
        ge=0.0,
        le=3600.0,
        description="on the ground between sorties: battery swap, new coil (s): ASSUMPTION",
    )
    improve_order: bool = Field(
        True, description="improve the course order (2-opt and or-opt on the segment costs)"
    )


class RoofRules(Frozen):
    """The ``rules:`` section of a roof file."""

    layout: LayoutRules = LayoutRules()
    sorties: SortieRules = SortieRules()
