"""The sensing of ``sim.localisation`` around a simulated flight's autopilot (issue 16, item 3).

:func:`localised_autopilot` wraps the autopilot the executive flies:

- ``mocap``: nothing (today's flight, bit-identical);
- ``vision``: a GNSS-grade estimate (:class:`aeroroof.sim.gnss.GnssAutopilot`), the camera
  (:class:`aeroroof.vision.in_flight.FlightCamera`, truth side) and the re-aim
  (:class:`aeroroof.executive.reaim.ReaimedAutopilot`, the executive's side);
- ``both``: the camera and the re-aim over the mocap estimate.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np

from aeroroof.config.models import MissionConfig
from aeroroof.guidance.plan import MissionPlan
from aeroroof.interfaces import Autopilot

if TYPE_CHECKING:
    from aeroroof.executive.reaim import ReaimedAutopilot
    from aeroroof.sim.world import SimWorld
    from aeroroof.vision.in_flight import FlightCamera

__all__ = ["Localised", "localised_autopilot"]


@dataclass
class Localised:
    """The autopilot the executive gets, with the camera and the re-aim (None in mocap)."""

    autopilot: Autopilot
    reaim: ReaimedAutopilot | None = None
    camera: FlightCamera | None = None
    stats: dict[str, float] = field(default_factory=dict)

    def close(self) -> None:
        """Free the camera's renderer and sum up its frames and fixes into :attr:`stats`."""
        if self.camera is None or self.reaim is None:
            return
        log = self.reaim.log
        self.stats = {
            "frames": float(self.camera.frames),
            "fixes": float(self.camera.fixes),
            "tracked": float(self.camera.tracked),
            "fixes_used": float(sum(1 for e in log if e[2])),
            "aim_m": float(np.linalg.norm(self.reaim.applied)),
        }
        self.camera.close()


def localised_autopilot(
    ap: Autopilot, world: SimWorld, mission: MissionConfig, plan: MissionPlan, seed: int
) -> Localised:
    """Wrap ``ap`` as ``mission.sim.localisation`` says (module doc)."""
    loc = mission.sim.localisation
    if not loc.uses_camera:
        return Localised(ap)
    from aeroroof.executive.reaim import ReaimedAutopilot
    from aeroroof.vision.in_flight import FlightCamera
    from aeroroof.vision.shingle import shingle_model

    inner = ap
    if loc.uses_gnss:
        from aeroroof.sim.gnss import GnssAutopilot

        inner = GnssAutopilot(ap, loc.gnss, seed)
    camera = FlightCamera(world, mission, loc.vision, seed)
    origin = shingle_model(mission.shingle).origin_R
    nails_S = {w.nail: np.asarray(w.p_nail_R, float) - origin for w in plan.windows}
    nails_G = {w.nail: np.asarray(w.p_nail_G, float) for w in plan.windows}
    reaim = ReaimedAutopilot(
        inner, camera, loc.vision, nails_S, nails_G, camera.cam.R_C2V(),
        np.asarray(camera.cam.mount_pos_V_m, float), np.asarray(plan.p_tip_V, float),
        _shingle_in_G(mission, origin),
    )  # fmt: skip
    return Localised(reaim, reaim, camera)


def _shingle_in_G(mission: MissionConfig, origin_R: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Return the believed shingle's frame S in G: R's axes, its butt-left corner (m)."""
    T = mission.roof.T_R2G()
    return np.asarray(T.R, float), np.asarray(T @ np.asarray(origin_R, float), float)
