"""Sub-pixel edges of a shingle's outline in the image (undistorted pixels).

:func:`fit_line` fits an edge's line to the outline points along it; :func:`edge_subpixel`
refits it to the 50 % crossings of profiles across it, sampled in the distorted image: a
step (dark shingle, light deck) is the mid-level crossing between the plateaus, unbiased by
a symmetric blur; a dark-on-dark edge (the shingle, the shadow line at its foot, asphalt
again: the profile dips) is the half-depth crossing on the shingle's side
(:func:`dip_crossings`).
"""

from __future__ import annotations

import numpy as np

from aeroroof.vision.camera import CameraConfig, distort_normalized

__all__ = ["dip_crossings", "edge_subpixel", "fit_line"]

#: Band about an edge whose outline points its line is fitted to (px).
LINE_BAND_PX = 2.0
#: Outline points this close to a vertex (fraction of the edge) are left out of its line fit.
CORNER_TRIM = 0.15
#: Sub-pixel edges: profiles across each edge at this many places over this range of the edge
#: (fractions; the notches of the butt are found by the plateau test), half length and step (px),
#: least step between the plateaus (grey levels).
EDGE_SAMPLES = 60
EDGE_S_RANGE = (0.12, 0.88)
EDGE_HALF_PX = 5.0
EDGE_STEP_PX = 0.25
EDGE_MIN_STEP = 12.0
#: Least depth (grey levels) of a dark-on-dark edge's dip below the shingle's side.
EDGE_MIN_DIP = 6.0


def fit_line(pts: np.ndarray, a: np.ndarray, b: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Line (point, unit direction) through the outline points along ``a`` -> ``b``."""
    import cv2

    ab = b - a
    n = float(np.linalg.norm(ab))
    s = (pts - a) @ ab / max(n * n, 1e-12)
    d = np.abs((pts - a) @ np.array([-ab[1], ab[0]])) / max(n, 1e-12)
    sel = pts[(s > CORNER_TRIM) & (s < 1 - CORNER_TRIM) & (d < LINE_BAND_PX)]
    if len(sel) < 4:
        return a, ab / max(n, 1e-12)
    vx, vy, x0, y0 = cv2.fitLine(sel.astype(np.float32), cv2.DIST_HUBER, 0, 0.01, 0.01)
    return np.array([x0[0], y0[0]]), np.array([vx[0], vy[0]])


def edge_subpixel(
    gray: np.ndarray,
    line: tuple,
    a: np.ndarray,
    b: np.ndarray,
    cam: CameraConfig,
    inside: np.ndarray,
) -> tuple[np.ndarray, np.ndarray]:
    """Refit an edge's line to its 50 % crossings between the dark and light sides.

    Profiles across the line (undistorted pixels) are sampled in the distorted image; the
    crossing of the mid level between the two plateaus is unbiased by a symmetric blur. A
    dark-on-dark edge (the shingle, then the shadow line at its foot, then asphalt again:
    the profile dips) is the crossing of the mid level between the shingle's side (toward
    ``inside``, a point inside the shingle) and the dip's bottom, on the shingle's side.
    """
    import cv2

    p0, d = line
    nrm = np.array([-d[1], d[0]])
    if (np.asarray(inside, float) - p0) @ nrm > 0:
        nrm = -nrm  # the profiles run from inside the shingle outward
    s = np.linspace(EDGE_S_RANGE[0], EDGE_S_RANGE[1], EDGE_SAMPLES)
    base = a + np.outer(s, b - a)
    base = p0 + np.outer((base - p0) @ d, d)  # onto the fitted line
    off = np.arange(-EDGE_HALF_PX, EDGE_HALF_PX + 1e-9, EDGE_STEP_PX)
    pts = base[:, None, :] + off[None, :, None] * nrm
    K = cam.K()
    xy = distort_normalized((pts.reshape(-1, 2) - K[:2, 2]) / [K[0, 0], K[1, 1]], cam.dist())
    uv = (xy * [K[0, 0], K[1, 1]] + K[:2, 2]).reshape(pts.shape).astype(np.float32)
    prof = cv2.remap(gray, uv[..., 0], uv[..., 1], cv2.INTER_LINEAR)
    q = max(2, len(off) // 5)
    lo_side, hi_side = prof[:, :q].mean(axis=1), prof[:, -q:].mean(axis=1)
    mid = (lo_side + hi_side) / 2
    prof = prof.astype(np.float64)
    lo_side, mid = lo_side.astype(np.float64), mid.astype(np.float64)
    rows = np.arange(len(s))
    # a step between plateaus: the one crossing of the mid level
    sign = np.sign(prof - mid[:, None])
    cross = np.diff(sign, axis=1) != 0
    j_s = np.argmax(cross, axis=1)
    a, b = prof[rows, j_s], prof[rows, j_s + 1]
    with np.errstate(divide="ignore", invalid="ignore"):
        at_s = off[j_s] + (mid - a) / (b - a) * EDGE_STEP_PX
    is_step = np.abs(hi_side - lo_side) >= EDGE_MIN_STEP
    ok_s = is_step & (cross.sum(axis=1) == 1)
    # a dark-on-dark edge: the dip's half-depth crossing on the shingle's side
    j_d = dip_crossings(prof, lo_side, q)
    ok_d = ~is_step & np.isfinite(j_d)
    at = np.where(ok_s, at_s, off[0] + np.where(ok_d, j_d, 0.0) * EDGE_STEP_PX)
    keep = ok_s | ok_d
    out = base[keep] + at[keep, None] * nrm
    if len(out) < 4:
        return line
    vx, vy, x0, y0 = cv2.fitLine(np.array(out, np.float32), cv2.DIST_HUBER, 0, 0.01, 0.01)
    return np.array([x0[0], y0[0]]), np.array([vx[0], vy[0]])


def dip_crossings(prof: np.ndarray, inner: np.ndarray, q: int) -> np.ndarray:
    """Sub-sample indices where dipping profiles (inside first) cross half the dip.

    Parameters
    ----------
    prof : ndarray, shape (N, M)
        Profiles, each from inside the shingle outward.
    inner : ndarray, shape (N,)
        The grey level on the inside of each.
    q : int
        The dip's bottom must lie at least this many samples in.

    Returns
    -------
    ndarray, shape (N,)
        The crossing, between the last sample at or above half depth before the bottom and
        the next; NaN where the dip is too shallow, at an end, or never comes up inside.
    """
    prof = np.asarray(prof, np.float64)
    n, m = prof.shape
    rows = np.arange(n)
    j = np.argmin(prof, axis=1)
    depth = np.asarray(inner, np.float64) - prof[rows, j]
    half = inner - depth / 2
    above = (prof >= half[:, None]) & (np.arange(m)[None, :] < j[:, None])
    k = m - 1 - np.argmax(above[:, ::-1], axis=1)  # the last one above, before the bottom
    ok = (j >= q) & (j < m - 1) & (depth >= EDGE_MIN_DIP) & above.any(axis=1)
    out = np.full(n, np.nan)
    r = np.flatnonzero(ok)
    a, b = prof[r, k[r]], prof[r, k[r] + 1]
    out[r] = k[r] + (a - half[r]) / (a - b)
    return out
