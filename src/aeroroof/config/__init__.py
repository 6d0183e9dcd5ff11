"""Mission files: schema (frozen pydantic models, SI inside) and loading."""

from aeroroof.config.loader import (
    ConfigError,
    default_mission_text,
    load_mission,
    mission_from_dict,
)
from aeroroof.config.models import (
    GuidanceConfig,
    MissionConfig,
    NailPattern,
    RoofConfig,
    ShingleConfig,
    ToolConfig,
    VehicleConfig,
)

__all__ = [
    "ConfigError",
    "GuidanceConfig",
    "MissionConfig",
    "NailPattern",
    "RoofConfig",
    "ShingleConfig",
    "ToolConfig",
    "VehicleConfig",
    "default_mission_text",
    "load_mission",
    "mission_from_dict",
]
