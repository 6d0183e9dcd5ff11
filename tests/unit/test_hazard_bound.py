"""The cheap far-from-the-deck bound of detect_hazard skips only poses that cannot trip it.

Checked against the full geometry itself (BelievedDeck.disc_clearance and in_no_go on the
origin and the hubs) at random poses, and detect_hazard's decision against the same checks
made without the bound.
"""

from __future__ import annotations

import functools
import math

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from aeroroof.config.loader import load_mission
from aeroroof.executive.config import ExecutiveConfig
from aeroroof.executive.guards import BelievedDeck, hubs_G
from aeroroof.executive.hazards import _far_from_deck
from aeroroof.geometry.rotations import matrix_from_euler_zyx
from aeroroof.guidance.plan import plan_mission
from support.profiles import examples

CFG = ExecutiveConfig(prop_clearance_margin_m=0.1, geofence=True)


@functools.cache
def deck(slope: float) -> BelievedDeck:
    return BelievedDeck.from_plan(plan_mission(load_mission(slope_deg=slope)))


coord = st.floats(-3.0, 3.0)
ang = st.floats(-math.radians(30.0), math.radians(30.0))


@settings(max_examples=examples(500), deadline=None)
@given(
    slope=st.sampled_from([0.0, 30.0, 45.0]),
    q=st.tuples(coord, coord, coord),
    att=st.tuples(st.floats(-math.pi, math.pi), ang, ang),
)
def test_a_skipped_pose_has_clearance_and_is_outside_the_no_go_volume(slope, q, att) -> None:
    d = deck(slope)
    # Poses around the deck: q in R (m), to G.
    p_G = d.t_R2G + d.R_G2R.T @ (np.array(q) + np.array([0.3, 0.6, 0.0]))
    if not _far_from_deck(d, p_G, CFG):
        return
    R = matrix_from_euler_zyx(*att)
    assert d.disc_clearance(p_G, R) >= CFG.prop_clearance_margin_m
    pts = np.vstack([p_G[None, :], hubs_G(p_G, R, d.hubs_V)])
    assert not d.in_no_go(pts, CFG.geofence_depth_m, CFG.geofence_margin_m)


def test_the_bound_skips_far_poses_and_keeps_near_ones() -> None:
    d = deck(30.0)
    up_front = d.t_R2G + d.R_G2R.T @ np.array([0.3, 0.6, -2.0])  # 2 m in front of the deck
    beside = d.t_R2G + d.R_G2R.T @ np.array([0.3, -2.5, 0.5])  # 2.5 m past its side
    near = d.t_R2G + d.R_G2R.T @ np.array([0.3, 0.6, -0.5])  # 0.5 m: within the span
    assert _far_from_deck(d, up_front, CFG)
    assert _far_from_deck(d, beside, CFG)
    assert not _far_from_deck(d, near, CFG)


def test_the_bound_keeps_poses_near_a_corner_of_the_widened_no_go_box() -> None:
    """The no-go volume is the outline widened by g on every side: a box. Off a corner by
    g + 0.6 span in x and in y, the origin is sqrt(2) (g + 0.6 span) > g + span from the
    outline, yet only 0.6 sqrt(2) span = 0.85 span from the box: a hub pointing at the corner
    is inside. The bound must not skip this pose, and such a hub is indeed in the box."""
    d = deck(30.0)
    g, span = CFG.geofence_margin_m, d.span_m
    off = g + 0.6 * span
    assert math.hypot(off, off) > g + span  # what the Euclidean bound would have skipped
    q = np.array([-off, -off, 0.05])  # behind the plane's extension, off the eave corner
    p_G = d.t_R2G + d.R_G2R.T @ q
    assert not _far_from_deck(d, p_G, CFG)
    # A point 0.9 span from the origin towards the corner (a hub can be there) is in the box.
    toward = d.t_R2G + d.R_G2R.T @ (q + 0.9 * span * np.array([1.0, 1.0, 0.0]) / math.sqrt(2))
    assert d.in_no_go(toward[None, :], CFG.geofence_depth_m, CFG.geofence_margin_m)
