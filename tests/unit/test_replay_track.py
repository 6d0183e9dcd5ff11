"""The replay track: a simulated nail goes back onto the true shingle the scene draws."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np

from aeroroof.config.loader import load_mission
from aeroroof.replay.track import _nail_R
from aeroroof.sim.truth import believed_from_true_R, draw_truth


def test_reported_nail_maps_back_to_where_it_went_on_the_true_shingle() -> None:
    """nails.csv reports believed_from_true_R(p_true); the replay draws p_true again."""
    mission = load_mission(None, 30.0, "lab")
    truth = draw_truth(mission, 3)
    assert truth.shingle_rotation_deg != 0.0 and list(truth.shingle_origin_R_m) != list(
        mission.shingle.origin_R_m
    )  # the lab world moves the shingle: the map is not the identity
    run = SimpleNamespace(mission=mission)
    for p_true in ([0.24, 0.18, 0.0], [0.25, 1.04, 0.0], [0.11, 0.6, 0.0]):
        reported = believed_from_true_R(mission, truth, np.array(p_true))
        back = _nail_R(run, truth, float(reported[0]), float(reported[1]))  # type: ignore[arg-type]
        assert np.allclose(back, p_true, atol=1e-12)
    assert np.array_equal(_nail_R(run, None, 0.3, 0.4), [0.3, 0.4, 0.0])  # type: ignore[arg-type]
