"""Labelled renders for training learned detectors (``aeroroof dataset``).

Each sample is ``NNNNNN.png`` (the camera image, 8-bit monochrome) and ``NNNNNN.json``: the
lighting, the roof slope, the distance, the camera's intrinsics (K, distortion, size), the
camera pose in R and G, the vehicle pose in G, the shingle's pose in C, and in pixels
(distorted image) the shingle's four corners, each cutout's four corners and the outline,
with a flag per point for inside the image. With the roof scene (the default;
:mod:`aeroroof.vision.roof`) ``neighbours`` lists every other shingle drawn: its course (0:
the target's, k: k courses below), its place in the course, its butt-left corner in R, its
corners and cutouts in pixels (a course below is partly covered by the one above: the flags
say only whether a point is inside the image). ``index.json`` lists the samples and the
camera. Samples are drawn from one seed: sample ``i`` uses ``seed + i``.
"""

from __future__ import annotations

import json
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

from aeroroof.config.vision_scene import VisionSceneConfig
from aeroroof.vision.camera import CameraConfig, project_points
from aeroroof.vision.roof import PlacedShingle
from aeroroof.vision.scene import Lighting
from aeroroof.vision.shingle import ShingleModel
from aeroroof.vision.views import View, sample_view

__all__ = ["DISTANCES_M", "SLOPES_DEG", "label", "write_dataset"]

#: Slopes (deg) and distances (m) the samples cycle through.
SLOPES_DEG = (0.0, 15.0, 30.0, 45.0)
DISTANCES_M = (0.5, 0.75, 1.0, 1.25, 1.5)


def _pixels(cam: CameraConfig, view: View, p_S: np.ndarray) -> dict[str, Any]:
    p_C = (view.R_S2C @ np.asarray(p_S, float).reshape(-1, 3).T).T + view.t_S2C
    uv = project_points(cam, p_C)
    inside = (uv[:, 0] >= 0) & (uv[:, 1] >= 0) & (uv[:, 0] <= cam.width_px - 1)
    inside &= uv[:, 1] <= cam.height_px - 1
    return {"uv": uv.round(4).tolist(), "inside": inside.tolist()}


def label(
    cam: CameraConfig,
    view: View,
    sm: ShingleModel,
    lighting: Lighting,
    slope_deg: float,
    layout: list[PlacedShingle] | None = None,
) -> dict[str, Any]:
    """Build the JSON label of one sample (module doc); ``layout``: the roof drawn."""
    neighbours = []
    for p in layout or []:
        if p.is_target:
            continue
        shift = np.array([p.origin_R[0] - sm.origin_R[0], p.origin_R[1] - sm.origin_R[1], 0.0])
        neighbours.append({
            "course": p.course, "offset": p.offset, "origin_R_m": list(p.origin_R),
            "corners_px": _pixels(cam, view, sm.corners_S + shift),
            "cutouts_px": [_pixels(cam, view, c + shift) for c in sm.cutouts_S],
        })  # fmt: skip
    return {
        "lighting": lighting.value,
        "slope_deg": slope_deg,
        "distance_m": view.distance_m,
        "camera": {
            "K": cam.K().tolist(),
            "dist_k1_k2_p1_p2_k3": list(cam.distortion),
            "width_px": cam.width_px,
            "height_px": cam.height_px,
            "exposure_s": cam.exposure_s,
        },
        "R_C2G": view.R_C2G.tolist(),
        "p_C_G_m": view.p_C_G.tolist(),
        "v_C_G_m_s": view.v_C_G.tolist(),
        "R_V2G": view.R_V2G.tolist(),
        "p_V_G_m": view.p_V_G.tolist(),
        "R_S2C": view.R_S2C.tolist(),
        "t_S2C_m": view.t_S2C.tolist(),
        "shingle_origin_R_m": sm.origin_R.tolist(),
        "corners_px": _pixels(cam, view, sm.corners_S),
        "cutouts_px": [_pixels(cam, view, c) for c in sm.cutouts_S],
        "outline_px": _pixels(cam, view, sm.outline_S),
        "neighbours": neighbours,
    }


def write_dataset(
    out: Path,
    count: int,
    seed: int,
    cam: CameraConfig,
    tags: bool = False,
    mission_path: str | None = None,
    progress: Callable[[int], None] | None = None,
    scene: VisionSceneConfig | None = None,
) -> list[str]:
    """Render ``count`` labelled samples into ``out``; the names written.

    Slopes cycle through :data:`SLOPES_DEG` (a renderer per slope), lighting through
    :class:`Lighting`; the distance is drawn between the first and last of
    :data:`DISTANCES_M`, the rest of the view by :func:`aeroroof.vision.views.sample_view`.
    ``scene``: the roof around the target (None: the default roof; ``kind: lone`` for the
    shingle alone on the deck).
    """
    import cv2

    from aeroroof.config.loader import load_mission
    from aeroroof.vision.render import CameraRenderer
    from aeroroof.vision.shingle import shingle_model

    out.mkdir(parents=True, exist_ok=True)
    names: list[str] = []
    cases = list(Lighting)
    for k, slope in enumerate(SLOPES_DEG):
        idx = [i for i in range(count) if i % len(SLOPES_DEG) == k]
        if not idx:
            continue
        mission = load_mission(mission_path, slope_deg=slope)
        sm = shingle_model(mission.shingle)
        scene = VisionSceneConfig() if scene is None else scene
        with CameraRenderer(mission, cam, tags=tags, scene=scene, seed=seed + k) as r:
            for i in idx:
                rng = np.random.default_rng(seed + i)
                light = cases[(i // len(SLOPES_DEG)) % len(cases)]
                d = float(rng.uniform(DISTANCES_M[0], DISTANCES_M[-1]))
                view = sample_view(mission, cam, d, rng)
                r.set_lighting(light)
                img = r.render(view.R_C2G, view.p_C_G, view.v_C_G, d, seed=seed + i)
                name = f"{i:06d}"
                cv2.imwrite(str(out / f"{name}.png"), img)
                lab = label(cam, view, sm, light, slope, r.vm.layout)
                lab |= {"seed": seed + i, "tags": tags, "scene": scene.model_dump(mode="json")}
                ex = r.last_exposure  # what the AEC settled on for this frame
                lab["camera"] |= {"exposure_s": ex.exposure_s, "gain": ex.gain}
                (out / f"{name}.json").write_text(json.dumps(lab, indent=1))
                names.append(name)
                if progress is not None:
                    progress(1)
    index = {"samples": sorted(names), "seed": seed, "camera": cam.model_dump(mode="json")}
    (out / "index.json").write_text(json.dumps(index, indent=1))
    return sorted(names)
