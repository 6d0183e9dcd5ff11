"""Each reliability fault's injection is observable in the simulator's truth, and a short run
of the bundled reliability campaign keeps the safety invariants."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from aeroroof.campaign.reliability import incident_lines, totals
from aeroroof.campaign.runner import run_campaign
from aeroroof.campaign.spec import builtin_campaign, builtin_mission_path
from aeroroof.config import load_mission
from aeroroof.flight.faults import Fault, FaultKind
from aeroroof.sim.fault_schedule import inject_faults, mocap_frame_period_s
from aeroroof.sim.nailer import switch_seen
from aeroroof.sim.world import SimWorld

SEED = 4


def _hover(world: SimWorld, seconds: float) -> None:
    sp = np.zeros(10)
    sp[:3] = world.readout.p_est_G + np.array([0.0, 0.0, -0.3])  # 30 cm up
    sp[9] = world.readout.yaw0
    for _ in range(round(seconds * world.ctrl_hz)):
        world.step_array(sp)


def test_a_lost_motor_makes_no_thrust_while_the_others_carry_the_vehicle() -> None:
    world = SimWorld(load_mission(world="lab"), seed=SEED)
    assert world.arm()
    _hover(world, 1.0)
    before = world.readout.rotor_thrust_N
    assert np.all(before > 5.0)  # all eight lifting (9.2 kg / 8 = 11 N each)
    world.faults.lose_motor(3)
    _hover(world, 0.5)
    after = world.readout.rotor_thrust_N
    assert after[2] == 0.0
    assert np.all(np.delete(after, 2) > 5.0)
    with pytest.raises(ValueError, match=r"sim\.rotors\.model: motor"):
        SimWorld(load_mission(world="ideal"), seed=SEED).faults.lose_motor(1)


def test_a_welded_relay_stays_closed_whatever_is_commanded() -> None:
    world = SimWorld(load_mission(world="ideal"), seed=SEED)
    world.nailgun.set_relay(False)
    assert not world.nailgun.relay_closed
    world.faults.stick_relay_closed()
    for cmd in (False, True, False):
        world.nailgun.set_relay(cmd, 1)
        world.step_array(np.r_[world.readout.p_est_G, np.zeros(6), world.readout.yaw0])
        assert world.nailgun.relay_closed


@pytest.mark.parametrize("misfire", [False, True])
def test_a_misfire_cycles_the_gun_on_relay_and_press_without_a_nail(misfire: bool) -> None:
    world = SimWorld(load_mission(world="ideal"), seed=SEED)
    world.nailgun.set_fire_hold(0.05)
    world.faults.inject_switch_stuck(True)  # pressed
    if misfire:
        world.faults.force_misfires()
    world.nailgun.set_relay(True, 1)
    sp = np.r_[world.readout.p_est_G, np.zeros(6), world.readout.yaw0]
    for _ in range(round(0.2 * world.ctrl_hz)):
        world.step_array(sp)
    assert len(world.nailgun.fire_times) == 1  # relay + press for the hold: one fire
    assert len(world.nailgun.nails) == 1
    assert world.nailgun.nails[0].misfire is misfire


def test_a_bouncing_switch_chatters_for_the_injected_time() -> None:
    world = SimWorld(load_mission(world="lab"), seed=SEED)
    P, S = world._core.params[0], world._core.state[0]
    rearm = float(P["rearm_s"])
    world.faults.bounce_switch(0.03, np.random.default_rng(1))
    assert float(P["bounce_s"]) == 0.03 and float(P["rearm_s"]) == rearm
    # a press at t0 = 1 s read with the row the next transition draws
    S["sw_phys"], S["sw_t0"], S["sw_row"] = 1, 1.0, 1
    row = np.array(S["nl_bounce"][1])
    n = int(row[0])
    offs = row[1 : 1 + n]
    assert n >= 2 and n % 2 == 0 and np.all((offs > 0.0) & (offs < 0.03))
    # just after the j-th toggle the contact reads open after an odd count, pressed after even
    for j, off in enumerate(offs):
        if j + 1 < n and offs[j + 1] - off < 2e-6:
            continue  # the next toggle follows at once
        assert switch_seen(P, S, 1.0 + off + 1e-6) == (1 if (j + 1) % 2 == 0 else 0)
    assert switch_seen(P, S, 1.03) == 1  # settled pressed after the bounce time
    assert offs.max() > rearm  # the chatter outlasts the trigger's debounce


def test_mocap_bursts_become_loss_windows_inside_the_burst() -> None:
    world = SimWorld(load_mission(world="lab"), seed=SEED)
    period = mocap_frame_period_s(world)
    faults = [
        Fault(FaultKind.MOCAP_DROPOUT, t_s=2.0, duration_s=1.0, value=0.5),
        Fault(FaultKind.MOCAP_JITTER, t_s=5.0, duration_s=0.5, value=0.02),
        Fault(FaultKind.MOTOR_LOST, t_s=3.0, motor=2),
    ]
    timed = inject_faults(world, faults)
    w = world.faults.losses
    drop = w[w[:, 0] < 4.0]
    jit = w[w[:, 0] >= 4.0]
    assert np.all((drop[:, 0] >= 2.0) & (drop[:, 1] <= 3.0 + 1e-9))
    assert 0.3 < np.sum(drop[:, 1] - drop[:, 0]) < 0.7  # about half the burst lost
    assert len(jit) == round(0.5 / period)
    assert np.all(jit[:, 1] - jit[:, 0] <= 0.02)
    assert [a.t_s for a in timed] == [3.0]  # the motor is lost at its time, not before


def test_the_reliability_campaign_keeps_its_invariants(tmp_path: Path) -> None:
    spec = builtin_campaign("reliability").model_copy(update={"flights": 8})
    recs = run_campaign(spec, tmp_path / "c", builtin_mission_path(spec), workers=1)
    t = totals(recs)
    assert t["flights"] == 8
    assert t["unsafe_fires"] == 0
    assert t["air_shots"] == 0
    for line in incident_lines(recs):  # every crash is explained by a cause line
        assert "crashed" not in line or " hit " in line
    kinds = {r["flight"]["fault_kind"] for r in recs.values()}
    assert len(kinds) >= 4  # the axis varies the fault between flights


def test_link_faults_come_from_the_link_loss_and_ground_killed_faults() -> None:
    from aeroroof.sim.fault_schedule import link_faults_of

    assert link_faults_of([Fault(FaultKind.MISFIRE, t_s=1.0)]) is None
    lf = link_faults_of(
        [
            Fault(FaultKind.LINK_LOSS, t_s=3.0, duration_s=2.0),
            Fault(FaultKind.GROUND_KILLED, t_s=9.0),
            Fault(FaultKind.LINK_LOSS, t_s=6.0, duration_s=0.5),
        ]
    )
    assert lf is not None
    assert lf.outages == ((3.0, 5.0), (6.0, 6.5)) and lf.ground_killed_at_s == 9.0
    assert lf.up(2.9) and not lf.up(3.0) and not lf.up(4.99) and lf.up(5.0)
    assert lf.up(8.9) and not lf.up(9.0) and not lf.up(100.0)
