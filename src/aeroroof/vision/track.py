"""Close in: the target's pose from its edges near a good prediction, when it overfills the view.

In the last part of an approach the camera is too close for the whole shingle (or both its
cutouts) to fit the view; the outline matcher of :mod:`aeroroof.vision.detect` then gives no
fix. With a prediction good to a few millimetres (the last fix carried by the estimate's
relative motion), :func:`track_shingle` refines the pose from whatever edges of the target
are in view (butt, cutout sides, ends, top), the way a model-based edge tracker does (RAPiD,
Harris 1992): the model's edges are sampled in S, projected with the prediction, and each
sample looks along the edge's normal, from inside the shingle outward, for the edge (a step
to a lighter deck, or the half-depth of the dip of the dark-on-dark shadow line on the
shingle's side); Gauss-Newton on the point-to-edge distances (the pixels' Jacobian from
``cv2.projectPoints``) moves the pose, a few rounds with a narrowing search. It needs edges
in two directions; its covariance is ``sigma^2 (J^T J)^-1``.
"""

from __future__ import annotations

import numpy as np

from aeroroof.vision.camera import CameraConfig
from aeroroof.vision.pose import PIXEL_SIGMA_FLOOR_PX, PnPResult
from aeroroof.vision.shingle import ShingleModel

__all__ = ["edge_offsets", "edge_samples", "track_shingle"]

#: Model sample spacing along the edges (m); search half-widths per round (px) and step (px).
SAMPLE_STEP_M = 0.008
SEARCH_PX = (24.0, 10.0, 4.0, 2.0)
SEARCH_STEP_PX = 0.5
#: Least contrast of a step (grey levels) and depth of a dip below the shingle's side.
MIN_STEP = 12.0
MIN_DIP = 6.0
#: Samples this far (px) from the image's border are left out.
BORDER_PX = 2.0
#: Least samples found in each of the two edge directions; residuals over this (px) are
#: outliers after the first round.
MIN_PER_DIRECTION = 10
OUTLIER_PX = 2.0
#: Least fraction of the samples in view whose edge is found within ``OUTLIER_PX`` at the end.
MIN_INLIER_FRACTION = 0.5


