"""Find the target shingle in a camera image and its pose in C, or say why not.

Classical mode (:func:`detect_shingle`): the shingle is the dark asphalt on the lighter deck.
The image is blurred and thresholded (Otsu's level, then a few darker levels); each large
dark region's outline is undistorted and simplified to a polygon, which must have the
shingle's ``4 + 4 (tabs - 1)`` vertices (butt edge, cutouts, side edges, top edge:
:mod:`aeroroof.vision.shingle`); the polygon's vertices are matched to the model's by the
cyclic shift whose homography fits best (the orientation fixed by the polygons' signed
areas); each corner is then refined as the intersection of the lines fitted to the outline
points of its two edges; PnP with refinement gives the pose
(:func:`aeroroof.vision.pose.solve_pose`). The sealant strip is then looked for along the
slope in the shingle's headlap (a dark band, :func:`_find_sealant`).

Fiducial mode (:func:`detect_tags`): AprilTags 36h11 (``cv2.aruco``) at known places on the
deck (:func:`aeroroof.vision.scene.tag_corners_R`); every tag seen adds its four corners.

Either returns a :class:`Detection`; ``ok`` False with a :class:`NoFix` reason when unsure.
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass, field, replace
from enum import Enum

import numpy as np

from aeroroof.vision.among import (
    REGION_WIDTH_PX,
    min_outline_points,
    roof_regions,
    select_target,
    top_is_open,
)
from aeroroof.vision.camera import CameraConfig, undistort_pixels
from aeroroof.vision.cutouts import cutout_points, line_intersection
from aeroroof.vision.edges import edge_subpixel as _edge_subpixel
from aeroroof.vision.edges import fit_line as _fit_line
from aeroroof.vision.pose import PnPResult, solve_pose
from aeroroof.vision.shingle import ShingleModel
from aeroroof.vision.track import track_shingle

__all__ = ["Detection", "NoFix", "detect_shingle", "detect_tags"]

#: Smallest dark region considered, as a fraction of the image.
MIN_AREA_FRACTION = 0.01
#: A region touching the border by less than this (px) is clipped: no fix.
BORDER_PX = 2
#: Hull simplification tolerances tried (percent of its perimeter): the first giving a
#: quadrilateral wins.
APPROX_EPS_PX = (0.5, 1.0, 1.5, 2.0, 3.0, 4.0)
#: A notch point is between these depths inside the butt edge (px); notch points further
#: apart than this (fraction of the edge) are two notches; a notch is this close to its place
#: in S (m).
NOTCH_DEPTH_PX = (2.0, 6.0)
NOTCH_GAP = 0.05
NOTCH_TOL_M = 0.03
#: A tracked pose may move this far from its prediction (m): a few times the drift between
#: fixes (the search reaches about as far close in).
TRACK_GATE_M = 0.05
#: Thresholds: Otsu's level, then Otsu's within the darker class, this deep; between two
#: levels (and below the last, toward the darkest) these fractions of the way down.
OTSU_DEPTH = 3
THRESHOLD_STEPS = (0.0, 0.33, 0.66)
#: "The darkest" of the thresholds: this quantile of the blurred image; largest regions
#: tried per threshold.
DARKEST_FRACTION = 0.01
#: Least spread (grey levels) from the darkest to Otsu's level: below it the image is flat.
MIN_CONTRAST = 20.0
CANDIDATES_PER_LEVEL = 3
#: Largest reprojection after PnP (px) and translation standard deviation (m) of a fix.
MAX_POSE_RMS_PX = 1.5
MAX_SIGMA_T_M = 0.02
#: Sealant search: samples along the slope and across (count), the margin from the ends (m),
#: and the least contrast against the headlap's median (grey levels).
SEALANT_SAMPLES = (160, 12)
SEALANT_END_MARGIN_M = 0.05
SEALANT_MIN_CONTRAST = 6.0


class NoFix(Enum):
    """Why a detection gave no pose."""

    NO_CANDIDATE = "no dark region large enough to be a shingle"
    CLIPPED = "the shingle runs off the image"
    SHAPE = "no outline with the shingle's corners and cutouts"
    POSE = "the pose does not fit the corners well enough"
    NO_TAGS = "no AprilTag of the deck seen"
    NOT_TOP = "the shingle-like outline found has no bare deck above it (not the last course)"
    AMBIGUOUS = "several shingles fit and none is clearly the predicted one, or none is near it"


@dataclass(frozen=True)
class Detection:
    """A detection: the pose of S in C, or the reason there is none.

    Attributes
    ----------
    ok : bool
    reason : NoFix or None
    mode : str
        ``classical``, ``tracked`` (refined from the edges near a good prior) or ``tags``.
    pose : PnPResult or None
        S in C with covariance.
    points_px : ndarray, shape (N, 2)
        Image points used (outline vertices or tag corners), distorted pixels.
    sealant_x_m : tuple of float or None
        Sealant strip's lower and upper edge found (x_S, m); None when not seen.
    tag_ids : list of int
        Tags used (fiducial mode).
    neighbours : list of PnPResult
        The other shingles found (their poses in C; with AMBIGUOUS, every candidate).
    """

    ok: bool
    reason: NoFix | None
    mode: str
    pose: PnPResult | None = None
    points_px: np.ndarray = field(default_factory=lambda: np.zeros((0, 2)))
    sealant_x_m: tuple[float, float] | None = None
    tag_ids: list[int] = field(default_factory=list)
    neighbours: list[PnPResult] = field(default_factory=list)


def _gray(img: np.ndarray) -> np.ndarray:
    import cv2

    return img if img.ndim == 2 else cv2.cvtColor(img, cv2.COLOR_BGR2GRAY)


def _signed_area(p: np.ndarray) -> float:
    x, y = p[:, 0], p[:, 1]
    return 0.5 * float(np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y))


def _notches(pts: np.ndarray, a: np.ndarray, b: np.ndarray, inward: np.ndarray) -> list[float]:
    """Positions (fraction of a -> b) of the notches (cutouts) opening on edge a -> b."""
    ab = b - a
    n = float(np.linalg.norm(ab))
    s = (pts - a) @ ab / (n * n)
    depth = (pts - a) @ inward
    sel = (s > 0.03) & (s < 0.97) & (depth > NOTCH_DEPTH_PX[0]) & (depth < NOTCH_DEPTH_PX[1])
    ss = np.sort(s[sel])
    if len(ss) == 0:
        return []
    groups = np.split(ss, np.flatnonzero(np.diff(ss) > NOTCH_GAP) + 1)
    return [float((g.min() + g.max()) / 2) for g in groups if len(g) >= 2]


def _otsu(hist: np.ndarray, top: int) -> int:
    """Otsu's level of the histogram's bins below ``top`` (grey level)."""
    h = hist[:top].astype(float)
    g = np.arange(top, dtype=float)
    w0 = np.cumsum(h)
    m0 = np.cumsum(h * g)
    total, mean_all = w0[-1], m0[-1]
    w1 = total - w0
    with np.errstate(divide="ignore", invalid="ignore"):
        between = (mean_all * w0 - total * m0) ** 2 / (w0 * w1)
    between[~np.isfinite(between)] = 0.0
    return int(np.argmax(between)) + 1


def _levels(hist: np.ndarray) -> list[float]:
    """Thresholds to try: Otsu's, then Otsu's again within each darker class, and between."""
    cdf = np.cumsum(hist)
    lo = float(np.searchsorted(cdf, DARKEST_FRACTION * cdf[-1]))
    levels = [float(_otsu(hist, 256))]
    for _ in range(OTSU_DEPTH - 1):
        if levels[-1] - lo < MIN_CONTRAST:
            break
        levels.append(float(_otsu(hist, int(levels[-1]))))
    if levels[0] - lo < MIN_CONTRAST:
        return []
    out = []
    for a, b in zip(levels, [*levels[1:], lo], strict=True):
        out += [a + f * (b - a) for f in THRESHOLD_STEPS]
    return out


def _candidates(gray: np.ndarray) -> Iterator[np.ndarray]:
    """Dark regions' outlines (pixel points, (N, 2)), largest first, Otsu's level first."""
    import cv2

    blur = cv2.GaussianBlur(gray, (5, 5), 0)
    hist = cv2.calcHist([blur], [0], None, [256], [0, 256]).ravel()
    min_area = MIN_AREA_FRACTION * gray.size
    min_len = min_outline_points(min_area)  # fewer points cannot enclose it
    for level in _levels(hist):
        _, mask = cv2.threshold(blur, level, 1, cv2.THRESH_BINARY_INV)
        contours, _ = cv2.findContours(mask, cv2.RETR_EXTERNAL, cv2.CHAIN_APPROX_NONE)
        big = [c for c in contours if len(c) >= min_len and cv2.contourArea(c) > min_area]
        for c in sorted(big, key=cv2.contourArea, reverse=True)[:CANDIDATES_PER_LEVEL]:
            yield c.reshape(-1, 2).astype(float)


def _find_sealant(
    gray: np.ndarray, pose: PnPResult, cam: CameraConfig, sm: ShingleModel
) -> tuple[float, float] | None:
    """Find the sealant strip's edges (x_S, m) in the brightness profile up the headlap."""
    import cv2

    e = sm.cutouts_S[0, 1, 0] if len(sm.cutouts_S) else 0.0
    H, L = sm.corners_S[2, 0], sm.corners_S[2, 1]
    xs = np.linspace(e + 0.005, H - 0.01, SEALANT_SAMPLES[0])
    ys = np.linspace(SEALANT_END_MARGIN_M, L - SEALANT_END_MARGIN_M, SEALANT_SAMPLES[1])
    X, Y = np.meshgrid(xs, ys, indexing="ij")
    pts = np.column_stack([X.ravel(), Y.ravel(), np.zeros(X.size)])
    rvec, _ = cv2.Rodrigues(pose.R_M2C)
    uv, _ = cv2.projectPoints(pts, rvec, pose.t_M2C, cam.K(), cam.dist())
    uv = uv.reshape((*X.shape, 2)).astype(np.float32)
    vals = cv2.remap(gray.astype(np.float32), uv[..., 0], uv[..., 1], cv2.INTER_LINEAR)
    profile = np.median(vals, axis=1)
    dev = np.median(profile) - profile  # the strip is darker than the granules
    k = int(np.argmax(dev))
    if dev[k] < SEALANT_MIN_CONTRAST:
        return None
    inside = dev > dev[k] / 2
    lo, hi = k, k
    while lo > 0 and inside[lo - 1]:
        lo -= 1
    while hi < len(xs) - 1 and inside[hi + 1]:
        hi += 1
    return float(xs[lo]), float(xs[hi])


