"""Straight legs against the roof: whether a transfer from the hold waypoint crosses a plane.

A leg from ``a_G`` to ``b_G`` crosses a plane when its ends lie on the two sides of the
plane (z_R changes sign) and the crossing point lies inside the plane's outline grown by the
vehicle's radius (arm plus propeller: the rotor ring must clear the edge too). A point model
of the vehicle: what the check does not see (the hanging nailgun, the legs in the plane's
neighbourhood without a crossing) is left to the safety distance ``d_s`` of the approach.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from aeroroof.geometry.transforms import Transform

__all__ = ["RoofLegs"]


class RoofLegs:
    """A leg checker for a roof's planes.

    Parameters
    ----------
    frames : sequence of Transform
        Each plane's ``T_R2G``.
    outlines : sequence of array_like, shape (k, 2)
        Each plane's deck outline in its R (m).
    radius_m : float
        Growth of each outline: the vehicle's radius (m).
    """

    def __init__(
        self, frames: Sequence[Transform], outlines: Sequence[Any], radius_m: float
    ) -> None:
        from shapely import Polygon, prepare

        self._inv = [T.inverse() for T in frames]
        self._polys = [Polygon(np.asarray(o, float)).buffer(radius_m) for o in outlines]
        for p in self._polys:
            prepare(p)
        # Above every grown outline: the highest outline vertex (least z_G) less the growth (a
        # point of a grown outline lies within radius_m of the outline, so within radius_m in
        # height). A leg with both ends above it meets no grown outline (planes are flat).
        self._above_z = (
            min(
                float(np.min((T @ np.column_stack([o, np.zeros(len(o))]))[:, 2]))
                for T, o in zip(frames, (np.asarray(o, float) for o in outlines), strict=True)
            )
            - radius_m
        )

    def __call__(self, a_G: np.ndarray, b_G: np.ndarray) -> bool:
        """Return True when the straight leg from ``a_G`` to ``b_G`` crosses no plane.

        Parameters
        ----------
        a_G, b_G : ndarray, shape (3,)
            Leg ends in G (m).

        Returns
        -------
        bool
            True when clear.
        """
        from shapely import contains_xy

        if a_G[2] < self._above_z and b_G[2] < self._above_z:
            return True
        for inv, poly in zip(self._inv, self._polys, strict=True):
            a, b = inv @ np.asarray(a_G, float), inv @ np.asarray(b_G, float)
            if a[2] * b[2] >= 0.0:
                continue
            t = a[2] / (a[2] - b[2])
            p = a + t * (b - a)
            if contains_xy(poly, p[0], p[1]):
                return False
        return True
