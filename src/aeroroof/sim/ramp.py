"""Straight-line trapezoidal target motion for the autopilot's own modes (take-off, RTL)."""

from __future__ import annotations

import math

import numpy as np

__all__ = ["LineRamp"]


class LineRamp:
    """Rest-to-rest motion along a straight line with a trapezoidal (or triangular) speed profile.

    Parameters
    ----------
    p0, p1 : ndarray, shape (3,)
        Start and end points (m, G).
    v_max : float
        Speed limit (m/s), > 0.
    a_max : float
        Acceleration limit (m/s^2), > 0.
    t0 : float
        Start time (s).

    Raises
    ------
    ValueError
        If ``v_max`` or ``a_max`` is not positive.
    """

    def __init__(
        self, p0: np.ndarray, p1: np.ndarray, v_max: float, a_max: float, t0: float
    ) -> None:
        if v_max <= 0.0 or a_max <= 0.0:
            raise ValueError(f"need v_max > 0 and a_max > 0, got {v_max}, {a_max}")
        self.p0 = np.asarray(p0, dtype=float).copy()
        self.p1 = np.asarray(p1, dtype=float).copy()
        d = self.p1 - self.p0
        self.length = float(np.linalg.norm(d))
        self.u = d / self.length if self.length > 0.0 else np.zeros(3)
        self.t0 = float(t0)
        self.a = a_max
        v = min(v_max, math.sqrt(self.length * a_max))
        self.v = v
        self.t_acc = v / a_max
        self.t_cruise = (self.length - v * self.t_acc) / v if v > 0.0 else 0.0
        self.t_end = self.t0 + 2.0 * self.t_acc + self.t_cruise

    def at(self, t: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Sample the motion at time ``t`` (s), clamped to ``[t0, t_end]``.

        Returns
        -------
        tuple of ndarray, each shape (3,)
            Position (m), velocity (m/s) and acceleration (m/s^2) in G.
        """
        tau = min(max(t - self.t0, 0.0), self.t_end - self.t0)
        ta, tc, a, v = self.t_acc, self.t_cruise, self.a, self.v
        if tau < ta:
            s, sd, sdd = 0.5 * a * tau * tau, a * tau, a
        elif tau < ta + tc:
            s, sd, sdd = 0.5 * a * ta * ta + v * (tau - ta), v, 0.0
        else:
            r = max(self.t_end - self.t0 - tau, 0.0)
            s, sd, sdd = self.length - 0.5 * a * r * r, a * r, -a if r > 0.0 else 0.0
        return self.p0 + s * self.u, sd * self.u, sdd * self.u
