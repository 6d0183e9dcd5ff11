"""The house under a multi-plane mission's roof: a deck per plane and a block under each.

A mission with ``targets`` (a sortie, :mod:`aeroroof.config.targets`) nails on several roof
planes of a house. Instead of the one-deck mission's deck, hinge and sawhorses
(:mod:`aeroroof.sim.model_scene`) this module adds the first shingle's plane as ``deck`` and
every other plane as ``deck1``, ``deck2``, ... (``deck_thickness_m`` thick, the top face the
plane: a box of the outline's extent, or for a hip's triangle or trapezoid the outline's prism
as a mesh; the tooltip, feet and rotors collide with it) and a block under each plane
(``house0``, ``house1``, ...): the walls and
attic from the ground up to the plane's eave, over the plane's horizontal footprint, an
obstacle for the rotors like the sawhorses (a rotor does not pass through a wall).

Truth: the world is built from the drawn (true) mission: its ``roof`` is the true pose of the
first shingle's plane, the other planes' true poses are drawn by
:func:`aeroroof.sim.truth_house.true_house`.

Frames: G NED (converted to MuJoCo's z-up by :mod:`aeroroof.sim.frames`), R per plane.
"""

from __future__ import annotations

import mujoco
import numpy as np

from aeroroof.config.models import MissionConfig
from aeroroof.geometry.rotations import quat_from_matrix
from aeroroof.geometry.transforms import Transform
from aeroroof.sim.frames import mj_frame_rot_from_ned, mj_from_ned
from aeroroof.sim.model_common import DECK_BIT, OBSTACLE_BIT, add_geom, dec

__all__ = ["HOUSE_RGBA", "add_deck_meshes", "add_house", "true_plane_frames"]

#: Colour of the house blocks (RGBA).
HOUSE_RGBA = (0.82, 0.78, 0.70, 1.0)
#: The blocks' top stays this far below the deck's underside, so the deck is what the tip and
#: the feet touch at the eave (m).
HOUSE_GAP_M = 0.005


def _mesh_name(k: int) -> str:
    """Name of plane ``k``'s deck mesh."""
    return f"deck_mesh{k}"


def add_deck_meshes(spec: mujoco.MjSpec, mission: MissionConfig) -> None:
    """Register the deck mesh of every plane whose outline is not its extent's rectangle.

    The mesh is the outline's prism in the plane's R: the outline at ``z_R = 0`` (the surface)
    and at ``z_R = deck_thickness_m`` (into the roof). MuJoCo collides a mesh by its convex
    hull: the layout's hip triangles and trapezoids are convex (a concave outline would be
    filled in). Nothing for a one-shingle mission.

    Parameters
    ----------
    spec : mujoco.MjSpec
        The model's spec.
    mission : MissionConfig
        The (true) mission.
    """
    tg = mission.targets
    if tg is None:
        return
    th = mission.roof.deck_thickness_m
    for k, p in enumerate(tg.planes):
        if p.is_rectangle() or p.outline_R_m is None:
            continue
        ring = np.array(p.outline_R_m, float)
        top = np.column_stack([ring, np.zeros(len(ring))])
        bottom = np.column_stack([ring, np.full(len(ring), th)])
        mesh = spec.add_mesh()
        mesh.name = _mesh_name(k)
        mesh.uservert = dec(np.vstack([top, bottom]).ravel())


def true_plane_frames(mission: MissionConfig) -> list[Transform]:
    """Every target plane's R to G in the (true) world of ``mission`` (module docstring).

    Parameters
    ----------
    mission : MissionConfig
        A true mission with ``targets`` (:func:`aeroroof.sim.truth_house.true_house`); its
        ``roof`` is the true pose of the first shingle's plane.

    Returns
    -------
    list of Transform
        In the order of ``targets.planes``.
    """
    tg = mission.targets
    assert tg is not None
    frames = [p.T_R2G() for p in tg.planes]
    frames[tg.plane_index(tg.shingles[0].plane)] = mission.roof.T_R2G()
    return frames


def _yaw_matrix(R_R2G: np.ndarray) -> np.ndarray:
    """Return the rotation about z_G turning x_G to x_R's horizontal direction, shape (3, 3)."""
    x = R_R2G[:, 0].copy()
    x[2] = 0.0
    n = float(np.linalg.norm(x))
    x = x / n if n > 1e-9 else np.array([1.0, 0.0, 0.0])
    y = np.array([-x[1], x[0], 0.0])
    return np.stack([x, y, np.array([0.0, 0.0, 1.0])], axis=1)


def add_house(
    world: mujoco.MjsBody, mission: MissionConfig, solref: list[float], friction: list[float]
) -> None:
    """Add the other planes' decks and the house blocks (module docstring).

    Parameters
    ----------
    world : mujoco.MjsBody
        The spec's world body.
    mission : MissionConfig
        The (true) mission, with ``targets``.
    solref, friction : list of float
        The deck's contact ``solref`` and friction (as ``deck``'s).
    """
    tg = mission.targets
    assert tg is not None
    first = tg.plane_index(tg.shingles[0].plane)
    th = mission.roof.deck_thickness_m
    ground_z_G = float(mission.guidance.takeoff_G_m[2])
    G = mujoco.mjtGeom
    j = 1
    for k, (p, T) in enumerate(zip(tg.planes, true_plane_frames(mission), strict=True)):
        name = "deck" if k == first else f"deck{j}"
        j += int(k != first)
        quat = dec(quat_from_matrix(mj_frame_rot_from_ned(T.R)))
        if p.is_rectangle():
            half = np.array([p.length_m, p.width_m, th]) / 2.0
            add_geom(world, name, G.mjGEOM_BOX, dec(half), DECK_BIT, pos=dec(mj_from_ned(T @ half)),
                     quat=quat, friction=friction, solref=solref)  # fmt: skip
        else:  # the outline's prism (aeroroof.sim.model_house.add_deck_meshes), placed at R
            pos = dec(mj_from_ned(T.t))
            g = add_geom(world, name, G.mjGEOM_MESH, [0.0, 0.0, 0.0], DECK_BIT,
                         pos=pos, quat=quat, friction=friction, solref=solref)  # fmt: skip
            g.meshname = _mesh_name(k)
        if not tg.house:
            continue
        # the footprint: the outline's extent projected on the ground, in the plane's yaw
        corners = np.array(
            [T @ np.array([x, y, th]) for x in (0, p.length_m) for y in (0, p.width_m)]
        )
        eave_z = float(corners[:, 2].max())  # NED: the lowest corner of the deck's underside
        height = ground_z_G - eave_z - HOUSE_GAP_M
        if height <= 0.0:
            continue
        Rz = _yaw_matrix(T.R)
        local = (corners - T.t) @ Rz  # in the yawed horizontal frame at the corner
        lo, hi = local[:, :2].min(axis=0), local[:, :2].max(axis=0)
        centre_local = np.array([(lo[0] + hi[0]) / 2, (lo[1] + hi[1]) / 2, 0.0])
        centre_G = T.t + Rz @ centre_local
        centre_G[2] = ground_z_G - height / 2.0
        size = [(hi[0] - lo[0]) / 2.0, (hi[1] - lo[1]) / 2.0, height / 2.0]
        add_geom(
            world,
            f"house{k}",
            G.mjGEOM_BOX,
            dec(size),
            OBSTACLE_BIT,
            pos=dec(mj_from_ned(centre_G)),
            quat=dec(quat_from_matrix(mj_frame_rot_from_ned(Rz))),
            rgba=HOUSE_RGBA,
        )