def _pose_ok(pose: PnPResult) -> bool:
    """Accept a pose that fits, faces the camera (z_S into the roof, away) and is certain."""
    return (
        pose.rms_px <= MAX_POSE_RMS_PX
        and pose.R_M2C[2, 2] > 0.0
        and float(pose.sigma_t_m().max()) <= MAX_SIGMA_T_M
    )


def _found(
    pose: PnPResult, gray: np.ndarray, cam: CameraConfig, sm: ShingleModel, others: list
) -> Detection:
    import cv2

    rvec, _ = cv2.Rodrigues(pose.R_M2C)
    uv, _ = cv2.projectPoints(sm.outline_S, rvec, pose.t_M2C, cam.K(), cam.dist())
    sealant = _find_sealant(gray, pose, cam, sm)
    return Detection(True, None, "classical", pose, uv.reshape(-1, 2), sealant, neighbours=others)


def _pose_of(
    contour: np.ndarray,
    gray: np.ndarray,
    cam: CameraConfig,
    sm: ShingleModel,
    top_x: float | None = None,
) -> PnPResult | NoFix:
    """Return the shingle's pose from one region's outline, or why not.

    ``top_x``: the region's top edge is at this x_S (m), not the shingle's top (the sealant
    strip's lower edge when it cuts the region).
    """
    import cv2

    h, w = gray.shape
    K = cam.K()
    expected_y = np.array([c[0, 1] + c[2, 1] for c in sm.cutouts_S]) / 2
    corners = sm.corners_S.copy()
    if top_x is not None:
        corners[2:, 0] = top_x
    corners_xy = corners[:, :2].astype(np.float32)
    model_pts = np.vstack([corners, *[[0.0, y, 0.0] for y in expected_y]])
    x, y = contour[:, 0], contour[:, 1]
    xy = undistort_pixels(cam, contour)
    und = xy * [K[0, 0], K[1, 1]] + K[:2, 2]
    if (
        x.min() < BORDER_PX
        or y.min() < BORDER_PX
        or x.max() > w - 1 - BORDER_PX
        or (y.max() > h - 1 - BORDER_PX)
    ):
        part = cutout_points(contour, und, sm)  # the ends are out: the cutouts alone
        pose = None if part is None else solve_pose(part[0], part[1], K, np.zeros(5))
        return NoFix.CLIPPED if pose is None or not _pose_ok(pose) else pose
    hull = cv2.convexHull(und.astype(np.float32)).reshape(-1, 1, 2)
    quad = None
    for eps in APPROX_EPS_PX:
        approx = cv2.approxPolyDP(hull, eps * cv2.arcLength(hull, True) / 100.0, True)
        if len(approx) == 4:
            quad = approx.reshape(4, 2).astype(float)
            break
    if quad is None:
        return NoFix.SHAPE
    if _signed_area(quad) > 0:  # S's corner order (BL, BR, TR, TL) has negative area
        quad = quad[::-1]
    centroid = quad.mean(axis=0)
    grayf = gray.astype(np.float32)
    lines = [_fit_line(und, quad[i], quad[(i + 1) % 4]) for i in range(4)]
    lines = [
        _edge_subpixel(grayf, ln, quad[i], quad[(i + 1) % 4], cam, centroid)
        for i, ln in enumerate(lines)
    ]
    refined = [line_intersection(lines[i - 1], lines[i]) for i in range(4)]
    if any(r is None for r in refined):
        return NoFix.SHAPE
    raw, quad = quad, np.array(refined)
    centroid = raw.mean(axis=0)
    found = None
    for k in range(4):  # the butt: the edge with the cutouts at their places (in S)
        r, q = np.roll(raw, -k, axis=0), np.roll(quad, -k, axis=0)
        a, b = r[0], r[1]  # the outline's own edge (the notches' depths are against it)
        normal = np.array([-(b - a)[1], (b - a)[0]]) / np.linalg.norm(b - a)
        inward = normal if (centroid - a) @ normal > 0 else -normal
        pos = _notches(und, a, b, inward)
        if len(pos) != len(expected_y):
            continue
        u = (q[1] - q[0]) / np.linalg.norm(q[1] - q[0])  # onto the refined butt line
        on = [q[0] + float((a + p * (b - a) - q[0]) @ u) * u for p in pos]
        H = cv2.getPerspectiveTransform(q.astype(np.float32), corners_xy)
        pts = np.array(on, np.float32).reshape(-1, 1, 2)
        y_S = cv2.perspectiveTransform(pts, H).reshape(-1, 2)[:, 1]
        if np.all(np.abs(y_S - expected_y) < NOTCH_TOL_M):
            found = (q, pts.reshape(-1, 2).astype(float))
            break
    if found is None:
        return NoFix.SHAPE
    quad, notch_px = found
    pose = solve_pose(model_pts, np.vstack([quad, notch_px]), K, np.zeros(5))
    return NoFix.POSE if pose is None or not _pose_ok(pose) else pose


