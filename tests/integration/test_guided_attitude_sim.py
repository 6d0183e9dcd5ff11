"""GUIDED attitude/thrust targets on the simulated autopilot, as ArduCopter's ModeGuided runs them.

References: ArduCopter 4.5 ModeGuided::angle_control_run with GUID_OPTIONS bit 3 (thrust as
thrust): the throttle is the given thrust through ``set_throttle_out`` with the angle boost
(``1 / (cos roll cos pitch)``), the position controller is not run (its integrators keep
their values), the attitude goes to the angle controller, and after GUID_TIMEOUT without a
new target the vehicle levels. A position target afterwards restarts the position loops from
the present throttle (``init_z_controller``: accel integrator = throttle - hover throttle).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from aeroroof.config.loader import load_mission
from aeroroof.interfaces import AttitudeTarget, Setpoint
from aeroroof.sim.backend import SimAutopilot
from aeroroof.sim.world import SimWorld


def _hovering(world: str = "ideal") -> tuple[SimWorld, SimAutopilot, Setpoint]:
    w = SimWorld(load_mission(world=world), seed=4, gains="set2")
    ap = SimAutopilot(w)
    assert ap.arm() and ap.takeoff(2.0)
    ap.wait_until(10.0)
    st = ap.state()
    hold = Setpoint(p_G=np.array(st.p_G), yaw=float(st.euler[0]))
    ap.send_setpoint(hold)
    ap.wait_until(12.0)
    return w, ap, hold


def test_thrust_target_is_the_throttle_with_the_angle_boost_and_integrators_freeze() -> None:
    w, ap, hold = _hovering()
    S = w._S
    hover = ap.hover_throttle()
    vxy_i, accz_i = np.array(S["vxy_i"]), float(S["accz_i"])
    att = AttitudeTarget(roll=0.0, pitch=math.radians(-6.0), yaw=hold.yaw, thrust=0.9 * hover)
    sp = Setpoint(p_G=hold.p_G, yaw=hold.yaw, attitude=att)
    t0 = ap.time_s()
    for k in range(1, 41):  # 0.4 s of a 100 Hz stream
        ap.send_setpoint(sp)
        ap.wait_until(t0 + 0.01 * k)
    assert int(S["att_mode"]) == 1
    # the position loops did not run: their integrators are where they were
    assert np.array_equal(np.array(S["vxy_i"]), vxy_i) and float(S["accz_i"]) == accz_i
    # throttle = thrust / cos(tilt) of the estimate (the boost), not what a z loop would give
    _, pitch, roll = ap.state().euler
    boost = 1.0 / (math.cos(roll) * math.cos(pitch))
    assert float(S["throttle"]) == pytest.approx(0.9 * hover * boost, rel=0.02)
    # the attitude follows the target through the angle controller
    assert float(pitch) == pytest.approx(math.radians(-6.0), abs=math.radians(1.0))
    # less thrust than hover: the vehicle sinks
    assert ap.state().v_G[2] > 0.05


def test_timeout_levels_and_a_position_target_restarts_the_loops() -> None:
    w, ap, hold = _hovering()
    S = w._S
    timeout = w.mission.sim.command.guid_timeout_s
    att = AttitudeTarget(
        roll=math.radians(5.0), pitch=0.0, yaw=hold.yaw, thrust=ap.hover_throttle()
    )
    ap.send_setpoint(Setpoint(p_G=hold.p_G, yaw=hold.yaw, attitude=att))
    t0 = ap.time_s()
    ap.wait_until(t0 + 0.5 * timeout)
    assert int(S["att_mode"]) == 1 and float(S["roll_cmd"]) == pytest.approx(math.radians(5.0))
    ap.wait_until(t0 + timeout + 1.0)
    assert int(S["att_mode"]) == 2  # timed out: level
    assert float(S["roll_cmd"]) == 0.0 and abs(ap.state().euler[2]) < math.radians(1.0)
    thr = float(S["att_thrust"])
    ap.send_setpoint(hold)
    ap.wait_until(ap.time_s() + 0.0025)  # one controller tick
    assert int(S["att_mode"]) == 0
    # init_z_controller seeded the accel integrator from that throttle (then one tick ran)
    assert float(S["accz_i"]) == pytest.approx(thr - float(S["thr_hover"]), abs=0.01)


def test_a_mode_change_ends_the_attitude_target() -> None:
    from aeroroof.interfaces import FlightMode

    w, ap, hold = _hovering()
    att = AttitudeTarget(roll=0.0, pitch=0.0, yaw=hold.yaw, thrust=0.5 * ap.hover_throttle())
    ap.send_setpoint(Setpoint(p_G=hold.p_G, yaw=hold.yaw, attitude=att))
    ap.wait_until(ap.time_s() + 0.1)
    assert ap.set_mode(FlightMode.BRAKE)
    ap.wait_until(ap.time_s() + 0.1)
    assert int(w._S["att_mode"]) == 0
