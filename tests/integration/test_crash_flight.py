"""Crashes end the flight: the executive over the simulator stops in CRASHED, motors off.

The invariant is checked over several set-ups: the vehicle is put against the ground or the
deck (a disc just inside it) while the executive is in different states of the mission, and
the run must end at once in CRASHED with the motors stopped, the relay open and the contact
recorded. Then the flight of issue 10 (``--gains set1 --slope 30 --seed 0``), whose tip slid
off the eave and whose propellers went through the deck, must now end crashed.
"""

from __future__ import annotations

import math

import mujoco
import numpy as np
import pytest

from aeroroof.config.loader import load_mission, mission_from_dict
from aeroroof.executive.config import ExecutiveConfig
from aeroroof.executive.executive import NailingExecutive
from aeroroof.executive.states import TERMINAL_STATES, ExitReason, MissionState, Reason
from aeroroof.flight.events import run_events
from aeroroof.flight.record import summary_of
from aeroroof.flight.simulated import simulate_mission
from aeroroof.geometry.rotations import quat_from_euler_zyx
from aeroroof.guidance.plan import plan_mission
from aeroroof.sim.backend import SimAutopilot, SimNailer
from aeroroof.sim.frames import mj_from_ned, mj_quat_from_ned
from aeroroof.sim.rotor_geoms import DISC_HALF_HEIGHT_M
from aeroroof.sim.world import SimWorld

S = MissionState
DEPTH_M = 0.005
"""How far the placed disc reaches into the obstacle (m)."""
WORLD_GEOMS = {"ground", "deck", "hinge", "sawhorse0", "sawhorse1"}


def _crash_mission(slope_deg: float = 30.0):
    d = load_mission(slope_deg=slope_deg, world="ideal").model_dump(mode="json")
    d["sim"]["crash"] = {"collide_rotors": True, "end_flight": True}
    return mission_from_dict(d, world="ideal")


def _place(world: SimWorld, p_G: np.ndarray, yaw: float, roll: float = 0.0) -> None:
    world.data.qpos[:3] = mj_from_ned(p_G)
    world.data.qpos[3:7] = mj_quat_from_ned(quat_from_euler_zyx(yaw, 0.0, roll))
    world.data.qvel[:] = 0.0
    mujoco.mj_forward(world.model, world.data)


def _against_ground(world: SimWorld) -> None:
    """Rolled 30 deg where it is, the lowest disc DEPTH_M into the ground."""
    m = world.mission
    tilt = math.radians(m.sim.airframe.thrust_axis_tilt_deg)
    roll = math.radians(30.0)
    R, r = m.vehicle.arm_radius_m, m.vehicle.prop_radius_m
    # lowest disc point below the origin: the hubs at 67.5 and 112.5 deg drop R sin(67.5)
    # sin(roll); a disc whose normal has vertical component c = cos(tilt) cos(roll) reaches
    # r sqrt(1 - c^2) lower with its rim and h c with its bottom face
    c = math.cos(tilt) * math.cos(roll)
    drop = R * math.sin(math.radians(67.5)) * math.sin(roll)
    drop += r * math.sqrt(1.0 - c * c) + DISC_HALF_HEIGHT_M * c
    p = world.readout.true_state().p_G.copy()
    p[2] = m.guidance.takeoff_G_m[2] - drop + DEPTH_M
    _place(world, p, m.roof.psi, roll=roll)


def _against_deck(world: SimWorld) -> None:
    """Level, rotor 1 pointing across the deck's side edge, its rim DEPTH_M into the top."""
    m = world.mission
    roof = m.roof
    yaw = roof.psi + math.pi / 2 - math.radians(22.5)
    # rotor plane above the top face by the half height, less the depth; the hub 0.1 m out
    z_R = -DISC_HALF_HEIGHT_M + DEPTH_M
    centre_R = np.array([roof.deck_length_m / 2, -0.1 - m.vehicle.arm_radius_m, z_R])
    _place(world, roof.T_R2G() @ centre_R, yaw)


def _feet_and_tip_off(world: SimWorld) -> None:
    """Retracted gear and the tool out of the contact set: a placed pose must not fling them."""
    m = world.model
    for name in ("foot0", "foot1", "foot2", "foot3", "tip"):
        m.geom_conaffinity[mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_GEOM, name)] = 0


