"""The laid roof around the target shingle: where each shingle lies, and its geoms.

:func:`roof_layout` places the shingles of :class:`aeroroof.config.vision_scene.VisionSceneConfig`
in R: the target's course (course 0: the target, ``left_laid`` neighbours on its left and
``right_laid`` on its right, ``joint_gap_m`` apart) and ``courses_below`` courses below it,
course ``k``'s butt ``k`` exposures lower and its joints ``k * course_offset_m`` further left
(modulo the length), wide enough to fill any view of the target. Each has a tone (a grey
factor on the asphalt, ``1 - tone_spread .. 1``, from ``default_rng([seed, SCENE_RNG_TAG])``).

:func:`add_roof` draws them as visual boxes: headlap, tabs (the cutouts are gaps showing the
course below), the sealant strip, and the thin shadow strips at the foot of each edge (below
the butt, inside the cutouts, beside the ends: the dark-on-dark edges). The courses are
stacked by depth so the upper one covers the one below: course ``k``'s top is ``k *
COURSE_STEP_M`` deeper than the target's (on a roof each course lies on the one below; the
target's top keeps the lone scene's place so its geometry is unchanged).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from aeroroof.config.models import ShingleConfig
from aeroroof.config.vision_scene import SCENE_RNG_TAG, VisionSceneConfig
from aeroroof.vision.shingle import (
    SEALANT_HALF_THICKNESS_M,
    SEALANT_RGBA,
    SEALANT_WIDTH_M,
    SHINGLE_THICKNESS_M,
)

__all__ = ["COURSE_STEP_M", "PlacedShingle", "add_roof", "roof_layout"]

#: Depth step between courses in the drawing (m): under the target's 3 mm, above the deck
#: (``courses_below`` + 1 steps, the filler's included, stay within the 3 mm).
COURSE_STEP_M = 0.0005
#: Shingles drawn each side of the target in the courses below (-).
BELOW_EACH_SIDE = 3
#: Lift of a shadow strip off the surface it lies on (m), against depth fighting.
SHADOW_LIFT_M = 0.0001
#: How far the plain filler under the lowest course reaches down the slope (m).
FILLER_DOWN_M = 1.0
#: Mean grey of the asphalt texture (0.7 of 0.17 and 0.3 granules of 0.34, scene.py's).
ASPHALT_MEAN_GRAY = 0.22
#: Lightest tone of a shingle (the target's factor range is 1 - spread .. 1).
TONE_BASE = 1.0


@dataclass(frozen=True)
class PlacedShingle:
    """One shingle of the roof.

    Attributes
    ----------
    origin_R : tuple of float
        Butt-left corner (x_R, y_R) (m).
    course : int
        0: the target's course; k: k courses below.
    offset : int
        Place in its course: 0 the target (course 0), negative to the left.
    tone : float
        Grey factor on the asphalt (-).
    """

    origin_R: tuple[float, float]
    course: int
    offset: int
    tone: float

    @property
    def is_target(self) -> bool:
        """Whether this is the shingle to be nailed."""
        return self.course == 0 and self.offset == 0


def roof_layout(s: ShingleConfig, cfg: VisionSceneConfig, seed: int = 0) -> list[PlacedShingle]:
    """Place the roof's shingles (module doc); the target first."""
    rng = np.random.default_rng([seed, SCENE_RNG_TAG])
    x0, y0 = s.origin_R_m
    pitch = s.length_m + cfg.joint_gap_m
    out = []
    for k in range(-cfg.left_laid, cfg.right_laid + 1):
        out.append((x0, y0 + k * pitch, 0, k))
    for c in range(1, cfg.courses_below + 1):
        shift = (c * cfg.course_offset_m) % pitch
        for k in range(-BELOW_EACH_SIDE, BELOW_EACH_SIDE + 1):
            out.append((x0 - c * s.exposure_m, y0 - shift + k * pitch, c, k))
    out.sort(key=lambda r: (r[2], abs(r[3])))
    tones = TONE_BASE - rng.uniform(0.0, cfg.tone_spread, len(out))
    return [
        PlacedShingle((x, y), c, k, float(t)) for (x, y, c, k), t in zip(out, tones, strict=True)
    ]


