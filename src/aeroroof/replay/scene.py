"""The replay's scene: the simulator's own MuJoCo model, dressed to be looked at, and posed.

:func:`build_replay_model` compiles :func:`aeroroof.sim.model.model_spec` of the track's
mission (the vehicle with its tool slide, the deck, hinge, sawhorses, take-off pad) with
visual-only geoms added (no collision bits, no mass): the S1000's hub, arms, propeller
discs and landing-gear legs, the tool's mount and barrel, the nose piece on the slide, the
shingle on the deck with its shingle line (red) and tar line (black). The rotor envelope, a
collision proxy, is hidden.
Nothing is simulated: :meth:`ReplayModel.pose` writes a recorded pose into ``qpos`` (the free
joint from G/V through :mod:`aeroroof.sim.frames`, the slide from the recorded compression)
and runs the kinematics only. :meth:`ReplayModel.add_markers` adds what changes over the
flight to a scene: the nails driven so far and the contact force as an arrow.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import mujoco
import numpy as np

from aeroroof.config.models import MissionConfig
from aeroroof.geometry.rotations import quat_from_matrix
from aeroroof.geometry.tool import tool_axis_in_vehicle, tooltip_in_vehicle
from aeroroof.replay.quality import SHADOW_MAP_PX, RenderQuality
from aeroroof.replay.track import ReplayPose, ReplayTrack
from aeroroof.sim.frames import (
    mj_body_from_frd,
    mj_frame_rot_from_ned,
    mj_from_ned,
    mj_quat_from_ned,
)
from aeroroof.sim.mixer import octo_x_mixer
from aeroroof.sim.model import model_spec
from aeroroof.sim.model_tool import foot_points_V

__all__ = ["ReplayModel", "build_replay_model"]

G = mujoco.mjtGeom
#: Visual sizes (m): hub half size, arm radius, propeller disc half thickness, tool barrel
#: and nose radii, shingle thickness (an asphalt strip shingle is ~3 mm), line half width.
HUB_HALF_M = (0.09, 0.09, 0.03)
ARM_RADIUS_M = 0.012
LEG_RADIUS_M = 0.008
PROP_HALF_THICKNESS_M = 0.002
BARREL_RADIUS_M = 0.025
NOSE_RADIUS_M = 0.008
NOSE_LENGTH_M = 0.08
SHINGLE_THICKNESS_M = 0.003
LINE_HALF_WIDTH_M = 0.003
#: Nail head drawn: radius and half height (m), a roofing nail's 3/8 in head.
NAIL_HEAD_RADIUS_M = 0.0095 / 2
NAIL_HEAD_HALF_M = 0.001
#: Force arrow: length per newton (m/N) and shaft width (m); 35 N (a nail press) ~ 0.35 m.
FORCE_SCALE_M_PER_N = 0.01
FORCE_ARROW_WIDTH_M = 0.012
#: Forces below this are not drawn (N): contact noise, not a press.
FORCE_MIN_N = 0.5
#: Colours (RGBA).
FRAME_RGBA = (0.15, 0.15, 0.18, 1.0)
PROP_RGBA = (0.1, 0.1, 0.1, 0.35)
TOOL_RGBA = (0.95, 0.45, 0.05, 1.0)
NOSE_RGBA = (0.8, 0.8, 0.85, 1.0)
DECK_RGBA = (0.78, 0.62, 0.42, 1.0)
SHINGLE_RGBA = (0.3, 0.3, 0.32, 1.0)
SHINGLE_LINE_RGBA = (0.9, 0.1, 0.1, 1.0)
TAR_LINE_RGBA = (0.02, 0.02, 0.02, 1.0)
NAIL_RGBA = (0.2, 0.9, 1.0, 1.0)
FORCE_RGBA = (1.0, 0.9, 0.1, 1.0)
GROUND_RGBA = (0.42, 0.5, 0.42, 1.0)
#: Ground reflectance when reflections are on (bench only: RenderQuality.reflections).
GROUND_REFLECTANCE = 0.3
#: Sun direction in W (down, from the south-east), sky gradient (RGB) and texture size (px).
SUN_DIR_W = (-0.3, 0.4, -1.0)
SKY_TOP_RGB = (0.45, 0.65, 0.9)
SKY_BOTTOM_RGB = (0.85, 0.9, 0.95)
SKY_TEXTURE_PX = 64


@dataclass(frozen=True)
class ReplayModel:
    """A compiled model to pose, with the ids the replay needs.

    Attributes
    ----------
    model : mujoco.MjModel
        The simulator's model plus visual geoms (module docstring).
    vehicle_body, tip_body, tip_geom : int
        Body ids of the vehicle and the tooltip; geom id of the tip sphere.
    tool_qpos : int
        qpos index of the slide.
    vehicle_geoms : ndarray of int
        Ids of every geom on the vehicle (its body and those below it).
    T_R2G_R, T_R2G_t : ndarray
        Roof pose drawn: rotation (3, 3) and corner (3,) in G (m).
    """

    model: mujoco.MjModel
    vehicle_body: int
    tip_body: int
    tip_geom: int
    tool_qpos: int
    vehicle_geoms: np.ndarray
    T_R2G_R: np.ndarray
    T_R2G_t: np.ndarray

    def pose(self, data: mujoco.MjData, p: ReplayPose) -> None:
        """Write the recorded pose into ``data`` (qpos) and compute the kinematics."""
        m = self.model
        q = np.asarray(m.qpos0, float).copy()
        adr = int(m.jnt_qposadr[m.body_jntadr[self.vehicle_body]])
        q[adr : adr + 3] = mj_from_ned(p.p_G)
        q[adr + 3 : adr + 7] = mj_quat_from_ned(quat_from_matrix(p.R_V2G))
        q[self.tool_qpos] = p.tip_compression
        data.qpos[:] = q
        mujoco.mj_kinematics(m, data)

    def roof_to_world(self, p_R: np.ndarray) -> np.ndarray:
        """Map a roof-frame point (m) to MuJoCo's world W (m), shape (3,)."""
        return mj_from_ned(self.T_R2G_R @ np.asarray(p_R, float) + self.T_R2G_t)

    def add_markers(
        self, scene: mujoco.MjvScene, data: mujoco.MjData, track: ReplayTrack, p: ReplayPose
    ) -> None:
        """Append the driven nails and the contact-force arrow to ``scene``'s geoms."""
        R_W = mj_frame_rot_from_ned(self.T_R2G_R)  # R axes in W
        for nail in track.nails:
            if nail.t_fire > p.t or scene.ngeom >= scene.maxgeom:
                continue
            pos = self.roof_to_world(nail.p_R - [0.0, 0.0, SHINGLE_THICKNESS_M + NAIL_HEAD_HALF_M])
            g = scene.geoms[scene.ngeom]
            mujoco.mjv_initGeom(
                g,
                G.mjGEOM_CYLINDER,
                np.array([NAIL_HEAD_RADIUS_M, NAIL_HEAD_HALF_M, 0.0]),
                pos,
                R_W.reshape(-1),
                np.array(NAIL_RGBA, np.float32),
            )
            scene.ngeom += 1
        f_R = np.asarray(p.f_tip_R, float)
        if np.linalg.norm(f_R) < FORCE_MIN_N or scene.ngeom >= scene.maxgeom:
            return
        start = np.asarray(data.geom_xpos[self.tip_geom], float)
        # the roof's push on the tool (minus the tip's force on the roof): it points out of
        # the deck, where it can be seen
        end = start + mj_from_ned(self.T_R2G_R @ (-f_R)) * FORCE_SCALE_M_PER_N
        g = scene.geoms[scene.ngeom]
        mujoco.mjv_initGeom(
            g,
            G.mjGEOM_ARROW,
            np.zeros(3),
            np.zeros(3),
            np.eye(3).reshape(-1),
            np.array(FORCE_RGBA, np.float32),
        )
        mujoco.mjv_connector(g, G.mjGEOM_ARROW, FORCE_ARROW_WIDTH_M, start, end)
        scene.ngeom += 1