@pytest.mark.parametrize(
    ("when", "obstacle", "place"),
    [
        (S.TAKEOFF, "ground", _against_ground),
        (S.HOLD, "ground", _against_ground),
        (S.TRANSFER, "deck", _against_deck),
        (S.APPROACH, "deck", _against_deck),
        (S.APPROACH, "ground", _against_ground),
    ],
)
def test_a_disc_touching_anything_ends_the_run_crashed(when, obstacle, place) -> None:
    mission = _crash_mission()
    plan = plan_mission(mission)
    world = SimWorld(mission, seed=3, gains="set2")
    ap, nailer = SimAutopilot(world), SimNailer(world)
    ex = NailingExecutive(plan, ap, nailer, ExecutiveConfig())
    dt = ex.config.dt
    t0, k, placed_at = ap.time_s(), 0, None
    while ex.tick() not in TERMINAL_STATES and ap.time_s() < t0 + 200.0:
        if placed_at is None and ex.state is when and world.t > 1.0:
            _feet_and_tip_off(world)
            place(world)
            placed_at = world.t
        k += 1
        ap.wait_until(t0 + k * dt)
    assert placed_at is not None, f"never reached {when}"
    r = ex.result()
    # the run ends on the first executive tick after the contact, in CRASHED
    assert r.final_state is S.CRASHED and r.exit_reason is ExitReason.CRASHED
    assert r.transitions[-1].reason is Reason.CRASHED
    assert r.transitions[-1].from_state is when
    assert r.t_end - placed_at <= dt + 1e-9
    c = world.crash
    assert c is not None and c.other == obstacle and c.part.startswith("disc")
    assert placed_at < c.t <= r.t_end + 1e-9
    # motors stopped, relay open, and they stay so: no re-arm, zero thrust from here on
    assert not world.armed and not ap.state().armed and ap.state().crashed
    assert not nailer.relay_closed()
    assert world.arm() is False and world.arming_failure() == "crashed"
    for _ in range(5):
        world.step()
        assert np.all(world.data.ctrl == 0.0)
    assert r.fires == ()


def test_issue_flight_set1_30deg_seed0_now_crashes() -> None:
    """The flight issue 10 names: set1 at 30 deg, seed 0; before, aborted_landed with a -24 cm
    propeller clearance. With collisions on, a disc meets the deck and the run ends there.

    Flown with issue 12's strike-preventing monitors off (they prevent this strike: see
    :func:`test_issue_flight_set1_30deg_seed0_prevented_by_the_monitors`)."""
    off = ExecutiveConfig(prop_clearance_margin_m=None, geofence=False, approach_slip_limit_m=None)
    run = simulate_mission(_crash_mission(30.0), seed=0, gains="set1", exec_config=off)
    s = summary_of(run)
    assert s["exit_reason"] == "crashed" and s["final_state"] == "crashed"
    crash = s["crash"]
    assert crash is not None
    assert crash["part"].startswith(("disc", "arm")) and crash["other"] in WORLD_GEOMS
    assert not s["armed"] and not s["landed"] and s["nails_deployed"] == 0
    assert s["safety_violations"] >= 1
    # the flight stops at the contact: nothing below the deck afterwards
    assert run.result.t_end - crash["t"] <= ExecutiveConfig().dt + 1e-9
    assert float(np.min(run.telemetry["prop_clearance"])) > -0.05
    rows = run_events(run.result, (), run.sim.crash if run.sim else None)
    kinds = [e["kind"] for e in rows]
    assert "crash" in kinds and kinds[-1] == "transition"
    assert rows[-1]["to_state"] == "crashed"


def test_issue_flight_set1_30deg_seed0_prevented_by_the_monitors() -> None:
    """The same flight with the default monitors (issue 12): no disc meets the deck, the
    vehicle lands, and the abort says it was a predicted strike, a geofence entry or the tip
    sliding on the deck in the approach (set1 slides before its switch closes here)."""
    run = simulate_mission(_crash_mission(30.0), seed=0, gains="set1")
    s = summary_of(run)
    assert s["crash"] is None and s["exit_reason"] != "crashed"
    assert float(np.min(run.telemetry["prop_clearance"])) > 0.0
    reasons = {tr.reason.value for tr in run.result.transitions}
    assert reasons & {"prop_clearance", "geofence", "approach_slip"}
