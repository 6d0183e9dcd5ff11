"""The targets of a multi-shingle mission: the roof planes it nails on and its shingles.

A one-shingle mission (today's mission file) has no ``targets``: its deck is ``roof`` and its
nails those of ``shingle``. A sortie (``aeroroof roof plan``'s ``sortie_NNN.yaml``, format
:data:`aeroroof.roof.sortie_file.SORTIE_FORMAT`) loads into a mission whose ``targets`` list
every plane used and every shingle in flight order with its nail points (R of its plane,
roof-wide numbers); the mission's ``roof`` is then the plane of the first shingle and its
``shingle`` section the template the layout used (exposure, band: the shingle and tar lines
of each target are measured from its own butt with the template's exposure and band).

Frames: G = NED ground; each plane has its own roof frame R (x_R up the slope, y_R along the
eave, z_R into the roof), ``R_R2G = Rz(yaw) Ry(slope) Rx(roll)`` as a mission's ``roof``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from pydantic import Field, model_validator

from aeroroof.config.base import Frozen, Vec2, Vec3
from aeroroof.geometry import roof as roof_geometry
from aeroroof.geometry.transforms import Transform

__all__ = ["MissionTargets", "PlaneFrame", "TargetNail", "TargetPlane", "TargetShingle"]


@dataclass(frozen=True)
class PlaneFrame:
    """A deck plane as the planner, executive and simulator use it.

    Attributes
    ----------
    id : str
        Its name (``"roof"`` for a one-shingle mission's deck).
    T_R2G : Transform
        Its roof frame R to G.
    length_m, width_m : float
        Deck extent along x_R and y_R (m).
    psi : float
        Its yaw psi_R (rad): the vehicle faces it at this yaw.
    """

    id: str
    T_R2G: Transform
    length_m: float
    width_m: float
    psi: float


class TargetPlane(Frozen):
    """A roof plane of a multi-shingle mission: its frame R in G and its extent."""

    id: str = Field(min_length=1, max_length=64, description="the plane's name in the roof file")
    corner_G_m: Vec3 = Field(
        description="R's origin (the outline's eave-left corner) in G, NED (m)"
    )
    yaw_deg: float = Field(ge=-180.0, le=180.0, description="plane yaw psi_R (deg)")
    slope_deg: float = Field(ge=0.0, lt=90.0, description="plane slope alpha (deg)")
    roll_deg: float = Field(0.0, ge=-45.0, le=45.0, description="plane roll phi_R (deg)")
    length_m: float = Field(gt=0.0, le=50.0, description="outline extent along x_R (m)")
    width_m: float = Field(gt=0.0, le=50.0, description="outline extent along y_R (m)")
    outline_R_m: list[Vec2] | None = Field(
        None,
        description="the plane's outline (x_R, y_R) (m), a convex polygon for the simulator's "
        "deck (a hip's triangle or trapezoid); null: the extent's rectangle",
    )

    def is_rectangle(self) -> bool:
        """Whether the outline is the extent's rectangle (or not given)."""
        if self.outline_R_m is None:
            return True
        corners = {(0.0, 0.0), (0.0, self.width_m), (self.length_m, 0.0),
                   (self.length_m, self.width_m)}  # fmt: skip
        pts = {(round(x, 9), round(y, 9)) for x, y in self.outline_R_m}
        return pts == {(round(x, 9), round(y, 9)) for x, y in corners}

    @property
    def alpha(self) -> float:
        """Slope alpha (rad)."""
        return math.radians(self.slope_deg)

    @property
    def psi(self) -> float:
        """Yaw psi_R (rad)."""
        return math.radians(self.yaw_deg)

    def T_R2G(self) -> Transform:
        """Transform from this plane's R to G (:func:`aeroroof.geometry.roof.T_R2G_from_roof`).

        Returns
        -------
        Transform
            ``R = Rz(psi) Ry(alpha) Rx(phi)``, ``t = corner_G_m`` (m).
        """
        return roof_geometry.T_R2G_from_roof(
            self.corner_G_m, self.psi, self.alpha, math.radians(self.roll_deg)
        )


class TargetNail(Frozen):
    """One nail of a target shingle."""

    nail: int = Field(ge=1, description="roof-wide nail number (the layout's)")
    p_R_m: Vec2 = Field(description="(x_R, y_R) on its plane (m)")


class TargetShingle(Frozen):
    """One shingle (or cut piece, or starter strip) of a multi-shingle mission."""

    number: int = Field(ge=1, description="roof-wide shingle number (the layout's)")
    plane: str = Field(min_length=1, description="id of its plane in ``planes``")
    course: int = Field(0, ge=0, description="course: 0 the starter strip, 1.. from the eave")
    kind: str = Field("full", description="full, cut or starter (the layout's piece kind)")
    origin_R_m: Vec2 = Field(description="butt-left corner of the uncut strip, R of its plane (m)")
    length_m: float = Field(gt=0.0, le=3.0, description="length along the eave (m)")
    height_m: float = Field(gt=0.0, le=1.0, description="height up the slope (m)")
    nails: list[TargetNail] = Field(min_length=1, description="its nails, in flight order")


class MissionTargets(Frozen):
    """Planes and shingles of a multi-shingle mission (module docstring)."""

    roof: str = Field(min_length=1, description="the roof's name (the roof file's)")
    sortie: int = Field(1, ge=1, description="the sortie's number (from 1)")
    house: bool = Field(
        True,
        description="the simulator puts a house block under each plane (walls up to the eave, a "
        "rotor obstacle) instead of the one-deck mission's sawhorses",
    )
    planes: list[TargetPlane] = Field(min_length=1, description="every plane a shingle is on")
    shingles: list[TargetShingle] = Field(min_length=1, description="in flight order")

    @model_validator(mode="after")
    def _check(self) -> MissionTargets:
        ids = [p.id for p in self.planes]
        if len(set(ids)) != len(ids):
            raise ValueError(f"targets.planes: ids must be unique, got {ids}")
        bad = sorted({s.plane for s in self.shingles} - set(ids))
        if bad:
            raise ValueError(f"targets.shingles name planes {bad} not in planes ({ids})")
        numbers = [n.nail for s in self.shingles for n in s.nails]
        if len(set(numbers)) != len(numbers):
            raise ValueError("targets.shingles: every nail number must appear once")
        planes = {p.id: p for p in self.planes}
        for s in self.shingles:
            pl = planes[s.plane]
            x0, y0 = s.origin_R_m
            for n in s.nails:
                x, y = n.p_R_m
                if not (0.0 <= x <= pl.length_m and 0.0 <= y <= pl.width_m):
                    raise ValueError(
                        f"targets: nail {n.nail} of shingle {s.number} at (x_R, y_R) = "
                        f"({x:.4g}, {y:.4g}) m is off plane {pl.id!r} [0, {pl.length_m:.4g}] x "
                        f"[0, {pl.width_m:.4g}] m"
                    )
                if not (x0 <= x <= x0 + s.height_m and y0 <= y <= y0 + s.length_m):
                    raise ValueError(
                        f"targets: nail {n.nail} at (x_R, y_R) = ({x:.4g}, {y:.4g}) m is off "
                        f"shingle {s.number} [{x0:.4g}, {x0 + s.height_m:.4g}] x "
                        f"[{y0:.4g}, {y0 + s.length_m:.4g}] m"
                    )
        return self

    def roof_problem(
        self,
        pose: tuple[list[float], float, float, float],
        extent: tuple[float, float],
        follows_slope: bool,
    ) -> str | None:
        """Why a mission's ``roof`` and mount do not fit these targets, or None.

        Parameters
        ----------
        pose : (list of float, float, float, float)
            The mission roof's ``corner_G_m``, ``yaw_deg``, ``slope_deg``, ``roll_deg``: they
            must be the first shingle's plane's.
        extent : (float, float)
            Its ``deck_length_m``, ``deck_width_m``: the plane's extent.
        follows_slope : bool
            The mount angle follows the slope (``tool.mount_angle_deg`` null): one flight has
            one mount angle, so every plane must have the same slope.

        Returns
        -------
        str or None
            The message, naming the fields.
        """
        first = self.plane(self.shingles[0].plane)
        theirs = (list(first.corner_G_m), first.yaw_deg, first.slope_deg, first.roll_deg)
        if pose != theirs or extent != (first.length_m, first.width_m):
            return (
                f"roof: with targets, roof must be the plane of the first shingle "
                f"({first.id!r}: corner {first.corner_G_m}, yaw {first.yaw_deg}, slope "
                f"{first.slope_deg}, roll {first.roll_deg} deg, {first.length_m} x "
                f"{first.width_m} m)"
            )
        slopes = sorted({p.slope_deg for p in self.planes})
        if follows_slope and len(slopes) > 1:
            return (
                f"targets.planes: slopes {slopes} deg differ and tool.mount_angle_deg is null "
                "(the mount follows the slope): one flight has one mount angle; fix "
                "tool.mount_angle_deg or fly the planes in separate sorties"
            )
        return None

    def nail_lines_x_m(self, exposure_m: float, band_m: float) -> list[tuple[float, float]]:
        """Return each nail's shingle line and tar line (x_R, m), in flight order.

        Measured from the nail's own shingle's butt with the template's ``exposure_m`` and
        ``band_m``; a starter strip (no tabs, no cutouts) has no shingle line, and its band is
        ``band_m`` centred on its planned nail line.
        """
        out = []
        for t in self.nail_shingles():
            if t.kind == "starter":
                x = t.nails[0].p_R_m[0]
                out.append((x - band_m / 2.0, x + band_m / 2.0))
            else:
                line = t.origin_R_m[0] + exposure_m
                out.append((line, line + band_m))
        return out

    def plane(self, plane_id: str) -> TargetPlane:
        """Return the plane named ``plane_id``."""
        return next(p for p in self.planes if p.id == plane_id)

    def plane_index(self, plane_id: str) -> int:
        """Index of the plane named ``plane_id`` in :attr:`planes`."""
        return next(k for k, p in enumerate(self.planes) if p.id == plane_id)

    def nail_points_R(self) -> np.ndarray:
        """Every nail point on its plane's surface (z_R = 0), in flight order.

        Returns
        -------
        ndarray, shape (N, 3)
            Nail points, each in the R of its own plane (m).
        """
        pts = [n.p_R_m for s in self.shingles for n in s.nails]
        return roof_geometry.surface_points_R(pts)

    def nail_shingles(self) -> list[TargetShingle]:
        """Return the shingle of each nail, in flight order (length N)."""
        return [s for s in self.shingles for _ in s.nails]

    def nail_planes(self) -> list[int]:
        """Return the plane index (into :attr:`planes`) of each nail, in flight order (length N)."""
        return [self.plane_index(s.plane) for s in self.shingles for _ in s.nails]
