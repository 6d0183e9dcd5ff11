"""Campaign files: an experiment design over many simulated flights.

A campaign is a matrix of conditions (world, slope, gain set, wind, mount angle, guidance
overrides)
times seeds, flown with a procedure: ``single`` (one test per condition) or ``bias_corrected``
(the paper's: fly a first test, shift the nail setpoints by the mean error of its nails, fly
a second test; with ``iterations: K`` the correction is repeated run to run, K tests in all).
Every flight gets a stable id from its content, so results do not depend on the order or the
worker that ran it, and a rerun knows what is done.
"""

from __future__ import annotations

import hashlib
import itertools
import json
from enum import Enum, StrEnum
from importlib import resources
from pathlib import Path
from typing import Any

import yaml
from pydantic import Field, NonNegativeInt, ValidationError, model_validator

from aeroroof.campaign.faults import FaultEntry
from aeroroof.campaign.records import ConditionData
from aeroroof.config.base import Frozen
from aeroroof.config.loader import ConfigError, format_validation_error
from aeroroof.config.sim import BUNDLED_GAIN_SETS, GainSet
from aeroroof.config.sim_localisation import LocalisationMode
from aeroroof.config.wind import WORLD_WIND, parse_wind
from aeroroof.config.worlds import DEFAULT_WORLD, World
from aeroroof.config.yamlsafe import read_yaml_file

__all__ = [
    "BUILTIN_CAMPAIGNS",
    "BuiltinCampaign",
    "Procedure",
    "CampaignSpec",
    "Condition",
    "FlightSpec",
    "load_campaign",
    "builtin_campaign",
    "builtin_mission_path",
]


class BuiltinCampaign(StrEnum):
    """Campaigns bundled in ``aeroroof/campaign/data`` (``<value>.yaml``; ``--builtin``)."""

    SMOKE = "smoke"
    """A quick check: 8 flights."""
    PAPER_TEST_SETS = "paper-test-sets"
    """The paper's test sets."""
    RELIABILITY = "reliability"
    """Short fault-injected flights in the lab and outdoor worlds (10,000 by default)."""


BUILTIN_CAMPAIGNS: tuple[str, ...] = tuple(c.value for c in BuiltinCampaign)
"""The values of :class:`BuiltinCampaign` as plain strings."""


#: Lighting cases of the camera (aeroroof.vision.scene.Lighting's values) and the default.
LIGHTING_CASES = ("sun_high", "sun_low", "overcast")
DEFAULT_LIGHTING = "sun_high"


class Procedure(str, Enum):
    """How each condition is flown."""

    SINGLE = "single"
    BIAS_CORRECTED = "bias_corrected"


class Matrix(Frozen):
    """The factors; the campaign flies their full cross product."""

    world: list[World] = Field(
        [DEFAULT_WORLD],
        min_length=1,
        description="world presets (ideal, lab, outdoor; aeroroof.config.worlds) the mission "
        "is flown in; default lab",
    )
    slope_deg: list[float] = Field([30.0], min_length=1, description="roof slopes (deg)")
    gains: list[GainSet] = Field(
        [GainSet.SET2], min_length=1, description=f"gain sets ({', '.join(BUNDLED_GAIN_SETS)})"
    )
    wind: list[str] = Field(
        [WORLD_WIND],
        min_length=1,
        description="wind specs (see --wind): 'world' (the default) flies the world's own wind; "
        "any other spec replaces it",
    )
    mount_angle_deg: list[float | None] = Field(
        [None], min_length=1, description="mount angles (deg); null: delta = alpha"
    )
    guidance: list[dict[str, float]] = Field(
        [{}], min_length=1, description="guidance overrides, e.g. {v_f_m_s: 0.2}"
    )
    # --- fusion ---
    localisation: list[LocalisationMode] = Field(
        [LocalisationMode.MOCAP],
        min_length=1,
        description="localisation of the final approach (mocap, vision, both; "
        "config/sim_localisation.py); default mocap",
    )
    lighting: list[str] = Field(
        [DEFAULT_LIGHTING],
        min_length=1,
        description="camera lighting cases (sun_high, sun_low, overcast) for vision and both; "
        "default sun_high",
    )
    # --- safe ---
    gains_by_slope: dict[float, GainSet] | None = Field(
        None,
        description="instead of the gains axis, one gain set per slope: {largest slope (deg): "
        "gain set}; a slope flies the set of the smallest bound >= it, e.g. {30: set2, 45: "
        "steep} (what the project recommends: README, Known limitations); null: the gains axis",
    )

    @model_validator(mode="after")
    def _check(self) -> Matrix:
        for c in self.lighting:
            if c not in LIGHTING_CASES:
                raise ValueError(
                    f"matrix.lighting: got {c!r}: expected one of {', '.join(LIGHTING_CASES)}"
                )
        for s in self.slope_deg:
            if not 0.0 <= s < 90.0:
                raise ValueError(f"matrix.slope_deg: got {s}: must be in [0, 90) deg")
        if self.gains_by_slope is not None:
            if "gains" in self.model_fields_set:
                raise ValueError("matrix: give gains or gains_by_slope, not both")
            for s in self.slope_deg:
                if self.gains_for(s) is None:
                    top = max(self.gains_by_slope, default=None)
                    raise ValueError(
                        f"matrix.gains_by_slope: slope {s} deg has no gain set: the largest "
                        f"bound is {top}; give a bound >= {s}"
                    )
        for w in self.wind:
            if w == WORLD_WIND:
                continue
            try:
                parse_wind(w, "matrix.wind")
            except ConfigError as err:
                raise ValueError(str(err)) from None
        return self

    def gains_for(self, slope_deg: float) -> GainSet | None:
        """Return the gain set ``gains_by_slope`` gives ``slope_deg`` (deg), None if none does."""
        assert self.gains_by_slope is not None
        bounds = sorted(b for b in self.gains_by_slope if b >= slope_deg)
        return self.gains_by_slope[bounds[0]] if bounds else None

    def gain_axis(self, slope_deg: float) -> list[GainSet]:
        """Return the gain sets flown at ``slope_deg`` (deg): the axis, or the slope's set."""
        if self.gains_by_slope is None:
            return list(self.gains)
        g = self.gains_for(slope_deg)
        assert g is not None  # checked on load
        return [g]


