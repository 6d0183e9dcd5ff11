"""The sortie file (``sortie_001.yaml``, ...): one multi-shingle, multi-plane flight.

``aeroroof simulate``, ``campaign`` (as its mission) and ``fly`` fly a sortie file as it is:
:func:`aeroroof.config.loader.load_mission` recognises ``format`` and converts the sortie into
a multi-shingle, multi-plane mission (:mod:`aeroroof.config.sortie_mission`,
:mod:`aeroroof.config.targets`). The format is documented and validated here
(:class:`SortieFile`):

- ``format``: ``aeroroof-sortie/1``; ``roof``: the roof's name; ``sortie``: the number (from 1);
- ``vehicle``, ``tool``, ``shingle``, ``guidance``: the mission sections of today's format
  that apply (the mission file's, with ``guidance.takeoff_G_m`` and ``hold_waypoint_G_m`` set
  to the sortie's take-off site and hold waypoint);
- ``planes``: each plane used: ``id``, ``corner_G_m`` (R's origin in G, NED, m),
  ``yaw_deg``, ``slope_deg``, ``roll_deg`` (0), ``length_m`` and ``width_m`` (the outline's
  extent along x_R and y_R) and the ``outline_R_m`` polygon;
- ``shingles``: in flight order, each with its roof-wide ``number``, ``plane`` (an id of
  ``planes``), ``course``, ``kind``, ``origin_R_m`` (butt-left corner of the uncut strip, R of
  its plane, m), ``length_m``, ``height_m`` and ``nails``: ``nail`` (roof-wide number),
  ``order`` (1.. within the sortie, the flight order) and ``p_R_m`` (x_R, y_R on the deck, m);
- ``estimate``: planned ``flight_time_s``, ``course_order_time_s``, ``energy_J``, ``nails``.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import yaml
from pydantic import Field, ValidationError, model_validator

from aeroroof.config.base import Frozen, Vec2, Vec3
from aeroroof.config.errors import ConfigError
from aeroroof.config.messages import format_validation_error
from aeroroof.config.models import GuidanceConfig, ShingleConfig, ToolConfig, VehicleConfig
from aeroroof.config.yamlsafe import read_yaml_file

__all__ = [
    "SORTIE_FORMAT",
    "SortieFile",
    "SortieNail",
    "SortiePlane",
    "SortieShingle",
    "load_sortie",
]

SORTIE_FORMAT = "aeroroof-sortie/1"


class SortiePlane(Frozen):
    """A plane a sortie nails on: its frame R in G and its size."""

    id: str = Field(min_length=1, max_length=64)
    corner_G_m: Vec3 = Field(description="R's origin in G (NED, m)")
    yaw_deg: float = Field(ge=-180.0, le=180.0)
    slope_deg: float = Field(ge=0.0, lt=90.0)
    roll_deg: float = Field(0.0, ge=-45.0, le=45.0)
    length_m: float = Field(gt=0.0, description="outline extent along x_R (m)")
    width_m: float = Field(gt=0.0, description="outline extent along y_R (m)")
    outline_R_m: list[Vec2] = Field(min_length=3)


class SortieNail(Frozen):
    """One nail of a sortie."""

    nail: int = Field(ge=1, description="roof-wide nail number")
    order: int = Field(ge=1, description="flight order within the sortie")
    p_R_m: Vec2 = Field(description="(x_R, y_R) on its plane's deck (m)")


class SortieShingle(Frozen):
    """One shingle (or cut piece) of a sortie."""

    number: int = Field(ge=1, description="roof-wide shingle number")
    plane: str = Field(min_length=1)
    course: int = Field(ge=0, description="0 starter strip, 1.. from the eave")
    kind: str
    origin_R_m: Vec2
    length_m: float = Field(gt=0.0)
    height_m: float = Field(gt=0.0)
    nails: list[SortieNail] = Field(min_length=1)


class SortieEstimate(Frozen):
    """The planner's estimates for the sortie."""

    flight_time_s: float = Field(gt=0.0)
    course_order_time_s: float = Field(gt=0.0)
    energy_J: float = Field(gt=0.0)
    nails: int = Field(ge=1)


class SortieFile(Frozen):
    """A sortie file (module docstring)."""

    format: str = Field(SORTIE_FORMAT, pattern=r"^aeroroof-sortie/1$")
    note: str = ""
    roof: str
    sortie: int = Field(ge=1)
    vehicle: VehicleConfig
    tool: ToolConfig
    shingle: ShingleConfig
    guidance: GuidanceConfig
    planes: list[SortiePlane] = Field(min_length=1)
    shingles: list[SortieShingle] = Field(min_length=1)
    estimate: SortieEstimate

    @model_validator(mode="after")
    def _check(self) -> SortieFile:
        ids = {p.id for p in self.planes}
        bad = sorted({s.plane for s in self.shingles} - ids)
        if bad:
            raise ValueError(f"shingles name planes {bad} not in planes ({sorted(ids)})")
        orders = sorted(n.order for s in self.shingles for n in s.nails)
        if orders != list(range(1, len(orders) + 1)):
            raise ValueError("nails[].order must number the sortie's nails 1..n once each")
        if self.estimate.nails != len(orders):
            raise ValueError(
                f"estimate.nails: got {self.estimate.nails}, the shingles hold {len(orders)}"
            )
        return self


def load_sortie(path: str | Path) -> SortieFile:
    """Read and validate a sortie file.

    Parameters
    ----------
    path : str or Path
        ``sortie_NNN.yaml``.

    Returns
    -------
    SortieFile
        The sortie.
    """
    _, data = read_yaml_file(Path(path), "sortie")
    if not isinstance(data, dict):
        raise ConfigError(f"{path}: expected a mapping (a sortie file)")
    try:
        return SortieFile.model_validate(data)
    except ValidationError as err:
        raise ConfigError(format_validation_error(err, str(path))) from None


def dump_sortie(sortie: SortieFile, sized_for: str = "") -> str:
    """Return the YAML text of a sortie file (a header comment, then the fields).

    Parameters
    ----------
    sortie : SortieFile
        The sortie.
    sized_for : str
        One more header line (the battery the sortie was sized for); "" for none.

    Returns
    -------
    str
        The file's text.
    """
    data: dict[str, Any] = sortie.model_dump(mode="json")
    head = (
        f"# {SORTIE_FORMAT}: sortie {sortie.sortie} of roof {sortie.roof!r}, written by "
        "`aeroroof roof plan`.\n# Fly it: `aeroroof simulate THIS_FILE -o RUN` (or campaign, "
        "fly).\n# Format: src/aeroroof/roof/sortie_file.py. Frames: G NED, each plane's R as "
        "a mission's roof.\n"
    )
    if sized_for:
        head += f"# {sized_for}\n"
    # libyaml's emitter when PyYAML has it: the pure-Python one took 60 ms a sortie file.
    dumper = getattr(yaml, "CSafeDumper", yaml.SafeDumper)
    text = yaml.dump(data, Dumper=dumper, sort_keys=False, width=100, default_flow_style=None)
    return head + text