def edge_samples(sm: ShingleModel) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Points on the shingle's edges in S, their inward directions, and edge direction classes.

    Returns
    -------
    X_S : ndarray, shape (N, 3)
        Points on the edges (m).
    in_S : ndarray, shape (N, 3)
        Unit vectors into the shingle, across the edge.
    kind : ndarray of int, shape (N,)
        0: edge along y_S (butt, top), 1: along x_S (ends, cutout sides).
    """
    H, L = sm.corners_S[2, 0], sm.corners_S[2, 1]
    cuts = [(c[0, 1], c[2, 1], c[1, 0]) for c in sm.cutouts_S]  # y left, y right, depth
    segs = []  # (a, b, inward)
    ys = [0.0] + [y for yl, yr, _ in cuts for y in (yl, yr)] + [L]
    for k in range(0, len(ys), 2):
        segs.append(((0.0, ys[k]), (0.0, ys[k + 1]), (1.0, 0.0)))
    for yl, yr, e in cuts:
        segs.append(((0.0, yl), (e, yl), (0.0, -1.0)))
        segs.append(((0.0, yr), (e, yr), (0.0, 1.0)))
    segs += [((0.0, 0.0), (H, 0.0), (0.0, 1.0)), ((0.0, L), (H, L), (0.0, -1.0))]
    segs.append(((H, 0.0), (H, L), (-1.0, 0.0)))
    X, inward, kind = [], [], []
    for a, b, n in segs:
        a, b = np.asarray(a), np.asarray(b)
        m = max(2, int(np.linalg.norm(b - a) / SAMPLE_STEP_M))
        s = (np.arange(m) + 0.5) / m
        p = a + np.outer(s, b - a)
        X.append(np.column_stack([p, np.zeros(m)]))
        inward.append(np.tile([n[0], n[1], 0.0], (m, 1)))
        kind.append(np.full(m, 0 if abs(n[0]) > 0 else 1))
    return np.vstack(X), np.vstack(inward), np.concatenate(kind)


def edge_offsets(prof: np.ndarray, step: float) -> np.ndarray:
    """Offsets (px, outward positive from each profile's middle) of the edge in each profile.

    Parameters
    ----------
    prof : ndarray, shape (N, M)
        Profiles across the edge, each from inside the shingle outward, ``step`` px apart.
    step : float
        Sample spacing (px).

    Returns
    -------
    ndarray, shape (N,)
        A step up (deck): the mid-level crossing nearest the middle; a dip (shadow line): the
        half-depth crossing on the inside; NaN where neither is found.
    """
    prof = np.asarray(prof, np.float64)
    n, m = prof.shape
    q = max(2, m // 6)
    inner = np.median(prof[:, :q], axis=1)
    outer = np.median(prof[:, -q:], axis=1)
    mid_i = (m - 1) / 2
    idx = np.arange(m)
    out = np.full(n, np.nan)
    # a step up to a lighter side: the crossing of the mid level nearest the middle
    is_step = outer - inner >= MIN_STEP
    level_s = (inner + outer) / 2
    cross = (prof[:, :-1] < level_s[:, None]) & (prof[:, 1:] >= level_s[:, None])
    dist = np.where(cross, np.abs(idx[:-1] - mid_i), np.inf)
    j_s = np.argmin(dist, axis=1)
    ok_s = is_step & np.isfinite(dist[np.arange(n), j_s])
    # a dip: the last sample inside the dip's minimum at or above half its depth
    j_min = np.argmin(prof, axis=1)
    low = prof[np.arange(n), j_min]
    level_d = inner - (inner - low) / 2
    above = (prof >= level_d[:, None]) & (idx[None, :] < j_min[:, None])
    has = above.any(axis=1)
    j_d = m - 1 - np.argmax(above[:, ::-1], axis=1)
    ok_d = ~is_step & (j_min >= q) & (inner - low >= MIN_DIP) & has
    j = np.where(is_step, j_s, j_d)
    level = np.where(is_step, level_s, level_d)
    ok = np.where(is_step, ok_s, ok_d) & (j < m - 1)
    r = np.flatnonzero(ok)
    a, b = prof[r, j[r]], prof[r, j[r] + 1]
    out[r] = (j[r] + (a - level[r]) / (a - b) - mid_i) * step
    return out


def track_shingle(
    gray: np.ndarray, cam: CameraConfig, sm: ShingleModel, R0: np.ndarray, t0: np.ndarray
) -> PnPResult | None:
    """Refine the predicted pose ``(R0, t0)`` of S in C from the target's edges (module doc).

    Returns None when too few edges are found in either direction.
    """
    import cv2

    X, inward, kind = edge_samples(sm)
    K, dist = cam.K(), cam.dist()
    h, w = gray.shape
    g = gray.astype(np.float32)
    rvec, _ = cv2.Rodrigues(np.asarray(R0, float))
    tvec = np.asarray(t0, float).reshape(3, 1).copy()
    rvec = rvec.reshape(3, 1)
    res = np.zeros(0)
    J = np.zeros((0, 6))
    for rnd, half in enumerate(SEARCH_PX):
        uv, jac = cv2.projectPoints(X, rvec, tvec, K, dist)
        uv = uv.reshape(-1, 2)
        uv_in, _ = cv2.projectPoints(X + 0.002 * inward, rvec, tvec, K, dist)
        n_in = uv_in.reshape(-1, 2) - uv
        n_in /= np.maximum(np.linalg.norm(n_in, axis=1, keepdims=True), 1e-9)
        off = np.arange(-half, half + 1e-9, SEARCH_STEP_PX)
        m = half + BORDER_PX
        ok = (uv[:, 0] > m) & (uv[:, 0] < w - 1 - m) & (uv[:, 1] > m) & (uv[:, 1] < h - 1 - m)
        idx = np.flatnonzero(ok)
        if len(idx) == 0:
            return None
        pts = uv[idx, None, :] - off[None, :, None] * n_in[idx, None, :]  # inside -> outside
        prof = cv2.remap(g, pts[..., 0].astype(np.float32), pts[..., 1].astype(np.float32),
                         cv2.INTER_LINEAR)  # fmt: skip
        o = edge_offsets(prof, SEARCH_STEP_PX)  # the edge lies o px outward of the projection
        found = np.isfinite(o)
        rows_a = idx[found]
        res = o[found]  # residual: projection minus edge, along the outward normal
        if rnd > 0 and len(res):
            keep = np.abs(res) <= OUTLIER_PX
            rows_a, res = rows_a[keep], res[keep]
        if min(np.sum(kind[rows_a] == 0), np.sum(kind[rows_a] == 1)) < MIN_PER_DIRECTION:
            return None
        if rnd == len(SEARCH_PX) - 1 and len(rows_a) < MIN_INLIER_FRACTION * len(idx):
            return None  # most edges in view not where the pose puts them: stuck or wrong
        jac = jac[:, :6].reshape(-1, 2, 6)
        n_out = -n_in[rows_a]
        J = np.einsum("ij,ijk->ik", n_out, jac[rows_a])
        # residual f = n_out . (proj - edge) = -o ; minimise |f + J d|^2
        f = -res
        try:
            d = -np.linalg.solve(J.T @ J, J.T @ f)
        except np.linalg.LinAlgError:
            return None
        rvec = rvec + d[:3].reshape(3, 1)
        tvec = tvec + d[3:].reshape(3, 1)
        res = f + J @ d
    dof = max(len(res) - 6, 1)
    sigma2 = max(float(res @ res) / dof, PIXEL_SIGMA_FLOOR_PX**2)
    try:
        cov = sigma2 * np.linalg.inv(J.T @ J)
    except np.linalg.LinAlgError:
        return None
    R, _ = cv2.Rodrigues(rvec)
    rms = float(np.sqrt(np.mean(res**2)))
    return PnPResult(np.asarray(R, float), tvec.reshape(3).astype(float), cov, rms)
