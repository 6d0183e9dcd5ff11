"""Constant-velocity-from-rest profile (paper: 'Constant Velocity Trajectory from Rest').

In 1D, ``s(t) = b3 t^3 + b4 t^4`` for ``0 <= t <= t1`` then ``s1(t1) + v_f (t - t1)`` until
``t_f``, with ``b3 = 4 a_max^2 / (9 v_f)``, ``b4 = -4 a_max^3 / (27 v_f^2)``,
``t1 = 3 v_f / (2 a_max)`` and ``t_f = t1 + (Delta_s - s1(t1)) / v_f``. The acceleration
peaks at ``t1 / 2`` with value a_max; at t1 the speed is v_f and the acceleration 0.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["ConstantVelocityProfile"]


@dataclass(frozen=True)
class ConstantVelocityProfile:
    """The 1D nailing profile over a distance ``delta_s`` (m).

    Attributes
    ----------
    v_f : float
        Final (nailing) speed (m/s).
    a_max : float
        Peak acceleration (m/s^2).
    delta_s : float
        Distance from start to end (m); must be at least ``s1(t1)``.
    """

    v_f: float
    a_max: float
    delta_s: float

    def __post_init__(self) -> None:
        """Check the limits, and that ``delta_s`` covers the acceleration phase."""
        if self.v_f <= 0 or self.a_max <= 0:
            raise ValueError(f"need v_f > 0 and a_max > 0, got v_f={self.v_f}, a_max={self.a_max}")
        if self.delta_s < self.s1:
            raise ValueError(
                f"delta_s = {self.delta_s} m is shorter than the acceleration distance "
                f"s1(t1) = {self.s1} m"
            )

    @property
    def b3(self) -> float:
        """Cubic coefficient (m/s^3)."""
        return 4.0 * self.a_max**2 / (9.0 * self.v_f)

    @property
    def b4(self) -> float:
        """Quartic coefficient (m/s^4)."""
        return -4.0 * self.a_max**3 / (27.0 * self.v_f**2)

    @property
    def t1(self) -> float:
        """Time to reach v_f (s)."""
        return 1.5 * self.v_f / self.a_max

    @property
    def s1(self) -> float:
        """Distance covered while accelerating, ``s1(t1) = v_f t1 / 2`` (m)."""
        return self.b3 * self.t1**3 + self.b4 * self.t1**4

    @property
    def t_f(self) -> float:
        """Duration of the whole profile (s)."""
        return self.t1 + (self.delta_s - self.s1) / self.v_f

    def time_at(self, s: float) -> float:
        """Time (s) at which the profile reaches distance ``s`` (m), ``s1 <= s <= delta_s``.

        Before ``s1`` the quartic is inverted numerically (bisection, to 1e-12 s).
        """
        if s >= self.s1:
            return self.t1 + (s - self.s1) / self.v_f
        lo, hi = 0.0, self.t1
        while hi - lo > 1e-12:
            mid = 0.5 * (lo + hi)
            if self.b3 * mid**3 + self.b4 * mid**4 < s:
                lo = mid
            else:
                hi = mid
        return 0.5 * (lo + hi)

    def pieces(self) -> list[tuple[float, float, np.ndarray]]:
        """Return the profile as polynomial pieces.

        Returns
        -------
        list of (t_start, t_end, coeffs)
            Profile times (s) of each piece and ``coeffs``, shape (6,): the coefficients of
            s (m) in the local time ``t - t_start``. The acceleration piece, then the cruise
            piece when there is one.
        """
        acc = np.array([0.0, 0.0, 0.0, self.b3, self.b4, 0.0])
        cruise = np.array([self.s1, self.v_f, 0.0, 0.0, 0.0, 0.0])
        out = [(0.0, self.t1, acc)]
        if self.t_f > self.t1:
            out.append((self.t1, self.t_f, cruise))
        return out

    def s(self, t: np.ndarray | float) -> np.ndarray:
        """Distance along the profile.

        Parameters
        ----------
        t : float or ndarray, shape (n,)
            Profile time (s), clipped to [0, t_f].

        Returns
        -------
        ndarray, shape () or (n,)
            s(t) (m).
        """
        t = np.clip(np.asarray(t, float), 0.0, self.t_f)
        return np.where(
            t <= self.t1, self.b3 * t**3 + self.b4 * t**4, self.s1 + self.v_f * (t - self.t1)
        )

    def s_dot(self, t: np.ndarray | float) -> np.ndarray:
        """Speed along the profile.

        Parameters
        ----------
        t : float or ndarray, shape (n,)
            Profile time (s), clipped to [0, t_f].

        Returns
        -------
        ndarray, shape () or (n,)
            s'(t) (m/s).
        """
        t = np.clip(np.asarray(t, float), 0.0, self.t_f)
        return np.where(t <= self.t1, 3 * self.b3 * t**2 + 4 * self.b4 * t**3, self.v_f)

    def s_ddot(self, t: np.ndarray | float) -> np.ndarray:
        """Acceleration along the profile.

        Parameters
        ----------
        t : float or ndarray, shape (n,)
            Profile time (s), clipped to [0, t_f].

        Returns
        -------
        ndarray, shape () or (n,)
            s''(t) (m/s^2).
        """
        t = np.clip(np.asarray(t, float), 0.0, self.t_f)
        return np.where(t <= self.t1, 6 * self.b3 * t + 12 * self.b4 * t**2, 0.0)
