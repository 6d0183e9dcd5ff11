"""The hazard monitors of a multi-plane sortie see every plane: the nearest one counts.

Invariants checked on a two-plane sortie of the bundled gable house (believed geometry only):
a pose over plane B while the plane under way is A is judged by B's clearance; the disc
clearance is the smallest over the planes; a point under both roof planes is always fenced and
one in front of both never; and along the nominal plan the other plane adds no alarm.
"""

from __future__ import annotations

import functools
import math

import numpy as np

from aeroroof.config.loader import load_mission
from aeroroof.executive.config import ExecutiveConfig
from aeroroof.executive.guards import BelievedDeck
from aeroroof.executive.hazards import detect_hazard
from aeroroof.executive.roof_decks import RoofDecks
from aeroroof.executive.states import MissionState, Reason
from aeroroof.geometry.rotations import matrix_from_euler_zyx
from aeroroof.guidance.plan import plan_mission
from aeroroof.interfaces import FlightMode, VehicleState

CLEAR_ONLY = ExecutiveConfig(geofence=False)
FENCE_ONLY = ExecutiveConfig(prop_clearance_margin_m=None, geofence=True)


@functools.cache
def sortie_plan(tmp: str = "/tmp"):
    """The plan of a sortie of the gable house over both planes (lab world): the packing's own
    if it made one, else two shingles either side of the ridge
    (:func:`support.sorties.spanning_sortie`)."""
    import tempfile
    from pathlib import Path

    from support.sorties import plan_builtin, spanning_sortie

    out = Path(tempfile.mkdtemp(dir=tmp)) / "roof"
    plan_builtin("gable-house", out)
    plan = plan_mission(load_mission(spanning_sortie(out)))
    assert plan.multi and len(plan.planes) == 2
    return plan


def _est(p_G, euler=(0.0, 0.0, 0.0), v_G=(0.0, 0.0, 0.0)) -> VehicleState:
    return VehicleState(
        t=0.0,
        p_G=np.asarray(p_G, float),
        v_G=np.asarray(v_G, float),
        euler=np.asarray(euler, float),
        omega_V=np.zeros(3),
        armed=True,
        landed=False,
        position_healthy=True,
        battery_fraction=1.0,
        mode=FlightMode.GUIDED,
    )


def _over(deck: BelievedDeck, x: float, y: float, z: float) -> np.ndarray:
    """A point given in a deck's R (m), in G."""
    return deck.t_R2G + deck.R_G2R.T @ np.array([x, y, z])


def test_a_pose_over_plane_b_is_judged_by_b_while_a_is_under_way():
    plan = sortie_plan()
    roof = RoofDecks.from_plan(plan)
    a, b = roof.decks
    # level vehicle over the middle of B, its discs 1 cm off B: B's clearance, A far away
    psi_b = plan.planes[1].psi
    euler = (psi_b, 0.0, 0.0)
    R = matrix_from_euler_zyx(*euler)
    mid = (b.length_m / 2, b.width_m / 2)
    # the origin's height above B at which B's disc clearance is 1 cm (bisection on the exact
    # clearance of B alone: the reference)
    lo, hi = 0.0, 2.0
    for _ in range(60):
        h = (lo + hi) / 2
        lo, hi = (h, hi) if b.disc_clearance(_over(b, *mid, -h), R) < 0.01 else (lo, h)
    p = _over(b, *mid, -hi)
    assert abs(b.disc_clearance(p, R) - 0.01) < 1e-6
    assert a.disc_clearance(p, R) > 0.5  # plane A (under way) sees nothing near
    # the nearest plane counts
    assert roof.disc_clearance(p, R) == min(a.disc_clearance(p, R), b.disc_clearance(p, R))
    # the monitors of the plane under way alone miss it; the roof's predict it
    assert detect_hazard(MissionState.TRANSFER, _est(p, euler), a, CLEAR_ONLY) is None
    fault = detect_hazard(MissionState.TRANSFER, _est(p, euler), roof, CLEAR_ONLY)
    assert fault is not None and fault.reason is Reason.PROP_CLEARANCE
    # ... and a point behind B (inside the house under B) is fenced though A's volume is not
    inside = _over(b, *mid, 0.3)
    assert not a.in_no_go(inside, 0.0, 0.5)
    fault = detect_hazard(MissionState.TRANSFER, _est(inside, euler), roof, FENCE_ONLY)
    assert fault is not None and fault.reason is Reason.GEOFENCE


