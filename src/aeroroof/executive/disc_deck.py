"""Exact clearance between the rotor discs and the roof deck, for the strike monitors.

A rotor disc is the flat disc of radius ``r`` centred on its hub, normal to the rotor axis; the
deck is the rectangle ``0 <= x_R <= L, 0 <= y_R <= W`` of the roof plane ``z_R = 0`` and the
solid behind it (``z_R >= 0``, +z_R points into the roof): the prism the monitors keep the
discs out of. The clearance of one disc is the smallest signed distance of a disc point to that
prism: ``-z_R`` for a point over the outline (negative behind the plane), otherwise its distance
to the prism's side (the outline's edge, and the plane where the point is in front of it).

Two parts give it exactly, up to the rim's sampling:

- the rim: the disc's boundary circle at :data:`RIM_SAMPLES` points. Over the outline the
  smallest ``-z_R`` of a tilted disc is on its rim; away from the prism's edges the distance
  along the rim is smooth, so sampling errs by the second order (0.4 mm for a 19 cm propeller
  at 48 points); near an edge, where it is not, the edge search below gives the value;
- the prism's edges: the outline's four sides and the corners' edges into the roof. A disc
  that hangs over an edge can come closer to it with a point of its face than with any rim
  point (a disc tilted across the deck's top edge, as the uphill propellers are on a 45 deg
  roof). The distance from a point to a disc is convex in the point, so along an edge it is a
  convex function of the edge parameter, minimised by a refining sampled search
  (:func:`_edge_search_py`, to 0.3 mm); an edge through a disc gives about 0.

The simulator's geometric strike check (:mod:`aeroroof.sim.clearance`) keeps its cheaper
deepest-point approximation, which is exact over the deck and overestimates the clearance by
the edges; MuJoCo's disc-deck contacts are the simulator's truth of a strike there.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np

__all__ = [
    "EDGE_ROUNDS",
    "EDGE_SAMPLES",
    "RAY_M",
    "RIM_SAMPLES",
    "disc_deck_clearance",
    "warm_up_disc_deck",
]

RIM_SAMPLES = 48
"""Rim points per disc (an even count: opposite points pair up)."""
_ANG = 2.0 * np.pi * np.arange(RIM_SAMPLES) / RIM_SAMPLES
_COS, _SIN = np.cos(_ANG), np.sin(_ANG)
RAY_M = 1.0
"""Length of the prism's corner edges searched behind the deck's plane (m): more than any
disc of a vehicle in front of the deck reaches behind it."""
EDGE_SAMPLES = 33
"""Samples along an edge per round of the search."""
EDGE_ROUNDS = 3
"""Rounds of the edge search: the bracket ends at (2/32)^3 = 2.4e-4 of the edge, 0.3 mm on
a 1.22 m edge, where the sampled distance errs by at most that much."""


def disc_deck_clearance(
    centres_R: np.ndarray,
    normal_R: np.ndarray,
    radius: float,
    length: float,
    width: float,
    near_m: float = 0.3,
) -> float:
    """Smallest clearance (m) of the discs to the deck prism (see the module doc).

    Parameters
    ----------
    centres_R : ndarray, shape (n, 3)
        Disc centres in the roof frame R (m).
    normal_R : ndarray, shape (3,)
        The discs' common normal (the rotor axis) in R; normalised here.
    radius : float
        Disc (propeller) radius (m).
    length, width : float
        Deck size along x_R and y_R (m).
    near_m : float, optional
        Edges are searched only where a disc could come within ``near_m`` of them (m): the
        result is exact below ``near_m`` (and below the rim's value).

    Returns
    -------
    float
        The clearance: exact (to 0.5 mm) when positive; negative when a disc reaches behind
        the deck's plane over the outline (then a bound: the depth may be larger); about 0
        when an edge passes through a disc.
    """
    c = np.ascontiguousarray(centres_R, dtype=np.float64)
    n = np.asarray(normal_R, dtype=np.float64)
    n = np.ascontiguousarray(n / np.sqrt(n @ n))
    return float(_clearance(c, n, float(radius), float(length), float(width), float(near_m)))


def _clearance_py(
    c: np.ndarray, n: np.ndarray, r: float, length: float, width: float, near_m: float
) -> float:
    n0, n1, n2 = n[0], n[1], n[2]
    # e = n x (x or y axis), normalised; f = n x e: two unit vectors spanning the disc
    if abs(n0) < 0.9:
        e0, e1, e2 = 0.0, n2, -n1
    else:
        e0, e1, e2 = -n2, 0.0, n0
    en = math.sqrt(e0 * e0 + e1 * e1 + e2 * e2)
    e0, e1, e2 = e0 / en, e1 / en, e2 / en
    f0, f1, f2 = n1 * e2 - n2 * e1, n2 * e0 - n0 * e2, n0 * e1 - n1 * e0
    best = math.inf
    for i in range(c.shape[0]):
        for k in range(RIM_SAMPLES):
            ca = r * math.cos(2.0 * math.pi * k / RIM_SAMPLES)
            sa = r * math.sin(2.0 * math.pi * k / RIM_SAMPLES)
            x = c[i, 0] + ca * e0 + sa * f0
            y = c[i, 1] + ca * e1 + sa * f1
            z = c[i, 2] + ca * e2 + sa * f2
            dx = min(max(x, 0.0), length) - x
            dy = min(max(y, 0.0), width) - y
            if dx == 0.0 and dy == 0.0:
                v = -z
            else:
                zz = min(z, 0.0)
                v = math.sqrt(dx * dx + dy * dy + zz * zz)
            best = min(best, v)
    return _edges(c, n, r, length, width, best, near_m)


def _edges_py(
    c: np.ndarray, n: np.ndarray, r: float, length: float, width: float, best: float,
    near_m: float,
) -> float:  # fmt: skip
    """Lower ``best`` (the rim's value) by the prism's edges that come nearer.

    The edges (see the module doc): the outline's sides, then the corners' rays into the roof.
    """
    n0, n1, n2 = n[0], n[1], n[2]
    cap = min(best, near_m)
    for j in range(8):
        if j < 4:
            ax = length if j in (1, 2) else 0.0
            ay = width if j in (2, 3) else 0.0
            bx = length if j in (0, 1) else 0.0
            by = width if j in (1, 2) else 0.0
            dx, dy, dz = bx - ax, by - ay, 0.0
        else:
            ax = length if j in (5, 6) else 0.0
            ay = width if j in (6, 7) else 0.0
            dx, dy, dz = 0.0, 0.0, RAY_M
        len2 = dx * dx + dy * dy + dz * dz
        for i in range(c.shape[0]):
            w0, w1, w2 = ax - c[i, 0], ay - c[i, 1], -c[i, 2]
            # a disc is at least (centre-to-edge distance - radius) from the edge
            t = min(max(-(w0 * dx + w1 * dy + w2 * dz) / len2, 0.0), 1.0)
            q0, q1, q2 = w0 + t * dx, w1 + t * dy, w2 + t * dz
            if math.sqrt(q0 * q0 + q1 * q1 + q2 * q2) - r >= cap:
                continue
            best = min(best, _edge_search(w0, w1, w2, dx, dy, dz, n0, n1, n2, r))
    return best


def _edges_np(
    c: np.ndarray, n: np.ndarray, r: float, length: float, width: float, best: float,
    near_m: float,
) -> float:  # fmt: skip
    """Compute :func:`_edges_py` in numpy: all near (disc, edge) pairs searched at once."""
    a = np.array([[0, 0, 0], [length, 0, 0], [length, width, 0], [0, width, 0]], float)
    a = np.vstack([a, a])  # the sides' starts, then the rays' corners
    d = np.vstack([np.roll(a[:4], -1, axis=0) - a[:4], np.tile([0.0, 0.0, RAY_M], (4, 1))])
    w0 = a[None, :, :] - c[:, None, :]  # (discs, edges, 3): edge start from the disc centre
    t = np.clip(-np.einsum("ijk,jk->ij", w0, d) / np.einsum("jk,jk->j", d, d), 0.0, 1.0)
    q = w0 + t[..., None] * d[None]
    ci, ej = np.nonzero(np.sqrt(np.einsum("ijk,ijk->ij", q, q)) - r < min(best, near_m))
    if len(ci) == 0:
        return best
    w, dd = w0[ci, ej], d[ej]
    k = len(ci)
    rows = np.arange(k)
    lo, span = np.zeros(k), np.ones(k)
    g_best = np.inf
    for _ in range(EDGE_ROUNDS):
        step = span / (EDGE_SAMPLES - 1)
        tt = lo[:, None] + step[:, None] * np.arange(EDGE_SAMPLES)[None, :]
        p = w[:, None, :] + tt[..., None] * dd[:, None, :]
        h = p @ n
        rho = np.sqrt(np.maximum(np.einsum("ksi,ksi->ks", p, p) - h * h, 0.0))
        out = np.maximum(rho - r, 0.0)
        g = h * h + out * out
        j = np.argmin(g, axis=1)
        g_best = min(g_best, float(np.min(g[rows, j])))
        lo = np.maximum(tt[rows, j] - step, 0.0)
        span = np.minimum(tt[rows, j] + step, 1.0) - lo
    return min(best, float(np.sqrt(g_best)))


def _clearance_np(
    c: np.ndarray, n: np.ndarray, r: float, length: float, width: float, near_m: float
) -> float:
    """Compute :func:`_clearance_py` with the rim in numpy: the fallback without numba.

    A Python loop over 384 rim points costs about a millisecond; this, a tenth of it.
    """
    n0, n1, n2 = float(n[0]), float(n[1]), float(n[2])
    e = np.array([0.0, n2, -n1]) if abs(n0) < 0.9 else np.array([-n2, 0.0, n0])
    e /= np.sqrt(e @ e)
    f = np.array([n1 * e[2] - n2 * e[1], n2 * e[0] - n0 * e[2], n0 * e[1] - n1 * e[0]])
    ring = r * (_COS[:, None] * e + _SIN[:, None] * f)  # (RIM_SAMPLES, 3)
    x = c[:, 0:1] + ring[:, 0]
    y = c[:, 1:2] + ring[:, 1]
    z = c[:, 2:3] + ring[:, 2]
    dx = np.clip(x, 0.0, length) - x
    dy = np.clip(y, 0.0, width) - y
    over = (dx == 0.0) & (dy == 0.0)
    off = np.sqrt(dx * dx + dy * dy + np.minimum(z, 0.0) ** 2)
    best = float(np.min(np.where(over, -z, off)))
    return _edges(c, n, r, length, width, best, near_m)


def _edge_search_py(
    w0: float, w1: float, w2: float, dx: float, dy: float, dz: float,
    n0: float, n1: float, n2: float, r: float,
) -> float:  # fmt: skip
    """Distance from the segment ``w + t d`` (t in [0, 1]) to a disc at the origin.

    ``w`` is the segment's start relative to the disc's centre; the disc has normal ``n`` and
    radius ``r``.

    The point-to-disc distance is convex along a segment, so its minimum lies within one
    sample spacing of the best sample: :data:`EDGE_ROUNDS` rounds of :data:`EDGE_SAMPLES`
    samples, each over the two spacings around the last best, shrink the bracket by
    ``2 / (EDGE_SAMPLES - 1)`` per round.
    """
    lo, span = 0.0, 1.0
    best = math.inf
    for _ in range(EDGE_ROUNDS):
        step = span / (EDGE_SAMPLES - 1)
        t_best = lo
        for k in range(EDGE_SAMPLES):
            t = lo + k * step
            p0, p1, p2 = w0 + t * dx, w1 + t * dy, w2 + t * dz
            h = p0 * n0 + p1 * n1 + p2 * n2
            rho = math.sqrt(max(p0 * p0 + p1 * p1 + p2 * p2 - h * h, 0.0))
            out = max(rho - r, 0.0)
            g = h * h + out * out
            if g < best:
                best, t_best = g, t
        lo = max(t_best - step, 0.0)
        span = min(t_best + step, 1.0) - lo
    return math.sqrt(best)


def warm_up_disc_deck() -> None:
    """Compile (or load from numba's cache) both loops now, with a disc at a deck edge.

    The first call otherwise compiles them (about 1.6 s on a cold cache) at the first check
    near the deck, inside one tick of a flight; the executive builds its deck with this.
    """
    disc_deck_clearance(np.array([[1.01, 0.5, -0.01]]), np.array([0.0, 0.0, -1.0]), 0.2, 1.0, 1.0)


_edge_search: Callable[..., float] = _edge_search_py
_edges: Callable[..., float] = _edges_np
_clearance: Callable[..., float] = _clearance_np
try:  # the simulator's extra brings numba: compiled, a call costs microseconds
    from numba import njit

    _edge_search = njit(cache=True, nogil=True)(_edge_search_py)
    _edges = njit(cache=True, nogil=True)(_edges_py)
    _clearance = njit(cache=True, nogil=True)(_clearance_py)
except ImportError:  # a companion computer without it: the same search in numpy
    pass
