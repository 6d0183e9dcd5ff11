"""Order a sortie's shingles for the least flight time: 2-opt on the planner's segment costs.

Each shingle is a chain of nails flown from one end to the other, in either direction. The
link between two shingles (:meth:`~aeroroof.roof.costs.SegmentCosts.link_s`) depends on the
two safety points only (the retract to the own safety point is the same at either end), the
waypoint legs (:meth:`~aeroroof.roof.costs.SegmentCosts.over_roof_s`) are the same both ways,
and a shingle's own path costs the same in both directions (its retracts join points ``d_s``
and ``d_b`` off one plane): the endpoint costs are symmetric, so reversing a run of shingles
changes only the two links at its ends, which is what 2-opt evaluates.
"""

from __future__ import annotations

import numpy as np

from aeroroof.roof.costs import SegmentCosts

__all__ = ["two_opt"]


def two_opt(
    costs: SegmentCosts,
    ends_G: np.ndarray,
    ends_plane: np.ndarray,
    plane_psi: np.ndarray,
    wp_G: np.ndarray,
    z_t: float,
) -> tuple[list[int], list[bool]]:
    """Return the shingle order (indices into the columns of ``ends_G``) and each direction.

    Parameters
    ----------
    costs : SegmentCosts
        The planner's segment costs.
    ends_G : ndarray, shape (2, n, 3)
        Safety points of each shingle's first (row 0) and last (row 1) nail in G (m).
    ends_plane : ndarray of int, shape (2, n)
        Their planes.
    plane_psi : ndarray, shape (P,)
        Yaw of every plane (rad).
    wp_G : ndarray, shape (3,)
        The hold waypoint (m).
    z_t : float
        Transit height z_G (m).

    Returns
    -------
    (list of int, list of bool)
        Shingles in flight order; True where one is flown first nail to last.
    """
    n = ends_G.shape[1]
    S = ends_G.reshape(2 * n, 3)  # endpoint e: 0..n-1 first nails, n..2n-1 last
    pl = ends_plane.reshape(2 * n)
    psi = plane_psi[pl]
    # c[e, f]: from endpoint e (exit) to endpoint f (entry); index 2n is the waypoint.
    c = np.empty((2 * n + 1, 2 * n + 1))
    c[: 2 * n, : 2 * n] = costs.link_s(
        S[:, None, :], S[None, :, :], psi[:, None], psi[None, :], pl[:, None] == pl[None, :], z_t
    )
    c[2 * n, : 2 * n] = costs.over_roof_s(wp_G[None, :], S, z_t)
    c[: 2 * n, 2 * n] = costs.over_roof_s(S, wp_G[None, :], z_t)
    c[2 * n, 2 * n] = 0.0
    cl = c.tolist()
    seq = list(range(n))
    fwd = [True] * n
    depot = 2 * n

    def entry(p: int) -> int:
        s = seq[p]
        return s if fwd[p] else s + n

    def exit_(p: int) -> int:
        s = seq[p]
        return s + n if fwd[p] else s

    improved = True
    passes = 0
    while improved and passes < 8:
        improved = False
        passes += 1
        for i in range(n):
            a = exit_(i - 1) if i > 0 else depot
            ei = entry(i)
            for j in range(i, n):
                b = entry(j + 1) if j + 1 < n else depot
                xj = exit_(j)
                delta = cl[a][xj] + cl[ei][b] - cl[a][ei] - cl[xj][b]
                if delta < -1e-9:
                    seq[i : j + 1] = seq[i : j + 1][::-1]
                    fwd[i : j + 1] = [not f for f in fwd[i : j + 1][::-1]]
                    improved = True
                    ei = entry(i)
    return seq, fwd