def detect_shingle(
    img: np.ndarray,
    cam: CameraConfig,
    sm: ShingleModel,
    prior: tuple[np.ndarray, np.ndarray] | None = None,
    track: bool = False,
) -> Detection:
    """Find the shingle and its pose, the classical way (module doc).

    Parameters
    ----------
    img : ndarray of uint8, shape (H, W) or (H, W, 3)
        The camera image (BGR when colour), of ``cam``'s size.
    cam : CameraConfig
        Intrinsics and distortion.
    sm : ShingleModel
        The target shingle.
    prior : (R_S2C (3, 3), t_S2C (3,)), optional
        The target's predicted pose in C (the believed geometry seen from the estimate): of
        several shingles found, the nearest is the target (:func:`aeroroof.vision.among.
        select_target`); None: the one nearest the optical axis.
    track : bool
        The prior is good to a few millimetres (a recent fix carried by the estimate): when
        no outline gives the target, refine the prior from the edges in view
        (:func:`aeroroof.vision.track.track_shingle`, mode ``tracked``).
    """
    gray = _gray(img)
    poses: list[PnPResult] = []
    reasons: list[NoFix] = []  # the first: the largest region, likeliest
    for contour in _candidates(gray):  # a shingle alone, dark on a light deck
        r = _pose_of(contour, gray, cam, sm)
        if not isinstance(r, NoFix):
            poses.append(r)
            break
        reasons.append(r)
    bin_f = int(np.ceil(gray.shape[1] / REGION_WIDTH_PX))
    if bin_f > 1 and not poses:  # a roof in a larger image: at the kernels' scale, binned
        return _binned(gray, cam, sm, prior, track, bin_f)
    for contour in roof_regions(gray) if bin_f == 1 else ():  # in a roof: between dark lines
        r = _pose_of(contour, gray, cam, sm)
        if r is NoFix.SHAPE or r is NoFix.POSE:  # the part below the sealant strip?
            r2 = _pose_of(contour, gray, cam, sm, sm.sealant_x_m[0])
            r = r if isinstance(r2, NoFix) else r2
        if not isinstance(r, NoFix) and not top_is_open(gray, r, cam, sm):
            r = NoFix.NOT_TOP
        if isinstance(r, NoFix):
            reasons.append(r)
        else:
            poses.append(r)
    target, others = select_target(poses, sm, prior) if poses else (None, [])
    if target is None and track and prior is not None:
        tracked = track_shingle(gray, cam, sm, prior[0], prior[1])
        if tracked is not None and _pose_ok(tracked) and _near(tracked, prior, sm):
            return replace(_found(tracked, gray, cam, sm, others), mode="tracked")
    if not poses:
        return Detection(False, reasons[0] if reasons else NoFix.NO_CANDIDATE, "classical")
    if target is None:
        return Detection(False, NoFix.AMBIGUOUS, "classical", neighbours=others)
    return _found(target, gray, cam, sm, others)


