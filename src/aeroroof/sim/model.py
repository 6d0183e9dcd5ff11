"""MuJoCo model of the mission: ground, roof deck, vehicle with rotors, nailgun tooltip.

Bodies: the vehicle (free joint, explicit mass/CoM/inertia, origin at the rotor-plane centre),
its tooltip (a slide joint along the tool axis with the tooltip spring k, hard stop at the
travel c, a small sphere that touches the roof) and four landing-gear feet. Each rotor is a
site with a ``general`` actuator: first-order lag (``filterexact``, the motor time constant),
control = thrust (N) along the site's z axis, and the drag torque ``+-k_m T`` about it.
Only the world geoms (ground, deck) and the vehicle's contact geoms (feet, tip) collide; the
feet touch the ground only: the S1000's landing gear retracts in flight, so it never meets the
deck (with it down, the front feet would reach a 30 deg roof before the tooltip).

The scene: the ground plane; the deck on its hinge, a thin cylinder along the deck's lower
edge (x_R = 0), which rests on two sawhorses (boxes from the ground up to the hinge, so the
deck corner sits at the mission's ``roof.corner_G_m``; none when the corner is within
SAWHORSE_MIN_HEIGHT_M of the ground); a take-off pad marker (visual only) at the take-off
point. The sawhorses are obstacles: they collide with the vehicle's rotor envelope, one flat
cylinder around all eight propeller discs and the hub (an S1000 hitting the stand while
approaching the eave; conservative between the discs, where the arms are, and one geom
instead of nine: each geom costs ~0.1 us of kinematics and broad phase per physics step),
not with the feet (retracted in flight) or the tip. The hinge is drawn but does not collide:
it lies under the deck's edge, which the strike check already covers, and a disc-cylinder
test at every step near the eave would cost more than the rest of the physics. The propeller
discs do not collide with the deck: a strike on the deck is detected geometrically
(:mod:`aeroroof.sim.clearance`) and reported.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import mujoco
import numpy as np

from aeroroof.config.models import MissionConfig
from aeroroof.geometry.rotations import quat_from_euler_zyx, quat_from_matrix
from aeroroof.geometry.tool import tool_axis_in_vehicle, tooltip_in_vehicle
from aeroroof.sim.frames import (
    GRAVITY_M_S2,
    mj_body_from_frd,
    mj_frame_rot_from_ned,
    mj_from_ned,
    mj_quat_from_ned,
)
from aeroroof.sim.mixer import MixerTable, octo_x_mixer

__all__ = ["SimModel", "build_model", "mjcf_text"]

#: Collision bits: ground and deck (contype) against feet and tip (conaffinity).
GROUND_BIT = 1
DECK_BIT = 2
#: Obstacles (sawhorses, hinge) against the vehicle's hub and propeller discs.
OBSTACLE_BIT = 4
#: Sawhorses: positions along the eave (fractions of the deck width), beam length along the
#: eave and depth across it (m); none below this corner height (m): the deck lies on the ground.
SAWHORSE_Y_FRACTIONS = (0.2, 0.8)
SAWHORSE_LENGTH_M = 0.4
SAWHORSE_DEPTH_M = 0.09
SAWHORSE_MIN_HEIGHT_M = 0.05
#: Take-off pad marker: radius and half thickness (m), visual only.
PAD_RADIUS_M = 0.5
PAD_HALF_THICKNESS_M = 0.001
#: Half height of the rotor envelope (hub and propeller discs), a cylinder of radius arm +
#: propeller radius in the rotor plane (m).
ROTOR_ENVELOPE_HALF_HEIGHT_M = 0.04
#: Noslip solver passes: remove the creep of MuJoCo's soft friction, so a tooltip that sticks
#: (|F_t| < mu F_n) does not drift down a slope (the light tip makes the creep large).
NOSLIP_ITERATIONS = 4
#: Contact damping ratio (critically damped contacts).
CONTACT_DAMPING_RATIO = 1.0
#: Tiny rotational inertia of the tooltip body (kg m^2): a point-like sliding nose piece.
TIP_INERTIA_KG_M2 = 1e-6
#: The nose piece may overshoot its rest position by this much (m) before its stop engages,
#: so the stop is not an active constraint in free flight (the spring holds it at zero).
TIP_OVERTRAVEL_M = 0.0005
#: Torsional and rolling friction of the world geoms (MuJoCo's defaults, m).
TORSIONAL_FRICTION_M = 0.005
ROLLING_FRICTION_M = 0.0001


@dataclass(frozen=True)
class SimModel:
    """A compiled model and the indices the world needs.

    Attributes
    ----------
    model : mujoco.MjModel
        Compiled model.
    mixer : MixerTable
        Motor table used for the actuators (same order).
    p_tip_V : ndarray, shape (3,)
        Uncompressed tooltip contact point in V (m).
    tool_axis_V : ndarray, shape (3,)
        Unit tool axis in V, pointing out of the tip.
    tool_qpos : int
        qpos index of the tooltip compression (m, >= 0).
    tip_geom, deck_geom, ground_geom, hinge_geom, pad_geom, envelope_geom : int
        Geom ids (``envelope_geom``: the rotor envelope).
    sawhorse_geoms : tuple of int
        Geom ids of the sawhorses (possibly none).
    tip_body : int
        Body id of the tooltip.
    ground_z_G : float
        Ground height in G, NED (m).
    """

    model: mujoco.MjModel
    mixer: MixerTable
    p_tip_V: np.ndarray
    tool_axis_V: np.ndarray
    tool_qpos: int
    tip_geom: int
    deck_geom: int
    ground_geom: int
    tip_body: int
    ground_z_G: float
    hinge_geom: int = -1
    pad_geom: int = -1
    envelope_geom: int = -1
    sawhorse_geoms: tuple[int, ...] = ()


def _rz(yaw: float) -> np.ndarray:
    """Rotation about z_G by ``yaw`` (rad), shape (3, 3)."""
    c, s = math.cos(yaw), math.sin(yaw)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def _fmt(v: np.ndarray | list[float] | tuple[float, ...]) -> str:
    return " ".join(f"{float(x):.12g}" for x in np.ravel(v))


def mjcf_text(mission: MissionConfig, physics_hz: float | None = None) -> str:
    """MJCF (XML) of the mission's world; ``physics_hz`` overrides ``sim.rates.physics_hz``."""
    sim = mission.sim
    af, veh, tool, roof = sim.airframe, mission.vehicle, mission.tool, mission.roof
    hz = sim.rates.physics_hz if physics_hz is None else physics_hz
    tc = sim.contact.solref_time_constant_s
    if tc < 2.0 / hz:
        raise ValueError(
            f"sim.contact.solref_time_constant_s must be >= 2 physics steps ({2.0 / hz:.4g} s "
            f"at {hz:g} Hz), got {tc}"
        )
    solref = f"{tc:.12g} {CONTACT_DAMPING_RATIO:g}"
    mixer = octo_x_mixer(veh.arm_radius_m)
    delta = mission.delta
    p_tip_V = tooltip_in_vehicle(tool.w_m, tool.l_m, tool.h_m, delta)
    axis_V = tool_axis_in_vehicle(delta)
    tip_centre_V = p_tip_V - af.tip_radius_m * axis_V

    ground_z_G = float(mission.guidance.takeoff_G_m[2])
    takeoff = np.asarray(mission.guidance.takeoff_G_m, float)
    p0_G = takeoff - np.array([0.0, 0.0, veh.landed_height_m])
    q0 = mj_quat_from_ned(quat_from_euler_zyx(roof.psi, 0.0, 0.0))

    T_R2G = roof.T_R2G()
    half = np.array([roof.deck_length_m, roof.deck_width_m, roof.deck_thickness_m]) / 2.0
    deck_centre_G = T_R2G @ half
    deck_quat = quat_from_matrix(mj_frame_rot_from_ned(T_R2G.R))

    body_mass = veh.mass_kg - af.tip_mass_kg
    if body_mass <= 0.0:
        raise ValueError(
            f"sim.airframe.tip_mass_kg ({af.tip_mass_kg}) must be below vehicle.mass_kg "
            f"({veh.mass_kg})"
        )
    tilt = math.radians(af.thrust_axis_tilt_deg)
    # Thrust (up, -z_V) leaning aft by `tilt`: (-sin t, 0, -cos t) in V; the site z axis.
    rotor_z_B = mj_body_from_frd(np.array([-math.sin(tilt), 0.0, -math.cos(tilt)]))

    s, r_f = af.gear_half_span_m, af.foot_radius_m
    feet = [
        mj_body_from_frd(np.array([sx * s, sy * s, veh.landed_height_m - r_f]))
        for sx in (1.0, -1.0)
        for sy in (1.0, -1.0)
    ]
    friction_deck = f"{sim.contact.friction_mu:g} {TORSIONAL_FRICTION_M} {ROLLING_FRICTION_M}"
    friction_gnd = f"{sim.contact.ground_friction_mu:g} {TORSIONAL_FRICTION_M} {ROLLING_FRICTION_M}"
    t_max = af.rotor_thrust_max_N * sim.ground_effect.max_gain

    # hinge along the lower edge, centred in the deck's thickness; sawhorses up to its bottom
    r_h = roof.deck_thickness_m / 2.0
    hinge_a_G = T_R2G @ np.array([0.0, 0.0, r_h])
    hinge_b_G = T_R2G @ np.array([0.0, roof.deck_width_m, r_h])
    scene = [
        f'    <geom name="hinge" type="cylinder" size="{r_h:.12g}" '
        f'fromto="{_fmt(mj_from_ned(hinge_a_G))} {_fmt(mj_from_ned(hinge_b_G))}" '
        'contype="0" conaffinity="0"/>',
        f'    <geom name="takeoff_pad" type="cylinder" size="{PAD_RADIUS_M:g} '
        f'{PAD_HALF_THICKNESS_M:g}" pos="{_fmt(mj_from_ned(takeoff))}" contype="0" '
        'conaffinity="0" rgba="0.9 0.6 0.1 1"/>',
    ]
    yaw_quat = quat_from_matrix(mj_frame_rot_from_ned(_rz(roof.psi)))
    for j, frac in enumerate(SAWHORSE_Y_FRACTIONS):
        top_G = T_R2G @ np.array([0.0, frac * roof.deck_width_m, r_h])
        top_G[2] += r_h  # NED: the hinge's lowest point
        height = ground_z_G - top_G[2]
        if height < SAWHORSE_MIN_HEIGHT_M:
            continue
        centre_G = np.array([top_G[0], top_G[1], top_G[2] + height / 2.0])
        size = [SAWHORSE_DEPTH_M / 2.0, SAWHORSE_LENGTH_M / 2.0, height / 2.0]
        scene.append(
            f'    <geom name="sawhorse{j}" type="box" size="{_fmt(size)}" '
            f'pos="{_fmt(mj_from_ned(centre_G))}" quat="{_fmt(yaw_quat)}" '
            f'contype="{OBSTACLE_BIT}" conaffinity="0" rgba="0.7 0.55 0.35 1"/>'
        )

    lines = [
        '<mujoco model="aeroroof">',
        '  <compiler angle="radian" autolimits="true"/>',
        f'  <option timestep="{1.0 / hz:.12g}" integrator="implicitfast" cone="elliptic" '
        f'noslip_iterations="{NOSLIP_ITERATIONS}" gravity="0 0 {-GRAVITY_M_S2:.12g}"/>',
        "  <worldbody>",
        f'    <geom name="ground" type="plane" size="0 0 1" pos="0 0 {-ground_z_G:.12g}" '
        f'contype="{GROUND_BIT}" conaffinity="0" friction="{friction_gnd}" solref="{solref}"/>',
        f'    <geom name="deck" type="box" size="{_fmt(half)}" '
        f'pos="{_fmt(mj_from_ned(deck_centre_G))}" quat="{_fmt(deck_quat)}" '
        f'contype="{DECK_BIT}" conaffinity="0" friction="{friction_deck}" solref="{solref}"/>',
        *scene,
        f'    <body name="vehicle" pos="{_fmt(mj_from_ned(p0_G))}" quat="{_fmt(q0)}">',
        '      <freejoint name="root"/>',
        f'      <inertial pos="{_fmt(mj_body_from_frd(np.asarray(af.com_V_m)))}" '
        f'mass="{body_mass:.12g}" diaginertia="{_fmt(af.inertia_kg_m2)}"/>',
    ]
    r_env = veh.arm_radius_m + veh.prop_radius_m
    lines.append(
        f'      <geom name="rotor_envelope" type="cylinder" size="{r_env:.12g} '
        f'{ROTOR_ENVELOPE_HALF_HEIGHT_M:g}" contype="0" conaffinity="{OBSTACLE_BIT}" mass="0" '
        'rgba="0.2 0.2 0.2 0.2"/>'
    )
    for i, p in enumerate(feet):
        lines.append(
            f'      <geom name="foot{i}" type="sphere" size="{r_f:g}" pos="{_fmt(p)}" '
            f'contype="0" conaffinity="{GROUND_BIT}" friction="0 0 0" mass="0"/>'
        )
    for i, p in enumerate(mixer.p_rotor_V):
        lines.append(
            f'      <site name="rotor{i + 1}" pos="{_fmt(mj_body_from_frd(p))}" '
            f'zaxis="{_fmt(rotor_z_B)}" size="{veh.prop_radius_m:g} 0.005" type="cylinder"/>'
        )

    lines += [
        f'      <body name="tip" pos="{_fmt(mj_body_from_frd(tip_centre_V))}">',
        f'        <joint name="tool" type="slide" axis="{_fmt(mj_body_from_frd(-axis_V))}" '
        f'range="{-TIP_OVERTRAVEL_M:.12g} {tool.travel_m:.12g}" '
        f'stiffness="{tool.spring_k_N_m:.12g}" springref="0" '
        f'damping="{af.tip_damping_N_s_m:.12g}" solreflimit="{solref}"/>',
        f'        <inertial pos="0 0 0" mass="{af.tip_mass_kg:.12g}" '
        f'diaginertia="{_fmt([TIP_INERTIA_KG_M2] * 3)}"/>',
        f'        <geom name="tip" type="sphere" size="{af.tip_radius_m:g}" contype="0" '
        f'conaffinity="{GROUND_BIT | DECK_BIT}" friction="0 0 0" mass="0"/>',
        "      </body>",
        "    </body>",
        "  </worldbody>",
        "  <actuator>",
    ]
    for i in range(8):
        # CW rotors push the body counter-clockwise seen from above: +z torque in B (up).
        km = -mixer.spin[i] * af.rotor_torque_ratio_m
        lines.append(
            f'    <general name="motor{i + 1}" site="rotor{i + 1}" gear="0 0 1 0 0 {km:.12g}" '
            f'dyntype="filterexact" dynprm="{af.motor_time_constant_s:.12g}" gainprm="1" '
            f'ctrlrange="0 {t_max:.12g}"/>'
        )
    lines += ["  </actuator>", "</mujoco>"]
    return "\n".join(lines)


