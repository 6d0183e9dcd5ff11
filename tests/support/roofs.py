"""Small roofs for the roof tests (helpers, not tests)."""

from __future__ import annotations

from typing import Any

from aeroroof.roof.loader import roof_from_dict
from aeroroof.roof.schema import RoofFile


def shed(
    length_m: float = 3.0,
    width_m: float = 4.0,
    pitch: str = "6/12",
    obstacles: list[dict[str, Any]] | None = None,
    high_wind: bool = False,
    **rules: Any,
) -> dict[str, Any]:
    """A one-plane shed roof mapping: eave at x_R = 0, rakes at both ends, ridge on top."""
    return {
        "name": "shed",
        "high_wind": high_wind,
        "takeoff_sites_G_m": [[0.0, 0.0, 0.0]],
        "planes": [
            {
                "id": "shed",
                "pitch": pitch,
                "corner_G_m": [3.0, -2.0, -2.5],
                "yaw_deg": 0.0,
                "outline_R_m": [[0, 0], [0, width_m], [length_m, width_m], [length_m, 0]],
                "edges": ["eave", "rake", "ridge", "rake"],
                "obstacles": obstacles or [],
            }
        ],
        "rules": rules,
    }


def shed_roof(**kw: Any) -> RoofFile:
    """The checked :func:`shed` roof."""
    return roof_from_dict(shed(**kw), "test-shed")
