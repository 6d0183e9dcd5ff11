"""The roof file: planes by outline and pitch, typed edges, obstacles, take-off sites.

A roof file (YAML) describes a whole roof as users measure it::

    name: gable-house
    high_wind: false            # six nails a shingle everywhere when true
    takeoff_sites_G_m: [[-6.0, 8.0, 0.0]]   # NED, m: where the vehicle may take off and land
    planes:
      - id: south
        kind: gable             # gable | hip | shed | dormer | other (informational)
        pitch: 6/12             # rise/12 as text, or pitch_deg: 26.57
        corner_G_m: [0.0, 0.0, -3.0]   # R's origin (the plane's lower-left eave corner), NED
        yaw_deg: 0.0            # psi_R: the plane faces -x_R's horizontal direction
        outline_R_m: [[0, 0], [0, 16.15], [6.81, 16.15], [6.81, 0]]   # (x_R up the slope, y_R)
        edges: [eave, rake, ridge, rake]   # edge k runs from outline vertex k to k+1
        obstacles:
          - {id: vent-1, kind: vent, outline_R_m: [[2, 3], [2, 3.3], [2.3, 3.3], [2.3, 3]]}

Frames are the project's (CONVENTIONS.md): each plane has its own roof frame R, placed in G by
``corner_G_m``, ``yaw_deg`` and the pitch exactly as a mission's ``roof`` section
(``T_R2G = (Rz(psi) Ry(alpha), corner)``). Outlines are in R (m, on the deck surface).
"""

from __future__ import annotations

import math
import re
from enum import StrEnum
from typing import Annotated

from pydantic import Field, FiniteFloat, model_validator

from aeroroof.config.base import Frozen, Vec3
from aeroroof.roof.params import RoofRules

__all__ = [
    "MIN_PITCH_RISE_IN_12",
    "EdgeType",
    "Obstacle",
    "ObstacleKind",
    "PlaneKind",
    "PlaneSpec",
    "RoofFile",
    "pitch_deg_from_rise",
]

MIN_PITCH_RISE_IN_12 = 2.0
"""Asphalt shingles never below 2/12 (roofing.md, Slopes)."""
DOUBLE_UNDERLAYMENT_RISE_IN_12 = 4.0
"""2/12 to 4/12 needs double underlayment (roofing.md, Slopes): a note in the summary."""

_PITCH_RE = re.compile(r"^\s*(\d+(?:\.\d+)?)\s*/\s*12\s*$")

Vec2R = Annotated[list[FiniteFloat], Field(min_length=2, max_length=2)]


def pitch_deg_from_rise(rise_in_12: float) -> float:
    """Slope angle (deg) of a pitch rise/12: ``atan(rise / 12)`` (roofing.md, Slopes)."""
    return math.degrees(math.atan(rise_in_12 / 12.0))


class EdgeType(StrEnum):
    """What an outline edge of a plane is (the trade's names)."""

    EAVE = "eave"
    """Lower horizontal edge: starter strip, courses start here, shingles overhang it."""
    RAKE = "rake"
    """Sloped gable edge: shingles overhang it and are cut along it."""
    RIDGE = "ridge"
    """Upper horizontal edge shared with the opposite plane: cut, covered by ridge caps."""
    HIP = "hip"
    """Sloped edge shared with an adjacent plane, convex: cut, covered by hip caps."""
    VALLEY = "valley"
    """Sloped edge shared with an adjacent plane, concave: shingles cut along it."""


OVERHANG_EDGES = frozenset({EdgeType.EAVE, EdgeType.RAKE})
"""Edges the shingles overhang (roofing.md, Laying pattern); the rest are cut at the line."""


class PlaneKind(StrEnum):
    """What roof a plane belongs to (for people and drawings; the layout reads the edges)."""

    GABLE = "gable"
    HIP = "hip"
    SHED = "shed"
    DORMER = "dormer"
    OTHER = "other"


class ObstacleKind(StrEnum):
    """What an obstacle on a plane is (only its outline matters to the layout)."""

    VENT = "vent"
    CHIMNEY = "chimney"
    SKYLIGHT = "skylight"
    OTHER = "other"


def _ring_problem(points: list[list[float]], what: str) -> str | None:
    """Why a closed polygon (no repeated last point) is unusable, or None."""
    if len(points) < 3:
        return f"{what}: got {len(points)} points: a polygon needs at least 3"
    area2 = 0.0
    for (x0, y0), (x1, y1) in zip(points, points[1:] + points[:1], strict=True):
        area2 += x0 * y1 - x1 * y0
    if abs(area2) < 1e-8:
        return f"{what}: the polygon has no area"
    return None


