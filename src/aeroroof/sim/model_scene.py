"""The scene of the MuJoCo model: ground, roof deck on its hinge, sawhorses, take-off pad.

The ground plane; the deck on its hinge, a thin cylinder along the deck's lower edge
(x_R = 0), which rests on two sawhorses (boxes from the ground up to the hinge, so the deck
corner sits at the mission's ``roof.corner_G_m``; none when the corner is within
SAWHORSE_MIN_HEIGHT_M of the ground); a take-off pad marker (visual only) at the take-off
point. The ground and the deck collide with the vehicle's feet and tooltip
(:data:`~aeroroof.sim.model_common.GROUND_BIT`, ``DECK_BIT``). The sawhorses are obstacles
(``OBSTACLE_BIT``): they collide with the vehicle's rotor envelope (:mod:`aeroroof.sim.model`),
not with the feet (retracted in flight) or the tip. The hinge is drawn but does not collide:
it lies under the deck's edge, which the strike check already covers, and a disc-cylinder
test at every step near the eave would cost more than the rest of the physics; with
``sim.crash.collide_rotors`` it is an obstacle for the propeller discs and arms
(:mod:`aeroroof.sim.rotor_geoms`).
"""

from __future__ import annotations

import math

import mujoco
import numpy as np

from aeroroof.config.models import MissionConfig
from aeroroof.geometry.rotations import quat_from_matrix
from aeroroof.sim.frames import mj_frame_rot_from_ned, mj_from_ned, mj_ground_plane_from_ned
from aeroroof.sim.model_common import (
    DECK_BIT,
    GROUND_BIT,
    OBSTACLE_BIT,
    ROLLING_FRICTION_M,
    TORSIONAL_FRICTION_M,
    add_geom,
    dec,
)
from aeroroof.sim.model_house import add_house

__all__ = ["SAWHORSE_Y_FRACTIONS", "add_scene"]

#: Sawhorses: positions along the eave (fractions of the deck width), beam length along the
#: eave and depth across it (m); none below this corner height (m): the deck lies on the ground.
SAWHORSE_Y_FRACTIONS = (0.2, 0.8)
SAWHORSE_LENGTH_M = 0.4
SAWHORSE_DEPTH_M = 0.09
SAWHORSE_MIN_HEIGHT_M = 0.05
#: Take-off pad marker: radius and half thickness (m), visual only.
PAD_RADIUS_M = 0.5
PAD_HALF_THICKNESS_M = 0.001
#: Colours (RGBA): take-off pad, sawhorses.
PAD_RGBA = (0.9, 0.6, 0.1, 1.0)
SAWHORSE_RGBA = (0.7, 0.55, 0.35, 1.0)


def _rz(yaw: float) -> np.ndarray:
    """Rotation about z_G by ``yaw`` (rad), shape (3, 3)."""
    c, s = math.cos(yaw), math.sin(yaw)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def _add_pad(world: mujoco.MjsBody, takeoff_G: np.ndarray) -> None:
    """Add the take-off pad marker (visual only) at ``takeoff_G`` (G, m)."""
    add_geom(
        world,
        "takeoff_pad",
        mujoco.mjtGeom.mjGEOM_CYLINDER,
        dec([PAD_RADIUS_M, PAD_HALF_THICKNESS_M]),
        pos=dec(mj_from_ned(takeoff_G)),
        rgba=PAD_RGBA,
    )


def add_scene(world: mujoco.MjsBody, mission: MissionConfig, solref: list[float]) -> None:
    """Add the ground, deck, hinge, take-off pad and sawhorses (see the module docstring).

    Parameters
    ----------
    world : mujoco.MjsBody
        The spec's world body; the geoms are added to it in this order (their ids).
    mission : MissionConfig
        Mission: ``roof``, the take-off point, ``sim.contact`` and ``sim.crash``.
    solref : list of float
        Contact ``solref`` (time constant, damping ratio) of the ground and the deck.
    """
    roof, contact = mission.roof, mission.sim.contact
    ground_z_G = float(mission.guidance.takeoff_G_m[2])
    takeoff = np.asarray(mission.guidance.takeoff_G_m, float)
    G = mujoco.mjtGeom
    ground_pos, ground_quat = mj_ground_plane_from_ned(ground_z_G)
    friction_gnd = dec([contact.ground_friction_mu, TORSIONAL_FRICTION_M, ROLLING_FRICTION_M])
    add_geom(
        world,
        "ground",
        G.mjGEOM_PLANE,
        [0.0, 0.0, 1.0],
        GROUND_BIT,
        pos=dec(ground_pos),
        quat=ground_quat,
        friction=friction_gnd,
        solref=solref,
    )

    T_R2G = roof.T_R2G()
    half = np.array([roof.deck_length_m, roof.deck_width_m, roof.deck_thickness_m]) / 2.0
    deck_quat = quat_from_matrix(mj_frame_rot_from_ned(T_R2G.R))
    friction_deck = dec([contact.friction_mu, TORSIONAL_FRICTION_M, ROLLING_FRICTION_M])
    if mission.targets is not None:
        # a house: a deck per plane and the blocks under them (aeroroof.sim.model_house)
        add_house(world, mission, solref, friction_deck)
        _add_pad(world, takeoff)
        return
    add_geom(
        world,
        "deck",
        G.mjGEOM_BOX,
        dec(half),
        DECK_BIT,
        pos=dec(mj_from_ned(T_R2G @ half)),
        quat=dec(deck_quat),
        friction=friction_deck,
        solref=solref,
    )

    # hinge along the lower edge, centred in the deck's thickness; sawhorses up to its bottom
    r_h = roof.deck_thickness_m / 2.0
    hinge_a_G = T_R2G @ np.array([0.0, 0.0, r_h])
    hinge_b_G = T_R2G @ np.array([0.0, roof.deck_width_m, r_h])
    add_geom(
        world,
        "hinge",
        G.mjGEOM_CYLINDER,
        dec(r_h),
        OBSTACLE_BIT if mission.sim.crash.collide_rotors else 0,
        fromto=dec([*mj_from_ned(hinge_a_G), *mj_from_ned(hinge_b_G)]),
    )
    _add_pad(world, takeoff)
    yaw_quat = dec(quat_from_matrix(mj_frame_rot_from_ned(_rz(roof.psi))))
    for j, frac in enumerate(SAWHORSE_Y_FRACTIONS):
        top_G = T_R2G @ np.array([0.0, frac * roof.deck_width_m, r_h])
        top_G[2] += r_h  # NED: the hinge's lowest point
        height = ground_z_G - top_G[2]
        if height < SAWHORSE_MIN_HEIGHT_M:
            continue
        centre_G = np.array([top_G[0], top_G[1], top_G[2] + height / 2.0])
        size = [SAWHORSE_DEPTH_M / 2.0, SAWHORSE_LENGTH_M / 2.0, height / 2.0]
        add_geom(
            world,
            f"sawhorse{j}",
            G.mjGEOM_BOX,
            dec(size),
            OBSTACLE_BIT,
            pos=dec(mj_from_ned(centre_G)),
            quat=yaw_quat,
            rgba=SAWHORSE_RGBA,
        )
