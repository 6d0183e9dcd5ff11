"""ArduPilot-style parameters of the simulated vehicle: the controller gains and a few of its own.

The gains are :class:`~aeroroof.config.sim_gains.GainsConfig` (ArduPilot names and units); a
PARAM_SET is validated by that model (the field's range) and handed to ``on_gains`` so the
simulator uses it from its next tick. The vehicle's own parameters (GCS failsafe, guided
timeout, ids) have ArduPilot's names, defaults and ranges. The gains are presented in one of
ArduPilot's two spellings (:class:`~aeroroof.mavlink.link.param_names.ParamFamily`: the legacy
cm names, or the metric names of ArduPilot 4.7+, converted on the way in and out), so a ground
station's detection of the family and its unit conversion are tested against both.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Protocol

from pydantic import ValidationError

from aeroroof.config.sim_gains import GainsConfig
from aeroroof.mavlink.link.param_names import (
    ParamFamily,
    legacy_from_vehicle,
    vehicle_from_legacy,
    vehicle_name,
)

__all__ = ["FsGcsAction", "HoverParam", "ParamSpec", "ParamStore", "VEHICLE_PARAMS"]


class FsGcsAction:
    """FS_GCS_ENABLE values we implement (ArduPilot Copter numbering)."""

    DISABLED = 0
    RTL = 1
    LAND = 5


@dataclass(frozen=True)
class ParamSpec:
    """A vehicle parameter: default, allowed range and whether it is an integer."""

    default: float
    lo: float
    hi: float
    integer: bool = False
    doc: str = ""


VEHICLE_PARAMS: dict[str, ParamSpec] = {
    "SYSID_THISMAV": ParamSpec(1, 1, 255, True, "our MAVLink system id"),
    "SYSID_MYGCS": ParamSpec(255, 1, 255, True, "only this GCS's heartbeats count"),
    "FS_GCS_ENABLE": ParamSpec(1, 0, 5, True, "GCS failsafe: 0 off, 1 RTL, 5 LAND"),
    "FS_GCS_TIMEOUT": ParamSpec(5.0, 2.0, 120.0, False, "GCS heartbeat timeout (s)"),
    "GUID_TIMEOUT": ParamSpec(3.0, 0.1, 5.0, False, "guided vel/acc target timeout (s)"),
    "ARMING_CHECK": ParamSpec(1, 0, 1, True, "1: check position and battery before arming"),
    "GUID_OPTIONS": ParamSpec(
        0,
        0,
        255,
        True,
        "GUIDED options bitmask (ArduCopter default 0); bit 3 (8): "
        "SET_ATTITUDE_TARGET's thrust is thrust, not a climb rate",
    ),
}
"""The vehicle's own parameters (ArduPilot names). The nailer's relay instance is the vehicle
script's NAIL_RELAY, not a parameter of its own here (two names for it could disagree)."""


class ExtraParams(Protocol):
    """Parameters another part adds (a vehicle script's ``param:add_param`` table)."""

    def names(self) -> list[str]: ...
    def get(self, name: str) -> float | None: ...
    def set(self, name: str, value: float) -> float | None: ...


class HoverParam:
    """MOT_THST_HOVER, the learned hover throttle, read live from the vehicle (REAL32).

    ArduCopter learns into the parameter itself (MOT_HOVER_LEARN), so a read in flight gives
    the value learned so far. A PARAM_SET of it is refused here (the simulator's learning owns
    the value).

    Parameters
    ----------
    read
        Returns the learned hover throttle (0..1).
    """

    NAME = "MOT_THST_HOVER"

    def __init__(self, read: Callable[[], float]) -> None:
        self._read = read

    def names(self) -> list[str]:
        """Return the one name."""
        return [self.NAME]

    def get(self, name: str) -> float | None:
        """Return the learned value for MOT_THST_HOVER (None for any other name)."""
        return float(self._read()) if name == self.NAME else None

    def set(self, name: str, value: float) -> float | None:
        """Refuse (None): the learned value is not set from outside here."""
        return None


