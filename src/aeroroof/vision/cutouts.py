"""Points of a shingle seen only in part: its cutouts, when its ends run off the image.

Close to the roof the 0.91 m shingle overfills the camera's view, but its cutouts (slots
from the butt to the shingle line) stay in it. Each slot is a deep, narrow convexity defect
of the dark region's outline (``cv2.convexityDefects``): its two sides are fitted as lines
(undistorted pixels), the butt edge as the line through the outline points on the hull
beside the slots, and each slot
gives three points in S: its butt corners ``(0, yc -+ w/2)`` (the butt line meets the sides)
and the middle of its top ``(e, yc)`` (the deepest outline point, on the slot's mid-line).
Every cutout of the shingle must be seen; they are told apart by their order along +y_S
(the slots point along +x_S, and y_S is x_S turned a quarter right in the image).
"""

from __future__ import annotations

import numpy as np

from aeroroof.vision.shingle import ShingleModel

__all__ = ["cutout_points"]

#: A slot: at least this deep (px) and at most this wide for its depth (width / depth).
SLOT_MIN_DEPTH_PX = 12.0
SLOT_MAX_ASPECT = 0.5
#: Outline points this close to a slot's mouth or top (fraction of its depth) are left out
#: of its side lines.
SIDE_TRIM = 0.15
#: Outline points deeper than this below the hull (px) are in a slot; those within this band
#: of it (px) are on the butt edge.
MOUTH_DEPTH_PX = 3.0
BUTT_BAND_PX = 1.0


def _line(pts: np.ndarray) -> tuple[np.ndarray, np.ndarray] | None:
    import cv2

    if len(pts) < 4:
        return None
    vx, vy, x0, y0 = cv2.fitLine(pts.astype(np.float32), cv2.DIST_HUBER, 0, 0.01, 0.01)
    return np.array([x0[0], y0[0]]), np.array([vx[0], vy[0]])


def line_intersection(l1: tuple, l2: tuple) -> np.ndarray | None:
    """Return where two lines ``(point, direction)`` in the image meet (px), or None if parallel."""
    (p1, d1), (p2, d2) = l1, l2
    A = np.column_stack([d1, -d2])
    if abs(np.linalg.det(A)) < 1e-6:
        return None
    s, _ = np.linalg.solve(A, p2 - p1)
    return p1 + s * d1


def cutout_points(
    contour: np.ndarray, und: np.ndarray, sm: ShingleModel
) -> tuple[np.ndarray, np.ndarray] | None:
    """Model points (S) and their undistorted pixels from the cutouts; None if not all seen.

    Parameters
    ----------
    contour : ndarray, shape (N, 2)
        The dark region's outline (distorted pixels, in order).
    und : ndarray, shape (N, 2)
        The same points undistorted (pixels of the ideal camera).
    sm : ShingleModel
        The shingle.

    Returns
    -------
    (p_S, uv) : ndarray, shapes (3 M, 3) and (3 M, 2)
        For each of the M cutouts, in order of y_S: its butt corners and the middle of its top.
    """
    import cv2

    n_cut = len(sm.cutouts_S)
    if n_cut < 2:
        return None
    c_int = np.rint(contour).astype(np.int32).reshape(-1, 1, 2)
    hull = cv2.convexHull(c_int, returnPoints=False)
    try:
        defects = cv2.convexityDefects(c_int, hull)
    except cv2.error:
        return None
    if defects is None:
        return None
    slots, butt_pts = [], []
    n = len(und)
    for s, e, _, d256 in defects.reshape(-1, 4):
        depth = d256 / 256.0
        if depth < SLOT_MIN_DEPTH_PX:
            continue
        idx = np.arange(s, e + (0 if e >= s else n)) % n
        a, b = und[s], und[e]
        ab = (b - a) / max(float(np.linalg.norm(b - a)), 1e-9)
        d = np.abs((und[idx] - a) @ np.array([-ab[1], ab[0]]))  # depth below the hull line
        inside = np.flatnonzero(d > MOUTH_DEPTH_PX)
        if len(inside) < 8:
            continue
        i0, i1 = inside[0], inside[-1]
        width = float(np.linalg.norm(und[idx[i0]] - und[idx[i1]]))
        if width > SLOT_MAX_ASPECT * depth:
            continue
        fi = int(np.argmax(d))
        side1, side2 = und[idx[i0 : fi + 1]], und[idx[fi : i1 + 1]]
        k1, k2 = max(1, int(SIDE_TRIM * len(side1))), max(1, int(SIDE_TRIM * len(side2)))
        l1, l2 = _line(side1[k1:-k1]), _line(side2[k2:-k2])
        if l1 is None or l2 is None:
            return None
        butt_pts.append(und[idx[d < BUTT_BAND_PX]])
        slots.append(((und[idx[i0]] + und[idx[i1]]) / 2, und[idx[fi]], l1, l2))
    if len(slots) != n_cut:
        return None
    x_dir = np.mean([top - mouth for mouth, top, _, _ in slots], axis=0)
    x_dir /= np.linalg.norm(x_dir)
    y_dir = np.array([-x_dir[1], x_dir[0]])
    slots.sort(key=lambda sl: float(sl[0] @ y_dir))
    butt = _line(np.concatenate(butt_pts))
    if butt is None:
        return None
    p_S, uv = [], []
    for (_, top, l1, l2), cut in zip(slots, sm.cutouts_S, strict=True):
        a, b = line_intersection(butt, l1), line_intersection(butt, l2)
        if a is None or b is None:
            return None
        lo, hi = (a, b) if a @ y_dir < b @ y_dir else (b, a)
        mid_dir = (l1[1] if l1[1] @ x_dir > 0 else -l1[1]) + (
            l2[1] if l2[1] @ x_dir > 0 else -l2[1]
        )
        mid_dir /= np.linalg.norm(mid_dir)
        mid = (lo + hi) / 2
        top_mid = mid + float((top - mid) @ mid_dir) * mid_dir
        yc = (cut[0, 1] + cut[2, 1]) / 2
        p_S += [cut[0], cut[3], [cut[1, 0], yc, 0.0]]
        uv += [lo, hi, top_mid]
    return np.asarray(p_S, float), np.asarray(uv, float)
