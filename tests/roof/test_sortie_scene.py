"""The MuJoCo house of a multi-plane sortie, probed with rays against the sortie file's numbers.

In the ideal world the true planes are the believed ones, so a ray cast along each plane's
normal (rebuilt here from its yaw and slope) must meet its deck at the plane's surface inside
the outline, and nothing beyond a hip line (a triangle's deck is its outline, not its extent).
"""

from __future__ import annotations

import math

import mujoco
import numpy as np
import pytest
import yaml

from aeroroof.config.loader import load_mission
from aeroroof.sim.frames import mj_from_ned
from aeroroof.sim.world import SimWorld
from support.sorties import multi_plane_sorties, plan_builtin

RAY_START_M = 2.0  # the ray starts this far off the surface, outside the roof


@pytest.fixture(scope="module")
def hip_sortie(tmp_path_factory):
    out = plan_builtin("hip-house", tmp_path_factory.mktemp("hip"))
    return multi_plane_sorties(out)[0]


def _frame(p):
    a, psi = math.radians(p["slope_deg"]), math.radians(p["yaw_deg"])
    up = np.array([math.cos(a) * math.cos(psi), math.cos(a) * math.sin(psi), -math.sin(a)])
    eave = np.array([-math.sin(psi), math.cos(psi), 0.0])
    return np.asarray(p["corner_G_m"], float), up, eave, np.cross(up, eave)


def _ray_hit(world, p_G, dir_G):
    """Distance (m) and geom name of the first geom a ray from p_G along dir_G meets."""
    geom = np.array([-1], dtype=np.int32)
    d = mujoco.mj_ray(world.model, world.data, mj_from_ned(p_G), mj_from_ned(dir_G), None, 1,
                      -1, geom)  # fmt: skip
    name = mujoco.mj_id2name(world.model, mujoco.mjtObj.mjOBJ_GEOM, int(geom[0]))
    return d, name


def test_every_plane_is_a_deck_at_its_surface_and_only_inside_its_outline(hip_sortie):
    raw = yaml.safe_load(hip_sortie.read_text())
    world = SimWorld(load_mission(hip_sortie, world="ideal"), seed=0)
    decks = []
    checked_triangle = False
    for p in raw["planes"]:
        c, up, eave, n = _frame(p)
        ring = np.array(p["outline_R_m"], float)
        inside = ring.mean(axis=0)  # a convex outline's vertex mean lies inside it
        p_G = c + inside[0] * up + inside[1] * eave - RAY_START_M * n
        d, name = _ray_hit(world, p_G, n)
        assert d == pytest.approx(RAY_START_M, abs=1e-6)
        assert name is not None and name.startswith("deck")
        decks.append(name)
        # a triangle's extent corner (x = L, y = 0) is off the outline: the ray passes it
        if len(ring) == 3:
            corner = c + p["length_m"] * up - RAY_START_M * n
            d_off, name_off = _ray_hit(world, corner, n)
            # nothing at the plane's own surface there (a box of the extent would be)
            assert name_off is None or abs(d_off - RAY_START_M) > 0.05, (name_off, d_off)
            checked_triangle = True
    assert len(set(decks)) == len(raw["planes"])
    assert checked_triangle, "the hip sortie has a hip-end triangle"


def test_the_house_block_stands_under_the_eave(hip_sortie):
    raw = yaml.safe_load(hip_sortie.read_text())
    world = SimWorld(load_mission(hip_sortie, world="ideal"), seed=0)
    p = raw["planes"][0]
    c, up, eave, _ = _frame(p)
    horiz = up.copy()
    horiz[2] = 0.0
    horiz /= np.linalg.norm(horiz)
    # from 3 m outside the eave's middle, at half the eave height, level toward the house
    mid = c + 0.5 * p["outline_R_m"][1][1] * eave
    start = mid - 3.0 * horiz
    start[2] = 0.5 * c[2]
    d, name = _ray_hit(world, start, horiz)
    assert name is not None and name.startswith("house")
    assert d == pytest.approx(3.0, abs=0.02)
