"""Every plane of a multi-plane plan as one believed roof, for the hazard monitors.

The per-deck parts of the executive follow the plane of the plan segment under way
(:mod:`aeroroof.executive.plane_switch`), but a rotor can come near another plane than the one
being nailed: over the ridge to the next plane, or a gust or a drift over a neighbouring plane
while the current plane is still the last one. The predicted-clearance and no-go monitors
(:func:`aeroroof.executive.hazards.detect_hazard`) therefore look at every plane:

- the disc clearance is the smallest over the planes (each
  :meth:`~aeroroof.executive.guards.BelievedDeck.disc_clearance`): the nearest plane counts;
- a point is in the no-go volume when it is in the volume behind the plane it is nearest to
  (distance to each plane's rectangle ``[0, length] x [0, width]`` at z_R = 0): behind the
  plane it faces, inside the house. Each plane's own volume is widened by the geofence margin
  past its edges, and past a ridge the neighbour's widened volume reaches over the far slope's
  surface; the nearest-plane rule keeps the space just above that slope (nearer to it) open,
  and still fences a point behind the nearest plane.

Believed geometry only (the plan's planes); a one-plane plan keeps its one
:class:`~aeroroof.executive.guards.BelievedDeck`.
"""

from __future__ import annotations

from collections.abc import Sequence
from functools import cached_property

import numpy as np

from aeroroof.executive.guards import BelievedDeck
from aeroroof.guidance.plan import MissionPlan

__all__ = ["RoofDecks"]


class RoofDecks:
    """The believed decks of every plane of a plan (module docstring).

    Parameters
    ----------
    decks : sequence of BelievedDeck
        One per plane, the same rotors.
    """

    def __init__(self, decks: Sequence[BelievedDeck]) -> None:
        if not decks:
            raise ValueError("RoofDecks needs at least one deck")
        self.decks = tuple(decks)
        self.hubs_V = self.decks[0].hubs_V
        self.prop_radius_m = self.decks[0].prop_radius_m

    @classmethod
    def from_plan(cls, plan: MissionPlan) -> RoofDecks:
        """Return the decks of every plane of a multi-plane ``plan``."""
        assert plan.planes is not None
        return cls([BelievedDeck.from_plan(plan, k) for k in range(len(plan.planes))])

    @cached_property
    def span_m(self) -> float:
        """Largest distance of a rotor-disc point from the vehicle origin (m)."""
        return self.decks[0].span_m

    def disc_clearance(self, p_G: np.ndarray, R_V2G: np.ndarray) -> float:
        """Smallest rotor-disc clearance over every plane (m) (the nearest plane counts).

        Parameters
        ----------
        p_G : ndarray, shape (3,)
            Vehicle origin in G (m).
        R_V2G : ndarray, shape (3, 3)
            Attitude, V to G.

        Returns
        -------
        float
            ``min_k`` of each deck's clearance (m).
        """
        return min(d.disc_clearance(p_G, R_V2G) for d in self.decks)

    def distances_m(self, p_G: np.ndarray) -> np.ndarray:
        """Distance of each point to each plane's rectangle (m).

        Parameters
        ----------
        p_G : ndarray, shape (k, 3)
            Points in G (m).

        Returns
        -------
        ndarray, shape (n_planes, k)
            Euclidean distance to the rectangle ``[0, length] x [0, width] x {0}`` in R (m).
        """
        out = []
        for d in self.decks:
            q = np.atleast_2d(d.to_R(p_G))
            dx = np.maximum(0.0, np.maximum(-q[:, 0], q[:, 0] - d.length_m))
            dy = np.maximum(0.0, np.maximum(-q[:, 1], q[:, 1] - d.width_m))
            out.append(np.sqrt(dx**2 + dy**2 + q[:, 2] ** 2))
        return np.array(out)

    def in_no_go(self, p_G: np.ndarray, depth_m: float, margin_m: float) -> bool:
        """Whether any point is in the no-go volume of the plane it is nearest to.

        Parameters
        ----------
        p_G : ndarray, shape (k, 3) or (3,)
            Points in G (m).
        depth_m, margin_m : float
            The geofence's depth behind each deck and margin past its outline (m).

        Returns
        -------
        bool
            True when some point is fenced by its nearest plane.
        """
        pts = np.atleast_2d(np.asarray(p_G, float))
        nearest = np.argmin(self.distances_m(pts), axis=0)
        return any(
            self.decks[int(k)].in_no_go(pts[nearest == k], depth_m, margin_m)
            for k in np.unique(nearest)
        )