def _vis(
    body: mujoco.MjsBody, name: str, kind: mujoco.mjtGeom, rgba: tuple, **attrs: object
) -> None:
    """Add a visual-only geom (no collision, no mass)."""
    geom = body.add_geom(name=name, type=kind, rgba=list(rgba))
    geom.contype = geom.conaffinity = 0
    geom.mass = 0.0
    geom.group = 1
    for k, v in attrs.items():
        setattr(geom, k, v)


def _dress_vehicle(spec: mujoco.MjSpec, mission: MissionConfig) -> None:
    veh, tool = mission.vehicle, mission.tool
    body = spec.body("vehicle")
    _vis(body, "vis_hub", G.mjGEOM_BOX, FRAME_RGBA, size=list(HUB_HALF_M))
    mixer = octo_x_mixer(veh.arm_radius_m)
    for i, p_V in enumerate(mixer.p_rotor_V):
        p_B = mj_body_from_frd(p_V)
        _vis(
            body,
            f"vis_arm{i}",
            G.mjGEOM_CAPSULE,
            FRAME_RGBA,
            size=[ARM_RADIUS_M, 0, 0],
            fromto=[0.0, 0.0, 0.0, *p_B],
        )
        _vis(
            body,
            f"vis_prop{i}",
            G.mjGEOM_CYLINDER,
            PROP_RGBA,
            size=[veh.prop_radius_m, PROP_HALF_THICKNESS_M, 0],
            pos=list(p_B),
        )
    for i, p_V in enumerate(foot_points_V(mission)):  # the landing-gear legs to the feet
        top = np.array([0.0, np.sign(p_V[1]) * HUB_HALF_M[1], 0.0])
        _vis(body, f"vis_leg{i}", G.mjGEOM_CAPSULE, FRAME_RGBA, size=[LEG_RADIUS_M, 0, 0],
             fromto=[*mj_body_from_frd(top), *mj_body_from_frd(p_V)])  # fmt: skip
    d = mission.delta
    axis = tool_axis_in_vehicle(d)
    across = np.array([np.cos(d), 0.0, -np.sin(d)])
    pivot = np.array([0.0, 0.0, tool.h_m])
    start = pivot + tool.w_m * across
    tip = tooltip_in_vehicle(tool.w_m, tool.l_m, tool.h_m, d)
    barrel_end = tip - (NOSE_LENGTH_M / 2 + mission.sim.airframe.tip_radius_m) * axis
    for name, a, b, r in (
        ("vis_mount", np.zeros(3), pivot, ARM_RADIUS_M),
        ("vis_tool_arm", pivot, start, ARM_RADIUS_M),
        ("vis_barrel", start, barrel_end, BARREL_RADIUS_M),
    ):
        if np.linalg.norm(b - a) > 1e-6:
            _vis(
                body,
                name,
                G.mjGEOM_CAPSULE,
                FRAME_RGBA if name != "vis_barrel" else TOOL_RGBA,
                size=[r, 0, 0],
                fromto=[*mj_body_from_frd(a), *mj_body_from_frd(b)],
            )
    # the nose piece rides on the slide: it moves with the tip body
    nose = -NOSE_LENGTH_M * mj_body_from_frd(axis)
    _vis(
        spec.body("tip"),
        "vis_nose",
        G.mjGEOM_CAPSULE,
        NOSE_RGBA,
        size=[NOSE_RADIUS_M, 0, 0],
        fromto=[0.0, 0.0, 0.0, *nose],
    )


