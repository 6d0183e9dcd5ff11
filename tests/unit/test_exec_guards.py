"""Monitors that prevent strikes (issue 12): the believed disc clearance against a closed-form
case, the geofence's volume, every re-planned path sampled in random states against the deck,
and the window's deadline on the autopilot clock (hypothesis).

The references are independent of the code under test: the clearance of a level vehicle over
a flat deck is its height less nothing (a parallel disc reaches no deeper than its hub), and
over a deck tilted by alpha it is the hub's distance to the plane less r sin(alpha); the path
check is replaced by a brute-force sampling of the returned path's rotor-disc rims.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from aeroroof.config.loader import load_mission
from aeroroof.executive.config import ExecutiveConfig
from aeroroof.executive.guards import BelievedDeck, hubs_G
from aeroroof.executive.interlock import Interlock, InterlockInputs
from aeroroof.executive.safe_paths import PathGuard, constrained_path
from aeroroof.executive.states import MissionState
from aeroroof.geometry.rotations import matrix_from_euler_zyx
from aeroroof.guidance.plan import plan_mission
from aeroroof.guidance.segments import SegmentKind
from support.profiles import examples

R_PROP = 0.19
ARM = 0.5225


def flat_deck(alpha: float = 0.0) -> BelievedDeck:
    """A 2 m x 3 m deck, origin at G's origin, sloped by ``alpha`` about y (x_R up the slope)."""
    R_R2G = matrix_from_euler_zyx(0.0, alpha, 0.0)
    ang = np.radians(22.5 + 45.0 * np.arange(8))
    hubs = np.stack([ARM * np.cos(ang), ARM * np.sin(ang), np.zeros(8)], axis=1)
    return BelievedDeck(R_R2G.T.copy(), np.zeros(3), 2.0, 3.0, hubs, R_PROP)


def test_level_vehicle_over_a_flat_deck_clears_by_its_height() -> None:
    deck = flat_deck()
    # NED: the deck's top face is z = 0 (z_R = z_G, into the roof = down); the vehicle is 0.4 m up.
    d = deck.disc_clearance(np.array([1.0, 1.5, -0.4]), np.eye(3))
    assert d == pytest.approx(0.4, abs=1e-12)


@pytest.mark.parametrize("alpha_deg", [10.0, 30.0, 45.0])
def test_level_vehicle_over_a_sloped_deck_closed_form(alpha_deg: float) -> None:
    a = math.radians(alpha_deg)
    deck = flat_deck(a)
    p_R = np.array([1.0, 1.5, -0.8])  # 0.8 m off the deck over its middle
    p_G = deck.R_G2R.T @ p_R
    ang = np.radians(22.5 + 45.0 * np.arange(8))
    # hub height off the plane: 0.8 - (x_V component along the slope's normal); x_V . n_R
    hubs_off = 0.8 - ARM * np.cos(ang) * math.sin(a) * -1.0
    # the disc (level) reaches r sin(alpha) deeper than its hub towards a plane tilted by alpha
    expected = float(np.min(hubs_off)) - R_PROP * math.sin(a)
    got = deck.disc_clearance(p_G, np.eye(3))
    brute = _brute_clearance(deck, p_G, np.eye(3))
    assert got == pytest.approx(brute, abs=2e-4)
    assert got == pytest.approx(expected, abs=1e-9)


def _brute_clearance(deck: BelievedDeck, p_G: np.ndarray, R_V2G: np.ndarray, n: int = 720) -> float:
    """Minimum over ``n`` rim points per disc over the deck's outline of their height above its
    top face (negative: through it); +inf when no rim point is over the deck."""
    th = np.linspace(0.0, 2 * np.pi, n, endpoint=False)
    rim_V = np.stack([np.cos(th), np.sin(th), np.zeros_like(th)], axis=1) * R_PROP
    best = math.inf
    for h in hubs_G(p_G, R_V2G, deck.hubs_V):
        pts = deck.to_R(h + rim_V @ R_V2G.T)
        over = (pts[:, 0] >= 0) & (pts[:, 0] <= deck.length_m)
        over &= (pts[:, 1] >= 0) & (pts[:, 1] <= deck.width_m)
        if np.any(over):
            best = min(best, float(np.min(-pts[over, 2])))
    return best


