"""Propeller-disc to roof-deck clearance (numba).

For each rotor disc (radius R_p, centred on its hub, normal to the rotor axis z_V) the point
reaching furthest towards the roof (+z_R) is found; its clearance is the distance from that
point to the deck's top face ``z_R = 0, 0 <= x_R <= L, 0 <= y_R <= W``: ``-z_R`` over the
deck, else the distance to the face's nearest edge point. Negative means the disc cuts the
deck. An approximation of the exact disc-rectangle distance that is exact over the deck.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

__all__ = ["prop_clearance"]

#: A disc this close to parallel with the deck is treated as parallel (-).
PARALLEL_EPS = 1e-12


@njit(cache=True, nogil=True)
def prop_clearance(P: np.void, S: np.void, R_V2G: np.ndarray) -> float:
    """Minimum clearance (m) of the rotor discs to the deck for the true pose in ``S``."""
    A = P.R_G2R
    # disc normal (z_V) in R
    nx = A[0, 0] * R_V2G[0, 2] + A[0, 1] * R_V2G[1, 2] + A[0, 2] * R_V2G[2, 2]
    ny = A[1, 0] * R_V2G[0, 2] + A[1, 1] * R_V2G[1, 2] + A[1, 2] * R_V2G[2, 2]
    nzz = A[2, 0] * R_V2G[0, 2] + A[2, 1] * R_V2G[1, 2] + A[2, 2] * R_V2G[2, 2]
    s = math.sqrt(max(0.0, 1.0 - nzz * nzz))
    ux, uy, uz = 0.0, 0.0, 0.0
    if s > PARALLEL_EPS:
        ux, uy, uz = -nzz * nx / s, -nzz * ny / s, (1.0 - nzz * nzz) / s
    best = np.inf
    for i in range(P.rotor_V.shape[0]):
        c = np.empty(3)
        for k in range(3):
            c[k] = (
                S.p[k]
                + R_V2G[k, 0] * P.rotor_V[i, 0]
                + R_V2G[k, 1] * P.rotor_V[i, 1]
                + R_V2G[k, 2] * P.rotor_V[i, 2]
                - P.t_R2G[k]
            )
        cx = A[0, 0] * c[0] + A[0, 1] * c[1] + A[0, 2] * c[2] + P.prop_radius * ux
        cy = A[1, 0] * c[0] + A[1, 1] * c[1] + A[1, 2] * c[2] + P.prop_radius * uy
        cz = A[2, 0] * c[0] + A[2, 1] * c[1] + A[2, 2] * c[2] + P.prop_radius * uz
        dx = min(max(cx, 0.0), P.deck_len) - cx
        dy = min(max(cy, 0.0), P.deck_wid) - cy
        if dx == 0.0 and dy == 0.0:
            d = -cz
        else:
            d = math.sqrt(dx * dx + dy * dy + min(cz, 0.0) ** 2)
        best = min(best, d)
    return best