class CampaignSpec(Frozen):
    """A campaign file."""

    name: str = Field(..., min_length=1, description="campaign name")
    description: str = Field("", description="what the campaign is for")
    mission: str | None = Field(
        None, description="mission file (relative to the campaign file); null: bundled"
    )
    matrix: Matrix = Matrix()
    seeds: list[NonNegativeInt] | None = Field(
        None, description="explicit seeds (>= 0); else 0..repetitions-1"
    )
    repetitions: int = Field(1, ge=1, le=10000, description="flights per condition and test")
    procedure: Procedure = Procedure.SINGLE
    iterations: int = Field(
        2, ge=2, le=20, description="bias_corrected: tests per condition (2 = the paper's)"
    )
    correct_horizontal: bool = Field(
        False, description="bias_corrected: also shift by the mean horizontal error"
    )
    # --- rel ---
    faults: list[FaultEntry] = Field(
        [],
        description="fault axis: per flight one entry drawn from its seed (aeroroof.campaign."
        "faults); empty: no faults",
    )
    executive: dict[str, Any] = Field(
        {},
        description="executive overrides for every flight (aeroroof.executive.config."
        "ExecutiveConfig fields, its units), e.g. {land_timeout_s: 0.5}; empty: its defaults",
    )
    flights: int | None = Field(
        None,
        ge=1,
        le=1_000_000,
        description="exactly this many flights, seeds 0..flights-1, flight k in condition "
        "k mod (number of conditions) (the matrix is cycled, not crossed with every seed); "
        "single procedure only; null: conditions x seeds",
    )

    @model_validator(mode="after")
    def _check_flights(self) -> CampaignSpec:
        if self.executive:
            from aeroroof.executive.config import ExecutiveConfig

            try:
                ExecutiveConfig.model_validate(self.executive)
            except ValidationError as err:
                raise ValueError(format_validation_error(err, "executive")) from None
        if self.flights is not None and self.procedure is not Procedure.SINGLE:
            raise ValueError(
                "flights: needs procedure: single (a bias correction needs every seed)"
            )
        if self.flights is not None and self.seeds:
            raise ValueError("flights: give flights or seeds, not both")
        return self

    def flight_conditions(self) -> list[tuple[Condition, list[int]]]:
        """Each condition with the seeds flown in it (per test)."""
        conds = self.conditions()
        if self.flights is None:
            return [(c, self.seed_list) for c in conds]
        n = len(conds)
        return [(c, list(range(i, self.flights, n))) for i, c in enumerate(conds)]

    @property
    def seed_list(self) -> list[int]:
        """Seeds flown per condition and test."""
        return list(self.seeds) if self.seeds else list(range(self.repetitions))

    @property
    def stages(self) -> int:
        """Tests per condition."""
        return self.iterations if self.procedure is Procedure.BIAS_CORRECTED else 1

    def conditions(self) -> list[Condition]:
        """Every condition of the matrix, in a fixed order."""
        m = self.matrix
        out = []
        cells = (
            (world, slope, gains, wind, mount, guid, loc, light)
            for world, slope in itertools.product(m.world, m.slope_deg)
            for gains, wind, mount, guid, loc, light in itertools.product(
                m.gain_axis(slope),
                m.wind,
                m.mount_angle_deg,
                m.guidance,
                m.localisation,
                m.lighting,
            )
        )
        for world, slope, gains, wind, mount, guid, loc, light in cells:
            if loc is LocalisationMode.MOCAP and light != m.lighting[0]:
                continue  # motion capture does not see the light: one cell is enough
            out.append(
                Condition(
                    world=world,
                    slope_deg=slope,
                    gains=gains,
                    wind=wind,
                    mount_angle_deg=mount,
                    guidance=dict(sorted(guid.items())),
                    localisation=loc,
                    lighting=light,
                )
            )
        return out

    def content_hash(self) -> str:
        """Hash of the campaign's content (not its file name), 12 hex digits."""
        d = self.model_dump(mode="json")
        if d["matrix"]["gains_by_slope"] is None:  # the hash of a campaign without it is kept
            del d["matrix"]["gains_by_slope"]
        for axis, default in (("localisation", ["mocap"]), ("lighting", [DEFAULT_LIGHTING])):
            if d["matrix"][axis] == default:  # likewise for the localisation axes
                del d["matrix"][axis]
        return _hash(d)

    @property
    def flight_count(self) -> int:
        """Total flights."""
        if self.flights is not None:
            return self.flights
        return len(self.conditions()) * len(self.seed_list) * self.stages