def test_geofence_volume_is_behind_the_deck_and_under_the_eave_only() -> None:
    deck = flat_deck(math.radians(30.0))
    to_G = deck.R_G2R.T
    assert deck.in_no_go(to_G @ np.array([1.0, 1.5, 0.05]), 0.0, 0.5)  # behind the deck
    assert deck.in_no_go(to_G @ np.array([-0.3, 1.5, 0.5]), 0.0, 0.5)  # under the eave
    assert not deck.in_no_go(to_G @ np.array([1.0, 1.5, -0.05]), 0.0, 0.5)  # in front
    assert not deck.in_no_go(to_G @ np.array([1.0, 4.0, 0.5]), 0.0, 0.5)  # beside, clear


MISSION = load_mission(slope_deg=35.0, world="ideal")
PLAN = plan_mission(MISSION)
DECK = BelievedDeck.from_plan(PLAN)
CFG = ExecutiveConfig()
GUARD = PathGuard(DECK, CFG)
G = MISSION.guidance
LIMITS = (G.transfer_v_max_m_s, G.transfer_a_max_m_s2, G.min_segment_s)


@settings(max_examples=examples(20))
@given(
    x=st.floats(0.05, 0.55),
    y=st.floats(0.1, 1.1),
    off=st.floats(0.08, 0.6),
    v=st.tuples(*[st.floats(-0.25, 0.25)] * 3),
)
def test_every_replanned_path_keeps_the_discs_off_the_deck(
    x: float, y: float, off: float, v: tuple[float, float, float]
) -> None:
    """From a random state in front of the deck, every re-planned path to a safety point never
    brings a rim point closer than min(start, floor) nor ends with the vehicle behind the
    plane, unless even the back-off cannot (the vehicle's own velocity carries it in)."""
    R = PLAN.R_V2G
    tip_V = PLAN.p_tip_V
    p_tip_G = PLAN.T_R2G @ np.array([x, y, -off])
    p0 = p_tip_G - R @ tip_V
    euler = np.array([PLAN.yaw, MISSION.vehicle.hover_pitch, MISSION.vehicle.hover_roll])
    target = PLAN.T_R2G @ np.array([0.3, 0.6, -1.0]) - R @ tip_V
    v0 = np.asarray(v, float)
    seg, why = constrained_path(SegmentKind.RETRACT, 0.0, p0, v0, euler, target, LIMITS, GUARD)
    d0 = _brute_clearance(DECK, p0, R, 90)
    ts = np.linspace(seg.t_start, seg.t_end, 80)
    dmin = min(_brute_clearance(DECK, seg.state(float(t))[0], R, 90) for t in ts)
    # Braking from v0 at a_max at best (bang-bang) no path avoids v^2 / (2 a) along the normal;
    # a quintic, smooth in acceleration, takes up to twice that.
    vn = max(0.0, float(v0 @ PLAN.T_R2G.R[:, 2]))
    unavoidable = 2.0 * vn * vn / (2 * G.transfer_a_max_m_s2)
    floor = min(d0, CFG.path_clearance_floor_m)
    assert dmin >= floor - unavoidable - 0.01, (why, d0, dmin)
    assert np.allclose(seg.state(seg.t_end)[0], target, atol=1e-9)


@settings(max_examples=examples(200))
@given(
    t_open=st.floats(0.0, 10.0),
    length=st.floats(0.1, 3.0),
    grace=st.floats(0.0, 1.0),
    steps=st.lists(st.floats(0.001, 0.3), min_size=1, max_size=60),
)
def test_relay_never_closed_past_the_window_deadline(
    t_open: float, length: float, grace: float, steps: list[float]
) -> None:
    """Whatever the plan clock says (in_window always True), the relay is open after the
    deadline fixed on the autopilot clock."""
    il = Interlock(10.0, math.radians(15.0))
    deadline = t_open + length + grace
    t = t_open
    for dt in steps:
        closed = il.update(
            InterlockInputs(
                t=t,
                state=MissionState.CONTACT,
                nail=1,
                switch_pressed=True,
                tilt=0.0,
                estimate_healthy=True,
                in_window=True,
                window_deadline_t=deadline,
            )
        )
        assert not (closed and t > deadline)
        if t <= deadline:
            assert closed
        t += dt
