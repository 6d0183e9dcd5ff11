"""The mission's MuJoCo model: the vehicle (rotors, motors, feet, tooltip) on the scene, compiled.

Bodies: the vehicle (free joint, explicit mass/CoM/inertia, origin at the rotor-plane centre),
its tooltip (a slide joint along the tool axis with the tooltip spring k, hard stop at the
travel c, a small sphere that touches the roof) and four landing-gear feet. Each rotor is a
site with a ``general`` actuator: first-order lag (``filterexact``, the motor time constant),
control = thrust (N) along the site's z axis, and the drag torque ``+-k_m T`` about it (with
``sim.rotors.model: motor``: thrust only, no dynamics; see :func:`_add_motors`).
Only the world geoms (ground, deck) and the vehicle's contact geoms (feet, tip) collide; the
feet touch the ground only: the S1000's landing gear retracts in flight, so it never meets the
deck (with it down, the front feet would reach a 30 deg roof before the tooltip).

The scene (ground, deck on its hinge, sawhorses, take-off pad) is
:mod:`aeroroof.sim.model_scene`. The sawhorses are obstacles for the vehicle's rotor envelope,
one flat cylinder around all eight propeller discs and the hub (an S1000 hitting the stand
while approaching the eave; conservative between the discs, where the arms are, and one geom
instead of nine: each geom costs ~0.1 us of kinematics and broad phase per physics step). The
propeller discs do not collide with the deck: a strike on the deck is detected geometrically
(:mod:`aeroroof.sim.clearance`) and reported; with ``sim.crash.collide_rotors`` discs and
arms that collide with everything replace the envelope (:mod:`aeroroof.sim.rotor_geoms`).

With ``sim.compliance`` the tool rocks on a compliant mount (its own body on a ball joint)
and each foot hangs on a sprung leg; with ``sim.nailer.drive_energy_J`` a recoil actuator
pushes the tool back along its axis (:mod:`aeroroof.sim.model_tool`; off by default).

The model is built with :class:`mujoco.MjSpec` (:func:`model_spec`), positions and directions
converted to MuJoCo's frames by :mod:`aeroroof.sim.frames`, then compiled (:func:`build_model`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import mujoco
import numpy as np

from aeroroof.config.models import MissionConfig
from aeroroof.config.sim_rotor import RotorModel
from aeroroof.geometry.rotations import quat_from_euler_zyx
from aeroroof.geometry.tool import tool_axis_in_vehicle, tooltip_in_vehicle
from aeroroof.sim.frames import gravity_mj, mj_body_from_frd, mj_from_ned, mj_quat_from_ned
from aeroroof.sim.mixer import MixerTable, octo_x_mixer
from aeroroof.sim.model_common import (
    DECK_BIT,
    GROUND_BIT,
    OBSTACLE_BIT,
    ROLLING_FRICTION_M,
    TORSIONAL_FRICTION_M,
    add_geom,
    dec,
)
from aeroroof.sim.model_house import add_deck_meshes
from aeroroof.sim.model_scene import SAWHORSE_Y_FRACTIONS, add_scene
from aeroroof.sim.model_tool import (
    MOUNT_JOINT,
    RECOIL_ACTUATOR,
    TOOL_BODY,
    add_leg,
    add_recoil_actuator,
    add_recoil_site,
    add_tool_body,
    check_spring_steps,
    foot_points_V,
    mount_spring_preload,
    split_vehicle_mass,
)
from aeroroof.sim.rotor_geoms import add_rotor_geoms, add_tool_pairs, rotor_geom_names

__all__ = ["SimModel", "build_model", "model_spec"]

#: Half height of the rotor envelope (hub and propeller discs), a cylinder of radius arm +
#: propeller radius in the rotor plane (m).
ROTOR_ENVELOPE_HALF_HEIGHT_M = 0.04
#: Noslip solver passes: remove the creep of MuJoCo's soft friction, so a tooltip that sticks
#: (|F_t| < mu F_n) does not drift down a slope (the light tip makes the creep large).
NOSLIP_ITERATIONS = 4
#: Contact damping ratio (critically damped contacts).
CONTACT_DAMPING_RATIO = 1.0
#: Contact priority of a sprung foot over the ground (its solref and friction are used).
FOOT_PRIORITY = 1
#: Tiny rotational inertia of the tooltip body (kg m^2): a point-like sliding nose piece.
TIP_INERTIA_KG_M2 = 1e-6
#: The nose piece may overshoot its rest position by this much (m) before its stop engages,
#: so the stop is not an active constraint in free flight (the spring holds it at zero).
TIP_OVERTRAVEL_M = 0.0005
#: Half height of the (visual) rotor disc sites (m).
ROTOR_SITE_HALF_HEIGHT_M = 0.005
#: Colour (RGBA) of the rotor envelope (translucent).
ENVELOPE_RGBA = (0.2, 0.2, 0.2, 0.2)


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
        Geom ids (``envelope_geom``: the rotor envelope, -1 with ``sim.crash.collide_rotors``).
    sawhorse_geoms : tuple of int
        Geom ids of the sawhorses (possibly none).
    rotor_geoms : tuple of int
        Geom ids of the propeller discs then the arms (``sim.crash.collide_rotors``; else
        none).
    tip_body : int
        Body id of the tooltip.
    tool_body, mount_qpos, recoil_actuator : int
        Compliant tool body id and the qpos index of its mount's quaternion, and the recoil
        actuator's index (-1: rigid mount, no recoil; :mod:`aeroroof.sim.model_tool`).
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
    # --- nailer ---
    tool_body: int = -1
    mount_qpos: int = -1
    recoil_actuator: int = -1
    rotor_geoms: tuple[int, ...] = ()
    # --- multi --- (a multi-plane house, aeroroof.sim.model_house)
    deck_geoms: tuple[int, ...] = ()
    """Every deck geom: ``deck`` and the other planes' ``deck1``, ``deck2``, ... ."""


