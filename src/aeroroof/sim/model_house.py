"""The house under a multi-plane mission's roof: a deck per plane and a block under each.

A mission with ``targets`` (a sortie, :mod:`aeroroof.config.targets`) nails on several roof
planes of a house. :mod:`aeroroof.sim.model_scene` adds the first shingle's plane as the
``deck`` (with its hinge: the eave's fascia board); this module adds every other plane as a
deck box ``deck1``, ``deck2``, ... (the outline's extent, ``deck_thickness_m`` thick, its top
face the plane; the tooltip, feet and rotors collide with it) and, instead of the one-deck
mission's sawhorses, a block under each plane (``house0``, ``house1``, ...): the walls and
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

__all__ = ["HOUSE_RGBA", "add_house", "true_plane_frames"]

#: Colour of the house blocks (RGBA).
HOUSE_RGBA = (0.82, 0.78, 0.70, 1.0)
#: The blocks' top stays this far below the deck's underside, so the deck is what the tip and
#: the feet touch at the eave (m).
HOUSE_GAP_M = 0.005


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
        half = np.array([p.length_m, p.width_m, th]) / 2.0
        if k != first:
            add_geom(
                world,
                f"deck{j}",
                G.mjGEOM_BOX,
                dec(half),
                DECK_BIT,
                pos=dec(mj_from_ned(T @ half)),
                quat=dec(quat_from_matrix(mj_frame_rot_from_ned(T.R))),
                friction=friction,
                solref=solref,
            )
            j += 1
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
