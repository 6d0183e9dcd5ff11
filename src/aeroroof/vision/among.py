"""The target among its neighbours: a laid roof's shingle regions, and the choice of the target.

On a roof the shingle to be nailed lies on the course below and beside its laid neighbours,
all the same dark asphalt: no threshold separates it. What does are the thin shadows at the
foot of every edge (:mod:`aeroroof.vision.roof`): dark lines a little darker than the
asphalt around them. :func:`roof_regions` finds them as a black-hat (closing minus image)
above a contrast, removes them from the asphalt (darker than Otsu's level, below the light
deck), and gives the outlines of what is left: each shingle of the top course is one region
with its own outline (butt, cutouts, ends, top: the cutouts end at the shingle line, the
joints between shingles run the full height), the courses below fall apart into tabs. The
sealant strip is dark too and may cut a shingle's region at the tar line: the detector then
matches the part below it (:func:`aeroroof.vision.detect.detect_shingle`).

A match must lie in the top course (:func:`top_is_open`: the deck shows above its top
edge), which rules out a false one a course lower. Several shingles may fit:
:func:`select_target` takes the one nearest the believed pose
(the prediction from the estimate and the believed geometry, or the optical axis when none
is given; distances along the roof) and says "ambiguous" when the second is not clearly
farther, or when none is near the prediction (a neighbour alone in view); the others are the
neighbours seen.
"""

from __future__ import annotations

from collections.abc import Iterator

import numpy as np

from aeroroof.vision.camera import CameraConfig
from aeroroof.vision.pose import PnPResult
from aeroroof.vision.shingle import ShingleModel

__all__ = [
    "AMBIGUITY_MARGIN_M",
    "min_outline_points",
    "SAME_SHINGLE_M",
    "roof_regions",
    "select_target",
    "top_is_open",
]

#: The kernels below are for images this wide (px: the flight camera's); wider ones are
#: binned to it first (:func:`aeroroof.vision.detect.detect_shingle`).
REGION_WIDTH_PX = 640
#: Line passes, each (pre-blur kernel px, odd; threshold): an edge line is darker than its
#: surroundings by the threshold times the median black-hat of the asphalt (the granules'
#: texture), at least ``LINE_MIN_GRAY`` grey levels; a line's blob spans at least
#: ``LINE_MIN_LENGTH_PX`` (granule clumps are smaller). Every pass gives its regions: a line
#: broken in one is often whole in another. At the safety point (1.5 m) a 5 mm shadow line is
#: 1 px wide in the binned image: a 5 px blur washes it into the granules, a low threshold
#: lets granule clumps cut the target's region; a joint hidden under a neighbour's end is
#: faint and wants the 5 px blur. Session 24, tuning seed 20010 (15 deg, sun_high / sun_low,
#: the frames at the safety point): the target's own region in 0.16 / 0.20 of the frames with
#: the one pass (5, 2.0) alone, 0.69 / 0.73 with the three.
LINE_PASSES = ((3, 2.5), (3, 3.0), (5, 2.0))
BLACKHAT_PX = 7
LINE_MIN_GRAY = 3.0
LINE_MIN_LENGTH_PX = 20
#: The lines are widened by this square (px) to close their gaps.
LINE_DILATE_PX = 3
#: Smallest region (fraction of the image), regions tried (largest first).
MIN_AREA_FRACTION = 0.01
REGIONS_MAX = 6
#: A region whose bounding box is within this (px, each side) of one already given is the same.
SAME_REGION_PX = 2.0
#: Two poses whose origins are closer than this (m) are one shingle; the target must be
#: nearer the prediction than any other shingle by this (m), else "ambiguous".
SAME_SHINGLE_M = 0.1
AMBIGUITY_MARGIN_M = 0.2
#: With a prior, the target lies within this of it along the roof (m): less than half the
#: 0.918 m pitch of the shingles in a course, so a lone neighbour in view is not taken.
PRIOR_GATE_M = 0.4
#: With a prior, a pose turned more than this from it (deg) is not the target: the
#: estimate's attitude is good to a fraction of a degree, the shingle's outline is symmetric
#: under a half turn.
PRIOR_MAX_TURN_DEG = 20.0
#: Top-course test: bands this far above and below the top edge (m, from the edge), this far
#: from the ends (m), samples along; least step up to the deck (grey levels).
TOP_BAND_M = (0.01, 0.03)
TOP_BAND_END_M = 0.05
TOP_BAND_SAMPLES = 12
TOP_MIN_STEP = 8.0