class ParamStore:
    """Name -> value store in a fixed order (PARAM_VALUE's param_index).

    Parameters
    ----------
    gains
        The simulator's controller gains (None: no gain parameters).
    on_gains
        Called with the new :class:`GainsConfig` after a gain is set.
    overrides
        Initial values of vehicle parameters (validated like a PARAM_SET).
    family
        The spelling of the gain parameters (legacy cm names or ArduPilot 4.7's metric ones).
    """

    def __init__(
        self,
        gains: GainsConfig | None = None,
        on_gains: Callable[[GainsConfig], None] | None = None,
        overrides: dict[str, float] | None = None,
        family: ParamFamily = ParamFamily.LEGACY,
    ) -> None:
        self.family = family
        self._gains = gains
        self._on_gains = on_gains
        self._vehicle = {k: float(s.default) for k, s in VEHICLE_PARAMS.items()}
        gain_names = (
            [vehicle_name(g, family) for g in GainsConfig.model_fields] if gains is not None else []
        )
        self._names = list(self._vehicle) + gain_names
        self._extra: list[ExtraParams] = []
        for k, v in (overrides or {}).items():
            if self.set(k, v) is None:
                spec = VEHICLE_PARAMS.get(k)
                allowed = f"[{spec.lo:g}, {spec.hi:g}]" if spec else "a known parameter"
                raise ValueError(f"parameter {k}: got {v!r}: expected {allowed}")

    def attach(self, extra: ExtraParams) -> None:
        """Append ``extra``'s parameters (e.g. a vehicle script's) to the list (REAL32)."""
        self._extra.append(extra)
        self._names += [n for n in extra.names() if n not in self._names]

    def _extra_of(self, name: str) -> ExtraParams | None:
        return next((e for e in self._extra if e.get(name) is not None), None)

    def names(self) -> list[str]:
        """All parameter names in index order."""
        return list(self._names)

    def __len__(self) -> int:
        """Count the parameters: the vehicle's own and the gains."""
        return len(self._names)

    def index(self, name: str) -> int:
        """Index of ``name`` (-1 when unknown)."""
        return self._names.index(name) if name in self._names else -1

    def get(self, name: str) -> float | None:
        """Value of ``name`` (None when unknown)."""
        if name in self._vehicle:
            return self._vehicle[name]
        extra = self._extra_of(name)
        if extra is not None:
            return extra.get(name)
        if self._gains is None or name not in self._names:
            return None
        legacy, _ = legacy_from_vehicle(name, 1.0)
        return vehicle_from_legacy(legacy, float(getattr(self._gains, legacy)), self.family)[1]

    def is_integer(self, name: str) -> bool:
        """Tell whether ``name`` is integer-valued (sent as INT32, else REAL32)."""
        spec = VEHICLE_PARAMS.get(name)
        if spec is not None:
            return spec.integer
        if self._extra_of(name) is not None:
            return False
        return GainsConfig.model_fields[legacy_from_vehicle(name, 1.0)[0]].annotation is int

    def set(self, name: str, value: float) -> float | None:
        """Set ``name``; the stored value, or None when unknown or out of range (unchanged)."""
        spec = VEHICLE_PARAMS.get(name)
        if spec is not None:
            v = float(value)
            if not spec.lo <= v <= spec.hi:
                return None
            self._vehicle[name] = float(round(v)) if spec.integer else v
            return self._vehicle[name]
        extra = self._extra_of(name)
        if extra is not None:
            return extra.set(name, float(value))
        if self._gains is None or name not in self._names:
            return None
        name, value = legacy_from_vehicle(name, float(value))
        v = round(value) if GainsConfig.model_fields[name].annotation is int else float(value)
        try:
            new = GainsConfig.model_validate({**self._gains.model_dump(), name: v})
        except ValidationError:
            return None
        self._gains = new
        if self._on_gains is not None:
            self._on_gains(new)
        return vehicle_from_legacy(name, float(getattr(new, name)), self.family)[1]

    @property
    def gains(self) -> GainsConfig | None:
        """Current gains."""
        return self._gains