def _roof_box(
    world: mujoco.MjsBody,
    mission: MissionConfig,
    name: str,
    lo_R: Sequence[float],
    hi_R: Sequence[float],
    rgba: tuple,
) -> None:
    """Add a visual box spanning ``lo_R`` .. ``hi_R`` (corners in R, m) on the roof."""
    T = mission.roof.T_R2G()
    centre = (np.asarray(lo_R) + np.asarray(hi_R)) / 2
    half = np.abs(np.asarray(hi_R) - np.asarray(lo_R)) / 2
    quat = quat_from_matrix(mj_frame_rot_from_ned(T.R))
    _vis(
        world,
        name,
        G.mjGEOM_BOX,
        rgba,
        size=list(half),
        pos=list(mj_from_ned(T @ centre)),
        quat=list(quat),
    )


def _dress_roof(spec: mujoco.MjSpec, mission: MissionConfig) -> None:
    s = mission.shingle
    x0, y0 = s.origin_R_m
    z = -SHINGLE_THICKNESS_M  # the shingle lies on the deck: out of the roof is -z_R
    world = spec.worldbody
    _roof_box(
        world,
        mission,
        "vis_shingle",
        [x0, y0, z],
        [x0 + s.height_m, y0 + s.length_m, 0.0],
        SHINGLE_RGBA,
    )
    zl = z - 0.0005
    for name, x, rgba in (
        ("vis_shingle_line", s.shingle_line_x_m, SHINGLE_LINE_RGBA),
        ("vis_tar_line", s.tar_line_x_m, TAR_LINE_RGBA),
    ):
        _roof_box(
            world,
            mission,
            name,
            [x - LINE_HALF_WIDTH_M, y0, zl],
            [x + LINE_HALF_WIDTH_M, y0 + s.length_m, z],
            rgba,
        )
    for k, yc in enumerate(s.cutout_y_m()):
        w = s.cutout_width_m / 2
        _roof_box(
            world,
            mission,
            f"vis_cutout{k}",
            [x0, yc - w, zl],
            [x0 + s.exposure_m, yc + w, z],
            DECK_RGBA,
        )


