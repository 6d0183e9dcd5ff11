"""Guidance: quintic segments, the nailing profile and the mission plan."""

from aeroroof.guidance.plan import MissionPlan, NailWindow, TrajectorySamples, plan_mission
from aeroroof.guidance.profile import ConstantVelocityProfile
from aeroroof.guidance.quintic import (
    poly_eval,
    quintic_duration,
    quintic_matrix,
    rest_to_rest_duration,
    solve_quintic,
)
from aeroroof.guidance.segments import (
    Piece,
    Segment,
    SegmentKind,
    hold_segment,
    line_segment,
    quintic_segment,
)

__all__ = [
    "ConstantVelocityProfile",
    "MissionPlan",
    "NailWindow",
    "Piece",
    "Segment",
    "SegmentKind",
    "TrajectorySamples",
    "hold_segment",
    "line_segment",
    "plan_mission",
    "poly_eval",
    "quintic_duration",
    "quintic_matrix",
    "quintic_segment",
    "rest_to_rest_duration",
    "solve_quintic",
]
