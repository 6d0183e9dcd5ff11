"""Faults injected in the MuJoCo simulator that the executive tests cover only on a double.

No contact (the deck is lower than the plan believes), tip slip (a slippery shingle at 45 deg),
excessive tilt (a tilt limit below the transfer manoeuvres) and a gust beyond the limits: each
ends in its documented outcome, the relay is never closed outside a nailing window, no nail
fires outside one, and the vehicle ends on the ground, disarmed.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import pytest

from aeroroof.config.loader import load_mission, mission_from_dict
from aeroroof.config.models import MissionConfig
from aeroroof.executive.config import ExecutiveConfig
from aeroroof.executive.executive import NailingExecutive
from aeroroof.executive.record import ExecutiveResult
from aeroroof.executive.states import TERMINAL_STATES, ExitReason, MissionState, Reason
from aeroroof.guidance.plan import MissionPlan, plan_mission
from aeroroof.sim.backend import SimAutopilot, SimNailer
from aeroroof.sim.world import SimWorld
from support.scenarios import ACCEPTANCE_SEEDS

pytestmark = pytest.mark.slow
S = MissionState
#: Not seed 7: set2's 45 deg retune was rejected on these scenarios at seed 7 (set2.yaml).
SEED = ACCEPTANCE_SEEDS[0]
MAX_TIME_S = 300.0
DECK_DROP_M = 0.35
"""The real deck is this much lower than planned: 0.30 m along the 30 deg normal > d_b."""
SLIPPERY_MU = 0.15
GUST_G_M_S = (0.0, 12.0, 0.0)
GUST_AT_S, GUST_FOR_S = 40.0, 3.0
TOL = 1e-9


def fly(
    plan_mission_cfg: MissionConfig,
    world_mission: MissionConfig,
    cfg: ExecutiveConfig | None = None,
    hook: Callable[[SimWorld, float], None] | None = None,
) -> tuple[MissionPlan, SimWorld, ExecutiveResult]:
    plan = plan_mission(plan_mission_cfg)
    world = SimWorld(world_mission, seed=SEED, gains="set2")
    ap, nailer = SimAutopilot(world), SimNailer(world)
    ex = NailingExecutive(plan, ap, nailer, cfg or ExecutiveConfig())
    t0, k = ap.time_s(), 0
    while ex.tick() not in TERMINAL_STATES and ap.time_s() < t0 + MAX_TIME_S:
        if hook is not None:
            hook(world, ap.time_s())
        k += 1
        ap.wait_until(t0 + k * ex.config.dt)
    nailer.set_relay(False)
    return plan, world, ex.result()


def check_safe(plan: MissionPlan, world: SimWorld, r: ExecutiveResult) -> None:
    c = r.telemetry_columns()
    relay = c["relay"]
    assert set(c["state"][relay]) <= {S.APPROACH.value, S.CONTACT.value}
    assert np.all(c["switch"][relay]) and np.all(c["est_healthy"][relay])
    for k in np.flatnonzero(relay):
        w = plan.windows[int(c["nail"][k]) - 1]
        assert w.t_open - TOL <= c["plan_t"][k] <= w.t_close + TOL
    # every physical fire happened with the relay closed by the executive
    assert len(world.nailgun.nails) == len(r.fires)
    assert len(set(r.nails_fired)) == len(r.nails_fired)
    assert r.landed and not r.armed
    truth = world.readout.true_state()
    assert truth.landed and not truth.armed


def test_no_contact_retracts_retries_once_then_skips() -> None:
    """The deck is 0.30 m further along the normal than believed: no press by the window close.

    The approach aims d_b = 0.24 m past the believed surface, so after a miss the rotors are
    where the believed deck is: the strike monitors (issue 12) may end the flight there rather
    than retry. Either way: the miss is detected, each nail is tried at most twice
    (on_no_contact: retry), nothing fires, the relay never closes, and the vehicle lands.
    """
    believed = load_mission(slope_deg=30.0, world="ideal")
    d = believed.model_dump(mode="json")
    d["roof"]["corner_G_m"][2] += DECK_DROP_M
    plan, world, r = fly(believed, mission_from_dict(d))
    assert Reason.NO_CONTACT in r.reasons()
    assert set(r.attempts) == {1, 2, 3, 4} and max(r.attempts.values()) <= 2
    assert r.nails_fired == () and world.nailgun.nails == []
    assert r.exit_reason in (ExitReason.COMPLETED_WITH_SKIPS, ExitReason.ABORTED_LANDED)
    if r.exit_reason is ExitReason.ABORTED_LANDED:
        assert {Reason.GEOFENCE, Reason.PROP_CLEARANCE} & set(r.reasons())
    else:
        assert r.attempts == {1: 2, 2: 2, 3: 2, 4: 2} and r.skipped == (1, 2, 3, 4)
    check_safe(plan, world, r)


def test_no_contact_skip_policy_does_not_retry() -> None:
    believed = load_mission(slope_deg=30.0, world="ideal")
    d = believed.model_dump(mode="json")
    d["roof"]["corner_G_m"][2] += DECK_DROP_M
    plan, world, r = fly(believed, mission_from_dict(d), ExecutiveConfig(on_no_contact="skip"))
    assert max(r.attempts.values()) <= 1 and r.attempts[1] == 1
    assert Reason.NO_CONTACT in r.reasons() and r.nails_fired == ()
    check_safe(plan, world, r)


def test_tip_slip_opens_the_relay_and_retracts() -> None:
    d = load_mission(slope_deg=45.0, world="ideal").model_dump(mode="json")
    d["sim"]["contact"]["friction_mu"] = SLIPPERY_MU
    m = mission_from_dict(d)
    plan, world, r = fly(m, m)
    # The tip slides before its switch closes (approach slip) or while pressed (tip slip).
    slips = {Reason.TIP_SLIP, Reason.APPROACH_SLIP}
    assert slips & set(r.reasons())
    c = r.telemetry_columns()
    # after each slip transition the relay is open at the next tick
    for tr in r.transitions:
        if tr.reason in slips:
            k = int(np.searchsorted(c["t"], tr.t + TOL))
            assert not c["relay"][min(k, len(c["relay"]) - 1)]
    assert world.nailgun.nails == []  # nothing fired while sliding
    check_safe(plan, world, r)


def test_excessive_tilt_stops_nailing_and_lands() -> None:
    m = load_mission(slope_deg=30.0, world="ideal")
    plan, world, r = fly(m, m, ExecutiveConfig(max_tilt_deg=3.0))
    assert r.abort_reason is Reason.EXCESSIVE_TILT
    assert r.final_state is S.ABORTED and r.exit_reason is ExitReason.ABORTED_LANDED
    assert r.nails_fired == ()
    check_safe(plan, world, r)


def test_gust_beyond_limits_holds_then_continues() -> None:
    m = load_mission(slope_deg=30.0, world="ideal")
    done: list[bool] = []

    def gust(world: SimWorld, t: float) -> None:
        if not done and t >= GUST_AT_S:
            world.faults.inject_gust(world.t, GUST_FOR_S, np.array(GUST_G_M_S))
            done.append(True)

    plan, world, r = fly(m, m, hook=gust)
    assert Reason.GUST in r.reasons() and Reason.CALM in r.reasons()
    states = r.states_visited()
    assert S.ABORT_HOLD in states
    assert r.final_state is S.DONE and r.nails_fired == (1, 2, 3, 4)
    check_safe(plan, world, r)
