"""Checks of a roof: what cannot be shingled is refused, with its reason.

Self-intersecting outlines, overlapping planes (their footprints in G's horizontal plane
overlap), obstacles off their plane, pitches below what shingles allow (2/12, roofing.md).
Steep planes are not errors: :mod:`aeroroof.roof.plan` flags them.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from aeroroof.config.errors import ConfigError
from aeroroof.geometry.roof import T_R2G_from_roof
from aeroroof.geometry.transforms import Transform
from aeroroof.roof.schema import MIN_PITCH_RISE_IN_12, PlaneSpec, RoofFile

__all__ = ["OFF_ROOF_TOL_M2", "OVERLAP_TOL_M2", "check_roof", "plane_T_R2G"]

OVERLAP_TOL_M2 = 1e-3
"""Footprints of two planes may share this much area (m^2): rounding along shared edges."""
OFF_ROOF_TOL_M2 = 1e-6
"""An obstacle may stick out of its plane by this much area (m^2): rounding."""


def plane_T_R2G(plane: PlaneSpec) -> Transform:
    """Return the plane's roof frame R in G, ``(Rz(psi) Ry(alpha), corner)`` as a mission's."""
    return T_R2G_from_roof(
        plane.corner_G_m, np.radians(plane.yaw_deg), np.radians(plane.slope_deg), 0.0
    )


def _footprint(plane: PlaneSpec) -> Any:
    """Project the plane's outline on G's horizontal plane (N, E), a shapely Polygon."""
    from shapely import Polygon

    pts = np.array([[x, y, 0.0] for x, y in plane.outline_R_m])
    p_G = plane_T_R2G(plane) @ pts
    return Polygon(p_G[:, :2])


def check_roof(roof: RoofFile, source: str) -> RoofFile:
    """Refuse a roof that cannot be shingled (module docstring); return it unchanged.

    Parameters
    ----------
    roof : RoofFile
        The validated roof file.
    source : str
        Its name, for messages.

    Returns
    -------
    RoofFile
        ``roof``.

    Raises
    ------
    ConfigError
        With one line per problem.
    """
    from shapely import Polygon

    problems: list[str] = []
    feet = []
    for k, pl in enumerate(roof.planes):
        where = f"{source}: planes[{k}] ({pl.id!r})"
        if pl.rise_in_12 < MIN_PITCH_RISE_IN_12 - 1e-9:
            problems.append(
                f"{where}: pitch {pl.rise_in_12:.2f}/12 ({pl.slope_deg:.2f} deg): asphalt "
                f"shingles need at least {MIN_PITCH_RISE_IN_12:g}/12 (9.46 deg)"
            )
        outline = Polygon(pl.outline_R_m)
        if not outline.is_valid:
            problems.append(f"{where}: outline_R_m crosses itself: expected a simple polygon")
            feet.append(None)
            continue
        for ob in pl.obstacles:
            poly = Polygon(ob.outline_R_m)
            if not poly.is_valid:
                problems.append(f"{where}: obstacle {ob.id!r}: outline crosses itself")
            elif poly.difference(outline).area > OFF_ROOF_TOL_M2:
                lo = np.min(ob.outline_R_m, axis=0).round(3).tolist()
                hi = np.max(ob.outline_R_m, axis=0).round(3).tolist()
                problems.append(
                    f"{where}: obstacle {ob.id!r} (R box {lo}..{hi} m) is off the roof: "
                    "expected its outline inside the plane's outline_R_m"
                )
        feet.append(_footprint(pl))
    for i in range(len(feet)):
        for j in range(i + 1, len(feet)):
            a, b = feet[i], feet[j]
            if a is None or b is None:
                continue
            shared = a.intersection(b).area
            if shared > OVERLAP_TOL_M2:
                problems.append(
                    f"{source}: planes {roof.planes[i].id!r} and {roof.planes[j].id!r} overlap "
                    f"({shared:.3f} m^2 seen from above): expected faces that meet only at "
                    "edges (cut the lower plane's outline around a dormer)"
                )
    if problems:
        raise ConfigError("\n".join(problems))
    return roof