def _light(spec: mujoco.MjSpec, shadows: bool) -> None:
    """Add a sun (directional, no shadow) and a brighter headlight; a sky-blue gradient skybox."""
    sun = spec.worldbody.add_light(name="sun")
    sun.type = mujoco.mjtLightType.mjLIGHT_DIRECTIONAL
    sun.dir = list(SUN_DIR_W)
    sun.diffuse = [0.6, 0.6, 0.6]
    sun.ambient = [0.15, 0.15, 0.15]
    sun.castshadow = shadows
    spec.visual.headlight.ambient = [0.3, 0.3, 0.3]
    spec.visual.headlight.diffuse = [0.4, 0.4, 0.4]
    sky = spec.add_texture(name="sky")
    sky.type = mujoco.mjtTexture.mjTEXTURE_SKYBOX
    sky.builtin = mujoco.mjtBuiltin.mjBUILTIN_GRADIENT
    sky.rgb1, sky.rgb2 = list(SKY_TOP_RGB), list(SKY_BOTTOM_RGB)
    sky.width = sky.height = SKY_TEXTURE_PX


def build_replay_model(
    mission: MissionConfig, width: int, height: int, quality: RenderQuality | None = None
) -> ReplayModel:
    """Compile the replay model of ``mission`` with an offscreen buffer of ``width x height``.

    Parameters
    ----------
    mission : MissionConfig
        The scene (roof, shingle, vehicle and tool).
    width, height : int
        Largest image the renderer will draw (pixels).
    quality : RenderQuality, optional
        Shadows, reflections, multisampling, buffer size (default: the replay's).

    Returns
    -------
    ReplayModel
        The model and its ids.
    """
    spec = model_spec(mission)
    _dress_vehicle(spec, mission)
    _dress_roof(spec, mission)
    q = quality or RenderQuality()
    bw, bh = q.buffer_px or (width, height)
    spec.visual.global_.offwidth = max(int(width), int(bw))
    spec.visual.global_.offheight = max(int(height), int(bh))
    spec.visual.quality.shadowsize = SHADOW_MAP_PX if q.shadows else 0
    spec.visual.quality.offsamples = int(q.multisamples)
    _light(spec, q.shadows)
    if q.reflections:
        mat = spec.add_material(name="ground_mirror")
        mat.reflectance = GROUND_REFLECTANCE
        mat.rgba = list(GROUND_RGBA)
        spec.geom("ground").material = "ground_mirror"
    m = spec.compile()

    def oid(kind: mujoco.mjtObj, name: str) -> int:
        return int(mujoco.mj_name2id(m, kind, name))

    env = oid(mujoco.mjtObj.mjOBJ_GEOM, "rotor_envelope")
    if env >= 0:
        m.geom_rgba[env, 3] = 0.0
    m.geom_rgba[oid(mujoco.mjtObj.mjOBJ_GEOM, "deck")] = DECK_RGBA
    if not q.reflections:
        m.geom_rgba[oid(mujoco.mjtObj.mjOBJ_GEOM, "ground")] = GROUND_RGBA
    if not q.shadows:
        m.light_castshadow[:] = 0
    vehicle = oid(mujoco.mjtObj.mjOBJ_BODY, "vehicle")
    jid = oid(mujoco.mjtObj.mjOBJ_JOINT, "tool")
    T = mission.roof.T_R2G()
    return ReplayModel(
        model=m,
        vehicle_body=vehicle,
        tip_body=oid(mujoco.mjtObj.mjOBJ_BODY, "tip"),
        tip_geom=oid(mujoco.mjtObj.mjOBJ_GEOM, "tip"),
        tool_qpos=int(m.jnt_qposadr[jid]),
        vehicle_geoms=np.flatnonzero(m.body_rootid[m.geom_bodyid] == vehicle),
        T_R2G_R=np.asarray(T.R, float),
        T_R2G_t=np.asarray(T.t, float),
    )
