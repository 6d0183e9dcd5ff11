"""In-process flights with nail_interlock.lua (lupa) owning the relay, and the link faults.

Invariants, recorded every controller tick from the world's truth: the relay is never closed
unless armed in GUIDED, and never for longer than one script period (10 ms) plus a tick with
the switch released; no nail leaves while the ground cannot reach the vehicle (after the
script's 0.3 s enable timeout); a dead ground station makes the vehicle's GCS failsafe bring it
down (RTL/LAND within FS_GCS_TIMEOUT) and land disarmed.
"""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import pytest

import aeroroof.campaign
from aeroroof.config import load_mission
from aeroroof.config.models import MissionConfig
from aeroroof.executive.states import FireSource
from aeroroof.flight.execute import run_executive
from aeroroof.guidance.plan import plan_mission
from aeroroof.interfaces import FlightMode
from aeroroof.sim.backend import SimAutopilot, SimNailer
from aeroroof.sim.ground_link import GroundLinkAutopilot, LinkFaults
from aeroroof.sim.script_nailer import ScriptLinkNailer
from aeroroof.sim.world import SimWorld

SCRIPT_PERIOD_S = 0.010
EN_TMO_S = 0.3
SEED = 1


def _with_script(m: MissionConfig) -> MissionConfig:
    cmd = m.sim.command.model_copy(update={"vehicle_script": True})
    return m.model_copy(update={"sim": m.sim.model_copy(update={"command": cmd})})


def _fly(world_name: str, faults: LinkFaults | None, max_time_s: float | None = None):
    mission = _with_script(load_mission(None, 30.0, world_name))
    plan = plan_mission(mission)
    world = SimWorld(mission, seed=SEED, gains="set2")
    vehicle = SimAutopilot(world)
    link = GroundLinkAutopilot(vehicle, faults) if faults is not None else None
    physical = SimNailer(world, hold_s=mission.tool.fire_hold_s)
    nailer = ScriptLinkNailer(vehicle, physical, link, mission.tool.fire_hold_s)
    ticks: list[tuple[float, bool, bool, bool, FlightMode]] = []
    vehicle.tick_hooks.append(
        lambda t: ticks.append(
            (t, physical.relay_closed(), physical.switch_pressed(), world.armed, vehicle.mode)
        )
    )
    result = run_executive(plan, link or vehicle, nailer, None, max_time_s)
    return world, vehicle, link, nailer, ticks, result


def _check_relay_invariants(ticks: list[tuple[float, bool, bool, bool, FlightMode]]) -> int:
    released_since: float | None = None
    closed_ticks = 0
    for t, relay, switch, armed, mode in ticks:
        if relay:
            closed_ticks += 1
            assert armed and mode is FlightMode.GUIDED, (t, armed, mode)
        released_since = None if switch else (t if released_since is None else released_since)
        if relay and released_since is not None:
            assert t - released_since <= SCRIPT_PERIOD_S + 0.0026, t
    return closed_ticks


def test_script_owns_the_relay_in_a_simulated_flight() -> None:
    world, _, _, nailer, ticks, result = _fly("ideal", None)
    assert nailer.host.runtime.runs > 1000
    assert _check_relay_invariants(ticks) > 0
    shots = world.nailgun.nails
    assert len(shots) == 4 and all(h.in_contact for h in shots)
    assert len(result.nailer_fires) == 4  # the script's count matches the tool's fires
    # Each fire the interlock counted is confirmed by the script's report (the nailer says it
    # reports fires only once its first report arrived: asked at each fire, not at the start).
    assert len(result.fire_confirmed) == 4 and all(result.fire_confirmed.values())
    # A confirming nailer (issue 12 item 2): each placed nail is the script's NAILFIRE, labelled
    # with the nail number the executive's ENABLE carried, not the ground's own count.
    assert [f.source for f in result.fires] == [FireSource.NAILER_REPORT] * 4
    assert [f.nail for f in result.fires] == [1, 2, 3, 4]
    assert [e.nail for e in result.nailer_fires] == [1, 2, 3, 4]


