"""The deck plane the simulator's per-deck truth refers to, in a house of several planes.

The simulator's per-deck quantities (the propeller strike clearance of
:mod:`aeroroof.sim.clearance`, the deck's ground-effect surface and mocap occlusion of
:mod:`aeroroof.sim.environment` and :mod:`aeroroof.sim.mocap`, the tip's point and force in R
of :mod:`aeroroof.sim.readout`, the crash record's R) read one deck pose from the parameter
record (``R_G2R``, ``t_R2G``, ``deck_len``, ``deck_wid``). With a multi-plane house
(:mod:`aeroroof.sim.model_house`) that deck is, at every controller tick, the true plane
nearest the true tooltip (distance to the plane's outline rectangle, its face or edges): the
plane being nailed while the tip is on it, and near a ridge the one the vehicle is over.
MuJoCo's contacts (the tip on any deck; with ``sim.crash.collide_rotors`` the discs and arms
against every deck and house block) need no choice. This is truth-side: the executive never
sees it.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from aeroroof.sim.model_house import true_plane_frames
from aeroroof.sim.records import WorldCore

__all__ = ["ActivePlane"]


class ActivePlane:
    """Keeps the parameter record's deck on the true plane nearest the tip (module docstring).

    Parameters
    ----------
    core : WorldCore
        The world's shared state; its (true) mission has ``targets`` with several planes.
    tip_G : callable
        Returns the true tooltip point in G (m), shape (3,).
    """

    def __init__(self, core: WorldCore, tip_G: Callable[[], np.ndarray]) -> None:
        mission = core.mission
        assert mission.targets is not None
        self._P = core.params[0]
        self._tip_G = tip_G
        frames = true_plane_frames(mission)
        self._R_G2R = np.stack([T.R.T for T in frames])  # (k, 3, 3)
        self._t = np.stack([T.t for T in frames])  # (k, 3)
        self._size = np.array([[p.length_m, p.width_m] for p in mission.targets.planes])
        first = mission.targets.plane_index(mission.targets.shingles[0].plane)
        self.index = first
        """Index of the plane in the record (into ``targets.planes``)."""

    def distances_m(self, p_G: np.ndarray) -> np.ndarray:
        """Distance of a point in G to each plane's outline rectangle (m), shape (k,)."""
        r = np.einsum("kij,kj->ki", self._R_G2R, np.asarray(p_G, float) - self._t)
        dx = np.clip(r[:, 0], 0.0, self._size[:, 0]) - r[:, 0]
        dy = np.clip(r[:, 1], 0.0, self._size[:, 1]) - r[:, 1]
        return np.sqrt(dx * dx + dy * dy + r[:, 2] ** 2)

    def update(self) -> None:
        """Put the plane nearest the tip into the parameter record (when it changed)."""
        k = int(np.argmin(self.distances_m(self._tip_G())))
        if k == self.index:
            return
        self.index = k
        P = self._P
        P["R_G2R"] = self._R_G2R[k]
        P["t_R2G"] = self._t[k]
        P["deck_len"] = self._size[k, 0]
        P["deck_wid"] = self._size[k, 1]
