"""The simulated vehicle's RTL against ArduCopter's (mode_rtl.cpp): climb, return, loiter, land.

ArduCopter's RTL (``sim.rtl.enabled``): from where it starts it climbs straight up to the
return altitude (RTL_ALT above home, the position where it armed, here with no cone), flies
straight to above home at that altitude, hovers RTL_LOIT_TIME, then lands at home and
disarms. Flown in the ideal world (exact physics) from a point 2 m off home and 1 m up.
"""

from __future__ import annotations

import numpy as np
import pytest

from aeroroof.config import load_mission
from aeroroof.config.sim_rtl import RtlConfig
from aeroroof.interfaces import FlightMode, Setpoint
from aeroroof.sim import SimAutopilot, SimWorld

RTL_ALT_M = 2.5
LOIT_S = 2.0
DT_S = 0.05


def _rtl_track(start_G: np.ndarray, cfg: RtlConfig) -> tuple[SimWorld, np.ndarray, np.ndarray]:
    m = load_mission(world="ideal")
    m = m.model_copy(update={"sim": m.sim.model_copy(update={"rtl": cfg})})
    w = SimWorld(m, seed=0)
    ap = SimAutopilot(w)
    assert ap.arm()
    home = w.readout.true_state().p_G.copy()  # where it armed, on its gear
    assert ap.takeoff(1.0)
    ap.wait_until(ap.time_s() + 4.0)
    ap.send_setpoint(Setpoint(p_G=start_G, yaw=0.0))
    ap.wait_until(ap.time_s() + 8.0)
    assert ap.set_mode(FlightMode.RTL)
    ts, ps = [], []
    t0 = ap.time_s()
    while ap.time_s() < t0 + 40.0 and w.armed:
        ap.wait_until(ap.time_s() + DT_S)
        ts.append(ap.time_s() - t0)
        ps.append(w.readout.true_state().p_G.copy())
    return w, np.asarray(ts), np.asarray(ps) - home


def test_rtl_climbs_first_then_returns_loiters_and_lands_at_home() -> None:
    cfg = RtlConfig(enabled=True, rtl_alt_m=RTL_ALT_M, rtl_cone_slope=0.0, rtl_loit_time_s=LOIT_S)
    w, t, d = _rtl_track(np.array([2.0, 1.0, -1.7]), cfg)  # 1 m above home, 2.24 m away
    alt = -d[:, 2]
    horiz = np.linalg.norm(d[:, :2], axis=1)
    start = horiz[0]
    # 1. climb first: until RTL_ALT is (nearly) reached, the vehicle does not head home
    below = alt < RTL_ALT_M - 0.1
    first_up = int(np.argmax(~below))
    assert first_up > 0 and np.all(np.abs(horiz[:first_up] - start) < 0.05)
    # 2. the return is flown at RTL_ALT (overshoot of the position loop aside)
    assert alt.max() == pytest.approx(RTL_ALT_M, abs=0.15)  # as test_sim_backend: climb overshoot
    going = (horiz < start - 0.1) & (horiz > 0.1)
    assert going.any() and np.all(alt[going] > RTL_ALT_M - 0.15)
    # 3. it hovers above home about RTL_LOIT_TIME before it descends
    k_above = int(np.argmax(horiz < 0.05))
    t_above = t[k_above]
    t_down = t[int(np.argmax((alt < alt[k_above] - 0.05) & (t > t_above)))]
    assert LOIT_S - 0.3 <= t_down - t_above <= LOIT_S + 1.0
    # 4. it lands at home and disarms (LAND's land detector)
    st = w.readout.true_state()
    assert not st.armed and st.landed and horiz[-1] < 0.1 and abs(d[-1, 2]) < 0.03


def test_ideal_world_keeps_the_simplified_rtl() -> None:
    """Off (the model default), RTL climbs only to the hold altitude: the ideal world's."""
    m = load_mission(world="ideal")
    assert not m.sim.rtl.enabled
    for world in ("lab", "outdoor"):
        r = load_mission(world=world).sim.rtl
        assert r.enabled and r.rtl_alt_m >= 2.0 and r.fs_gcs_timeout_s == 2.0
