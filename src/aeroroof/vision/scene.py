"""The camera's scene: the simulator's MJCF dressed with asphalt, OSB, lights and tags.

:func:`build_vision_model` compiles :func:`aeroroof.sim.model.model_spec` of the mission
with visual-only geoms (no collision, no mass), like :mod:`aeroroof.replay.scene`:

- the deck in an OSB-like material (a procedural texture of random flakes);
- with the roof scene (:mod:`aeroroof.vision.roof`), the target among its courses below and
  its neighbours, every edge's foot in a thin shadow (dark on dark); else, lone on the deck,
- the target shingle as its headlap and its tabs (the cutouts are gaps that show the deck),
  in an asphalt material: a procedural texture of random granules (about 1.5 mm), dark
  grey on darker grey, matte; its ends are dark-on-dark against the shadowed edge;
- the sealant strip: a thin near-black band with a high specular and shininess (glossy);
- with ``tags=True``, AprilTags (36h11, ids 0..2) above the shingle, each drawn as boxes, one
  per black cell, on a white square: exact corners (:data:`TAG_CELL_M`, :func:`tag_corners_R`);
- a gradient sky (a skybox), bright like a real one;
- a camera on a mocap body (OpenCV's C turned to MuJoCo's camera axes by :func:`mj_cam_pose`).

The vehicle is drawn nowhere: its geoms are made invisible (the camera looks ahead of the
tool; the tool in view is not modelled). Lighting cases (:class:`Lighting`) are set on the
compiled model (:func:`set_lighting`): the headlight is off (there is none outdoors).
"""

from __future__ import annotations

import math
from enum import Enum
from typing import Any

import numpy as np

from aeroroof.config.models import MissionConfig
from aeroroof.config.vision_scene import VisionSceneConfig
from aeroroof.vision.roof import PlacedShingle, add_roof
from aeroroof.vision.shingle import (
    SEALANT_HALF_THICKNESS_M,
    SEALANT_RGBA,
    SEALANT_WIDTH_M,
    SHINGLE_THICKNESS_M,
)

__all__ = [
    "TAG_CELL_M",
    "TAG_IDS",
    "Lighting",
    "VisionModel",
    "build_vision_model",
    "mj_cam_pose",
    "set_lighting",
    "tag_corners_R",
]

#: AprilTag 36h11: 8 x 8 cells inside a white border one cell wide; cell size (m).
TAG_CELL_M = 0.01
TAG_CELLS = 8
#: Tags drawn with ``tags=True``: ids and centres (x_R, y_R) on the deck (m), above the shingle.
TAG_IDS = (0, 1, 2)
TAG_CENTRES_R_M = ((0.49, 0.25), (0.49, 0.61), (0.49, 0.97))
TAG_HALF_THICKNESS_M = 0.0003
TAG_BLACK = [0.05, 0.05, 0.05, 1.0]
#: Material colours (RGB) and texture sizes (texels); texrepeat is per metre (texuniform).
ASPHALT_RGB, ASPHALT_MARK_RGB, ASPHALT_RANDOM = (0.17, 0.17, 0.18), (0.34, 0.33, 0.31), 0.3
OSB_RGB, OSB_MARK_RGB, OSB_RANDOM = (0.72, 0.58, 0.38), (0.52, 0.4, 0.24), 0.35
TEXTURE_PX = 512
ASPHALT_TEXREPEAT_PER_M = 1.0 / (TEXTURE_PX * 0.0015)  # 1.5 mm granules
OSB_TEXREPEAT_PER_M = 1.0 / (TEXTURE_PX * 0.004)
SEALANT_SPECULAR, SEALANT_SHININESS = 1.0, 0.9
ASPHALT_SPECULAR, ASPHALT_SHININESS = 0.05, 0.1
#: Sky: a gradient skybox (RGB, top and horizon) and its texture size (px), as the replay's.
SKY_TOP_RGB = (0.55, 0.7, 0.9)
SKY_BOTTOM_RGB = (0.9, 0.92, 0.95)
SKY_TEXTURE_PX = 64
#: The lab's geoms around the deck, hidden in the roof scene.
LAB_PROPS = ("hinge", "sawhorse0", "sawhorse1")