def add_roof(
    box: Callable[..., None], s: ShingleConfig, cfg: VisionSceneConfig, seed: int = 0
) -> list[PlacedShingle]:
    """Draw the roof with ``box(name, lo_R, hi_R, **attrs)``; return the layout.

    ``box`` adds a visual box spanning two corners in R (:func:`aeroroof.vision.scene._box`).
    """
    layout = roof_layout(s, cfg, seed)
    t = SHINGLE_THICKNESS_M
    g = cfg.edge_shadow_gray
    for i, p in enumerate(layout):
        z = -t + p.course * COURSE_STEP_M  # this shingle's top
        zb = z + COURSE_STEP_M - SHADOW_LIFT_M  # its shadows, on the course below's top
        rgba = [p.tone, p.tone, p.tone, 1.0]
        _shingle(box, f"roof{i}", s, p.origin_R, z, rgba, sealant=p.course == 0)
        if cfg.edge_shadow_m > 0.0:
            shade = [g * ASPHALT_MEAN_GRAY * p.tone] * 3 + [1.0]
            _shadows(box, f"roof{i}", s, p.origin_R, zb, cfg.edge_shadow_m, shade)
    if cfg.courses_below > 0:  # the courses further down, plain: under the lowest's gaps
        x0, y0 = s.origin_R_m
        xk = x0 - cfg.courses_below * s.exposure_m
        z = -t + (cfg.courses_below + 1) * COURSE_STEP_M
        span = (BELOW_EACH_SIDE + 1) * s.length_m
        box("roof_below", [xk - FILLER_DOWN_M, y0 - span, z], [xk + s.height_m, y0 + span, z + t],
            material="asphalt", rgba=[TONE_BASE - cfg.tone_spread / 2] * 3 + [1.0])  # fmt: skip
    return layout


def _shingle(box: Callable[..., Any], name: str, s: ShingleConfig, o: tuple, z: float,
             rgba: list, sealant: bool) -> None:  # fmt: skip
    x0, y0 = o
    xe = x0 + s.exposure_m
    zz = z + SHINGLE_THICKNESS_M
    box(f"{name}_headlap", [xe, y0, z], [x0 + s.height_m, y0 + s.length_m, zz],
        material="asphalt", rgba=rgba)  # fmt: skip
    edges = _tab_edges(s, y0)
    for k in range(s.tabs):
        box(f"{name}_tab{k}", [x0, edges[2 * k], z], [xe, edges[2 * k + 1], zz],
            material="asphalt", rgba=rgba)  # fmt: skip
    if not sealant:  # covered by the course above
        return
    tar = s.tar_line_x_m - s.origin_R_m[0] + x0
    zs = z - SEALANT_HALF_THICKNESS_M
    box(f"{name}_sealant", [tar, y0 + 0.01, zs], [tar + SEALANT_WIDTH_M, y0 + s.length_m - 0.01, z],
        rgba=list(SEALANT_RGBA), material="sealant")  # fmt: skip


def _tab_edges(s: ShingleConfig, y0: float) -> list[float]:
    w = s.cutout_width_m / 2
    cuts = [yc - s.origin_R_m[1] + y0 for yc in s.cutout_y_m()]
    return [y0] + [c for yc in cuts for c in (yc - w, yc + w)] + [y0 + s.length_m]


def _shadows(box: Callable[..., Any], name: str, s: ShingleConfig, o: tuple, z: float,
             w: float, rgba: list) -> None:  # fmt: skip
    """Shadow strips at the foot of the butt, the cutouts' sides and the ends."""
    x0, y0 = o
    xe, xt = x0 + s.exposure_m, x0 + s.height_m
    zz = z - SHADOW_LIFT_M
    m = "matte"
    box(f"{name}_sh_butt", [x0 - w, y0 - w, zz], [x0, y0 + s.length_m + w, z], rgba=rgba,
        material=m)  # fmt: skip
    box(f"{name}_sh_left", [x0, y0 - w, zz], [xt, y0, z], rgba=rgba, material=m)
    box(f"{name}_sh_right", [x0, y0 + s.length_m, zz], [xt, y0 + s.length_m + w, z], rgba=rgba,
        material=m)  # fmt: skip
    edges = _tab_edges(s, y0)
    for k in range(s.tabs - 1):
        a, b = edges[2 * k + 1], edges[2 * k + 2]  # the cutout's sides
        ww = min(w, (b - a) / 2)
        box(f"{name}_sh_cut{k}a", [x0, a, zz], [xe, a + ww, z], rgba=rgba, material=m)
        box(f"{name}_sh_cut{k}b", [x0, b - ww, zz], [xe, b, z], rgba=rgba, material=m)
