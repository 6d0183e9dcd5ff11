"""The true poses of a multi-plane house's planes (the simulator's truth; belief never sees it).

:func:`aeroroof.sim.truth.draw_truth` draws the deck pose of a mission's ``roof`` (the first
shingle's plane of a sortie) from ``sim.truth``'s ``deck_*`` half-widths. Each other plane of
a multi-plane sortie gets its own draw of the same half-widths (uniform, about its own
corner): every plane is set out and measured like the one deck the lab spreads describe
(realism.md sec. 1 for the measurement; the spreads are the lab world's), its angle
half-widths scaled to its extent (:func:`aeroroof.sim.truth.deck_angle_scale`). The draws come
from their own generator, ``np.random.default_rng([seed, HOUSE_RNG_TAG])``, only when the
mission has several planes, so every other draw of the world is unchanged.
"""

from __future__ import annotations

import numpy as np

from aeroroof.config.models import MissionConfig
from aeroroof.sim.truth import deck_angle_scale

__all__ = ["HOUSE_RNG_TAG", "true_house"]

HOUSE_RNG_TAG = 0x686F75
"""Tag of the generator of the other planes' pose errors ("hou")."""


def true_house(true: MissionConfig, seed: int) -> MissionConfig:
    """Return the true mission with every plane of ``targets`` at its true pose.

    Parameters
    ----------
    true : MissionConfig
        The true mission of :func:`aeroroof.sim.truth.true_mission` (its ``roof`` already the
        first plane's true pose).
    seed : int
        The world's seed.

    Returns
    -------
    MissionConfig
        ``true`` itself without several planes; else a copy whose ``targets.planes`` hold the
        true poses (the first shingle's plane: ``roof``'s; the others drawn).
    """
    tg = true.targets
    if tg is None or len(tg.planes) < 2:
        return true
    spread = true.sim.truth
    rng = np.random.default_rng([seed, HOUSE_RNG_TAG])
    first = tg.plane_index(tg.shingles[0].plane)
    r = true.roof
    planes = []
    for k, p in enumerate(tg.planes):
        if k == first:
            upd = {"corner_G_m": list(r.corner_G_m), "yaw_deg": r.yaw_deg,
                   "slope_deg": r.slope_deg, "roll_deg": r.roll_deg}  # fmt: skip
        else:
            e = rng.uniform(-1.0, 1.0, 6)
            c = np.asarray(p.corner_G_m, float) + e[:3] * np.asarray(spread.deck_corner_m)
            a = deck_angle_scale(p.length_m, p.width_m)
            upd = {
                "corner_G_m": [float(x) for x in c],
                "yaw_deg": p.yaw_deg + float(e[3]) * spread.deck_yaw_deg * a,
                "slope_deg": p.slope_deg + float(e[4]) * spread.deck_slope_deg * a,
                "roll_deg": p.roll_deg + float(e[5]) * spread.deck_roll_deg * a,
            }
        planes.append(p.model_copy(update=upd))
    return true.model_copy(update={"targets": tg.model_copy(update={"planes": planes})})