class Lighting(Enum):
    """Lighting cases: sun high, a raking low sun, and overcast (diffuse sky only)."""

    SUN_HIGH = "sun_high"
    SUN_LOW = "sun_low"
    OVERCAST = "overcast"


#: Per case: sun elevation (deg), sun azimuth in W (deg), directional diffuse, specular and
#: ambient (grey levels).
_LIGHT = {
    Lighting.SUN_HIGH: (60.0, 150.0, 0.75, 0.6, 0.3),
    Lighting.SUN_LOW: (15.0, 60.0, 0.8, 0.7, 0.32),
    Lighting.OVERCAST: (80.0, 0.0, 0.2, 0.05, 0.7),
}


def tag_corners_R(tag_index: int) -> np.ndarray:
    """Corners of tag ``TAG_IDS[tag_index]``'s black square in R, aruco's order.

    Returns
    -------
    ndarray, shape (4, 3)
        Top-left, top-right, bottom-right, bottom-left as the tag image shows them (top = up
        the slope, left = low y_R), on the tag's surface (m).
    """
    xc, yc = TAG_CENTRES_R_M[tag_index]
    h = TAG_CELLS * TAG_CELL_M / 2
    z = -4 * TAG_HALF_THICKNESS_M
    return np.array(
        [[xc + h, yc - h, z], [xc + h, yc + h, z], [xc - h, yc + h, z], [xc - h, yc - h, z]]
    )


class VisionModel:
    """A compiled scene and the ids to pose its camera.

    Attributes
    ----------
    model : mujoco.MjModel
    cam_id, cam_mocap, sun_id : int
        The camera's id, its body's mocap index, the sun's light id.
    T_R2G_R, T_R2G_t : ndarray
        The roof's pose: rotation (3, 3), corner (3,) in G.
    layout : list of PlacedShingle
        The shingles drawn (the target first).
    """

    def __init__(self, model: Any, cam_id: int, cam_mocap: int, mission: MissionConfig):
        T = mission.roof.T_R2G()
        self.model = model
        self.cam_id = cam_id
        self.cam_mocap = cam_mocap
        import mujoco

        self.sun_id = int(mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_LIGHT, "sun"))
        self.T_R2G_R = np.asarray(T.R, float)
        self.T_R2G_t = np.asarray(T.t, float)
        self.layout: list[PlacedShingle] = []


