"""The GNSS-grade estimate of ``--localisation vision`` against closed forms."""

from __future__ import annotations

import numpy as np
import pytest

from aeroroof.config.sim_localisation import GnssConfig, LocalisationConfig, LocalisationMode
from aeroroof.interfaces import FlightMode, Setpoint, VehicleState
from aeroroof.sim.gnss import GnssAutopilot, GnssError


def test_default_is_mocap_without_camera_or_gnss() -> None:
    loc = LocalisationConfig()
    assert loc.mode is LocalisationMode.MOCAP
    assert not loc.uses_camera and not loc.uses_gnss


def test_stationary_spread_is_the_closed_form() -> None:
    # b' = -a b + r, r Gauss-Markov (sigma, rate c): var b = sigma^2 / (a (a + c))
    cfg = GnssConfig()
    a, c = 1 / cfg.bias_time_constant_s, 1 / cfg.rate_time_constant_s
    expect = cfg.rate_std_m_s / np.sqrt(a * (a + c))
    b = np.array([GnssError(cfg, s, 0.0).b for s in range(4000)])
    assert b[:, 0].std() == pytest.approx(expect, rel=0.05)
    assert b[:, 1].std() == pytest.approx(expect, rel=0.05)
    assert b[:, 2].std() == pytest.approx(cfg.vertical_factor * expect, rel=0.05)
    assert 0.1 < expect < 0.5  # tens of cm, inside EK3_POSNE_M_NSE 0.5 m


def test_short_term_drift_is_the_rate_times_time() -> None:
    # over dt << both time constants the error moves by b' dt, and b' = r - a b has the
    # stationary variance sigma^2 (1 + a / (a + c) - 2 a / (a + c)) = sigma^2 c / (a + c)
    cfg = GnssConfig()
    a, c = 1 / cfg.bias_time_constant_s, 1 / cfg.rate_time_constant_s
    d = []
    for s in range(1500):
        e = GnssError(cfg, s, 0.0)
        b0 = e.b.copy()
        for k in range(1, 51):
            e.advance(0.02 * k)
        d.append((e.b - b0)[0])
    assert np.std(d) == pytest.approx(cfg.rate_std_m_s * np.sqrt(c / (a + c)) * 1.0, rel=0.08)


class _Inner:
    def __init__(self) -> None:
        self.t = 0.0
        self.sent: list[Setpoint] = []

    def time_s(self) -> float:
        return self.t

    def wait_until(self, t_s: float) -> None:
        self.t = t_s

    def state(self) -> VehicleState:
        z = np.zeros(3)
        return VehicleState(self.t, np.array([1.0, 2.0, -3.0]), z, z, z, True, False, True, 1.0,
                            FlightMode.GUIDED)  # fmt: skip

    def send_setpoint(self, sp: Setpoint) -> None:
        self.sent.append(sp)


def test_the_estimate_and_the_target_move_together() -> None:
    inner = _Inner()
    ap = GnssAutopilot(inner, GnssConfig(), seed=5)
    assert np.allclose(ap.state().p_G, [1.0, 2.0, -3.0])  # the origin is set at the start
    ap.wait_until(30.0)
    off = ap.offset_G
    assert np.linalg.norm(off) > 1e-3
    assert np.allclose(ap.state().p_G, np.array([1.0, 2.0, -3.0]) + off)
    ap.send_setpoint(Setpoint(np.array([4.0, 5.0, -6.0])))
    # the controller flies to target - offset: where the vehicle ends up believing it is at
    assert np.allclose(inner.sent[-1].p_G + off, [4.0, 5.0, -6.0])