def test_clearance_is_the_least_over_planes_and_the_fence_holds_the_house():
    plan = sortie_plan()
    roof = RoofDecks.from_plan(plan)
    a, b = roof.decks
    rng = np.random.default_rng(1401)
    lo = np.minimum(a.t_R2G, b.t_R2G) - 2.0
    hi = np.maximum(a.t_R2G, b.t_R2G) + 2.0
    ridge = _over(a, a.length_m, a.width_m / 2, 0.0)
    lo[2], hi[2] = ridge[2] - 2.0, ridge[2] + 3.0
    behind_both = in_front_of_both = 0
    for _ in range(400):
        p = rng.uniform(lo, hi)
        ang = rng.uniform([-math.pi, -0.4, -0.4], [math.pi, 0.4, 0.4])
        R = matrix_from_euler_zyx(*ang)
        assert roof.disc_clearance(p, R) == min(a.disc_clearance(p, R), b.disc_clearance(p, R))
        qa, qb = a.to_R(p), b.to_R(p)
        over_a = 0 <= qa[0] <= a.length_m and 0 <= qa[1] <= a.width_m
        over_b = 0 <= qb[0] <= b.length_m and 0 <= qb[1] <= b.width_m
        if qa[2] > 0 and qb[2] > 0 and (over_a or over_b):  # under the roof, in the house
            behind_both += 1
            assert roof.in_no_go(p, 0.0, 0.5)
        if qa[2] < 0 and qb[2] < 0:  # above both planes' surfaces: open air
            in_front_of_both += 1
            assert not roof.in_no_go(p, 0.0, 0.5)
        # the clearance monitor fires exactly when the least clearance is below the margin
        fault = detect_hazard(MissionState.HOLD, _est(p, ang), roof, CLEAR_ONLY)
        low = roof.disc_clearance(p, R) < CLEAR_ONLY.prop_clearance_margin_m
        assert (fault is not None and fault.reason is Reason.PROP_CLEARANCE) == low
    assert behind_both > 20 and in_front_of_both > 20


def test_the_other_plane_adds_no_alarm_along_the_nominal_sortie_plan():
    plan = sortie_plan()
    roof = RoofDecks.from_plan(plan)
    cfg = ExecutiveConfig()
    m = plan.mission
    ts = np.arange(plan.segments[1].t_start, plan.segments[-1].t_start, 0.05)
    smp = plan.sample(ts)
    other_min = np.inf  # the least clearance to the plane not under way
    for k in range(len(ts)):
        euler = (smp.yaw[k], m.vehicle.hover_pitch, m.vehicle.hover_roll)
        est = _est(smp.p[k], euler, smp.v[k])
        own = int(plan.segment_plane[int(smp.segment_index[k])])
        # what the plane under way alone decides (today's monitors; the planned approach at
        # full speed predicted 0.25 s ahead does come within the margin at some nails)
        alone = detect_hazard(MissionState.TRANSFER, est, roof.decks[own], cfg)
        both = detect_hazard(MissionState.TRANSFER, est, roof, cfg)
        assert (alone is None) == (both is None), ts[k]
        other = 1 - own
        R = matrix_from_euler_zyx(*euler)
        other_min = min(other_min, roof.decks[other].disc_clearance(smp.p[k], R))
    # not vacuous: the plan passes within a rotor span of the plane it is not on (the ridge)
    assert other_min < roof.span_m
