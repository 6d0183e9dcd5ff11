"""A GNSS-grade position estimate: the autopilot's EKF on a roof without a mocap lab.

:class:`GnssError` is the slowly drifting error of :class:`~aeroroof.config.sim_localisation.
GnssConfig` (per axis of G: ``b' = -b / tau_b + r``, ``r`` first-order Gauss-Markov), drawn
from its own generator ``default_rng([seed, GNSS_RNG_TAG])``, starting from its stationary
spread (solved from the continuous Lyapunov equation of the pair ``(b, r)``).

:class:`GnssAutopilot` wraps the simulated autopilot (:class:`~aeroroof.sim.backend.
SimAutopilot`): what it reports is its estimate plus ``b`` (and velocity plus ``b'``), and
the position target it is sent is moved by ``-b`` (velocity by ``-b'``) before the
controller gets it. For an error that changes slowly against the position loop (tens of
seconds against about one) this is the closed loop of an EKF whose position is off by
``b``: the vehicle flies ``b`` away from where it believes it is, and believes the target
reached. The world's truth and its noise block are untouched. Not modelled: the vehicle's
own failsafe paths (LAND, RTL inside the simulated autopilot) still use its unbiased
estimate.

The EKF's origin is set where the vehicle stands when the flight starts (the mission's
take-off point, marked on the ground like the roof is measured from it), so the error the
flight sees is the drift since then, ``b(t) - b(t0)``: a GNSS copter flies relative to its
origin, not in absolute coordinates.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from aeroroof.autopilot_proxy import AutopilotProxy
from aeroroof.config.sim_localisation import GNSS_RNG_TAG, GnssConfig
from aeroroof.interfaces import Autopilot, Setpoint, VehicleState

__all__ = ["GnssAutopilot", "GnssError"]


def _stationary_cov(cfg: GnssConfig) -> np.ndarray:
    """Stationary covariance of ``(b, r)`` for one horizontal axis, shape (2, 2)."""
    from scipy.linalg import solve_continuous_lyapunov

    a, c = 1.0 / cfg.bias_time_constant_s, 1.0 / cfg.rate_time_constant_s
    A = np.array([[-a, 1.0], [0.0, -c]])
    Q = np.array([[0.0, 0.0], [0.0, 2.0 * cfg.rate_std_m_s**2 * c]])
    return np.asarray(solve_continuous_lyapunov(A, -Q), float)


class GnssError:
    """The GNSS-grade estimate's error in G (m), stepped on the autopilot clock.

    Parameters
    ----------
    cfg : GnssConfig
        The error model.
    seed : int
        The flight's seed (the generator is ``default_rng([seed, GNSS_RNG_TAG])``).
    t0 : float
        Clock at the start (s).
    """

    def __init__(self, cfg: GnssConfig, seed: int, t0: float) -> None:
        self.cfg = cfg
        self.rng = np.random.default_rng([seed, GNSS_RNG_TAG])
        self.scale = np.array([1.0, 1.0, cfg.vertical_factor])
        L = np.linalg.cholesky(_stationary_cov(cfg) + 1e-18 * np.eye(2))
        draw = L @ self.rng.standard_normal((2, 3))
        self.b = draw[0] * self.scale
        self.r = draw[1] * self.scale
        self.t = float(t0)

    @property
    def rate_G(self) -> np.ndarray:
        """``b'`` (m/s), shape (3,)."""
        return self.r - self.b / self.cfg.bias_time_constant_s

    def advance(self, t: float) -> None:
        """Step to clock ``t`` (s); Euler-Maruyama (steps of a tick, 1000x the time constants)."""
        dt = float(t) - self.t
        if dt <= 0.0:
            return
        c = self.cfg
        phi = np.exp(-dt / c.rate_time_constant_s)
        self.b = self.b + dt * self.rate_G
        noise = np.sqrt(1.0 - phi * phi) * c.rate_std_m_s * self.scale
        self.r = phi * self.r + noise * self.rng.standard_normal(3)
        self.t = float(t)


class GnssAutopilot(AutopilotProxy):
    """An :class:`Autopilot` whose position estimate is GNSS-grade (module doc).

    Parameters
    ----------
    inner : Autopilot
        The simulated autopilot.
    cfg : GnssConfig
        The error model.
    seed : int
        The flight's seed.
    """

    def __init__(self, inner: Autopilot, cfg: GnssConfig, seed: int) -> None:
        super().__init__(inner)
        self.error = GnssError(cfg, seed, float(inner.time_s()))
        self._b0 = self.error.b.copy()

    @property
    def offset_G(self) -> np.ndarray:
        """The estimate minus the truth now (m), shape (3,): the drift since the origin."""
        return self.error.b - self._b0

    def wait_until(self, t_s: float) -> None:
        """Run the vehicle to ``t_s`` and step the error with it."""
        self._inner.wait_until(t_s)
        self.error.advance(float(self._inner.time_s()))

    def state(self) -> VehicleState:
        """Return the estimate, off by the GNSS drift."""
        st = self._inner.state()
        return replace(
            st,
            p_G=np.asarray(st.p_G, float) + self.offset_G,
            v_G=np.asarray(st.v_G, float) + self.error.rate_G,
        )

    def send_setpoint(self, sp: Setpoint) -> None:
        """Pass the target on in the unbiased frame the simulated controller flies."""
        e = self.error
        # replace(), not a new Setpoint: an attitude/thrust target (the thrust press) rides along
        self._inner.send_setpoint(
            replace(
                sp,
                p_G=np.asarray(sp.p_G, float) - self.offset_G,
                v_G=np.asarray(sp.v_G, float) - e.rate_G,
            )
        )