def _add_vehicle(
    world: mujoco.MjsBody, mission: MissionConfig, mixer: MixerTable, solref: list[float]
) -> None:
    """Add the vehicle body (free joint, inertia, envelope, feet, rotor sites) and its tooltip."""
    af, veh = mission.sim.airframe, mission.vehicle
    G = mujoco.mjtGeom
    p0_G = np.asarray(mission.guidance.takeoff_G_m, float) - [0.0, 0.0, veh.landed_height_m]
    q0 = mj_quat_from_ned(quat_from_euler_zyx(mission.roof.psi, 0.0, 0.0))
    vehicle = world.add_body(name="vehicle", pos=dec(mj_from_ned(p0_G)), quat=dec(q0))
    vehicle.add_freejoint(name="root")
    vehicle.explicitinertial = True
    vehicle.ipos = dec(mj_body_from_frd(np.asarray(af.com_V_m)))
    vehicle.mass = dec(veh.mass_kg - af.tip_mass_kg)[0]
    vehicle.inertia = dec(af.inertia_kg_m2)
    split_vehicle_mass(vehicle, mission, dec)  # compliant tool and gear: their own bodies

    r_env = veh.arm_radius_m + veh.prop_radius_m
    if not mission.sim.crash.collide_rotors:
        add_geom(
            vehicle,
            "rotor_envelope",
            G.mjGEOM_CYLINDER,
            dec([r_env, ROTOR_ENVELOPE_HALF_HEIGHT_M]),
            0,
            OBSTACLE_BIT,
            mass=0.0,
            rgba=ENVELOPE_RGBA,
        )
    r_f = af.foot_radius_m
    for i, p_V in enumerate(foot_points_V(mission)):
        _add_foot(vehicle, mission, i, p_V, r_f, solref)
    tilt = math.radians(af.thrust_axis_tilt_deg)
    roll = math.radians(af.thrust_axis_roll_deg)
    # Thrust (up, -z_V) leaning aft by `tilt`, then right by `roll`: Rx(roll) Ry(tilt) (-z_V)
    # = (-sin t, sin r cos t, -cos r cos t) in V; the site z axis. (roll 0: (-sin t, 0, -cos t)
    # bit for bit.)
    rotor_z_B = mj_body_from_frd(
        np.array(
            [-math.sin(tilt), math.sin(roll) * math.cos(tilt), -math.cos(roll) * math.cos(tilt)]
        )
    )
    for i, p in enumerate(mixer.p_rotor_V):
        site = vehicle.add_site(
            name=f"rotor{i + 1}",
            type=G.mjGEOM_CYLINDER,
            pos=dec(mj_body_from_frd(p)),
            size=dec([veh.prop_radius_m, ROTOR_SITE_HALF_HEIGHT_M, ROTOR_SITE_HALF_HEIGHT_M]),
        )
        site.alt.type = mujoco.mjtOrientation.mjORIENTATION_ZAXIS
        site.alt.zaxis = dec(rotor_z_B)
    if mission.sim.crash.collide_rotors:
        add_rotor_geoms(vehicle, mission, mixer, rotor_z_B, GROUND_BIT | DECK_BIT | OBSTACLE_BIT)

    _add_tool(vehicle, mission, solref)