def min_outline_points(area_px: float) -> int:
    """Fewest points of an outline (8-connected, every pixel) that can enclose ``area_px``.

    A closed curve of length P encloses at most P^2 / (4 pi) (the isoperimetric inequality);
    an outline of N pixel steps is at most sqrt(2) N long: N >= sqrt(4 pi A / 2).
    """
    return int(np.floor(np.sqrt(2.0 * np.pi * max(area_px, 0.0))))


def roof_regions(gray: np.ndarray) -> Iterator[np.ndarray]:
    """Outlines (pixel points, (N, 2)) of the asphalt regions between edge lines, largest first."""
    import cv2

    f = max(1, int(np.ceil(gray.shape[1] / REGION_WIDTH_PX)))
    if f > 1:  # at the scale the kernels are for; the outlines scale back
        small = cv2.resize(
            gray, (gray.shape[1] // f, gray.shape[0] // f), interpolation=cv2.INTER_AREA
        )
        for c in roof_regions(small):
            yield c * f + (f - 1) / 2
        return
    k = cv2.getStructuringElement(cv2.MORPH_ELLIPSE, (BLACKHAT_PX, BLACKHAT_PX))
    min_area = MIN_AREA_FRACTION * gray.size
    min_len = min_outline_points(min_area)  # fewer points cannot enclose it
    seen: list[np.ndarray] = []  # bounding boxes yielded (a region found again is not)
    blurred: dict[int, tuple] = {}
    for blur_px, over in LINE_PASSES:
        if blur_px not in blurred:
            blur = cv2.GaussianBlur(gray, (blur_px, blur_px), 0)
            level, _ = cv2.threshold(blur, 0, 255, cv2.THRESH_BINARY + cv2.THRESH_OTSU)
            dark = blur < level
            if not dark.any():
                return
            # Otsu's level, then Otsu's within its dark class (a deck in shade is darker)
            inner, _ = cv2.threshold(
                blur[dark].reshape(-1, 1), 0, 255, cv2.THRESH_BINARY + cv2.THRESH_OTSU
            )
            hat = cv2.morphologyEx(blur, cv2.MORPH_BLACKHAT, k)
            blurred[blur_px] = (blur, hat, (level, inner), float(np.median(hat[dark])))
        blur, hat, levels, texture = blurred[blur_px]
        thr = max(LINE_MIN_GRAY, over * texture)
        n, lab, st, _ = cv2.connectedComponentsWithStats((hat > thr).astype(np.uint8))
        keep = np.zeros(n, bool)
        keep[1:] = np.maximum(st[1:, 2], st[1:, 3]) >= LINE_MIN_LENGTH_PX
        lines = keep[np.asarray(lab, np.intp)].astype(np.uint8)
        if LINE_DILATE_PX > 1:
            lines = cv2.dilate(lines, np.ones((LINE_DILATE_PX, LINE_DILATE_PX), np.uint8))
        for lv in levels:
            mask = ((blur < lv) & (lines == 0)).astype(np.uint8)
            contours, _ = cv2.findContours(mask, cv2.RETR_EXTERNAL, cv2.CHAIN_APPROX_NONE)
            big = [c for c in contours if len(c) >= min_len and cv2.contourArea(c) > min_area]
            for c in sorted(big, key=cv2.contourArea, reverse=True)[:REGIONS_MAX]:
                box = np.asarray(cv2.boundingRect(c), float)
                if any(np.abs(box - b).max() <= SAME_REGION_PX for b in seen):
                    continue
                seen.append(box)
                yield c.reshape(-1, 2).astype(float)


def top_is_open(gray: np.ndarray, pose: PnPResult, cam: CameraConfig, sm: ShingleModel) -> bool:
    """Whether the deck shows above the shingle's top edge (it lies in the top course).

    The target is the last shingle laid: above its top edge the deck is bare and lighter
    than the asphalt; a false match one course lower (the course below's tabs with the
    target's lower part) has the target's headlap there instead. Compares the median grey
    of a band just above the top edge with one just below it; True when the band above is
    out of view (nothing to tell).
    """
    import cv2

    H, L = sm.corners_S[2, 0], sm.corners_S[2, 1]
    ys = np.linspace(TOP_BAND_END_M, L - TOP_BAND_END_M, TOP_BAND_SAMPLES)
    vals = []
    for x0, x1 in ((H + TOP_BAND_M[0], H + TOP_BAND_M[1]), (H - TOP_BAND_M[1], H - TOP_BAND_M[0])):
        X, Y = np.meshgrid(np.linspace(x0, x1, 3), ys, indexing="ij")
        pts = np.column_stack([X.ravel(), Y.ravel(), np.zeros(X.size)])
        rvec, _ = cv2.Rodrigues(pose.R_M2C)
        uv, _ = cv2.projectPoints(pts, rvec, pose.t_M2C, cam.K(), cam.dist())
        uv = uv.reshape(-1, 2)
        h, w = gray.shape
        inside = (uv[:, 0] >= 0) & (uv[:, 0] <= w - 1) & (uv[:, 1] >= 0) & (uv[:, 1] <= h - 1)
        if inside.sum() < TOP_BAND_SAMPLES:
            return True
        u, v = np.rint(uv[inside]).astype(int).T
        vals.append(float(np.median(gray[v, u])))
    return vals[0] - vals[1] >= TOP_MIN_STEP


def _angle_deg(R: np.ndarray) -> float:
    return float(np.degrees(np.arccos(np.clip((np.trace(R) - 1.0) / 2.0, -1.0, 1.0))))


def _centre_C(pose: PnPResult, sm: ShingleModel) -> np.ndarray:
    return pose.R_M2C @ sm.centre_S + pose.t_M2C


def select_target(
    poses: list[PnPResult],
    sm: ShingleModel,
    prior: tuple[np.ndarray, np.ndarray] | None,
) -> tuple[PnPResult | None, list[PnPResult]]:
    """Pick the target among the shingles found (module doc).

    Parameters
    ----------
    poses : list of PnPResult
        Every shingle pose found (S in C), duplicates allowed (the first of them is kept).
    sm : ShingleModel
        The shingle.
    prior : (R_S2C (3, 3), t_S2C (3,)) or None
        The predicted pose of the target; None: the target is the one the camera looks at
        (nearest the optical axis).

    Returns
    -------
    target : PnPResult or None
        None when ambiguous, or (with a prior) when none lies within ``PRIOR_GATE_M``.
    neighbours : list of PnPResult
        The other shingles seen (one pose each).
    """
    if prior is not None:  # a shingle turned half round fits its own outline too: not it
        R0 = np.asarray(prior[0], float)
        poses = [p for p in poses if _angle_deg(p.R_M2C @ R0.T) <= PRIOR_MAX_TURN_DEG]
    distinct: list[PnPResult] = []
    for p in poses:  # the first of duplicates wins (the caller's order of trust)
        c = _centre_C(p, sm)
        if all(np.linalg.norm(c - _centre_C(q, sm)) > SAME_SHINGLE_M for q in distinct):
            distinct.append(p)
    if not distinct:
        return None, []
    if prior is None:
        dist = [float(np.hypot(*_centre_C(p, sm)[:2])) for p in distinct]
    else:  # along the roof (the prior's S plane): the neighbours and courses lie that way
        R0 = np.asarray(prior[0], float)
        c0 = R0 @ sm.centre_S + np.asarray(prior[1], float)
        dist = [float(np.hypot(*(R0.T @ (_centre_C(p, sm) - c0))[:2])) for p in distinct]
    order = np.argsort(dist)
    if len(order) > 1 and dist[order[1]] - dist[order[0]] < AMBIGUITY_MARGIN_M:
        return None, distinct
    if prior is not None and dist[order[0]] > PRIOR_GATE_M:
        return None, distinct
    best = distinct[int(order[0])]
    return best, [p for p in distinct if p is not best]