def build_model(mission: MissionConfig, physics_hz: float | None = None) -> SimModel:
    """Compile the mission's MuJoCo model (see :func:`mjcf_text`)."""
    m = mujoco.MjModel.from_xml_string(mjcf_text(mission, physics_hz))
    tool = mission.tool
    delta = mission.delta
    jid = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, "tool")

    def gid(name: str) -> int:
        return int(mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_GEOM, name))

    return SimModel(
        model=m,
        mixer=octo_x_mixer(mission.vehicle.arm_radius_m),
        p_tip_V=tooltip_in_vehicle(tool.w_m, tool.l_m, tool.h_m, delta),
        tool_axis_V=tool_axis_in_vehicle(delta),
        tool_qpos=int(m.jnt_qposadr[jid]),
        tip_geom=mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_GEOM, "tip"),
        deck_geom=mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_GEOM, "deck"),
        ground_geom=mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_GEOM, "ground"),
        tip_body=mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, "tip"),
        ground_z_G=float(mission.guidance.takeoff_G_m[2]),
        hinge_geom=gid("hinge"),
        pad_geom=gid("takeoff_pad"),
        envelope_geom=gid("rotor_envelope"),
        sawhorse_geoms=tuple(
            g for g in (gid(f"sawhorse{j}") for j in range(len(SAWHORSE_Y_FRACTIONS))) if g >= 0
        ),
    )
