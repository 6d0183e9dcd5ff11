"""The edge tracker's edge search (vision/track.py ``edge_offsets``) on profiles with known edges.

Closed forms: a blurred step (a ramp between two plateaus) crosses its mid level where the
ramp's middle is; a dip (the shadow line) is found at half its depth on the inside; a flat
profile and a dip too shallow give no edge; a step down (darker outside: the shadow side of a
dark-on-dark edge) is a dip that does not come back, found at half its depth.
"""

import numpy as np
import pytest

from aeroroof.vision.track import MIN_DIP, MIN_STEP, edge_offsets

STEP = 0.5
M = 41  # samples: the middle is sample 20


def _ramp(edge_px: float, lo: float, hi: float, width_px: float = 2.0) -> np.ndarray:
    x = (np.arange(M) - (M - 1) / 2) * STEP
    return lo + (hi - lo) * np.clip((x - edge_px) / width_px + 0.5, 0.0, 1.0)


def _dip(centre_px: float, side: float, depth: float, half_width_px: float = 1.5) -> np.ndarray:
    x = (np.arange(M) - (M - 1) / 2) * STEP
    return side - depth * np.clip(1.0 - np.abs(x - centre_px) / half_width_px, 0.0, 1.0)


@pytest.mark.parametrize("edge", [-4.1, -1.3, 0.0, 0.7, 3.6])
def test_a_step_is_found_at_its_mid_level(edge):
    o = edge_offsets(_ramp(edge, 40.0, 120.0)[None, :], STEP)
    assert o[0] == pytest.approx(edge, abs=1e-9)


@pytest.mark.parametrize("centre", [-2.0, 0.5, 3.0])  # on samples: the minimum is sampled
def test_a_dip_is_found_at_half_depth_on_the_inside(centre):
    o = edge_offsets(_dip(centre, 60.0, 20.0)[None, :], STEP)
    assert o[0] == pytest.approx(centre - 1.5 / 2, abs=1e-9)  # linear flank: half-way down


def test_no_edge_where_there_is_none():
    flat = np.full(M, 50.0)
    shallow = _dip(0.0, 60.0, 0.5 * MIN_DIP)
    down = _ramp(-0.5, 120.0, 120.0 - 2 * MIN_STEP)  # darker outside
    o = edge_offsets(np.vstack([flat, shallow, down, _ramp(1.0, 40.0, 120.0)]), STEP)
    assert np.isnan(o[:2]).all()
    assert o[2] == pytest.approx(-0.5, abs=1e-9)
    assert o[3] == pytest.approx(1.0, abs=1e-9)  # rows are independent