def mj_cam_pose(R_C2G: np.ndarray, p_C_G: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Position in W and quaternion (w, x, y, z) of MuJoCo's camera for OpenCV's C in G.

    MuJoCo's camera looks along its -z with y up; OpenCV's along +z with y down.
    """
    from aeroroof.geometry.rotations import quat_from_matrix
    from aeroroof.sim.frames import mj_frame_rot_from_ned, mj_from_ned

    R_mjcam2G = np.asarray(R_C2G, float) @ np.diag([1.0, -1.0, -1.0])
    return mj_from_ned(np.asarray(p_C_G, float)), quat_from_matrix(mj_frame_rot_from_ned(R_mjcam2G))


def _box(body: Any, mission: MissionConfig, name: str, lo_R: Any, hi_R: Any, **attrs: Any) -> None:
    """Add a visual-only box spanning ``lo_R`` .. ``hi_R`` (corners in R, m)."""
    import mujoco

    from aeroroof.geometry.rotations import quat_from_matrix
    from aeroroof.sim.frames import mj_frame_rot_from_ned, mj_from_ned

    T = mission.roof.T_R2G()
    lo, hi = np.asarray(lo_R, float), np.asarray(hi_R, float)
    g = body.add_geom(name=name, type=mujoco.mjtGeom.mjGEOM_BOX)
    g.size = list(np.abs(hi - lo) / 2)
    g.pos = list(mj_from_ned(T @ ((lo + hi) / 2)))
    g.quat = list(quat_from_matrix(mj_frame_rot_from_ned(T.R)))
    g.contype = g.conaffinity = 0
    g.mass = 0.0
    g.group = 1
    for k, v in attrs.items():
        setattr(g, k, v)


def _material(spec: Any, name: str, rgb: tuple, mark: tuple, random: float, rep: float) -> None:
    import mujoco

    tex = spec.add_texture(name=f"{name}_tex")
    tex.type = mujoco.mjtTexture.mjTEXTURE_2D
    tex.builtin = mujoco.mjtBuiltin.mjBUILTIN_FLAT
    tex.mark = mujoco.mjtMark.mjMARK_RANDOM
    tex.random = random
    tex.rgb1, tex.rgb2, tex.markrgb = list(rgb), list(rgb), list(mark)
    tex.width = tex.height = TEXTURE_PX
    mat = spec.add_material(name=name)
    mat.textures[mujoco.mjtTextureRole.mjTEXROLE_RGB] = f"{name}_tex"
    mat.texuniform = True
    mat.texrepeat = [rep, rep]


def _dress(
    spec: Any, mission: MissionConfig, tags: bool, scene: VisionSceneConfig, seed: int
) -> list[PlacedShingle]:
    _material(
        spec, "asphalt", ASPHALT_RGB, ASPHALT_MARK_RGB, ASPHALT_RANDOM, ASPHALT_TEXREPEAT_PER_M
    )
    _material(spec, "osb", OSB_RGB, OSB_MARK_RGB, OSB_RANDOM, OSB_TEXREPEAT_PER_M)
    asphalt = spec.material("asphalt")
    asphalt.specular, asphalt.shininess = ASPHALT_SPECULAR, ASPHALT_SHININESS
    spec.geom("deck").material = "osb"
    world = spec.worldbody
    if tags:
        _add_tags(world, mission)
    if scene.kind == "roof":

        def box(name: str, lo: Any, hi: Any, **attrs: Any) -> None:
            _box(world, mission, name, lo, hi, **attrs)

        return add_roof(box, mission.shingle, scene, seed)
    s = mission.shingle
    x0, y0 = s.origin_R_m
    z = -SHINGLE_THICKNESS_M
    xe = x0 + s.exposure_m
    _box(world, mission, "vis_headlap", [xe, y0, z], [x0 + s.height_m, y0 + s.length_m, 0.0],
         material="asphalt", rgba=[1, 1, 1, 1])  # fmt: skip
    edges = [y0] + [c for yc in s.cutout_y_m() for c in (yc - s.cutout_width_m / 2,
             yc + s.cutout_width_m / 2)] + [y0 + s.length_m]  # fmt: skip
    for k in range(s.tabs):
        _box(world, mission, f"vis_tab{k}", [x0, edges[2 * k], z], [xe, edges[2 * k + 1], 0.0],
             material="asphalt", rgba=[1, 1, 1, 1])  # fmt: skip
    tar = s.tar_line_x_m
    zs = z - SEALANT_HALF_THICKNESS_M
    _box(world, mission, "vis_sealant", [tar, y0 + 0.01, zs], [tar + SEALANT_WIDTH_M,
         y0 + s.length_m - 0.01, z], rgba=list(SEALANT_RGBA), material="sealant")  # fmt: skip
    return [PlacedShingle((x0, y0), 0, 0, 1.0)]


def _add_tags(world: Any, mission: MissionConfig) -> None:
    import cv2

    d = cv2.aruco.getPredefinedDictionary(cv2.aruco.DICT_APRILTAG_36h11)
    t = TAG_HALF_THICKNESS_M
    for i, tag_id in enumerate(TAG_IDS):
        img = cv2.aruco.generateImageMarker(d, tag_id, TAG_CELLS)  # one pixel a cell
        xc, yc = TAG_CENTRES_R_M[i]
        h = (TAG_CELLS + 2) * TAG_CELL_M / 2
        _box(world, mission, f"tag{tag_id}_white", [xc - h, yc - h, -2 * t], [xc + h, yc + h, 0],
             rgba=[0.92, 0.92, 0.9, 1.0])  # fmt: skip
        top, left = xc + TAG_CELLS * TAG_CELL_M / 2, yc - TAG_CELLS * TAG_CELL_M / 2
        for r in range(TAG_CELLS):
            for c in range(TAG_CELLS):
                if img[r, c] > 127:
                    continue
                xa, ya = top - (r + 1) * TAG_CELL_M, left + c * TAG_CELL_M
                hi = [xa + TAG_CELL_M, ya + TAG_CELL_M, -2 * t]
                _box(world, mission, f"tag{tag_id}_{r}_{c}", [xa, ya, -4 * t], hi, rgba=TAG_BLACK)


def build_vision_model(
    mission: MissionConfig,
    width: int,
    height: int,
    fovy_deg: float,
    tags: bool = False,
    scene: VisionSceneConfig | None = None,
    seed: int = 0,
) -> VisionModel:
    """Compile the camera's scene of ``mission`` (module doc).

    Parameters
    ----------
    mission : MissionConfig
        Roof, deck, shingle.
    width, height : int
        Offscreen buffer (px): the undistorted render, larger than the image.
    fovy_deg : float
        The pinhole render's vertical field of view (deg).
    tags : bool
        Draw the AprilTags on the deck (fiducial mode).
    scene : VisionSceneConfig, optional
        The roof around the target; None: the lone shingle on the deck.
    seed : int
        Seed of the roof's shingle tones.
    """
    import mujoco

    from aeroroof.sim.model import model_spec

    spec = model_spec(mission)
    sealant = spec.add_material(name="sealant")
    sealant.specular, sealant.shininess = SEALANT_SPECULAR, SEALANT_SHININESS
    matte = spec.add_material(name="matte")  # the edges' shadows: no highlight
    matte.specular, matte.shininess = 0.0, 0.0
    scene = VisionSceneConfig(kind="lone") if scene is None else scene
    layout = _dress(spec, mission, tags, scene, seed)
    spec.visual.global_.offwidth = int(width)
    spec.visual.global_.offheight = int(height)
    spec.visual.quality.shadowsize = 0
    spec.visual.quality.offsamples = 4
    spec.visual.headlight.ambient = [0.0, 0.0, 0.0]
    spec.visual.headlight.diffuse = [0.0, 0.0, 0.0]
    spec.visual.headlight.specular = [0.0, 0.0, 0.0]
    spec.visual.map.znear = 0.01
    sun = spec.worldbody.add_light(name="sun")
    sun.type = mujoco.mjtLightType.mjLIGHT_DIRECTIONAL
    sun.castshadow = False
    sky = spec.add_texture(name="sky")
    sky.type = mujoco.mjtTexture.mjTEXTURE_SKYBOX
    sky.builtin = mujoco.mjtBuiltin.mjBUILTIN_GRADIENT
    sky.rgb1, sky.rgb2 = list(SKY_TOP_RGB), list(SKY_BOTTOM_RGB)
    sky.width = sky.height = SKY_TEXTURE_PX
    cam_body = spec.worldbody.add_body(name="vision_cam", mocap=True)
    cam = cam_body.add_camera(name="vision")
    cam.fovy = float(fovy_deg)
    m = spec.compile()
    vehicle = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, "vehicle")
    m.geom_rgba[m.body_rootid[m.geom_bodyid] == vehicle, 3] = 0.0
    env = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_GEOM, "rotor_envelope")
    if env >= 0:
        m.geom_rgba[env, 3] = 0.0
    for name in LAB_PROPS:  # the lab's deck stand would poke through the courses below
        gid = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_GEOM, name)
        if scene.kind == "roof" and gid >= 0:
            m.geom_rgba[gid, 3] = 0.0
    body = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, "vision_cam")
    vm = VisionModel(
        m,
        cam_id=mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_CAMERA, "vision"),
        cam_mocap=int(m.body_mocapid[body]),
        mission=mission,
    )
    vm.layout = layout
    set_lighting(vm, Lighting.SUN_HIGH)
    return vm


def set_lighting(vm: VisionModel, case: Lighting) -> None:
    """Set the sun and sky of lighting ``case`` on the compiled model."""
    el, az, diffuse, specular, ambient = _LIGHT[case]
    e, a = math.radians(el), math.radians(az)
    m = vm.model
    i = vm.sun_id
    m.light_dir[i] = [-math.cos(e) * math.cos(a), -math.cos(e) * math.sin(a), -math.sin(e)]
    m.light_diffuse[i] = [diffuse] * 3
    m.light_specular[i] = [specular] * 3
    m.light_ambient[i] = [ambient] * 3
