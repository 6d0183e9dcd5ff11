"""The interlock's tip-on-face gate: the relay closes only with the estimated tip on the deck
face at the nail (issue 12: an off-deck closure at the deck's lower edge after a gust).

References are built by construction: a tip placed at a known in-plane distance and plane
offset from the nail point, and a nail point a known distance inside the outline, so that the
expected answer follows from the numbers drawn, not from the function under test.
"""

from __future__ import annotations

import math

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from aeroroof.executive.interlock import Interlock, InterlockInputs, RelayInhibit
from aeroroof.executive.states import MissionState
from aeroroof.executive.tip_face import TipFace, tip_on_face
from support.profiles import examples

L, W = 0.6096, 1.2192  # the bundled deck (m)
TOL = TipFace(margin_m=0.03, plane_tol_m=0.05, nail_tol_m=0.15)
NAIL = np.array([0.2429, 0.4572, 0.0])  # the reliability mission's nail (m, R)


@settings(max_examples=examples(400), deadline=None)
@given(
    d=st.floats(0.0, 0.2),
    ang=st.floats(0.0, 2.0 * math.pi),
    z=st.floats(-0.1, 0.1),
)
def test_near_a_nail_well_inside_the_deck_the_gate_is_the_two_tolerances(
    d: float, ang: float, z: float
) -> None:
    # The nail is 0.24 m inside the outline: a tip within 0.2 m of it is inside the outline
    # shrunk by 0.03 m, so only the in-plane distance d and the plane offset z decide.
    tip = NAIL + np.array([d * math.cos(ang), d * math.sin(ang), z])
    want = d <= TOL.nail_tol_m - 1e-12 and abs(z) <= TOL.plane_tol_m - 1e-12
    if abs(d - TOL.nail_tol_m) > 1e-9 and abs(abs(z) - TOL.plane_tol_m) > 1e-9:
        assert tip_on_face(tip, NAIL, L, W, TOL) == want


@settings(max_examples=examples(300), deadline=None)
@given(
    inset=st.floats(-0.05, 0.05),
    side=st.sampled_from(["x0", "x1", "y0", "y1"]),
    z=st.floats(-0.02, 0.02),
)
def test_a_tip_at_the_outline_passes_only_inside_the_margin(
    inset: float, side: str, z: float
) -> None:
    # The nail point put on the tip itself, so the nail tolerance always holds: only the
    # outline decides. ``inset`` is the tip's distance inside the side (negative: outside).
    mid = {"x0": (inset, W / 2), "x1": (L - inset, W / 2), "y0": (L / 2, inset)}
    x, y = mid.get(side, (L / 2, W - inset))
    tip = np.array([x, y, z])
    if abs(inset - TOL.margin_m) > 1e-9:
        assert tip_on_face(tip, tip, L, W, TOL) == (inset >= TOL.margin_m)


def test_the_off_deck_closure_of_the_campaign_is_refused() -> None:
    # The tip at the deck's lower edge (x_R = 0), 2.4 cm past the deck plane, level with the
    # nail along the eave: 0.24 m from the nail point and on the outline.
    tip = np.array([0.0, NAIL[1], 0.024])
    assert not tip_on_face(tip, NAIL, L, W, TOL)
    # The pressed tip at the nail (its 7 mm travel into the deck's side of the plane) passes.
    assert tip_on_face(NAIL + np.array([0.005, -0.004, 0.007]), NAIL, L, W, TOL)


def test_a_nan_tip_is_refused() -> None:
    for i in range(3):
        tip = NAIL.copy()
        tip[i] = float("nan")
        assert not tip_on_face(tip, NAIL, L, W, TOL)


@settings(max_examples=examples(200), deadline=None)
@given(st.lists(st.tuples(st.booleans(), st.integers(1, 12)), min_size=1, max_size=20))
def test_the_relay_is_never_closed_with_the_tip_off_the_face(
    runs: list[tuple[bool, int]],
) -> None:
    il = Interlock(0.5, math.radians(15.0))
    t = 0.0
    for on_face, count in runs:
        for _ in range(count):
            u = InterlockInputs(
                t, MissionState.CONTACT, 1, True, 0.0, True, True, tip_on_face=on_face
            )
            relay = il.update(u)
            if not on_face:
                assert not relay
                assert il.last.inhibit in (RelayInhibit.TIP_OFF_FACE, RelayInhibit.ALREADY_FIRED)
            t += 0.0625  # exact in binary: the press time is counted without rounding
    # A fire needs 0.5 s of consecutive on-face updates: 9 updates, 8 steps of 62.5 ms.
    longest, cur = 0, 0
    for on_face, count in runs:
        cur = cur + count if on_face else 0
        longest = max(longest, cur)
    assert (il.fired_nails == frozenset({1})) == (longest >= 9)
