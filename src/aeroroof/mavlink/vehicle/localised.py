"""``aeroroof sitl --localisation vision|both``: the simulated vehicle's estimate and camera node.

What ``aeroroof simulate`` splits between the truth side and the executive
(:mod:`aeroroof.flight.localised`) is split here between the vehicle and the ground: the
vehicle keeps what a real one would have on board,

- ``vision``: its EKF's estimate is GNSS-grade (:class:`aeroroof.sim.gnss.GnssAutopilot`,
  as in ``simulate``), so its telemetry (LOCAL_POSITION_NED) carries the GNSS drift and its
  GUIDED targets are flown in that frame;
- ``vision`` and ``both``: the companion's camera node (:class:`~aeroroof.mavlink.vehicle.
  camera_node.SimCameraNode`, :class:`aeroroof.vision.in_flight.FlightCamera` in a process of
  its own), which sends fixes over the link;
- ``mocap``: neither (today's vehicle).

The ground (``aeroroof fly --localisation``, :mod:`aeroroof.mavlink.ground.camera_fixes`)
re-aims from the fixes it receives.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from aeroroof.config.models import MissionConfig
from aeroroof.interfaces import Autopilot

if TYPE_CHECKING:
    from aeroroof.mavlink.vehicle.camera_node import SimCameraNode
    from aeroroof.sim.world import SimWorld

__all__ = ["localised_vehicle"]


def localised_vehicle(
    ap: Autopilot, world: SimWorld, mission: MissionConfig, seed: int
) -> tuple[Autopilot, SimCameraNode | None]:
    """Return the vehicle's autopilot and camera node as ``mission.sim.localisation`` says.

    Parameters
    ----------
    ap : Autopilot
        The simulated autopilot on ``world``.
    world : SimWorld
        The world (the camera renders its truth).
    mission : MissionConfig
        The mission flown (its ``sim.localisation``).
    seed : int
        The vehicle's seed (the GNSS error and the camera's noise draw from their own
        generators, ``default_rng([seed, tag])``).

    Returns
    -------
    autopilot : Autopilot
        ``ap``, or its GNSS-grade wrapper (``vision``).
    camera : SimCameraNode or None
        The camera node (``vision`` and ``both``).
    """
    loc = mission.sim.localisation
    if not loc.uses_camera:
        return ap, None
    from aeroroof.mavlink.vehicle.camera_node import CompanionProcess, SimCameraNode

    if loc.uses_gnss:
        from aeroroof.sim.gnss import GnssAutopilot

        ap = GnssAutopilot(ap, loc.gnss, seed)
    companion = CompanionProcess(world.true_mission, mission, loc.vision, seed)
    return ap, SimCameraNode(companion, world)
