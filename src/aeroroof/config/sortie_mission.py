"""A sortie file (``aeroroof roof plan``'s ``sortie_NNN.yaml``) as a mission's mapping.

The sortie is validated as a :class:`~aeroroof.roof.sortie_file.SortieFile` (its own field
names in the messages), then written as the mapping of a multi-shingle mission
(:mod:`aeroroof.config.targets`): ``vehicle``, ``tool``, ``guidance`` as they are; ``shingle``
the layout's template (exposure and band judge each target); ``roof`` the plane of the first
shingle (its corner, yaw, slope, roll and outline extent); ``targets`` every plane and every
shingle in flight order, each shingle's nails sorted by the sortie's ``order``. The world is
merged afterwards like a mission file's.
"""

from __future__ import annotations

from typing import Any

from pydantic import ValidationError

from aeroroof.config.errors import ConfigError
from aeroroof.config.messages import format_validation_error
from aeroroof.roof.sortie_file import SORTIE_FORMAT, SortieFile, SortiePlane

__all__ = ["is_sortie", "mission_data_from_sortie"]


def is_sortie(data: dict[str, Any]) -> bool:
    """Whether a mapping is a sortie file's (it has a ``format`` key; mission files have none)."""
    return "format" in data


def _plane(p: SortiePlane) -> dict[str, Any]:
    """Return a sortie plane as a :class:`~aeroroof.config.targets.TargetPlane` mapping."""
    return {
        "id": p.id,
        "corner_G_m": list(p.corner_G_m),
        "yaw_deg": p.yaw_deg,
        "slope_deg": p.slope_deg,
        "roll_deg": p.roll_deg,
        "length_m": p.length_m,
        "width_m": p.width_m,
        "outline_R_m": [list(v) for v in p.outline_R_m],
    }


def mission_data_from_sortie(data: dict[str, Any], source: str) -> dict[str, Any]:
    """Return the mission mapping of a sortie file's mapping (module docstring).

    Parameters
    ----------
    data : dict
        The sortie file as parsed.
    source : str
        The file, for messages.

    Returns
    -------
    dict
        A mission mapping with ``targets``.

    Raises
    ------
    ConfigError
        An unknown format, a field the sortie schema refuses, or nails whose flight order
        interleaves shingles (each shingle is nailed in one visit).
    """
    fmt = data.get("format")
    if fmt != SORTIE_FORMAT:
        raise ConfigError(
            f"{source}: field 'format': got {fmt!r}: the only file format with a 'format' field "
            f"is {SORTIE_FORMAT!r} (a sortie of `aeroroof roof plan`); a mission file has none"
        )
    try:
        sortie = SortieFile.model_validate(data)
    except ValidationError as err:
        raise ConfigError(format_validation_error(err, source)) from None
    shingles, expected = [], 1
    for s in sortie.shingles:
        nails = sorted(s.nails, key=lambda n: n.order)
        orders = [n.order for n in nails]
        if orders != list(range(expected, expected + len(nails))):
            raise ConfigError(
                f"{source}: shingle {s.number}: nails[].order {orders}: each shingle's nails "
                f"must follow one another in the flight order (expected {expected}.."
                f"{expected + len(nails) - 1}, shingles in flight order)"
            )
        expected += len(nails)
        shingles.append(
            {
                "number": s.number,
                "plane": s.plane,
                "course": s.course,
                "kind": s.kind,
                "origin_R_m": list(s.origin_R_m),
                "length_m": s.length_m,
                "height_m": s.height_m,
                "nails": [{"nail": n.nail, "p_R_m": list(n.p_R_m)} for n in nails],
            }
        )
    first = next(p for p in sortie.planes if p.id == sortie.shingles[0].plane)
    return {
        "name": f"{sortie.roof}-sortie-{sortie.sortie:03d}",
        "vehicle": sortie.vehicle.model_dump(mode="json"),
        "tool": sortie.tool.model_dump(mode="json"),
        "shingle": sortie.shingle.model_dump(mode="json"),
        "guidance": sortie.guidance.model_dump(mode="json"),
        "roof": {
            "corner_G_m": list(first.corner_G_m),
            "yaw_deg": first.yaw_deg,
            "slope_deg": first.slope_deg,
            "roll_deg": first.roll_deg,
            "deck_length_m": first.length_m,
            "deck_width_m": first.width_m,
        },
        "targets": {
            "roof": sortie.roof,
            "sortie": sortie.sortie,
            "planes": [_plane(p) for p in sortie.planes],
            "shingles": shingles,
        },
    }