def _hash(obj: Any) -> str:
    return hashlib.sha256(json.dumps(obj, sort_keys=True).encode()).hexdigest()[:12]


class Condition(Frozen):
    """One cell of the matrix."""

    world: World
    slope_deg: float
    gains: GainSet
    wind: str
    mount_angle_deg: float | None
    guidance: dict[str, float]
    # --- fusion ---
    localisation: LocalisationMode = LocalisationMode.MOCAP
    lighting: str = DEFAULT_LIGHTING

    def _fusion_default(self) -> bool:
        return self.localisation is LocalisationMode.MOCAP and self.lighting == DEFAULT_LIGHTING

    @property
    def key(self) -> str:
        """Stable id of the condition, 12 hex digits (a mocap condition keeps its old key)."""
        d = self.model_dump(mode="json")
        if self._fusion_default():
            del d["localisation"], d["lighting"]
        return _hash(d)

    @property
    def label(self) -> str:
        """Human-readable label."""
        mount = "" if self.mount_angle_deg is None else f" mount {self.mount_angle_deg:g}"
        guid = "".join(f" {k}={v:g}" for k, v in self.guidance.items())
        loc = "" if self._fusion_default() else f" {self.localisation} {self.lighting}"
        return f"{self.world} slope {self.slope_deg:g} {self.gains} {self.wind}{mount}{guid}{loc}"

    def as_data(self) -> ConditionData:
        """Return the condition as JSON, what ``model_dump(mode="json")`` gives, typed.

        Returns
        -------
        ConditionData
            The fields in declaration order; the gain set by its value, ``guidance`` a copy.
        """
        data = ConditionData(
            world=self.world.value,
            slope_deg=self.slope_deg,
            gains=self.gains.value,
            wind=self.wind,
            mount_angle_deg=self.mount_angle_deg,
            guidance=dict(self.guidance),
        )
        if not self._fusion_default():
            data["localisation"] = self.localisation.value
            data["lighting"] = self.lighting
        return data


class FlightSpec(Frozen):
    """One flight of a campaign (before any bias correction is known)."""

    campaign_hash: str
    condition: Condition
    stage: int = Field(..., ge=1, description="test number within the condition (1 = first)")
    seed: int

    @property
    def flight_id(self) -> str:
        """Stable id: condition, stage and seed."""
        return f"{self.condition.key}-s{self.stage}-{self.seed}"


def _parse(data: Any, source: str) -> CampaignSpec:
    if not isinstance(data, dict):
        raise ConfigError(f"{source}: expected a mapping at the top level")
    try:
        return CampaignSpec.model_validate(data)
    except ValidationError as err:
        raise ConfigError(format_validation_error(err, source)) from None


def load_campaign(path: Path) -> tuple[CampaignSpec, Path | None]:
    """Load a campaign file; returns the spec and the resolved mission path (or None)."""
    _, data = read_yaml_file(path, "campaign")
    if data is None:
        raise ConfigError(f"{path}: empty campaign file")
    spec = _parse(data, str(path))
    mission = None if spec.mission is None else (path.parent / spec.mission).resolve()
    return spec, mission


def builtin_campaign(name: BuiltinCampaign | str) -> CampaignSpec:
    """Load a bundled campaign by name (a :class:`BuiltinCampaign` or its value)."""
    if name not in BUILTIN_CAMPAIGNS:
        raise ConfigError(
            f"--builtin: got {name!r}: expected one of {', '.join(BUILTIN_CAMPAIGNS)}"
        )
    campaign = BuiltinCampaign(name)
    text = resources.files("aeroroof.campaign.data").joinpath(f"{campaign}.yaml").read_text()
    return _parse(yaml.safe_load(text), f"<bundled {campaign}.yaml>")


def builtin_mission_path(spec: CampaignSpec) -> Path | None:
    """Locate the bundled mission file a bundled campaign names (``mission:``).

    Parameters
    ----------
    spec : CampaignSpec
        A campaign from :func:`builtin_campaign`.

    Returns
    -------
    Path or None
        ``aeroroof/campaign/data/<mission>`` on disk, or None when the campaign sets none.
    """
    if spec.mission is None:
        return None
    return Path(str(resources.files("aeroroof.campaign.data").joinpath(spec.mission)))
