"""Shingle layout of one plane by the trade's rules, in the plane's roof frame R (shapely).

Per plane (roofing.md, Laying pattern and Nailing; every value in :class:`LayoutRules` or the
mission's ``shingle`` section):

- the deck outline is grown past its eaves and rakes by the overhangs (hips, ridges and
  valleys are cut at the line); obstacles are cut out;
- rows are aligned on a vertical chalk line: at the plane's centre when it is longer than
  ``centre_start_length_m`` along the eave (30 ft), else at its left end;
- a starter strip along the eave (the strip with its tabs cut off: height ``height -
  exposure``, past the eave by ``starter_overhang_m``), then courses 1, 2, ... with their butts
  at ``-overhang_m + (k - 1) exposure`` from the eave, each course's joints shifted by
  ``course_offset_m`` from the one below (modulo the strip length), until the ridge (or apex);
- each strip is clipped to the grown outline: what is left is a full shingle or a cut piece
  (a strip split by an obstacle gives one piece per part);
- nails: the four- or six-nail pattern on the nail line (``exposure + nail_above_cutouts``
  above the butt); on a cut piece the pattern nails that stay ``cut_edge_margin_m`` from every
  cut edge and ``obstacle_clearance_m`` from obstacles, plus a nail at each end of the part of
  the nail line that is left (so each end of a cut piece is held). A piece with fewer than
  ``min_nails_per_piece`` nails is flagged for hand nailing, never dropped;
- hand nails: a nail closer than ``deck_edge_margin_m`` to the DECK outline (the cut-edge
  margin is measured from the grown outline, so rake-end nails sit ~17 mm inside the deck)
  is not given to the vehicle, whose last relay gate refuses a tip that near the deck's edge
  (:mod:`aeroroof.executive.tip_face`): it stays in the piece, flagged per nail
  (``LaidShingle.vehicle_nail``), for the crew. A piece none of whose nails is a vehicle nail
  is flagged for hand nailing as a whole.

Shingles are numbered in the order the crew lays them (course by course from the eave, along
+y_R), nails in the same order, each shingle's from its left end.
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import StrEnum
from typing import Any

import numpy as np

from aeroroof.config.models import ShingleConfig
from aeroroof.geometry.roof import FOUR_NAIL_OFFSETS_M, cutout_y_R, six_nail_offsets_m
from aeroroof.roof.params import LayoutRules
from aeroroof.roof.schema import OVERHANG_EDGES, EdgeType, PlaneSpec

__all__ = [
    "LaidShingle",
    "PieceKind",
    "PlaneLayout",
    "layout_plane",
    "nail_offsets_y",
    "vehicle_nail_mask",
]

_MIN_PIECE_AREA_M2 = 1e-4
"""Slivers below 1 cm^2 left by clipping are rounding, not pieces."""
_FULL_TOL = 1e-9
"""Relative area deficit below which a clipped strip is still a full shingle."""


class PieceKind(StrEnum):
    """What a laid piece is."""

    STARTER = "starter"
    FULL = "full"
    CUT = "cut"


@dataclass(frozen=True)
class LaidShingle:
    """One laid piece (a starter strip, a full shingle or a cut piece) on a plane.

    Attributes
    ----------
    plane : int
        Index of its plane in the roof file.
    course : int
        0 for the starter strip, 1, 2, ... from the eave.
    kind : PieceKind
        Starter, full or cut.
    origin_R : tuple of float
        Butt-left corner ``(x_R, y_R)`` of the uncut strip (m).
    length_m, height_m : float
        Size of the uncut strip (m).
    polygon : shapely Polygon
        The piece in R (m).
    nails_R : ndarray, shape (n, 2)
        Nail points ``(x_R, y_R)`` on the deck surface (m), from the left end.
    cut_by : tuple of str
        Edge types (and ``obstacle``) that cut the piece; empty for a full strip.
    hand_nail : bool
        Fewer nails fit than the rule asks, or none is a vehicle nail: flagged for hand
        nailing.
    vehicle_nail : ndarray of bool, shape (n,)
        Per nail of ``nails_R``: True where the vehicle sets it, False for a hand nail (closer
        than ``deck_edge_margin_m`` to the deck outline).
    """

    plane: int
    course: int
    kind: PieceKind
    origin_R: tuple[float, float]
    length_m: float
    height_m: float
    polygon: Any
    nails_R: np.ndarray
    cut_by: tuple[str, ...]
    hand_nail: bool
    vehicle_nail: np.ndarray

    @property
    def vehicle_nails_R(self) -> np.ndarray:
        """The nails the vehicle sets, shape (m, 2) (m)."""
        return self.nails_R[self.vehicle_nail]

    @property
    def hand_nail_count(self) -> int:
        """Nails left to the crew for the deck-edge margin."""
        return int(len(self.nails_R) - np.count_nonzero(self.vehicle_nail))


@dataclass(frozen=True)
class PlaneLayout:
    """The layout of one plane.

    Attributes
    ----------
    index : int
        The plane's index in the roof file.
    spec : PlaneSpec
        The plane.
    deck : shapely Polygon
        The deck outline in R (m).
    region : shapely Polygon or MultiPolygon
        Where shingles lie: the deck grown by the overhangs, obstacles cut out (m).
    shingles : list of LaidShingle
        In lay order.
    courses : int
        Courses above the starter strip.
    nails_per_shingle : int
        4 or 6 by the rule for this plane.
    """

    index: int
    spec: PlaneSpec
    deck: Any
    region: Any
    shingles: list[LaidShingle]
    courses: int
    nails_per_shingle: int


def nail_offsets_y(shingle: ShingleConfig, six: bool) -> np.ndarray:
    """Nail positions along a strip from its left end (m), the mission's pattern.

    Parameters
    ----------
    shingle : ShingleConfig
        The mission's shingle (length, tabs, end offset, six-nail offset).
    six : bool
        Six-nail pattern (else four).

    Returns
    -------
    ndarray, shape (4,) or (6,)
        Increasing offsets along +y_R (m).
    """
    per_cutout = (
        six_nail_offsets_m(shingle.six_nail_cutout_offset_m) if six else FOUR_NAIL_OFFSETS_M
    )
    ys = [shingle.end_offset_m]
    for yc in cutout_y_R(0.0, shingle.length_m, shingle.tabs):
        ys += [yc + d for d in per_cutout]
    ys.append(shingle.length_m - shingle.end_offset_m)
    return np.array(ys)


def _grown(deck: Any, spec: PlaneSpec, eave_m: float, rake_m: float) -> Any:
    """Grow the deck outward past its eaves by ``eave_m`` and rakes by ``rake_m`` (m)."""
    from shapely import Polygon, union_all

    pts = np.asarray(spec.outline_R_m, float)
    ccw = deck.exterior.is_ccw
    parts = [deck]
    for k, kind in enumerate(spec.edges):
        if kind not in OVERHANG_EDGES:
            continue
        d = eave_m if kind is EdgeType.EAVE else rake_m
        if d <= 0:
            continue
        p0, p1 = pts[k], pts[(k + 1) % len(pts)]
        t = (p1 - p0) / np.linalg.norm(p1 - p0)
        n = np.array([t[1], -t[0]]) if ccw else np.array([-t[1], t[0]])  # outward normal
        parts.append(Polygon([p0, p1, p1 + d * n, p0 + d * n]))
    return union_all(parts)


def _edge_lines(spec: PlaneSpec) -> list[tuple[str, Any]]:
    from shapely import LineString

    pts = spec.outline_R_m
    return [
        (str(kind), LineString([pts[k], pts[(k + 1) % len(pts)]]))
        for k, kind in enumerate(spec.edges)
    ]


def _nails_on_piece(
    piece: Any, nail_ok: Any, x_line: float, y0: float, length: float, offsets: np.ndarray
) -> np.ndarray:
    """Nails of a cut piece on its nail line (module docstring), shape (n, 2)."""
    from shapely import LineString, get_parts

    end = float(offsets[0])
    line = LineString([(x_line, y0 + end), (x_line, y0 + length - end)])
    left = line.intersection(piece).intersection(nail_ok)
    ys_pattern = y0 + offsets
    ys: list[float] = []
    spacing = float(np.min(np.diff(offsets))) / 2.0
    for part in get_parts(left):
        if part.is_empty:
            continue
        yy = np.asarray(part.coords)[:, 1] if part.geom_type != "Point" else [part.y]
        a, b = float(np.min(yy)), float(np.max(yy))
        kept = [float(y) for y in ys_pattern if a - 1e-12 <= y <= b + 1e-12]
        for e in (a, b):
            if all(abs(e - y) >= spacing for y in kept):
                kept.append(e)
        ys += kept
    ys = sorted(set(ys))
    return np.array([[x_line, y] for y in ys]).reshape(-1, 2)


def vehicle_nail_mask(deck: Any, nails_R: np.ndarray, margin_m: float) -> np.ndarray:
    """Whether each nail is at least ``margin_m`` inside the deck outline (every edge).

    Parameters
    ----------
    deck : shapely Polygon
        The plane's deck outline in R (m).
    nails_R : ndarray, shape (n, 2)
        Nail points ``(x_R, y_R)`` (m).
    margin_m : float
        Least distance from the outline (m), >= 0.

    Returns
    -------
    ndarray of bool, shape (n,)
        True for a vehicle nail: inside the deck and at least the margin from its boundary.
    """
    import shapely

    pts = shapely.points(np.asarray(nails_R, float).reshape(-1, 2))
    inside = shapely.contains_xy(deck, np.asarray(nails_R, float).reshape(-1, 2))
    return inside & (shapely.distance(deck.exterior, pts) >= margin_m)


def layout_plane(
    index: int,
    spec: PlaneSpec,
    shingle: ShingleConfig,
    rules: LayoutRules,
    six_nails: bool,
) -> PlaneLayout:
    """Lay out one plane (module docstring).

    Parameters
    ----------
    index : int
        The plane's index in the roof file.
    spec : PlaneSpec
        The plane (outline, edges, obstacles in R).
    shingle : ShingleConfig
        The shingle (size, exposure, tabs, nail line, offsets).
    rules : LayoutRules
        The trade's rules.
    six_nails : bool
        Six nails a shingle (high wind or steep) instead of four.

    Returns
    -------
    PlaneLayout
        The pieces in lay order with their nails.
    """
    import shapely
    from shapely import Polygon, union_all

    deck = Polygon(spec.outline_R_m)
    obstacles = union_all([Polygon(o.outline_R_m) for o in spec.obstacles])
    grown = _grown(deck, spec, rules.overhang_m, rules.overhang_m)
    region = grown.difference(obstacles) if spec.obstacles else grown
    # Mitred offsets contain the round ones: a nail inside is at least the margin away, where
    # the chords of a round offset would let one come a fraction of a millimetre closer.
    nail_ok = grown.buffer(-rules.cut_edge_margin_m, join_style="mitre")
    if spec.obstacles:
        nail_ok = nail_ok.difference(
            obstacles.buffer(rules.obstacle_clearance_m, join_style="mitre")
        )
    edges = _edge_lines(spec)
    obstacle_ring = obstacles.boundary if spec.obstacles else None

    L, H, e = shingle.length_m, shingle.height_m, shingle.exposure_m
    offsets = nail_offsets_y(shingle, six_nails)
    xmin, _, xmax, _ = deck.bounds
    _, ymin, _, ymax = grown.bounds
    # Long roofs start at the centre from a vertical chalk line (a joint of course 1 there),
    # short ones at the left rake.
    long_roof = (ymax - ymin) > rules.centre_start_length_m
    y_ref = 0.5 * (ymin + ymax) if long_roof else ymin

    rows: list[tuple[int, float, float, float]] = []  # course, butt x, height, row offset
    if rules.starter_strip:
        starter_h = H - e
        rows.append((0, xmin - rules.starter_overhang_m, starter_h, rules.course_offset_m))
    k = 1
    while True:
        xb = xmin - rules.overhang_m + (k - 1) * e
        if xb >= xmax - 1e-9:
            break
        rows.append((k, xb, H, ((k - 1) * rules.course_offset_m) % L))
        k += 1
    courses = k - 1

    starter_region = region
    if rules.starter_strip:
        g2 = _grown(deck, spec, rules.starter_overhang_m, rules.overhang_m)
        starter_region = g2.difference(obstacles) if spec.obstacles else g2

    cx, cy0, ch, ck = [], [], [], []
    for course, xb, h, off in rows:
        # The first joint of the row at or left of the grown outline's left end.
        first = y_ref - off - L * np.ceil((y_ref - off - ymin) / L - 1e-12)
        n = int(np.ceil((ymax - first) / L - 1e-12))
        y0 = first + L * np.arange(max(n, 0))
        cx += [xb] * len(y0)
        cy0 += list(y0)
        ch += [h] * len(y0)
        ck += [course] * len(y0)
    bx, by, bh = np.array(cx), np.array(cy0), np.array(ch)
    boxes = shapely.box(bx, by, bx + bh, by + L)
    course_arr = np.array(ck)
    clip = np.where(course_arr == 0, starter_region, region)
    pieces = shapely.intersection(boxes, clip)
    parts, owner = shapely.get_parts(pieces, return_index=True)
    areas = shapely.area(parts)
    keep = areas >= _MIN_PIECE_AREA_M2
    parts, owner, areas = parts[keep], owner[keep], areas[keep]
    # Full strips: the whole box survived and is the only part of its box.
    counts = np.bincount(owner, minlength=len(boxes))
    full = (areas >= (bh[owner] * L) * (1 - _FULL_TOL)) & (counts[owner] == 1)
    x_line = np.where(
        course_arr[owner] == 0,
        bx[owner] + rules.starter_nail_above_butt_m,
        bx[owner] + e + shingle.nail_above_cutouts_m,
    )
    pattern_y = by[owner][:, None] + offsets[None, :]
    pattern_ok = shapely.contains_xy(
        nail_ok, np.broadcast_to(x_line[:, None], pattern_y.shape), pattern_y
    ).all(axis=1)
    laid: list[dict[str, Any]] = []
    for j in range(len(parts)):
        b = int(owner[j])
        course = int(course_arr[b])
        y0 = float(by[b])
        if full[j] and pattern_ok[j]:
            nails = np.column_stack([np.full(len(offsets), x_line[j]), pattern_y[j]])
            cut_by: tuple[str, ...] = ()
        else:
            nails = _nails_on_piece(parts[j], nail_ok, float(x_line[j]), y0, L, offsets)
            boundary = parts[j].boundary
            tol = rules.overhang_m + rules.starter_overhang_m + 1e-6
            cut_by = tuple(
                sorted(
                    {name for name, ln in edges if boundary.distance(ln) <= tol}
                    | (
                        {"obstacle"}
                        if obstacle_ring is not None and boundary.distance(obstacle_ring) < 1e-6
                        else set()
                    )
                )
            )
        kind = PieceKind.STARTER if course == 0 else PieceKind.FULL if full[j] else PieceKind.CUT
        laid.append(
            {
                "plane": index,
                "course": course,
                "kind": kind,
                "origin_R": (float(bx[b]), y0),
                "length_m": L,
                "height_m": float(bh[b]),
                "polygon": parts[j],
                "nails_R": nails,
                "cut_by": cut_by,
                "too_few": len(nails)
                < (rules.min_nails_per_piece if not full[j] else len(offsets)),
            }
        )
    # The deck-edge margin, all nails of the plane at once (an exact distance: a hand nail is
    # one within the margin, no more).
    n_of = [len(d["nails_R"]) for d in laid]
    flat = np.concatenate([d["nails_R"] for d in laid]) if laid else np.empty((0, 2))
    masks = np.split(vehicle_nail_mask(deck, flat, rules.deck_edge_margin_m), np.cumsum(n_of)[:-1])
    shingles: list[LaidShingle] = []
    for d, by_vehicle in zip(laid, masks, strict=True):
        too_few = d.pop("too_few")
        shingles.append(
            LaidShingle(
                **d, hand_nail=too_few or not bool(by_vehicle.any()), vehicle_nail=by_vehicle
            )
        )
    return PlaneLayout(
        index=index,
        spec=spec,
        deck=deck,
        region=region,
        shingles=shingles,
        courses=courses,
        nails_per_shingle=len(offsets),
    )