def _add_foot(
    vehicle: mujoco.MjsBody,
    mission: MissionConfig,
    i: int,
    p_V: np.ndarray,
    r_f: float,
    solref: list[float],
) -> None:
    """Add landing-gear foot ``i`` (centre ``p_V`` in V): on the vehicle, or on a sprung leg."""
    body, pos_V, sprung = add_leg(vehicle, i, p_V, mission)
    attrs: dict[str, object] = {"friction": [0.0, 0.0, 0.0]}
    if sprung:  # the leg's spring gives the compliance: a stiff contact, the ground's friction
        mu = mission.sim.contact.ground_friction_mu
        attrs = {
            "priority": FOOT_PRIORITY,
            "solref": solref,
            "friction": dec([mu, TORSIONAL_FRICTION_M, ROLLING_FRICTION_M]),
        }
    add_geom(
        body,
        f"foot{i}",
        mujoco.mjtGeom.mjGEOM_SPHERE,
        dec(r_f),
        0,
        GROUND_BIT,
        pos=dec(mj_body_from_frd(pos_V)),
        mass=0.0,
        **attrs,
    )


def _add_tool(vehicle: mujoco.MjsBody, mission: MissionConfig, solref: list[float]) -> None:
    """Add the tooltip slide (on the vehicle, or on the compliant tool body) and recoil site."""
    af, tool = mission.sim.airframe, mission.tool
    G = mujoco.mjtGeom
    carrier, origin_V = vehicle, np.zeros(3)
    if mission.sim.compliance.mount_enabled:
        carrier, origin_V = add_tool_body(vehicle, mission, dec)
    add_recoil_site(carrier, origin_V, mission)
    axis_V = tool_axis_in_vehicle(mission.delta)
    tip_centre_V = tooltip_in_vehicle(tool.w_m, tool.l_m, tool.h_m, mission.delta)
    tip_centre_V -= af.tip_radius_m * axis_V
    tip = carrier.add_body(name="tip", pos=dec(mj_body_from_frd(tip_centre_V - origin_V)))
    joint = tip.add_joint(
        name="tool",
        type=mujoco.mjtJoint.mjJNT_SLIDE,
        axis=dec(mj_body_from_frd(-axis_V)),
        range=dec([-TIP_OVERTRAVEL_M, tool.travel_m]),
    )
    # polynomial spring and damper: only the linear terms
    joint.stiffness = dec([tool.spring_k_N_m, 0.0, 0.0])
    joint.springref = 0.0
    joint.damping = dec([af.tip_damping_N_s_m, 0.0, 0.0])
    joint.solref_limit = solref
    tip.explicitinertial = True
    tip.ipos = [0.0, 0.0, 0.0]
    tip.mass = dec(af.tip_mass_kg)[0]
    tip.inertia = dec([TIP_INERTIA_KG_M2] * 3)
    add_geom(
        tip,
        "tip",
        G.mjGEOM_SPHERE,
        dec(af.tip_radius_m),
        0,
        GROUND_BIT | DECK_BIT,
        friction=[0.0, 0.0, 0.0],
        mass=0.0,
    )


def _add_motors(spec: mujoco.MjSpec, mission: MissionConfig, mixer: MixerTable) -> None:
    """One ``general`` actuator per rotor site: lagged thrust (N) and drag torque.

    With ``sim.rotors.model: motor`` the actuator is thrust only (N) with no dynamics and no
    control limit: the lag, limit and torque are the omega model's (:mod:`aeroroof.sim.rotor`,
    which applies the reaction torque through ``xfrc_applied``).
    """
    af = mission.sim.airframe
    if mission.sim.rotors.model is RotorModel.MOTOR:
        for i in range(len(mixer.spin)):
            motor = spec.add_actuator(
                name=f"motor{i + 1}",
                target=f"rotor{i + 1}",
                trntype=mujoco.mjtTrn.mjTRN_SITE,
                dyntype=mujoco.mjtDyn.mjDYN_NONE,
                gaintype=mujoco.mjtGain.mjGAIN_FIXED,
                biastype=mujoco.mjtBias.mjBIAS_NONE,
            )
            motor.gear = [0.0, 0.0, 1.0, 0.0, 0.0, 0.0]
            motor.gainprm = [1.0] + [0.0] * (len(motor.gainprm) - 1)
        return
    t_max = af.rotor_thrust_max_N * mission.sim.ground_effect.max_gain
    for i in range(len(mixer.spin)):
        # CW rotors push the body counter-clockwise seen from above: +z torque in B (up).
        km = -mixer.spin[i] * af.rotor_torque_ratio_m
        motor = spec.add_actuator(
            name=f"motor{i + 1}",
            target=f"rotor{i + 1}",
            trntype=mujoco.mjtTrn.mjTRN_SITE,
            dyntype=mujoco.mjtDyn.mjDYN_FILTEREXACT,
            gaintype=mujoco.mjtGain.mjGAIN_FIXED,
            biastype=mujoco.mjtBias.mjBIAS_NONE,
        )
        motor.gear = dec([0.0, 0.0, 1.0, 0.0, 0.0, km])
        motor.dynprm = [dec(af.motor_time_constant_s)[0]] + [0.0] * (len(motor.dynprm) - 1)
        motor.gainprm = [1.0] + [0.0] * (len(motor.gainprm) - 1)
        motor.ctrlrange = dec([0.0, t_max])


