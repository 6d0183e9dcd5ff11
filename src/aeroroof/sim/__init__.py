"""MuJoCo simulator of the nailing octocopter: world, ArduPilot-style controller, backends.

Frames and units follow CONVENTIONS.md (G = NED, V = FRD, R = roof; SI); only
:mod:`aeroroof.sim.frames` knows MuJoCo's z-up frames.
"""

from aeroroof.sim.backend import SimAutopilot, SimNailer
from aeroroof.sim.batch import BatchJob, BatchMode, BatchWorld, run_batch, run_job
from aeroroof.sim.faults import GustShape
from aeroroof.sim.flight import FlightLog, fly_plan, plan_setpoints
from aeroroof.sim.gains import load_gains
from aeroroof.sim.records import NailHit
from aeroroof.sim.world import SimWorld

__all__ = [
    "BatchJob",
    "BatchMode",
    "BatchWorld",
    "FlightLog",
    "GustShape",
    "NailHit",
    "SimAutopilot",
    "SimNailer",
    "SimWorld",
    "fly_plan",
    "load_gains",
    "plan_setpoints",
    "run_batch",
    "run_job",
]
