"""The nailing executive: state machine, interlock and backend Protocols."""

from aeroroof.executive.config import ExecutiveConfig, FaultPolicy
from aeroroof.executive.executive import NailingExecutive
from aeroroof.executive.interlock import Interlock, InterlockInputs, RelayInhibit, interlock_step
from aeroroof.executive.record import TELEMETRY_COLUMNS, ExecutiveResult, NailFire
from aeroroof.executive.states import (
    ExitReason,
    FireSource,
    MissionState,
    Reason,
    Transition,
)
from aeroroof.interfaces import (
    Autopilot,
    FireEvent,
    FlightMode,
    Nailer,
    Setpoint,
    VehicleState,
)

__all__ = [
    "TELEMETRY_COLUMNS",
    "Autopilot",
    "ExecutiveConfig",
    "ExecutiveResult",
    "ExitReason",
    "FaultPolicy",
    "FireEvent",
    "FireSource",
    "FlightMode",
    "Interlock",
    "InterlockInputs",
    "MissionState",
    "NailFire",
    "NailingExecutive",
    "Nailer",
    "Reason",
    "RelayInhibit",
    "Setpoint",
    "Transition",
    "VehicleState",
    "interlock_step",
]