def model_spec(mission: MissionConfig, physics_hz: float | None = None) -> mujoco.MjSpec:
    """Build the mission's world as an uncompiled :class:`mujoco.MjSpec` (see the module docstring).

    Parameters
    ----------
    mission : MissionConfig
        Mission: roof, vehicle, tool and the ``sim`` section.
    physics_hz : float or None
        Physics rate (Hz); None: ``sim.rates.physics_hz``.

    Returns
    -------
    mujoco.MjSpec
        The spec, in MuJoCo's z-up frames (converted through :mod:`aeroroof.sim.frames`);
        ``spec.to_xml()`` gives its MJCF.
    """
    sim = mission.sim
    hz = sim.rates.physics_hz if physics_hz is None else physics_hz
    tc = sim.contact.solref_time_constant_s
    if tc < 2.0 / hz:
        raise ValueError(
            f"sim.contact.solref_time_constant_s must be >= 2 physics steps ({2.0 / hz:.4g} s "
            f"at {hz:g} Hz), got {tc}"
        )
    if mission.vehicle.mass_kg - sim.airframe.tip_mass_kg <= 0.0:
        raise ValueError(
            f"sim.airframe.tip_mass_kg ({sim.airframe.tip_mass_kg}) must be below "
            f"vehicle.mass_kg ({mission.vehicle.mass_kg})"
        )
    check_spring_steps(mission, hz)
    spec = mujoco.MjSpec()
    spec.modelname = "aeroroof"
    # MjSpec's defaults, set for the reader: angles in radians (MJCF's default is degrees),
    # and a joint or actuator with a range is limited.
    spec.compiler.degree = False
    spec.compiler.autolimits = True
    opt = spec.option
    opt.timestep = dec(1.0 / hz)[0]
    opt.integrator = mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    opt.cone = mujoco.mjtCone.mjCONE_ELLIPTIC
    opt.noslip_iterations = NOSLIP_ITERATIONS
    opt.gravity = dec(gravity_mj())
    solref = dec([tc, CONTACT_DAMPING_RATIO])
    mixer = octo_x_mixer(mission.vehicle.arm_radius_m)
    add_deck_meshes(spec, mission)  # --- multi --- a house's hip planes (none otherwise)
    add_scene(spec.worldbody, mission, solref)
    _add_vehicle(spec.worldbody, mission, mixer, solref)
    _add_motors(spec, mission, mixer)
    add_recoil_actuator(spec, mission)
    if sim.crash.collide_rotors:
        add_tool_pairs(spec, spec.body("vehicle"), mixer)
    return spec


def build_model(mission: MissionConfig, physics_hz: float | None = None) -> SimModel:
    """Compile the mission's MuJoCo model (:func:`model_spec`) and find its indices.

    Parameters
    ----------
    mission : MissionConfig
        Mission.
    physics_hz : float or None
        Physics rate (Hz); None: ``sim.rates.physics_hz``.

    Returns
    -------
    SimModel
        The compiled model with its geom, body and joint indices.
    """
    m = model_spec(mission, physics_hz).compile()
    tool_body = int(mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, TOOL_BODY))
    mount_qpos = -1
    if tool_body >= 0:
        mount = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, MOUNT_JOINT)
        mount_qpos = int(m.jnt_qposadr[mount])
        m.qpos_spring[mount_qpos : mount_qpos + 4] = mount_spring_preload(mission)
    tool = mission.tool
    delta = mission.delta
    jid = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, "tool")

    def gid(name: str) -> int:
        return int(mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_GEOM, name))

    mixer = octo_x_mixer(mission.vehicle.arm_radius_m)
    return SimModel(
        model=m,
        mixer=mixer,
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
        tool_body=tool_body,
        mount_qpos=mount_qpos,
        recoil_actuator=int(mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_ACTUATOR, RECOIL_ACTUATOR)),
        rotor_geoms=tuple(g for g in map(gid, rotor_geom_names(mixer)) if g >= 0),
        deck_geoms=_deck_geoms(m),
    )


def _deck_geoms(m: mujoco.MjModel) -> tuple[int, ...]:
    """Ids of ``deck`` and of the house's other decks ``deck1``, ``deck2``, ... in order."""
    out = [int(mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_GEOM, "deck"))]
    j = 1
    while (g := int(mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_GEOM, f"deck{j}"))) >= 0:
        out.append(g)
        j += 1
    return tuple(out)