class Obstacle(Frozen):
    """A vent, chimney or skylight on a plane: no shingle there, nails kept clear of it."""

    id: str = Field(min_length=1, max_length=64, description="name, for messages")
    kind: ObstacleKind = ObstacleKind.OTHER
    outline_R_m: list[Vec2R] = Field(
        min_length=3, max_length=256, description="polygon in the plane's R frame (x_R, y_R), m"
    )

    @model_validator(mode="after")
    def _check_ring(self) -> Obstacle:
        problem = _ring_problem([list(p) for p in self.outline_R_m], "outline_R_m")
        if problem:
            raise ValueError(problem)
        return self


class PlaneSpec(Frozen):
    """One planar roof face (gable, hip, shed or dormer face) with its own frame R."""

    id: str = Field(min_length=1, max_length=64, description="name, for messages and files")
    kind: PlaneKind = Field(PlaneKind.OTHER, description="gable, hip, shed, dormer or other")
    pitch: str | None = Field(
        None, description="pitch as rise/12 text ('6/12'); give this or pitch_deg"
    )
    pitch_deg: float | None = Field(
        None, gt=0.0, lt=90.0, description="pitch as the slope angle (deg); or pitch"
    )
    corner_G_m: Vec3 = Field(description="R's origin in G (NED, m): the lower-left eave corner")
    yaw_deg: float = Field(0.0, ge=-180.0, le=180.0, description="psi_R of the plane (deg)")
    outline_R_m: list[Vec2R] = Field(
        min_length=3, max_length=256, description="the deck outline in R (x_R, y_R), m"
    )
    edges: list[EdgeType] = Field(
        min_length=3, max_length=256, description="type of edge k (vertex k to k+1)"
    )
    obstacles: list[Obstacle] = Field(default_factory=list, max_length=64)

    @model_validator(mode="after")
    def _check(self) -> PlaneSpec:
        if (self.pitch is None) == (self.pitch_deg is None):
            raise ValueError(
                f"plane {self.id!r}: give exactly one of pitch ('6/12') and pitch_deg "
                f"(got pitch={self.pitch!r}, pitch_deg={self.pitch_deg!r})"
            )
        if self.pitch is not None and _PITCH_RE.match(self.pitch) is None:
            raise ValueError(
                f"plane {self.id!r}: pitch: got {self.pitch!r}: expected rise/12 such as '6/12'"
            )
        if len(self.edges) != len(self.outline_R_m):
            raise ValueError(
                f"plane {self.id!r}: edges: got {len(self.edges)} types for "
                f"{len(self.outline_R_m)} outline edges: expected one per edge"
            )
        problem = _ring_problem([list(p) for p in self.outline_R_m], f"plane {self.id!r}")
        if problem:
            raise ValueError(problem)
        ids = [o.id for o in self.obstacles]
        if len(set(ids)) != len(ids):
            raise ValueError(f"plane {self.id!r}: obstacle ids must be unique, got {ids}")
        return self

    @property
    def slope_deg(self) -> float:
        """The slope angle alpha (deg)."""
        if self.pitch_deg is not None:
            return float(self.pitch_deg)
        m = _PITCH_RE.match(self.pitch or "")
        assert m is not None  # checked at construction
        return pitch_deg_from_rise(float(m.group(1)))

    @property
    def rise_in_12(self) -> float:
        """The pitch as rise per 12 of run."""
        return 12.0 * math.tan(math.radians(self.slope_deg))


class RoofFile(Frozen):
    """A whole roof: its planes, the high-wind flag and the take-off sites."""

    name: str = Field("roof", min_length=1, max_length=64)
    high_wind: bool = Field(
        False, description="high-wind zone: six nails a shingle (roofing.md, Nailing)"
    )
    takeoff_sites_G_m: list[Vec3] = Field(
        min_length=1,
        max_length=32,
        description="take-off and landing sites in G (NED, m; on the ground, z 0)",
    )
    planes: list[PlaneSpec] = Field(min_length=1, max_length=64)
    rules: RoofRules = Field(RoofRules(), description="the trade's and the sorties' rules")

    @model_validator(mode="after")
    def _unique(self) -> RoofFile:
        ids = [p.id for p in self.planes]
        if len(set(ids)) != len(ids):
            raise ValueError(f"planes: ids must be unique, got {ids}")
        return self