def _binned(
    gray: np.ndarray,
    cam: CameraConfig,
    sm: ShingleModel,
    prior: tuple[np.ndarray, np.ndarray] | None,
    track: bool,
    f: int,
) -> Detection:
    """Detect in the image binned ``f`` x ``f`` (the pose is C's all the same); pixels back."""
    import cv2

    h, w = gray.shape[0] // f * f, gray.shape[1] // f * f
    small = cv2.resize(gray[:h, :w], (w // f, h // f), interpolation=cv2.INTER_AREA)
    det = detect_shingle(small, cam.binned(f), sm, prior, track)
    return replace(det, points_px=(det.points_px + 0.5) * f - 0.5)


def _near(pose: PnPResult, prior: tuple[np.ndarray, np.ndarray], sm: ShingleModel) -> bool:
    """Whether a tracked pose stayed within ``TRACK_GATE_M`` of its prediction (nail line)."""
    c = pose.R_M2C @ sm.centre_S + pose.t_M2C
    c0 = np.asarray(prior[0], float) @ sm.centre_S + np.asarray(prior[1], float)
    return float(np.linalg.norm(c - c0)) <= TRACK_GATE_M


def detect_tags(img: np.ndarray, cam: CameraConfig, sm: ShingleModel) -> Detection:
    """Find the shingle's pose from the AprilTags of the marked deck (module doc)."""
    import cv2

    from aeroroof.vision.scene import TAG_IDS, tag_corners_R

    gray = _gray(img)
    params = cv2.aruco.DetectorParameters()
    params.cornerRefinementMethod = cv2.aruco.CORNER_REFINE_SUBPIX
    det = cv2.aruco.ArucoDetector(
        cv2.aruco.getPredefinedDictionary(cv2.aruco.DICT_APRILTAG_36h11), params
    )
    corners, ids, _ = det.detectMarkers(gray)
    obj, uv, used = [], [], []
    for c, i in zip(corners, [] if ids is None else ids.ravel(), strict=False):
        if int(i) not in TAG_IDS:
            continue
        obj.append(tag_corners_R(TAG_IDS.index(int(i))) - sm.origin_R)
        uv.append(np.asarray(c, float).reshape(4, 2))
        used.append(int(i))
    if not used:
        return Detection(False, NoFix.NO_TAGS, "tags")
    p_S, px = np.concatenate(obj), np.concatenate(uv)
    pose = solve_pose(p_S, px, cam.K(), cam.dist())
    if pose is None or pose.rms_px > MAX_POSE_RMS_PX or pose.R_M2C[2, 2] <= 0.0:
        return Detection(False, NoFix.POSE, "tags", points_px=px, tag_ids=used)
    return Detection(True, None, "tags", pose, px, None, used)
