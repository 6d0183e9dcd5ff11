"""In-process flights with nail_interlock.lua (lupa) owning the relay, and the link faults.

Invariants, recorded every controller tick from the world's truth: the relay is never closed
unless armed in GUIDED, and never for longer than one script period (10 ms) plus a tick with
the switch released; no nail leaves while the ground cannot reach the vehicle (after the
script's 0.3 s enable timeout); a dead ground station makes the vehicle's GCS failsafe bring it
down (RTL/LAND within FS_GCS_TIMEOUT) and land disarmed.
"""

from __future__ import annotations

import pytest

from aeroroof.config import load_mission
from aeroroof.config.models import MissionConfig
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
