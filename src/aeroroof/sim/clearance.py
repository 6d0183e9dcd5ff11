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

from aeroroof.sim.records import ParamsRecord, StateRecord

__all__ = ["prop_clearance"]

#: A disc this close to parallel with the deck is treated as parallel (-).
PARALLEL_EPS = 1e-12


@njit(cache=True, nogil=True)
def prop_clearance(P: ParamsRecord, S: StateRecord, R_V2G: np.ndarray) -> float:
    """Minimum clearance (m) of the rotor discs to the deck for the true pose in ``S``.

    Parameters
    ----------
    P : ParamsRecord
        Constants: hubs ``rotor_V`` (8, 3) (m, V), ``prop_radius`` (m), roof pose ``R_G2R``,
        ``t_R2G`` and deck size ``deck_len``, ``deck_wid`` (m).
    S : StateRecord
        State; reads the true position ``p`` (m, G).
    R_V2G : ndarray, shape (3, 3)
        True attitude, V to G.

    Returns
    -------
    float
        Smallest disc clearance (m); negative when a disc cuts the deck.
    """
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
        # hub relative to the roof origin (G); scalars: no allocation in the per-tick loop
        r = P.rotor_V[i]
        c0 = S.p[0] + R_V2G[0, 0] * r[0] + R_V2G[0, 1] * r[1] + R_V2G[0, 2] * r[2] - P.t_R2G[0]
        c1 = S.p[1] + R_V2G[1, 0] * r[0] + R_V2G[1, 1] * r[1] + R_V2G[1, 2] * r[2] - P.t_R2G[1]
        c2 = S.p[2] + R_V2G[2, 0] * r[0] + R_V2G[2, 1] * r[1] + R_V2G[2, 2] * r[2] - P.t_R2G[2]
        cx = A[0, 0] * c0 + A[0, 1] * c1 + A[0, 2] * c2 + P.prop_radius * ux
        cy = A[1, 0] * c0 + A[1, 1] * c1 + A[1, 2] * c2 + P.prop_radius * uy
        cz = A[2, 0] * c0 + A[2, 1] * c1 + A[2, 2] * c2 + P.prop_radius * uz
        dx = min(max(cx, 0.0), P.deck_len) - cx
        dy = min(max(cy, 0.0), P.deck_wid) - cy
        if dx == 0.0 and dy == 0.0:
            d = -cz
        else:
            d = math.sqrt(dx * dx + dy * dy + min(cz, 0.0) ** 2)
        best = min(best, d)
    return best