def test_no_shot_while_the_link_is_out() -> None:
    t0, t1 = 30.0, 33.0
    world, _, link, _, ticks, _ = _fly("lab", LinkFaults(outages=((t0, t1),)), 45.0)
    _check_relay_invariants(ticks)
    assert link is not None and link.failsafe_t is None  # 3 s < FS_GCS_TIMEOUT
    assert not any(t0 + EN_TMO_S <= h.t < t1 for h in world.nailgun.nails)
    assert not any(relay for t, relay, *_ in ticks if t0 + EN_TMO_S + SCRIPT_PERIOD_S <= t < t1)


@pytest.mark.slow  # the vehicle flies home and lands on its own (about 40 s of wall time)
def test_killed_ground_gcs_failsafe_lands() -> None:
    t_kill = 31.0
    faults = LinkFaults(ground_killed_at_s=t_kill, fs_gcs_timeout_s=5.0)
    world, vehicle, link, _, ticks, _ = _fly("lab", faults)
    _check_relay_invariants(ticks)
    assert link is not None and link.failsafe_t is not None
    assert link.failsafe_t == pytest.approx(t_kill + 5.0, abs=0.01)  # last beat + FS_GCS_TIMEOUT
    assert not any(relay for t, relay, *_ in ticks if t >= t_kill + EN_TMO_S + SCRIPT_PERIOD_S)
    assert not world.armed and world.landed
    assert vehicle.mode in (FlightMode.RTL, FlightMode.LAND)


RELIABILITY_MISSION = Path(aeroroof.campaign.__file__).parent / "data" / "reliability-mission.yaml"
PRESS_TMO_S = 1.0


@pytest.mark.slow  # the vehicle flies home on its own after the kill (about 25 s of wall time)
@pytest.mark.parametrize("slope", [10.0, 30.0])
def test_ground_killed_in_the_press_lands_on_the_ground_not_on_the_roof(slope: float) -> None:
    """The ground dies the moment the tip touches the deck: its last target lies in the deck.
    Whatever the script and the GCS failsafe do, the vehicle must end landed and disarmed on
    the ground (not on the roof, not fallen), with no strike and no crash; the press watchdog
    (NAIL_PRESS_TMO without a ground message) takes it out of GUIDED before the GCS failsafe
    would."""
    mission = _with_script(load_mission(RELIABILITY_MISSION, slope, "lab"))
    plan = plan_mission(mission)
    world = SimWorld(mission, seed=SEED, gains="set2")
    vehicle = SimAutopilot(world)
    link = GroundLinkAutopilot(vehicle, LinkFaults(fs_gcs_timeout_s=5.0))
    physical = SimNailer(world, hold_s=mission.tool.fire_hold_s)
    nailer = ScriptLinkNailer(vehicle, physical, link, mission.tool.fire_hold_s)
    killed: list[float] = []
    modes: list[tuple[float, FlightMode]] = []

    def kill_at_first_press(t: float) -> None:
        modes.append((t, vehicle.mode))
        if not killed and world.armed and physical.switch_pressed():
            killed.append(t)
            link.faults = replace(link.faults, ground_killed_at_s=t)

    vehicle.tick_hooks.append(kill_at_first_press)
    run_executive(plan, link, nailer, None, 60.0)
    assert killed, "the tip never touched the deck"
    t_kill = killed[0]
    left_guided = next(t for t, m in modes if t > t_kill and m is not FlightMode.GUIDED)
    # the press watchdog, not the GCS failsafe (FS_GCS_TIMEOUT 5 s after the last beat), took
    # the vehicle out of GUIDED
    assert t_kill + PRESS_TMO_S <= left_guided < t_kill + 5.0
    assert link.failsafe_t is None or link.failsafe_t > left_guided
    assert world.crash is None
    assert not world.readout.prop_strike
    assert not world.armed and world.landed
    # standing on its gear on the ground (its origin landed_height_m above it), not on the roof
    ground_z = float(mission.guidance.takeoff_G_m[2]) - mission.vehicle.landed_height_m
    assert abs(float(world.readout.true_state().p_G[2]) - ground_z) < 0.05
